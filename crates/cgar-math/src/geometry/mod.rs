//! Geometric elements (Skript 7.1, 6.2.2): lines, rays and segments in parametric form, planes
//! in parametric and Hesse normal form, distances, intersections and axis-aligned boxes.
//!
//! Lines, segments, planes and boxes are generic over [`crate::Vector`], so the same code runs
//! in 2D and 3D, in `f32` and `f64` (a "plane" in 2D is a line in Hesse form, as in Übung 7.2).

mod aabb;
mod intersect;
mod line;
mod plane;

pub use aabb::Aabb;
pub use intersect::{
    LineIntersection, TriangleHit, intersect_line_plane, intersect_lines_2d, intersect_ray_plane,
    intersect_ray_triangle,
};
pub use line::{Line, Ray, Segment, SegmentClosest, distance_point_line, distance_point_segment};
pub use plane::{ParametricPlane, Plane};
