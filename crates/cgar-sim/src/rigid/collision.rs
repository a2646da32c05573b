//! Convex polygon collision by the separating axis theorem, with contact manifolds from
//! clipping the incident edge against the reference face (as in Box2D).

use glam::DVec2;

use super::RigidBody2d;

/// One contact point between two bodies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Contact point in world coordinates (midway between the surfaces).
    pub point: DVec2,
    /// Separation along the normal (negative: penetration depth).
    pub separation: f64,
    /// Identifies the pair of features, so impulses can be carried over between steps.
    pub feature: u32,
}

/// The contact of two bodies: a shared normal (unit, from the first body to the second) and
/// one or two points.
#[derive(Debug, Clone, PartialEq)]
pub struct Manifold {
    /// Contact normal from the first body towards the second.
    pub normal: DVec2,
    /// Contact points (one or two).
    pub contacts: Vec<Contact>,
}

struct WorldPolygon {
    vertices: Vec<DVec2>,
    normals: Vec<DVec2>,
}

fn world_polygon(b: &RigidBody2d) -> Option<WorldPolygon> {
    let p = b.shape.polygon()?;
    let rot = DVec2::from_angle(b.angle);
    Some(WorldPolygon {
        vertices: p
            .vertices()
            .iter()
            .map(|v| b.position + rot.rotate(*v))
            .collect(),
        normals: p.normals().iter().map(|n| rot.rotate(*n)).collect(),
    })
}

/// The edge of `a` along which `b` is separated most, and that separation.
fn max_separation(a: &WorldPolygon, b: &WorldPolygon) -> (usize, f64) {
    let mut best = (0, f64::NEG_INFINITY);
    for (i, (n, v)) in a.normals.iter().zip(&a.vertices).enumerate() {
        let s = b
            .vertices
            .iter()
            .map(|w| n.dot(*w - *v))
            .fold(f64::INFINITY, f64::min);
        if s > best.1 {
            best = (i, s);
        }
    }
    best
}

fn clip(
    points: [DVec2; 2],
    ids: [u32; 2],
    normal: DVec2,
    offset: f64,
) -> Option<([DVec2; 2], [u32; 2])> {
    let d0 = normal.dot(points[0]) - offset;
    let d1 = normal.dot(points[1]) - offset;
    match (d0 <= 0.0, d1 <= 0.0) {
        (true, true) => Some((points, ids)),
        (false, false) => None,
        (keep0, _) => {
            let t = d0 / (d0 - d1);
            let cut = points[0] + (points[1] - points[0]) * t;
            Some(if keep0 {
                ([points[0], cut], [ids[0], ids[1] | 0x80])
            } else {
                ([cut, points[1]], [ids[0] | 0x80, ids[1]])
            })
        }
    }
}

/// The contact manifold of two polygonal bodies, `None` when they are apart (or a shape has no
/// polygon outline).
pub fn collide(a: &RigidBody2d, b: &RigidBody2d) -> Option<Manifold> {
    let pa = world_polygon(a)?;
    let pb = world_polygon(b)?;
    let (edge_a, sep_a) = max_separation(&pa, &pb);
    if sep_a > 0.0 {
        return None;
    }
    let (edge_b, sep_b) = max_separation(&pb, &pa);
    if sep_b > 0.0 {
        return None;
    }
    // prefer A as reference unless B's face is clearly better (keeps features coherent)
    let (reference, incident, edge, flip) = if sep_b > sep_a + 5e-4 {
        (&pb, &pa, edge_b, true)
    } else {
        (&pa, &pb, edge_a, false)
    };
    let n_ref = reference.normals[edge];
    // incident edge: most anti-parallel to the reference normal
    let inc = (0..incident.normals.len())
        .min_by(|&i, &j| {
            incident.normals[i]
                .dot(n_ref)
                .total_cmp(&incident.normals[j].dot(n_ref))
        })
        .unwrap_or(0);
    let m = incident.vertices.len();
    let k = reference.vertices.len();
    let inc_pts = [incident.vertices[inc], incident.vertices[(inc + 1) % m]];
    let v1 = reference.vertices[edge];
    let v2 = reference.vertices[(edge + 1) % k];
    let tangent = (v2 - v1).normalize_or_zero();
    let base = ((edge as u32) << 16) | ((inc as u32) << 8) | if flip { 0x4000_0000 } else { 0 };
    let ids = [base, base | 1];
    let (pts, ids) = clip(inc_pts, ids, -tangent, -tangent.dot(v1))?;
    let (pts, ids) = clip(pts, ids, tangent, tangent.dot(v2))?;
    let front = n_ref.dot(v1);
    let normal = if flip { -n_ref } else { n_ref };
    let contacts: Vec<Contact> = pts
        .iter()
        .zip(ids)
        .filter_map(|(p, id)| {
            let separation = n_ref.dot(*p) - front;
            (separation <= 0.0).then(|| Contact {
                point: *p - n_ref * (0.5 * separation),
                separation,
                feature: id,
            })
        })
        .collect();
    (!contacts.is_empty()).then_some(Manifold { normal, contacts })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rigid::Shape;

    fn square(at: DVec2, angle: f64) -> RigidBody2d {
        RigidBody2d::new(
            Shape::Rectangle {
                width: 1.0,
                height: 1.0,
            },
            1.0,
        )
        .unwrap()
        .at(at, angle)
    }

    #[test]
    fn separated_touching_and_resting() {
        assert!(
            collide(
                &square(DVec2::ZERO, 0.0),
                &square(DVec2::new(1.1, 0.0), 0.0)
            )
            .is_none()
        );
        let m = collide(
            &square(DVec2::ZERO, 0.0),
            &square(DVec2::new(0.0, 0.95), 0.0),
        )
        .unwrap();
        assert!((m.normal - DVec2::Y).length() < 1e-12);
        assert_eq!(m.contacts.len(), 2);
        for c in &m.contacts {
            assert!((c.separation + 0.05).abs() < 1e-12);
            assert!((c.point.y - 0.475).abs() < 1e-12);
        }
        // reversed order: the normal flips
        let m = collide(
            &square(DVec2::new(0.0, 0.95), 0.0),
            &square(DVec2::ZERO, 0.0),
        )
        .unwrap();
        assert!((m.normal + DVec2::Y).length() < 1e-12);
    }

    #[test]
    fn corner_contact_has_one_point() {
        let tilted = square(
            DVec2::new(0.0, 0.5 + 0.5f64.sqrt() - 0.02),
            core::f64::consts::FRAC_PI_4,
        );
        let m = collide(&square(DVec2::ZERO, 0.0), &tilted).unwrap();
        assert_eq!(m.contacts.len(), 1);
        assert!((m.contacts[0].separation + 0.02).abs() < 1e-9);
        assert!(m.contacts[0].point.x.abs() < 1e-9);
    }
}
