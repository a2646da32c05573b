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

/// The broad phase: every pair (i < j) of bodies whose axis-aligned boxes (around the same
/// world vertices [`collide`] uses, grown by 1 nm against rounding) overlap, with not both
/// static, sorted as a double loop over (i, j) would visit them — so a step sees the same
/// pairs in the same order as the O(n²) loop, only without the pairs that cannot touch
/// (sort and sweep along x, then the y test).
pub(crate) fn candidate_pairs(bodies: &[RigidBody2d]) -> Vec<(usize, usize)> {
    const GROW: f64 = 1e-9;
    let mut boxes: Vec<(usize, DVec2, DVec2)> = bodies
        .iter()
        .enumerate()
        .filter_map(|(i, b)| {
            let p = world_polygon(b)?;
            let (lo, hi) = p.vertices.iter().fold(
                (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
                |(lo, hi), v| (lo.min(*v), hi.max(*v)),
            );
            Some((i, lo - GROW, hi + GROW))
        })
        .collect();
    boxes.sort_by(|a, b| a.1.x.total_cmp(&b.1.x).then(a.0.cmp(&b.0)));
    let mut pairs = Vec::new();
    for (k, (i, lo, hi)) in boxes.iter().enumerate() {
        for (j, lo2, hi2) in &boxes[k + 1..] {
            if lo2.x > hi.x {
                break;
            }
            if lo2.y <= hi.y && lo.y <= hi2.y && !(bodies[*i].is_static() && bodies[*j].is_static())
            {
                pairs.push(((*i).min(*j), (*i).max(*j)));
            }
        }
    }
    pairs.sort_unstable();
    pairs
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

    /// The broad phase against the brute force it replaces: on random piles of boxes (some
    /// touching, some overlapping, some apart, a static floor), every pair `collide` finds is
    /// a candidate, and the candidates come in the double loop's order.
    #[test]
    fn broad_phase_keeps_every_colliding_pair_in_loop_order() {
        let mut rng = cgar_math::random::SplitMix64::new(11);
        for _ in 0..40 {
            let mut bodies = vec![
                RigidBody2d::fixed(
                    Shape::Rectangle {
                        width: 8.0,
                        height: 0.2,
                    },
                    DVec2::ZERO,
                )
                .unwrap(),
            ];
            for _ in 0..30 {
                let (w, h) = (rng.range_f64(0.2, 1.0), rng.range_f64(0.2, 1.0));
                let at = DVec2::new(rng.range_f64(-3.0, 3.0), rng.range_f64(0.0, 3.0));
                bodies.push(
                    RigidBody2d::new(
                        Shape::Rectangle {
                            width: w,
                            height: h,
                        },
                        1.0,
                    )
                    .unwrap()
                    .at(at, rng.range_f64(-3.2, 3.2)),
                );
            }
            let pairs = candidate_pairs(&bodies);
            let mut sorted = pairs.clone();
            sorted.sort_unstable();
            sorted.dedup();
            assert_eq!(pairs, sorted, "sorted, no pair twice");
            // exactly the pairs whose boxes (around the world vertices, grown by 1 nm)
            // overlap, not both static, by brute force over every pair
            let boxes: Vec<(DVec2, DVec2)> = bodies
                .iter()
                .map(|b| {
                    let rot = DVec2::from_angle(b.angle);
                    let world: Vec<DVec2> = b
                        .shape
                        .polygon()
                        .unwrap()
                        .vertices()
                        .iter()
                        .map(|v| b.position + rot.rotate(*v))
                        .collect();
                    let lo = world.iter().copied().reduce(DVec2::min).unwrap();
                    let hi = world.iter().copied().reduce(DVec2::max).unwrap();
                    (lo - 1e-9, hi + 1e-9)
                })
                .collect();
            let mut brute = Vec::new();
            for i in 0..bodies.len() {
                for j in i + 1..bodies.len() {
                    let ((lo, hi), (lo2, hi2)) = (boxes[i], boxes[j]);
                    let overlap = lo.x <= hi2.x && lo2.x <= hi.x && lo.y <= hi2.y && lo2.y <= hi.y;
                    if overlap && !(bodies[i].is_static() && bodies[j].is_static()) {
                        brute.push((i, j));
                    }
                }
            }
            assert_eq!(pairs, brute);
            let mut colliding = 0;
            for i in 0..bodies.len() {
                for j in i + 1..bodies.len() {
                    if collide(&bodies[i], &bodies[j]).is_some() {
                        colliding += 1;
                        assert!(
                            pairs.contains(&(i, j)),
                            "({i}, {j}) collides but is no candidate"
                        );
                    }
                }
            }
            assert!(colliding > 0 && pairs.len() < bodies.len() * (bodies.len() - 1) / 2);
        }
    }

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
        // reversed: the flat square's face is still the reference (its separation, −0.02,
        // is far better than any face of the tilted one), so the normal is −y, from the
        // tilted square (now the first body) down to the flat one
        let r = collide(&tilted, &square(DVec2::ZERO, 0.0)).unwrap();
        assert!((r.normal + DVec2::Y).length() < 1e-12, "{r:?}");
        assert_eq!(r.contacts.len(), 1);
        assert!((r.contacts[0].separation + 0.02).abs() < 1e-9);
        assert!(r.contacts[0].point.x.abs() < 1e-9);
        assert_ne!(
            r.contacts[0].feature, m.contacts[0].feature,
            "flipped pair, other id"
        );
    }

    /// The broad phase's 1 nm margin: two unit squares side by side are candidates up to a
    /// gap of 2 nm (each box grown by 1 nm) and not beyond; exactly touching grown boxes
    /// (closed intervals) are candidates; two static bodies never are.
    #[test]
    fn broad_phase_margin_and_static_pairs() {
        let pair = |gap: f64| {
            candidate_pairs(&[
                square(DVec2::ZERO, 0.0),
                square(DVec2::new(1.0 + gap, 0.0), 0.0),
            ])
        };
        assert_eq!(pair(0.0), vec![(0, 1)]);
        assert_eq!(pair(1.5e-9), vec![(0, 1)]);
        assert_eq!(pair(2.5e-9), vec![]);
        assert_eq!(pair(-0.1), vec![(0, 1)]);
        // the grown boxes meeting in exactly one x value: find the position where the
        // second box's grown left edge equals the first's grown right edge bit for bit
        let hi = 0.5 + 1e-9;
        let mut x: f64 = 1.0 + 2e-9 - 1e-15;
        while (x + -0.5) - 1e-9 < hi {
            x = x.next_up();
        }
        assert_eq!((x + -0.5) - 1e-9, hi, "an exact meeting point exists");
        let bodies = [square(DVec2::ZERO, 0.0), square(DVec2::new(x, 0.0), 0.0)];
        assert_eq!(candidate_pairs(&bodies), vec![(0, 1)]);
        // the same overlap, both static: no pair; one static: a pair
        let wall = |at: DVec2| {
            RigidBody2d::fixed(
                Shape::Rectangle {
                    width: 1.0,
                    height: 1.0,
                },
                at,
            )
            .unwrap()
        };
        let overlapping = DVec2::new(0.5, 0.0);
        assert_eq!(
            candidate_pairs(&[wall(DVec2::ZERO), wall(overlapping)]),
            vec![]
        );
        assert_eq!(
            candidate_pairs(&[wall(DVec2::ZERO), square(overlapping, 0.0)]),
            vec![(0, 1)]
        );
        // boxes that overlap in x but not in y, and in y but not in x
        let far = |at: DVec2| candidate_pairs(&[square(DVec2::ZERO, 0.0), square(at, 0.0)]);
        assert_eq!(far(DVec2::new(0.2, 3.0)), vec![]);
        assert_eq!(far(DVec2::new(0.2, -3.0)), vec![]);
        assert_eq!(far(DVec2::new(3.0, 0.2)), vec![]);
    }

    /// Exactly touching squares (separation 0) are in contact, not apart; a square on top
    /// and one at the side touch different faces, so no feature id is shared.
    #[test]
    fn touching_squares_are_in_contact() {
        let mut ids = Vec::new();
        for at in [DVec2::new(0.0, 1.0), DVec2::new(1.0, 0.0)] {
            let m = collide(&square(DVec2::ZERO, 0.0), &square(at, 0.0)).unwrap();
            assert!((m.normal - at).length() < 1e-12, "{m:?}");
            assert_eq!(m.contacts.len(), 2);
            assert!(m.contacts.iter().all(|c| c.separation == 0.0), "{m:?}");
            ids.push(m.contacts.iter().map(|c| c.feature).collect::<Vec<_>>());
        }
        assert!(ids[0].iter().all(|id| !ids[1].contains(id)), "{ids:?}");
    }

    /// A unit square resting 0.05 deep on a 2 m wide box and overhanging its right end: the
    /// incident edge (y = 0.45, x from 0.3 to 1.3) is clipped to the reference face's end at
    /// x = 1, so the contacts are (0.3, 0.475) and (1, 0.475), both 0.05 deep, each named
    /// by its own feature; the clipped point's feature differs from the one it had resting
    /// fully on the box. Mirrored, the left end clips alike.
    #[test]
    fn an_overhanging_edge_is_clipped_to_the_reference_face() {
        let slab = RigidBody2d::new(
            Shape::Rectangle {
                width: 2.0,
                height: 1.0,
            },
            1.0,
        )
        .unwrap();
        for side in [1.0, -1.0] {
            let inside = collide(&slab, &square(DVec2::new(0.2 * side, 0.95), 0.0)).unwrap();
            let over = collide(&slab, &square(DVec2::new(0.8 * side, 0.95), 0.0)).unwrap();
            assert!((over.normal - DVec2::Y).length() < 1e-12);
            let mut xs: Vec<f64> = over.contacts.iter().map(|c| c.point.x * side).collect();
            xs.sort_by(f64::total_cmp);
            assert_eq!(xs.len(), 2);
            assert!(
                (xs[0] - 0.3).abs() < 1e-12 && (xs[1] - 1.0).abs() < 1e-12,
                "{xs:?}"
            );
            for c in &over.contacts {
                assert!((c.point.y - 0.475).abs() < 1e-12 && (c.separation + 0.05).abs() < 1e-12);
            }
            let clipped = over
                .contacts
                .iter()
                .find(|c| (c.point.x * side - 1.0).abs() < 1e-12)
                .unwrap();
            let kept = over
                .contacts
                .iter()
                .find(|c| (c.point.x * side - 0.3).abs() < 1e-12)
                .unwrap();
            assert_ne!(clipped.feature, kept.feature);
            let ids: Vec<u32> = inside.contacts.iter().map(|c| c.feature).collect();
            assert!(ids.contains(&kept.feature), "{ids:?} {kept:?}");
            assert!(!ids.contains(&clipped.feature), "{ids:?} {clipped:?}");
        }
    }

    /// Feature ids name the pair of features: turning either square by a quarter turn puts
    /// another of its edges into the contact, so over the 16 combinations of turns, each with
    /// the upper square overhanging the right and then the left end (one contact point
    /// clipped, one kept), all 64 contact ids are distinct.
    #[test]
    fn every_pair_of_features_has_its_own_id() {
        let mut ids = Vec::new();
        for qa in 0..4 {
            for qb in 0..4 {
                let turn = |q: i32| f64::from(q) * core::f64::consts::FRAC_PI_2;
                for side in [0.8, -0.8] {
                    let m = collide(
                        &square(DVec2::ZERO, turn(qa)),
                        &square(DVec2::new(side, 0.95), turn(qb)),
                    )
                    .unwrap();
                    assert!((m.normal - DVec2::Y).length() < 1e-9, "{qa} {qb} {m:?}");
                    assert_eq!(m.contacts.len(), 2, "{qa} {qb} {m:?}");
                    ids.extend(m.contacts.iter().map(|c| c.feature));
                }
            }
        }
        let mut unique = ids.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), 64, "{ids:x?}");
    }
}
