//! Planar targets: the homography of ≥ 4 coplanar points and both poses of the planar
//! ambiguity by IPPE (Collins & Bartoli, "Infinitesimal Plane-based Pose Estimation", IJCV
//! 2014), each refined by Levenberg–Marquardt and ranked by reprojection error.
//!
//! A square marker of side s has the corners of OpenCV's `SOLVEPNP_IPPE_SQUARE` order
//! ([`square_marker_points`]): (−s/2, s/2, 0), (s/2, s/2, 0), (s/2, −s/2, 0), (−s/2, −s/2, 0) —
//! top-left, top-right, bottom-right, bottom-left with the marker's y axis up and its z axis out
//! of the marker towards the viewer.

// Index loops mirror the matrix formulas they implement; `!(x > 0.0)` is meant: NaN fails it.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use glam::{DMat3, DVec2, DVec3};

use super::linalg::{rotation_z_to, solve};
use super::pinhole::Pinhole;
use super::pose::Pose;
use super::refine::{
    LmParams, PnpSolution, Shape, check_image_spread, check_in_front, check_inputs, refine_lm,
    shape, spread,
};
use crate::error::{MathError, Result};

/// Both poses of a planar target, ranked: `best` has the lower reprojection error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarPoses {
    /// The pose with the lower reprojection error.
    pub best: PnpSolution,
    /// The other pose of the ambiguity, when it puts every point in front of the camera.
    pub alternative: Option<PnpSolution>,
}

/// The four corners of a square marker of side `side`, in the IPPE_SQUARE order.
pub fn square_marker_points(side: f64) -> [DVec3; 4] {
    let h = 0.5 * side;
    [
        DVec3::new(-h, h, 0.0),
        DVec3::new(h, h, 0.0),
        DVec3::new(h, -h, 0.0),
        DVec3::new(-h, -h, 0.0),
    ]
}

/// The pose of a square marker of side `side` from its four corner pixels (in the order of
/// [`square_marker_points`]).
pub fn solve_square_marker(k: &Pinhole, side: f64, corners: &[DVec2; 4]) -> Result<PlanarPoses> {
    if !(side.is_finite() && side > 0.0) {
        return Err(MathError::InvalidParameter {
            name: "side",
            value: side,
            reason: "a marker side must be positive and finite",
        });
    }
    solve_planar(
        k,
        &square_marker_points(side),
        corners,
        &LmParams::default(),
    )
}

/// The homography H (3×3, H₃₃ = 1) with `to ~ H · (from, 1)` from ≥ 4 point pairs, by the
/// normalised DLT (Hartley) with least squares for more than four pairs.
pub fn homography(from: &[DVec2], to: &[DVec2]) -> Result<DMat3> {
    let f3: Vec<DVec3> = from.iter().map(|p| p.extend(0.0)).collect();
    check_inputs("homography", &f3, to, 4)?;
    check_image_spread(from)?;
    check_image_spread(to)?;
    let norm = |pts: &[DVec2]| {
        let n = pts.len() as f64;
        let c = pts.iter().copied().sum::<DVec2>() / n;
        let d = pts.iter().map(|p| (*p - c).length()).sum::<f64>() / n;
        let s = std::f64::consts::SQRT_2 / d.max(1e-300);
        (c, s)
    };
    let (cf, sf) = norm(from);
    let (ct, st) = norm(to);
    let mut ata = [[0.0; 8]; 8];
    let mut atb = [0.0; 8];
    for (a, b) in from.iter().zip(to) {
        let x = (*a - cf) * sf;
        let u = (*b - ct) * st;
        let r1 = [x.x, x.y, 1.0, 0.0, 0.0, 0.0, -u.x * x.x, -u.x * x.y];
        let r2 = [0.0, 0.0, 0.0, x.x, x.y, 1.0, -u.y * x.x, -u.y * x.y];
        for i in 0..8 {
            atb[i] += r1[i] * u.x + r2[i] * u.y;
            for j in 0..8 {
                ata[i][j] += r1[i] * r1[j] + r2[i] * r2[j];
            }
        }
    }
    let h = solve(ata, atb).map_err(|_| {
        MathError::Degenerate("the homography is singular (three points collinear?)")
    })?;
    let hn = DMat3::from_cols(
        DVec3::new(h[0], h[3], h[6]),
        DVec3::new(h[1], h[4], h[7]),
        DVec3::new(h[2], h[5], 1.0),
    );
    // H = T_to⁻¹ · Hn · T_from with T(p) = s (p − c)
    let t_from = DMat3::from_cols(
        DVec3::new(sf, 0.0, 0.0),
        DVec3::new(0.0, sf, 0.0),
        DVec3::new(-sf * cf.x, -sf * cf.y, 1.0),
    );
    let t_to_inv = DMat3::from_cols(
        DVec3::new(1.0 / st, 0.0, 0.0),
        DVec3::new(0.0, 1.0 / st, 0.0),
        DVec3::new(ct.x, ct.y, 1.0),
    );
    let h = t_to_inv * hn * t_from;
    let w = h.z_axis.z;
    // relative: a w that is rounding noise beside the other entries is a 0
    let biggest = h.to_cols_array().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if !(w.abs() > 1e-12 * biggest) || !h.is_finite() {
        return Err(MathError::Degenerate(
            "the homography maps the plane origin to infinity",
        ));
    }
    Ok(h / w)
}

