//! Ordinary use of cgar-math, printed: vectors, a matrix inverse, a transform chain, the
//! lecture's camera, a ray through a triangle, a curve and a pose from four marker corners.
//!
//! ```text
//! cargo run -p cgar-math --example math_basics
//! ```

use cgar_math::camera::{Intrinsics, LectureCamera, LecturePipeline};
use cgar_math::curves::Bezier;
use cgar_math::geometry::{Ray, intersect_ray_triangle};
use cgar_math::glam::{DMat4, DVec2, DVec3, Mat2, Vec2, Vec3};
use cgar_math::matrix::CheckedInverse;
use cgar_math::tracking::{Pinhole, PnpMethod, Pose, rotation_from_vector, solve_pnp};
use cgar_math::{MathError, transform, vector};

fn main() -> Result<(), MathError> {
    // Skript 1.1: lengths, angles, projections; a zero vector is an error, not a NaN
    let (v, w) = (Vec3::new(3.0, 4.0, 0.0), Vec3::new(1.0, 0.0, 0.0));
    println!(
        "|v| = {}, angle(v, w) = {:.4} rad",
        v.length(),
        vector::angle(v, w)?
    );
    println!("v projected onto w = {:?}", vector::project(v, w)?.vector);
    if let Err(e) = vector::normalize(Vec3::ZERO) {
        println!("normalising the zero vector: {e}");
    }

    // Skript 2: a checked inverse; a singular matrix is an error
    let a = Mat2::from_cols(Vec2::new(2.0, 1.0), Vec2::new(1.0, 3.0));
    println!("A⁻¹ = {:?}", a.checked_inverse()?);
    if let Err(e) = Mat2::ZERO.checked_inverse() {
        println!("inverting a singular matrix: {e}");
    }

    // Skript 3.1: world_from_object = T · R, applied to a point
    let world_from_object = transform::translation(Vec3::new(1.0, 0.0, 0.0))
        * transform::rotation_z(std::f32::consts::FRAC_PI_2);
    println!(
        "(1, 0, 0) in the world: {:?}",
        world_from_object.transform_point3(Vec3::X)
    );

    // Skript 3.2: a point through every stage of the lecture's pipeline
    let camera = LectureCamera::look_at(
        DVec3::new(2.0, 3.0, 0.0),
        DVec3::new(5.0, 2.0, 0.0),
        DVec3::Z,
    )?;
    let lecture = LecturePipeline::new(
        camera,
        1.0,
        Intrinsics::from_fovx(1024, 768, 60f64.to_radians())?,
    )?;
    let t = lecture.trace(DMat4::IDENTITY, DVec3::new(5.0, 2.0, 1.0))?;
    println!(
        "camera {:.3?} → image {:.3?} → pixel {:.1?}",
        t.camera, t.image, t.pixel
    );

    // Skript 7.1: a ray through a triangle (Möller–Trumbore)
    let ray = Ray::new(Vec3::new(0.2, 0.2, 1.0), Vec3::new(0.0, 0.0, -1.0))?;
    let hit = intersect_ray_triangle(&ray, Vec3::ZERO, Vec3::X, Vec3::Y);
    println!("ray hits the triangle: {hit:?}");

    // Skript 4.1: a cubic Bézier curve at λ = 0.5
    let curve = Bezier::new(vec![
        Vec2::ZERO,
        Vec2::new(0.0, 1.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(1.0, 0.0),
    ])?;
    println!("Bézier(0.5) = {:?}", curve.eval(0.5)?);

    // beyond the lecture: a 10 cm marker's pose from its four corners, as OpenCV's solvePnP
    let k = Pinhole::new(800.0, 800.0, 320.0, 240.0)?;
    let truth = Pose {
        rotation: rotation_from_vector(DVec3::new(0.3, -0.2, 0.1))?,
        translation: DVec3::new(0.02, -0.01, 0.5),
    };
    let corners = [(-0.05, 0.05), (0.05, 0.05), (0.05, -0.05), (-0.05, -0.05)]
        .map(|(x, y)| DVec3::new(x, y, 0.0));
    let pixels: Vec<DVec2> = corners
        .iter()
        .map(|p| k.project(truth.transform_point(*p)))
        .collect::<Result<_, _>>()?;
    let sol = solve_pnp(&k, &corners, &pixels, PnpMethod::Planar)?;
    println!(
        "marker at {:.4?} m, reprojection error {:.1e} px",
        sol.pose.translation, sol.reprojection_rms
    );
    Ok(())
}
