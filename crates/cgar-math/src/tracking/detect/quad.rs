//! The marker candidate's quadrilateral: the convex hull of a dark component and the four
//! hull points that span it, accepted only when the hull hugs that quad.

use glam::DVec2;

fn cross(o: DVec2, a: DVec2, b: DVec2) -> f64 {
    (a - o).perp_dot(b - o)
}

/// One half of the monotone chain hull: appends the points of `chain` (sorted by x, then y;
/// or that reversed) that turn left (counter-clockwise with y up: positive [`cross`]) — collinear
/// points dropped — and removes the last, where the other half starts. Both halves give the
/// hull from the least point, counter-clockwise with y up.
pub(super) fn half_hull<'a>(hull: &mut Vec<DVec2>, chain: impl Iterator<Item = &'a DVec2>) {
    let start = hull.len();
    for &p in chain {
        while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
        {
            hull.pop();
        }
        hull.push(p);
    }
    hull.pop();
}

/// The convex quadrilateral of a component given by its rows' extents (y, leftmost x,
/// rightmost x) in increasing y, clockwise on screen, when its hull is one.
pub(super) fn quad_of_rows(rows: &[(u32, u32, u32)], min_side: f64) -> Option<[DVec2; 4]> {
    let mut pts: Vec<DVec2> = Vec::with_capacity(2 * rows.len());
    for &(y, x0, x1) in rows {
        let y = y as f64;
        pts.push(DVec2::new(x0 as f64, y));
        if x1 != x0 {
            pts.push(DVec2::new(x1 as f64, y));
        }
    }
    // Andrew's monotone chain: one half left to right, the other back
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let mut hull: Vec<DVec2> = Vec::with_capacity(pts.len() + 1);
    half_hull(&mut hull, pts.iter());
    half_hull(&mut hull, pts.iter().rev());
    if hull.len() < 4 {
        return None;
    }
    // diagonal: the farthest pair; the other corners: farthest from it on each side (of equally
    // far candidates, as a square's two diagonals, the first in hull order: `max_by` keeps the
    // last maximum, so it walks the candidates backwards)
    let dist2 = |(i, j): (usize, usize)| (hull[i] - hull[j]).length_squared();
    let (ia, ic) = (0..hull.len())
        .flat_map(|i| (i + 1..hull.len()).map(move |j| (i, j)))
        .rev()
        .max_by(|&p, &q| dist2(p).total_cmp(&dist2(q)))?;
    let (a, c) = (hull[ia], hull[ic]);
    // (a side with no hull point gives a corner on the diagonal, which the convexity test
    // below refuses)
    let side = |p: &&DVec2| cross(a, c, **p);
    let b = *hull
        .iter()
        .rev()
        .max_by(|p, q| side(p).total_cmp(&side(q)))?;
    let d = *hull.iter().min_by(|p, q| side(p).total_cmp(&side(q)))?;
    // clockwise on screen (positive shoelace area with y down): twice the area of a, d, c, b
    // is (c − a) × (b − d) = side(b) − side(d), positive for corners on opposite sides
    let quad = [a, d, c, b];
    // every side long enough, convex, and the hull hugging the quad
    let sides: Vec<f64> = (0..4)
        .map(|i| (quad[(i + 1) % 4] - quad[i]).length())
        .collect();
    if sides.iter().any(|s| *s < min_side - 2.0) {
        return None;
    }
    if (0..4).any(|i| cross(quad[i], quad[(i + 1) % 4], quad[(i + 2) % 4]) <= 0.0) {
        return None;
    }
    let tol = (0.06 * sides.iter().sum::<f64>() / 4.0).max(1.5);
    for p in &hull {
        let dist = (0..4)
            .map(|i| {
                let (p0, p1) = (quad[i], quad[(i + 1) % 4]);
                (p1 - p0).perp_dot(*p - p0).abs() / (p1 - p0).length()
            })
            .fold(f64::INFINITY, f64::min);
        if dist > tol {
            return None;
        }
    }
    Some(quad)
}