/// IPPE: the two rotations (camera_from_plane) of a plane whose homography to normalised image
/// coordinates is `h`, from its Jacobian at the plane origin.
fn ippe_rotations(h: &DMat3) -> Result<[DMat3; 2]> {
    let e = |r: usize, c: usize| h.col(c)[r];
    let (p, q) = (e(0, 2), e(1, 2)); // image of the origin (H₃₃ = 1)
    let j00 = e(0, 0) - e(2, 0) * p;
    let j01 = e(0, 1) - e(2, 1) * p;
    let j10 = e(1, 0) - e(2, 0) * q;
    let j11 = e(1, 1) - e(2, 1) * q;
    let rv = rotation_z_to(DVec3::new(p, q, 1.0).normalize());
    let g = |r: usize, c: usize| rv.col(c)[r];
    let b00 = g(0, 0) - p * g(2, 0);
    let b01 = g(0, 1) - p * g(2, 1);
    let b10 = g(1, 0) - q * g(2, 0);
    let b11 = g(1, 1) - q * g(2, 1);
    // A = B⁻¹ J up to a positive factor, which the division by γ below removes: B⁻¹ is
    // adj(B) / det B, and det B = (p, q, 1)·(rv z) = √(1 + p² + q²) > 0 (Cauchy–Binet over
    // B = [I | −(p, q)] · rv's first two columns), so B is never singular
    let (i00, i01, i10, i11) = (b11, -b01, -b10, b00);
    let a00 = i00 * j00 + i01 * j10;
    let a01 = i00 * j01 + i01 * j11;
    let a10 = i10 * j00 + i11 * j10;
    let a11 = i10 * j01 + i11 * j11;
    let s00 = a00 * a00 + a01 * a01;
    let s01 = a00 * a10 + a01 * a11;
    let s11 = a10 * a10 + a11 * a11;
    let gamma = (0.5 * (s00 + s11 + ((s00 - s11) * (s00 - s11) + 4.0 * s01 * s01).sqrt())).sqrt();
    if !(gamma > 1e-300) || !gamma.is_finite() {
        return Err(MathError::Degenerate("IPPE: the homography has no scale"));
    }
    let (r00, r01, r10, r11) = (a00 / gamma, a01 / gamma, a10 / gamma, a11 / gamma);
    let b0 = (1.0 - r00 * r00 - r10 * r10).max(0.0).sqrt();
    let mut b1 = (1.0 - r01 * r01 - r11 * r11).max(0.0).sqrt();
    if -(r00 * r01 + r10 * r11) < 0.0 {
        b1 = -b1;
    }
    let make = |b0: f64, b1: f64| {
        let c1 = DVec3::new(r00, r10, b0);
        let c2 = DVec3::new(r01, r11, b1);
        rv * DMat3::from_cols(c1, c2, c1.cross(c2))
    };
    Ok([make(b0, b1), make(-b0, -b1)])
}

/// The least-squares translation for a known rotation: x_i (R Xᵢ + t)_z = (R Xᵢ + t)_x, etc.
fn translation_for(r: &DMat3, plane: &[DVec2], normalized: &[DVec2]) -> Result<DVec3> {
    let mut a = [[0.0; 3]; 3];
    let mut b = [0.0; 3];
    for (x, u) in plane.iter().zip(normalized) {
        let rp = *r * x.extend(0.0);
        let rows = [
            ([1.0, 0.0, -u.x], u.x * rp.z - rp.x),
            ([0.0, 1.0, -u.y], u.y * rp.z - rp.y),
        ];
        for (row, rhs) in rows {
            for i in 0..3 {
                b[i] += row[i] * rhs;
                for j in 0..3 {
                    a[i][j] += row[i] * row[j];
                }
            }
        }
    }
    let t = solve(a, b)?;
    Ok(DVec3::from_array(t))
}

