//! The scenes of the app: each has a settings struct (plain data, testable without a window),
//! a `*_panel_ui` for its parameters and a `*_view` that draws it.

pub mod camera;
pub mod cloth;
pub mod coordinates;
pub mod curves;
pub mod deformables;
pub mod ik;
pub mod lighting;
pub mod particles;
pub mod rigid;
pub mod skinning;
pub mod tracking;
pub mod vectors;

/// Every scene, by its command-line name (single kebab-case words).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SceneId {
    /// Vectors: dot, angle, projection, orthogonal, cross/area (Skript 1.1).
    Vectors,
    /// Coordinate systems and the change of basis; the 2D camera of Übung 3.5 (Skript 2).
    Coordinates,
    /// The camera pipeline, lecture and GPU conventions, with an observer view (Skript 3.2).
    Camera,
    /// Marker tracking in 2D and the AR loop (Skript 3.3).
    Tracking,
    /// Curves and basis functions (Skript 4.1).
    Curves,
    /// Blinn-Phong lighting and texture filtering (Skript 5).
    Lighting,
    /// Skeletons and skinning (Skript 6.2).
    Skinning,
    /// Inverse kinematics on an N-link planar chain (Skript 6.3).
    Ik,
    /// Particles and fire (Skript 8.1).
    Particles,
    /// Mass–spring cloth (Skript 8.1).
    Cloth,
    /// 2D rigid bodies with contacts (Skript 8.2).
    Rigid,
    /// Shape-matching deformables (Skript 8.3).
    Deformables,
}

impl SceneId {
    /// All scenes in menu order.
    pub const ALL: [SceneId; 12] = [
        SceneId::Vectors,
        SceneId::Coordinates,
        SceneId::Camera,
        SceneId::Tracking,
        SceneId::Curves,
        SceneId::Lighting,
        SceneId::Skinning,
        SceneId::Ik,
        SceneId::Particles,
        SceneId::Cloth,
        SceneId::Rigid,
        SceneId::Deformables,
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            SceneId::Vectors => "vectors",
            SceneId::Coordinates => "coordinates",
            SceneId::Camera => "camera",
            SceneId::Tracking => "tracking",
            SceneId::Curves => "curves",
            SceneId::Lighting => "lighting",
            SceneId::Skinning => "skinning",
            SceneId::Ik => "ik",
            SceneId::Particles => "particles",
            SceneId::Cloth => "cloth",
            SceneId::Rigid => "rigid-bodies",
            SceneId::Deformables => "deformables",
        }
    }

    /// The menu title.
    pub fn title(self) -> &'static str {
        match self {
            SceneId::Vectors => "1 Vectors and matrices",
            SceneId::Coordinates => "2 Coordinate systems",
            SceneId::Camera => "3 Camera pipeline",
            SceneId::Tracking => "4 Tracking and AR",
            SceneId::Curves => "5 Curves",
            SceneId::Lighting => "6 Lighting and textures",
            SceneId::Skinning => "7 Skinning",
            SceneId::Ik => "8 Inverse kinematics",
            SceneId::Particles => "9 Particles and fire",
            SceneId::Cloth => "10 Cloth",
            SceneId::Rigid => "11 Rigid bodies 2D",
            SceneId::Deformables => "12 Deformables",
        }
    }

    /// The scene with this command-line name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// A labelled 3-vector of drag values; true when changed.
pub fn vec3_row(ui: &mut egui::Ui, label: &str, v: &mut glam::Vec3, speed: f32) -> bool {
    ui.horizontal(|ui| {
        let l = ui.label(label).id;
        let mut changed = false;
        for c in [&mut v.x, &mut v.y, &mut v.z] {
            changed |= ui
                .add(egui::DragValue::new(c).speed(speed).max_decimals(3))
                .labelled_by(l)
                .changed();
        }
        changed
    })
    .inner
}

/// Formats a 3-vector for the number tables.
pub fn fmt3(v: impl Into<glam::DVec3>) -> String {
    let v = v.into();
    format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z)
}

/// Maps a canvas: world units (y up) to screen points (y down), centred in `rect`.
#[derive(Debug, Clone, Copy)]
pub struct Canvas {
    /// The screen rectangle.
    pub rect: egui::Rect,
    /// Screen points per world unit.
    pub scale: f32,
    /// World point at the rectangle's centre.
    pub center: glam::Vec2,
}

impl Canvas {
    /// World → screen.
    pub fn to_screen(self, p: glam::Vec2) -> egui::Pos2 {
        let c = self.rect.center();
        egui::pos2(
            c.x + (p.x - self.center.x) * self.scale,
            c.y - (p.y - self.center.y) * self.scale,
        )
    }

    /// Screen → world.
    pub fn to_world(self, p: egui::Pos2) -> glam::Vec2 {
        let c = self.rect.center();
        glam::Vec2::new(
            (p.x - c.x) / self.scale + self.center.x,
            -(p.y - c.y) / self.scale + self.center.y,
        )
    }

    /// Draws a light grid with unit spacing and the axes.
    pub fn grid(self, painter: &egui::Painter) {
        let grey = egui::Stroke::new(1.0, egui::Color32::from_gray(50));
        let axis = egui::Stroke::new(1.5, egui::Color32::from_gray(110));
        let lo = self.to_world(self.rect.left_bottom());
        let hi = self.to_world(self.rect.right_top());
        for x in (lo.x.floor() as i32)..=(hi.x.ceil() as i32) {
            let s = if x == 0 { axis } else { grey };
            painter.line_segment(
                [
                    self.to_screen(glam::Vec2::new(x as f32, lo.y)),
                    self.to_screen(glam::Vec2::new(x as f32, hi.y)),
                ],
                s,
            );
        }
        for y in (lo.y.floor() as i32)..=(hi.y.ceil() as i32) {
            let s = if y == 0 { axis } else { grey };
            painter.line_segment(
                [
                    self.to_screen(glam::Vec2::new(lo.x, y as f32)),
                    self.to_screen(glam::Vec2::new(hi.x, y as f32)),
                ],
                s,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_single_kebab_case_words_and_round_trip() {
        for s in SceneId::ALL {
            assert!(
                s.name().chars().all(|c| c.is_ascii_lowercase() || c == '-'),
                "{}",
                s.name()
            );
            assert_eq!(SceneId::from_name(s.name()), Some(s));
        }
        assert_eq!(SceneId::from_name("nope"), None);
    }

    #[test]
    fn canvas_round_trip() {
        let c = Canvas {
            rect: egui::Rect::from_min_size(egui::pos2(10.0, 20.0), egui::vec2(400.0, 300.0)),
            scale: 50.0,
            center: glam::Vec2::new(1.0, -1.0),
        };
        let p = glam::Vec2::new(2.5, 0.5);
        assert!((c.to_world(c.to_screen(p)) - p).length() < 1e-5);
        assert!(
            c.to_screen(glam::Vec2::new(1.0, 0.0)).y < c.to_screen(glam::Vec2::new(1.0, -1.0)).y,
            "world y up"
        );
    }
}