/// Both poses of ≥ 4 coplanar `object` points seen at `image`, each refined by
/// Levenberg–Marquardt, ranked by reprojection error.
pub fn solve_planar(
    k: &Pinhole,
    object: &[DVec3],
    image: &[DVec2],
    params: &LmParams,
) -> Result<PlanarPoses> {
    check_inputs("planar PnP", object, image, 4)?;
    let (c, w, v) = spread(object);
    match shape(w) {
        Shape::Collinear => return Err(MathError::Degenerate("the object points are collinear")),
        Shape::General => {
            return Err(MathError::Degenerate(
                "the object points are not coplanar: use the Lm method",
            ));
        }
        Shape::Coplanar => {}
    }
    check_image_spread(image)?;
    // plane frame: origin at the centroid; axes along the spread (or the object's own x, y when
    // the points already lie in z = 0, which keeps the square marker exact)
    let in_xy = object
        .iter()
        .all(|p| (p.z - c.z).abs() <= 1e-12 * (1.0 + w[2].sqrt()));
    let object_from_plane = if in_xy {
        DMat3::IDENTITY
    } else {
        let a = DVec3::new(v[0][2], v[1][2], v[2][2]);
        let b = DVec3::new(v[0][1], v[1][1], v[2][1]);
        DMat3::from_cols(a, b, a.cross(b))
    };
    let plane_from_object = object_from_plane.transpose();
    let plane: Vec<DVec2> = object
        .iter()
        .map(|p| (plane_from_object * (*p - c)).truncate())
        .collect();
    let normalized: Vec<DVec2> = image.iter().map(|u| k.normalize(*u)).collect();
    let h = homography(&plane, &normalized)?;
    let rotations = ippe_rotations(&h)?;
    let mut found = Vec::with_capacity(2);
    for r_plane in rotations {
        let t_plane = translation_for(&r_plane, &plane, &normalized)?;
        // p_cam = R_p Pᵀ (X − c) + t_p  ⇒  R = R_p Pᵀ, t = t_p − R c
        let r = r_plane * plane_from_object;
        let init = Pose {
            rotation: r,
            translation: t_plane - r * c,
        };
        if check_in_front(&init, object).is_err() {
            continue;
        }
        if let Ok(sol) = refine_lm(k, object, image, init, params) {
            found.push(sol);
        }
    }
    found.sort_by(|a, b| a.reprojection_rms.total_cmp(&b.reprojection_rms));
    let mut it = found.into_iter();
    let best = it.next().ok_or(MathError::BehindCamera { depth: 0.0 })?;
    Ok(PlanarPoses {
        best,
        alternative: it.next(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn k() -> Pinhole {
        Pinhole::new(800.0, 700.0, 320.0, 240.0).unwrap()
    }

    /// The point `h` maps `p` to.
    fn apply(h: DMat3, p: DVec2) -> DVec2 {
        let q = h * p.extend(1.0);
        q.truncate() / q.z
    }

    fn max_abs(m: DMat3) -> f64 {
        m.to_cols_array().iter().fold(0.0f64, |d, v| d.max(v.abs()))
    }

    /// A known H (H₃₃ = 1) applied to pixel-sized points is recovered to 10⁻¹⁰ (relative), from
    /// exactly four pairs and from nine (least squares), whatever scale H is given at;
    /// collinear points and an H that sends the plane origin to infinity (H₃₃ = 0, found as
    /// rounding noise beside the other entries) are refused.
    #[test]
    fn homography_recovers_a_known_one() {
        let h = DMat3::from_cols(
            DVec3::new(1.2, 0.1, 2e-4),
            DVec3::new(-0.3, 0.9, -1e-4),
            DVec3::new(350.0, 220.0, 1.0),
        );
        let grid: Vec<DVec2> = (0..9)
            .map(|i| DVec2::new((i % 3) as f64 * 150.0 - 40.0, (i / 3) as f64 * 90.0 + 10.0))
            .collect();
        let corners = [grid[0], grid[2], grid[8], grid[6]];
        for from in [&corners[..], &grid[..]] {
            let to: Vec<DVec2> = from.iter().map(|p| apply(h * 3.5, *p)).collect();
            let got = homography(from, &to).unwrap();
            let rel = (got - h)
                .to_cols_array()
                .iter()
                .zip(h.to_cols_array())
                .fold(0.0f64, |d, (e, v)| d.max(e.abs() / v.abs().max(1e-3)));
            assert!(rel < 1e-10, "{got} vs {h}");
        }
        let line: Vec<DVec2> = (0..4)
            .map(|i| DVec2::new(i as f64, 2.0 * i as f64))
            .collect();
        assert!(matches!(
            homography(&line, &corners),
            Err(MathError::Degenerate(_))
        ));
        // (x, y) ↦ ((x + 1)/(x + y), y/(x + y)): the origin goes to infinity
        let to_inf = DMat3::from_cols(
            DVec3::new(1.0, 0.0, 1.0),
            DVec3::new(0.0, 1.0, 1.0),
            DVec3::new(1.0, 0.0, 0.0),
        );
        let from = [
            DVec2::new(1.0, 0.0),
            DVec2::new(0.0, 1.0),
            DVec2::new(2.0, 3.0),
            DVec2::new(3.0, 1.0),
        ];
        // at four scales of the image, so that the threshold cannot be absolute
        for scale in [1e-3, 1.0, 1e3, 1e6] {
            let to: Vec<DVec2> = from.iter().map(|p| apply(to_inf, *p) * scale).collect();
            assert!(
                matches!(
                    homography(&from, &to),
                    Err(MathError::Degenerate(msg)) if msg.contains("infinity")
                ),
                "{scale}"
            );
        }
    }

    /// IPPE on the exact homography H = [r₁ r₂ t]/t_z of a plane seen by (R, t): one of its two
    /// rotations is R; the other has the in-plane axes reflected through the plane normal to
    /// the line of sight v = t/|t| (I − 2vvᵀ applied to r₁ and r₂, so the plane's normal is
    /// mirrored about v: the planar ambiguity in closed form).
    #[test]
    fn ippe_gives_the_pose_and_its_mirror_about_the_line_of_sight() {
        for (w, t) in [
            (DVec3::new(0.5, 0.0, 0.0), DVec3::new(0.02, 0.01, 1.5)),
            (DVec3::new(2.8, 0.4, -0.3), DVec3::new(-0.2, 0.15, 0.9)),
            (DVec3::new(0.1, -0.6, 1.9), DVec3::new(0.3, -0.1, 2.0)),
        ] {
            let r = super::super::pose::exp_so3(w);
            let h = DMat3::from_cols(r.x_axis, r.y_axis, t) * (1.0 / t.z);
            let [a, b] = ippe_rotations(&h).unwrap();
            let v = t.normalize();
            let mirror = DMat3::IDENTITY - 2.0 * DMat3::from_cols(v * v.x, v * v.y, v * v.z);
            let (m1, m2) = (mirror * r.x_axis, mirror * r.y_axis);
            let other = DMat3::from_cols(m1, m2, m1.cross(m2));
            let (same, alt) = if max_abs(a - r) < max_abs(b - r) {
                (a, b)
            } else {
                (b, a)
            };
            assert!(max_abs(same - r) < 1e-12, "{same} vs {r}");
            assert!(max_abs(alt - other) < 1e-12, "{alt} vs {other}");
            // and the least-squares translation for the true rotation is t
            let plane: Vec<DVec2> = (0..5)
                .map(|i| DVec2::new((i % 3) as f64 * 0.04 - 0.03, (i / 2) as f64 * 0.05 - 0.02))
                .collect();
            let normalized: Vec<DVec2> = plane
                .iter()
                .map(|p| {
                    let c = r * p.extend(0.0) + t;
                    c.truncate() / c.z
                })
                .collect();
            let got = translation_for(&r, &plane, &normalized).unwrap();
            assert!((got - t).length() < 1e-12, "{got} vs {t}");
        }
        // a NaN, and no scale
        let mut nan = DMat3::IDENTITY;
        nan.z_axis.x = f64::NAN;
        assert!(ippe_rotations(&nan).is_err());
        assert!(matches!(
            ippe_rotations(&DMat3::from_cols(DVec3::ZERO, DVec3::ZERO, DVec3::Z)),
            Err(MathError::Degenerate(msg)) if msg.contains("scale")
        ));
    }

    /// Without refinement (no iteration) IPPE and the least-squares translation already give
    /// the exact pose of exact pixels: for a square marker in z = 0 and for points on a plane
    /// that is neither z = 0 nor through the origin (the plane frame from the spread).
    #[test]
    fn the_closed_form_alone_is_exact_on_exact_pixels() {
        let truth = Pose {
            rotation: super::super::pose::exp_so3(DVec3::new(2.9, 0.3, 0.2)),
            translation: DVec3::new(0.05, -0.03, 0.7),
        };
        let tilted = DMat3::from_rotation_y(0.4) * DMat3::from_rotation_x(-0.3);
        let scattered: Vec<DVec3> = [
            (0.0, 0.0),
            (0.1, 0.02),
            (0.03, 0.09),
            (-0.05, 0.04),
            (0.06, -0.07),
        ]
        .iter()
        .map(|&(x, y)| tilted * DVec3::new(x, y, 0.0) + DVec3::new(0.3, -0.1, 0.2))
        .collect();
        let none = LmParams {
            max_iterations: 0,
            ..Default::default()
        };
        for object in [square_marker_points(0.1).to_vec(), scattered] {
            let image: Vec<DVec2> = object
                .iter()
                .map(|p| k().project(truth.transform_point(*p)).unwrap())
                .collect();
            let both = solve_planar(&k(), &object, &image, &none).unwrap();
            assert_eq!(both.best.iterations, 0);
            assert!(both.best.pose.rotation_angle_to(&truth) < 1e-9, "{both:?}");
            assert!((both.best.pose.translation - truth.translation).length() < 1e-9);
            assert!(both.best.reprojection_rms < 1e-7);
            let alt = both.alternative.expect("both poses are in front");
            assert!(alt.reprojection_rms > both.best.reprojection_rms);
        }
    }

    /// Hartley's normalisation is what keeps the DLT solvable for pixel coordinates far from
    /// the origin: nine points around (10⁴, 5·10³), 400 px and 1.5 px apart, map back to their
    /// images within 10⁻⁹ of their spacing (with the scale inverted, or without centring, the
    /// 8×8 system is singular to rounding there). A square marker's corners by hand; it needs a positive
    /// side: 0 is refused as a parameter, before any geometry.
    #[test]
    fn homography_far_from_the_origin_and_the_marker_side() {
        let h = DMat3::from_cols(
            DVec3::new(1.2, 0.1, 2e-6),
            DVec3::new(-0.3, 0.9, -1e-6),
            DVec3::new(350.0, 220.0, 1.0),
        );
        // 400 px apart (a wrong scale shows) and 1.5 px apart (a wrong centre shows)
        for spread in [400.0, 1.5] {
            let from: Vec<DVec2> = (0..9)
                .map(|i| {
                    let grid = DVec2::new(
                        (i % 3) as f64 * 1.5,
                        (i / 3) as f64 * 0.9 + 0.1 * (i % 2) as f64,
                    );
                    DVec2::new(1e4, 5e3) + grid * spread
                })
                .collect();
            let to: Vec<DVec2> = from.iter().map(|p| apply(h, *p)).collect();
            let got = homography(&from, &to).unwrap();
            for (f, t) in from.iter().zip(&to) {
                let err = (apply(got, *f) - *t).length();
                assert!(err < 1e-9 * spread.max(1.0), "{spread}: {f} off by {err}");
            }
        }
        let corners = [
            DVec2::new(300.0, 200.0),
            DVec2::new(340.0, 200.0),
            DVec2::new(340.0, 240.0),
            DVec2::new(300.0, 240.0),
        ];
        // the corners by hand, in OpenCV's IPPE_SQUARE order
        let want = [(-0.1, 0.1), (0.1, 0.1), (0.1, -0.1), (-0.1, -0.1)];
        for (got, (x, y)) in square_marker_points(0.2).iter().zip(want) {
            assert_eq!(*got, DVec3::new(x, y, 0.0));
        }
        for side in [0.0, -0.1, f64::NAN] {
            assert!(matches!(
                solve_square_marker(&k(), side, &corners),
                Err(MathError::InvalidParameter { name: "side", .. })
            ));
        }
        assert!(solve_square_marker(&k(), 0.1, &corners).is_ok());
    }
}
