//! Each stage of the detector against an oracle of its own: window sums and dark pixels by
//! brute force, components by flood fill, quads and edges from shapes drawn here with known
//! corners, cells and codes from markers placed and turned here by hand.

use glam::{DMat2, DVec2};

use super::components::{Run, connect_runs, runs_by_component};
use super::decode::{border_is_dark, decode};
use super::edges::refine;
use super::quad::{half_hull, quad_of_rows};
use super::threshold::{dark_runs, integral_image, next_byte};
use super::*;
use crate::random::SplitMix64;

fn random_image(rng: &mut SplitMix64, w: u32, h: u32) -> GrayImage {
    // half the images plain noise, half stripes on noise (windows then straddle dark and bright)
    let striped = rng.below(2) == 0;
    let data = (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as i64, (i / w) as i64);
            if striped {
                let wave = if (x / 3 + y / 2) % 3 == 0 { 40 } else { 190 };
                (wave + rng.below(31) as i64 - 15) as u8
            } else {
                rng.below(256) as u8
            }
        })
        .collect();
    GrayImage::new(w, h, data).unwrap()
}

#[test]
fn the_integral_image_holds_every_prefix_sum() {
    let mut rng = SplitMix64::new(1);
    for (w, h) in [(1, 1), (1, 7), (9, 1), (13, 11)] {
        let img = random_image(&mut rng, w, h);
        let ii = integral_image(&img);
        let (w, h) = (w as usize, h as usize);
        assert_eq!(ii.len(), (w + 1) * (h + 1));
        for y in 0..=h {
            for x in 0..=w {
                let brute: u32 = (0..y)
                    .flat_map(|yy| (0..x).map(move |xx| (yy, xx)))
                    .map(|(yy, xx)| img.data[yy * w + xx] as u32)
                    .sum();
                assert_eq!(ii[y * (w + 1) + x], brute, "{w}×{h} at ({x}, {y})");
            }
        }
    }
}

/// v < mean − offset over the window clipped to the image, i.e. sum − v·area > offset·area,
/// summed pixel by pixel.
fn dark_by_brute_force(img: &GrayImage, r: usize, offset: f64) -> Vec<bool> {
    let (w, h) = (img.width as usize, img.height as usize);
    let mut out = Vec::with_capacity(w * h);
    for y in 0..h {
        for x in 0..w {
            let (mut sum, mut area) = (0i64, 0i64);
            for yy in y.saturating_sub(r)..=(y + r).min(h - 1) {
                for xx in x.saturating_sub(r)..=(x + r).min(w - 1) {
                    sum += img.data[yy * w + xx] as i64;
                    area += 1;
                }
            }
            out.push((sum - img.data[y * w + x] as i64 * area) as f64 > offset * area as f64);
        }
    }
    out
}

/// Every run lies in one row, runs come in scan order with a gap between neighbours, each is
/// its own parent, and `row_start` indexes the first run of each row.
fn check_runs(runs: &[Run], row_start: &[usize], w: usize, h: usize) -> Vec<bool> {
    assert_eq!(row_start.len(), h + 1);
    assert_eq!(row_start[h], runs.len());
    let mut mask = vec![false; w * h];
    for (i, run) in runs.iter().enumerate() {
        assert_eq!(run.parent, i);
        assert!(run.x0 <= run.x1 && (run.x1 as usize) < w);
        let y = run.y as usize;
        assert!(
            (row_start[y]..row_start[y + 1]).contains(&i),
            "run {i} in row {y}"
        );
        if i + 1 < runs.len() && runs[i + 1].y == run.y {
            assert!(runs[i + 1].x0 > run.x1 + 1, "runs {i} and {} touch", i + 1);
        }
        for x in run.x0..=run.x1 {
            mask[y * w + x as usize] = true;
        }
    }
    mask
}

#[test]
fn dark_runs_are_the_pixels_below_their_window_mean() {
    let mut rng = SplitMix64::new(2);
    for (w, h) in [(1, 1), (1, 9), (9, 1), (5, 4), (40, 23), (64, 3), (3, 64)] {
        for _ in 0..2 {
            let img = random_image(&mut rng, w, h);
            let ii = integral_image(&img);
            for r in [1, 2, 3, 7, 30] {
                for offset in [-1e12, -3.5, -0.0, 0.0, 2.25, 7.0, 1e12] {
                    let (runs, row_start) = dark_runs(&img, &ii, r, offset);
                    let got = check_runs(&runs, &row_start, w as usize, h as usize);
                    let want = dark_by_brute_force(&img, r, offset);
                    assert_eq!(got, want, "{w}×{h}, r {r}, offset {offset}");
                }
            }
        }
    }
    // the thresholds themselves: a pixel 7 levels below a flat surround of 100 is not dark at
    // offset 7 only by the amount it pulls its own window's mean down
    let mut data = vec![100u8; 25];
    data[12] = 93;
    let img = GrayImage::new(5, 5, data).unwrap();
    let ii = integral_image(&img);
    // r = 1: sum − v·area = 8·7 = 56 > offset·9 exactly while offset < 56/9
    for (offset, dark) in [(6.2, true), (56.0 / 9.0 - 1e-9, true), (56.0 / 9.0, false)] {
        let (runs, _) = dark_runs(&img, &ii, 1, offset);
        assert_eq!(runs.len(), dark as usize, "offset {offset}");
    }
}

#[test]
fn next_byte_finds_the_first_byte_that_differs() {
    let mut rng = SplitMix64::new(3);
    for len in 0..40 {
        for _ in 0..4 {
            // stretches of up to 19 equal bytes, so whole eight-byte words are skipped
            let mut mask = Vec::with_capacity(len);
            let mut v = rng.below(2) as u8;
            while mask.len() < len {
                let n = (1 + rng.below(19)).min(len - mask.len());
                mask.extend(std::iter::repeat_n(v, n));
                v ^= 1;
            }
            for skip in [0, 1] {
                for from in 0..len + 3 {
                    let want = mask
                        .get(from..)
                        .and_then(|rest| rest.iter().position(|&b| b != skip))
                        .map(|i| from + i);
                    assert_eq!(next_byte(&mask, from, skip), want, "{mask:?} {from} {skip}");
                }
            }
        }
    }
}

/// The maximal horizontal stretches of a mask, in scan order, and each row's first run.
fn runs_of(mask: &[bool], w: usize, h: usize) -> (Vec<Run>, Vec<usize>) {
    let (mut runs, mut row_start) = (Vec::new(), Vec::new());
    for y in 0..h {
        row_start.push(runs.len());
        let mut x = 0;
        while x < w {
            if mask[y * w + x] {
                let x0 = x;
                while x + 1 < w && mask[y * w + x + 1] {
                    x += 1;
                }
                runs.push(Run::new(y as u32, x0 as u32, x as u32, runs.len()));
            }
            x += 1;
        }
    }
    row_start.push(runs.len());
    (runs, row_start)
}

/// 4-connected labels by flood fill, numbered in the scan order of each component's first
/// pixel.
fn flood_labels(mask: &[bool], w: usize, h: usize) -> Vec<Option<usize>> {
    let mut label = vec![None; w * h];
    let mut next = 0;
    for start in 0..w * h {
        if !mask[start] || label[start].is_some() {
            continue;
        }
        let mut stack = vec![start];
        label[start] = Some(next);
        while let Some(p) = stack.pop() {
            let (x, y) = (p % w, p / w);
            let mut near = Vec::new();
            if x > 0 {
                near.push(p - 1);
            }
            if x + 1 < w {
                near.push(p + 1);
            }
            if y > 0 {
                near.push(p - w);
            }
            if y + 1 < h {
                near.push(p + w);
            }
            for q in near {
                if mask[q] && label[q].is_none() {
                    label[q] = Some(next);
                    stack.push(q);
                }
            }
        }
        next += 1;
    }
    label
}

/// Connects the runs of `mask` and checks the components against a flood fill: every run
/// once, grouped by root, the groups numbered as the flood fill numbers them. Returns how
/// many components there are.
fn check_components(mask: &[bool], w: usize, h: usize, what: &str) -> usize {
    let (mut runs, row_start) = runs_of(mask, w, h);
    connect_runs(&mut runs, &row_start);
    let order = runs_by_component(&mut runs);
    let labels = flood_labels(mask, w, h);
    let label_of = |r: &Run| labels[r.y as usize * w + r.x0 as usize].unwrap();
    assert_eq!(order.len(), runs.len());
    let mut seen = vec![false; runs.len()];
    for (g, group) in order.chunk_by(|a, b| a.0 == b.0).enumerate() {
        let root = group[0].0;
        assert_eq!(group[0].1, root, "a component's root is its first run");
        for pair in group.windows(2) {
            assert!(pair[0].1 < pair[1].1, "runs of a component in scan order");
        }
        for &(r, i) in group {
            assert_eq!(r, root);
            assert!(!seen[i]);
            seen[i] = true;
            assert_eq!(label_of(&runs[i]), g, "{what}: run {i} in group {g}");
        }
    }
    let components = labels.iter().flatten().max().map_or(0, |m| m + 1);
    assert_eq!(
        order.chunk_by(|a, b| a.0 == b.0).count(),
        components,
        "{what}"
    );
    components
}

#[test]
fn components_are_those_of_a_flood_fill_in_scan_order() {
    let mut rng = SplitMix64::new(4);
    for trial in 0..60 {
        let (w, h) = (1 + rng.below(30), 1 + rng.below(20));
        let density = [0.2, 0.45, 0.6, 0.9][trial % 4];
        let mask: Vec<bool> = (0..w * h).map(|_| rng.next_f64() < density).collect();
        check_components(&mask, w, h, &format!("trial {trial}"));
    }
    // by hand: runs that share exactly one column with the run above join (a staircase either
    // way is one component), runs that touch only at a corner do not (4-connectivity)
    for (rows, want) in [
        (&["####....", "...####.", "......##"][..], 1),
        (&["......##", "...####.", "####...."][..], 1),
        (&["##......", "..##....", "....##.."][..], 3),
        (&["....##..", "..##....", "##......"][..], 3),
        (&["#.#.#.#.", "########", ".#.#.#.#"][..], 1),
        (&["#..#", "####", "#..#", "#..#"][..], 1),
        (&["#.#", ".#.", "#.#"][..], 5),
    ] {
        let (w, h) = (rows[0].len(), rows.len());
        let mask: Vec<bool> = rows
            .iter()
            .flat_map(|r| r.bytes().map(|b| b == b'#'))
            .collect();
        assert_eq!(
            check_components(&mask, w, h, &format!("{rows:?}")),
            want,
            "{rows:?}"
        );
    }
}

/// The monotone chain against the definition of a convex hull: from the least point (by x,
/// then y) every turn is strictly to the left, and every input point lies inside or on it,
/// on random integer clouds (many collinear and repeated points) and on a square's grid.
#[test]
fn the_hull_turns_left_around_every_point() {
    let turn = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
    let mut rng = SplitMix64::new(9);
    let mut clouds: Vec<Vec<DVec2>> = (0..200)
        .map(|trial| {
            let (n, span) = (3 + trial % 40, 2 + trial % 9);
            (0..n)
                .map(|_| dv(rng.below(span) as f64, rng.below(span) as f64))
                .collect()
        })
        .collect();
    clouds.push(
        (0..25)
            .map(|i| dv((i % 5) as f64, (i / 5) as f64))
            .collect(),
    );
    for mut pts in clouds {
        pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
        let mut hull = Vec::new();
        half_hull(&mut hull, pts.iter());
        half_hull(&mut hull, pts.iter().rev());
        let distinct = pts.windows(2).filter(|p| p[0] != p[1]).count() + 1;
        let collinear = pts
            .iter()
            .all(|p| turn(pts[0], pts[pts.len() - 1], *p) == 0.0);
        if collinear {
            // the hull of points on a line is its two ends (one where all coincide)
            assert_eq!(hull.len(), distinct.min(2), "{pts:?}: {hull:?}");
            continue;
        }
        assert_eq!(hull[0], pts[0], "{pts:?}: {hull:?}");
        let n = hull.len();
        for i in 0..n {
            let (o, a) = (hull[i], hull[(i + 1) % n]);
            assert!(turn(o, a, hull[(i + 2) % n]) > 0.0, "{pts:?}: {hull:?}");
            for p in &pts {
                assert!(turn(o, a, *p) >= 0.0, "{p} outside {hull:?}");
            }
        }
    }
}

/// The rows (y, first x, last x) of the pixel centres inside a convex polygon.
fn rows_inside(poly: &[DVec2]) -> Vec<(u32, u32, u32)> {
    let inside = |p: DVec2| {
        (0..poly.len()).all(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            (b - a).perp_dot(p - a) >= 0.0
        })
    };
    let mut rows = Vec::new();
    for y in 0..200u32 {
        let xs: Vec<u32> = (0..200u32)
            .filter(|&x| inside(DVec2::new(x as f64, y as f64)))
            .collect();
        if let (Some(&x0), Some(&x1)) = (xs.first(), xs.last()) {
            rows.push((y, x0, x1));
        }
    }
    rows
}

/// Whether `got` is `want` up to where the cycle starts, each corner within `tol`.
fn same_cycle(got: [DVec2; 4], want: [DVec2; 4], tol: f64) -> bool {
    (0..4).any(|s| (0..4).all(|i| (got[(i + s) % 4] - want[i]).length() <= tol))
}

fn dv(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

#[test]
fn quads_of_drawn_squares_have_their_corners() {
    // an upright square of pixels 10..=40: its corner pixels, top-left, top-right, bottom-right,
    // bottom-left (clockwise on screen)
    let rows: Vec<_> = (10..=40).map(|y| (y, 10, 40)).collect();
    let want = [
        dv(10.0, 10.0),
        dv(40.0, 10.0),
        dv(40.0, 40.0),
        dv(10.0, 40.0),
    ];
    let quad = quad_of_rows(&rows, 16.0).unwrap();
    assert!(same_cycle(quad, want, 0.0), "{quad:?}");
    // turned by 20° about (60, 60), corners on no pixel centre: within a pixel of the truth
    let turn = DMat2::from_angle(20f64.to_radians());
    let want = [
        dv(-25.0, -25.0),
        dv(25.0, -25.0),
        dv(25.0, 25.0),
        dv(-25.0, 25.0),
    ]
    .map(|c| dv(60.3, 59.8) + turn * c);
    let quad = quad_of_rows(&rows_inside(&want), 16.0).unwrap();
    assert!(same_cycle(quad, want, 1.0), "{quad:?} vs {want:?}");
    // a long thin quad is still one; listed from the bottom up it is the same quad
    let want = [
        dv(20.0, 30.0),
        dv(150.0, 40.0),
        dv(148.0, 70.0),
        dv(22.0, 62.0),
    ];
    let rows = rows_inside(&want);
    let quad = quad_of_rows(&rows, 16.0).unwrap();
    assert!(same_cycle(quad, want, 1.0), "{quad:?}");
}

#[test]
fn shapes_that_are_not_quads_are_refused() {
    // a triangle, an L, a pentagon with one corner cut off by a quarter of its side
    let triangle = rows_inside(&[dv(20.0, 20.0), dv(80.0, 30.0), dv(40.0, 90.0)]);
    assert_eq!(quad_of_rows(&triangle, 16.0), None);
    let ell: Vec<_> = (10..=40)
        .map(|y| (y, 10, if y <= 20 { 40 } else { 20 }))
        .collect();
    assert_eq!(quad_of_rows(&ell, 16.0), None);
    let pentagon = rows_inside(&[
        dv(25.0, 10.0),
        dv(70.0, 10.0),
        dv(70.0, 70.0),
        dv(10.0, 70.0),
        dv(10.0, 25.0),
    ]);
    assert_eq!(quad_of_rows(&pentagon, 16.0), None);
    // a single row or column has no area
    assert_eq!(quad_of_rows(&[(5, 10, 60)], 4.0), None);
    let column: Vec<_> = (5..60).map(|y| (y, 10, 10)).collect();
    assert_eq!(quad_of_rows(&column, 4.0), None);
}

/// The hull may stray from the quad by 6 % of the mean side (at least 1.5 px): a square of
/// side 60 with its top-left corner cut by c pixels has a hull point c·(60 − c)/60 off the
/// quad's slanted side, 1.93 px for c = 2 (kept: under 3.6, over 1.5), 2.85 px for c = 3
/// (kept: a tolerance of a third less would refuse it) and 4.58 px for c = 5 (refused).
#[test]
fn the_hull_may_stray_from_the_quad_by_a_fraction_of_its_side() {
    let cut = |c: u32| -> Vec<(u32, u32, u32)> {
        (10..=70)
            .map(|y| (y, 10 + c.saturating_sub(y - 10), 70))
            .collect()
    };
    assert!(quad_of_rows(&cut(0), 16.0).is_some());
    assert!(quad_of_rows(&cut(2), 16.0).is_some());
    assert!(quad_of_rows(&cut(3), 16.0).is_some());
    assert_eq!(quad_of_rows(&cut(5), 16.0), None);
}

/// Sides shorter than the minimum less two pixels are refused: a square of pixels 10..=30
/// has sides of 20.
#[test]
fn quads_below_the_minimum_side_are_refused() {
    let rows: Vec<_> = (10..=30).map(|y| (y, 10, 30)).collect();
    assert!(quad_of_rows(&rows, 22.0).is_some());
    assert_eq!(quad_of_rows(&rows, 22.5), None);
    // one short side is enough: 20 × 40
    let rows: Vec<_> = (10..=30).map(|y| (y, 10, 50)).collect();
    assert!(quad_of_rows(&rows, 22.0).is_some());
    assert_eq!(quad_of_rows(&rows, 23.0), None);
}

/// An image `w` × `h` whose pixel is the mean of `linear` over n × n points spread evenly over
/// its square, encoded with `gamma` (1: linear).
fn supersampled(w: u32, h: u32, n: u32, gamma: f64, linear: impl Fn(DVec2) -> f64) -> GrayImage {
    let mut data = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let mut sum = 0.0;
            for sy in 0..n {
                for sx in 0..n {
                    sum += linear(dv(
                        x as f64 - 0.5 + (sx as f64 + 0.5) / n as f64,
                        y as f64 - 0.5 + (sy as f64 + 0.5) / n as f64,
                    ));
                }
            }
            let mean = sum / (n * n) as f64;
            data.push((255.0 * (mean / 255.0).powf(1.0 / gamma)).round() as u8);
        }
    }
    GrayImage::new(w, h, data).unwrap()
}

/// A dark (20) convex quad on a light (230) page, each pixel the mean of 16 × 16 samples of
/// its square, then encoded with `gamma` (1: linear).
fn draw_quad(quad: [DVec2; 4], w: u32, h: u32, gamma: f64) -> GrayImage {
    let inside =
        |p: DVec2| (0..4).all(|i| (quad[(i + 1) % 4] - quad[i]).perp_dot(p - quad[i]) >= 0.0);
    supersampled(w, h, 16, gamma, |p| if inside(p) { 20.0 } else { 230.0 })
}

fn lut(gamma: f64) -> [f64; 256] {
    core::array::from_fn(|v| 255.0 * (v as f64 / 255.0).powf(gamma))
}

fn max_corner_error(got: [DVec2; 4], want: [DVec2; 4]) -> f64 {
    (0..4)
        .map(|i| (got[i] - want[i]).length())
        .fold(0.0, f64::max)
}

#[test]
fn refined_corners_come_from_the_edges() {
    let turn = DMat2::from_angle(10f64.to_radians());
    for (centre, half) in [(dv(40.3, 41.7), 18.0), (dv(45.0, 44.2), 30.0)] {
        let truth = [dv(-1.0, -1.0), dv(1.0, -1.0), dv(1.0, 1.0), dv(-1.0, 1.0)]
            .map(|c| centre + turn * (c * half));
        let img = draw_quad(truth, 90, 90, 1.0);
        // a rough quad up to a pixel off in each corner, as the pixel hull gives
        let offsets = [dv(0.8, -0.6), dv(-0.7, 0.9), dv(0.5, 0.6), dv(-0.9, -0.4)];
        let rough: [DVec2; 4] = core::array::from_fn(|i| truth[i] + offsets[i]);
        let refined = refine(&img, &lut(1.0), rough).unwrap();
        let e = max_corner_error(refined, truth);
        assert!(e < 0.05, "half side {half}: {e} px, {refined:?}");
        // the profile is read through the lookup table: an image encoded with gamma 2.2 is
        // as accurate through the matching table, and measurably off through a linear one
        let encoded = draw_quad(truth, 90, 90, 2.2);
        let e_matched = max_corner_error(refine(&encoded, &lut(2.2), rough).unwrap(), truth);
        let e_linear = max_corner_error(refine(&encoded, &lut(1.0), rough).unwrap(), truth);
        eprintln!(
            "half side {half}: linear {e} px, gamma 2.2 {e_matched} px, through a linear table {e_linear} px"
        );
        assert!(e_matched < 0.05, "{e_matched}");
        assert!(e_linear > 0.1, "{e_linear}");
    }
}

#[test]
fn refinement_without_edges_gives_up() {
    let truth = [
        dv(20.0, 20.0),
        dv(60.0, 20.0),
        dv(60.0, 60.0),
        dv(20.0, 60.0),
    ];
    // a page without contrast (the profile spans under 10 levels)
    let flat = GrayImage::new(80, 80, (0..6400).map(|i| 120 + (i % 7) as u8).collect()).unwrap();
    assert_eq!(refine(&flat, &lut(1.0), truth), None);
    // a rough quad 8 px off the drawn one (edges beyond the 2.3 px profile)
    let img = draw_quad(truth, 80, 80, 1.0);
    let off = truth.map(|c| c + dv(8.0, 8.0));
    assert_eq!(refine(&img, &lut(1.0), off), None);
    assert!(refine(&img, &lut(1.0), truth).is_some());
}

/// A page of 255 with a square of `cells` × `cells` cells of 10 px at (20, 20), each cell
/// painted by `cell(row, col)`; the quad through the square's outer pixel edges.
fn cell_page(cells: usize, cell: impl Fn(usize, usize) -> u8) -> (GrayImage, [DVec2; 4]) {
    let side = 40 + 10 * cells;
    let mut data = vec![255u8; side * side];
    for y in 0..10 * cells {
        for x in 0..10 * cells {
            data[(y + 20) * side + x + 20] = cell(y / 10, x / 10);
        }
    }
    let (lo, hi) = (19.5, 19.5 + 10.0 * cells as f64);
    let quad = [dv(lo, lo), dv(hi, lo), dv(hi, hi), dv(lo, hi)];
    (
        GrayImage::new(side as u32, side as u32, data).unwrap(),
        quad,
    )
}

#[test]
fn the_border_check_wants_a_dark_ring_inside_a_lighter_surround() {
    let dict = MarkerDictionary::standard();
    let n = dict.bits() as usize + 2;
    let ring = |r: usize, c: usize| r == 0 || c == 0 || r == n - 1 || c == n - 1;
    // the surround is 255: a ring 15 levels darker passes, 14 does not
    for (level, ok) in [(240u8, true), (241, false), (0, true)] {
        let (img, quad) = cell_page(n, |r, c| if ring(r, c) { level } else { 255 });
        assert_eq!(border_is_dark(&img, dict, quad), ok, "ring at {level}");
    }
    // at most a quarter of the ring's 4n samples may be bright: the top row's n − 2 inner
    // cells are one sample each, and so are the bottom row's
    let bright = |k: usize| {
        move |r: usize, c: usize| {
            let lit = (r == 0 && (1..n - 1).contains(&c))
                || (r == n - 1 && (1..n - 1).contains(&c) && c <= k - (n - 2));
            if ring(r, c) && !lit { 0 } else { 255 }
        }
    };
    for (k, ok) in [(n, true), (n + 1, false)] {
        let (img, quad) = cell_page(n, bright(k));
        assert_eq!(
            border_is_dark(&img, dict, quad),
            ok,
            "{k} bright samples of {}",
            4 * n
        );
    }
}

/// A marker of `dict` drawn by hand from its code: bit r·N + c is the cell in row r, column c
/// (printed upright), white where set; black `lo`, white `hi`.
fn marker_cells(dict: &MarkerDictionary, id: usize, lo: u8, hi: u8) -> Vec<Vec<u8>> {
    let n = dict.bits() as usize;
    let code = dict.code(id).unwrap();
    (0..n + 2)
        .map(|r| {
            (0..n + 2)
                .map(|c| {
                    let inner = (1..=n).contains(&r) && (1..=n).contains(&c);
                    if inner && code >> ((r - 1) * n + c - 1) & 1 == 1 {
                        hi
                    } else {
                        lo
                    }
                })
                .collect()
        })
        .collect()
}

/// The cells turned a quarter clockwise on screen, `turns` times.
fn turned(cells: &[Vec<u8>], turns: usize) -> Vec<Vec<u8>> {
    let m = cells.len();
    let mut out = cells.to_vec();
    for _ in 0..turns {
        let prev = out.clone();
        for r in 0..m {
            for c in 0..m {
                // the cell at (r, c) moves to (c, m − 1 − r)
                out[c][m - 1 - r] = prev[r][c];
            }
        }
    }
    out
}

#[test]
fn decoding_reads_the_id_and_where_its_top_left_went() {
    for dict in [
        MarkerDictionary::standard(),
        MarkerDictionary::by_name("apriltag-36h11").unwrap(),
    ] {
        let m = dict.bits() as usize + 2;
        for id in [0, 5, dict.len() - 1] {
            let cells = marker_cells(dict, id, 0, 255);
            for turns in 0..4 {
                let t = turned(&cells, turns);
                let (img, quad) = cell_page(m, |r, c| t[r][c]);
                let det = decode(&img, dict, quad, 0).unwrap();
                assert_eq!(
                    (det.id, det.bit_errors),
                    (id, 0),
                    "{} turned {turns}",
                    dict.name()
                );
                // the printed top-left corner, turned clockwise with the cells, sits at the
                // quad's top-left, top-right, bottom-right, bottom-left for 0..4 turns
                assert_eq!(det.corners[0], quad[turns], "turns {turns}");
                for i in 0..4 {
                    assert_eq!(det.corners[i], quad[(turns + i) % 4]);
                }
            }
        }
    }
}

/// A cell's value is the mean of nine samples at −0.2, 0 and +0.2 of a cell around its centre
/// in each direction. Black bit cells whose last four pixel rows (or columns) of ten are white
/// still read black, six samples of nine being black (85 against a threshold of 127.5); with
/// the samples at +0.2, 0, +0.2 they would read white.
#[test]
fn each_cell_is_the_mean_of_nine_samples_around_its_centre() {
    let dict = MarkerDictionary::standard();
    let n = dict.bits() as usize;
    let id = 5;
    let cells = marker_cells(dict, id, 0, 255);
    for along_rows in [true, false] {
        let (mut img, quad) = cell_page(n + 2, |r, c| cells[r][c]);
        let side = img.width as usize;
        for (r, c) in (1..=n).flat_map(|r| (1..=n).map(move |c| (r, c))) {
            if cells[r][c] != 0 {
                continue;
            }
            for (k, j) in (6..10).flat_map(|k| (0..10).map(move |j| (k, j))) {
                let (y, x) = if along_rows { (k, j) } else { (j, k) };
                img.data[(20 + 10 * r + y) * side + 20 + 10 * c + x] = 255;
            }
        }
        let det = decode(&img, dict, quad, 0);
        assert_eq!(
            det.map(|d| (d.id, d.bit_errors)),
            Some((id, 0)),
            "white {} of the black cells",
            if along_rows {
                "bottom rows"
            } else {
                "right columns"
            }
        );
    }
}

#[test]
fn decoding_needs_contrast_a_black_border_and_few_bit_errors() {
    let dict = MarkerDictionary::by_name("apriltag-36h11").unwrap();
    let m = dict.bits() as usize + 2;
    // white − black of 30 levels decodes, 29 does not
    for (hi, ok) in [(130u8, true), (129, false)] {
        let cells = marker_cells(dict, 7, 100, hi);
        let (img, quad) = cell_page(m, |r, c| cells[r][c]);
        assert_eq!(decode(&img, dict, quad, 0).is_some(), ok, "white {hi}");
    }
    // of the ring's 4(N + 1) = 28 cells, two may be bright (one in twelve), three may not
    let lit = [(0usize, 3usize), (m - 1, 4), (2, 0)];
    for k in [2, 3] {
        let mut cells = marker_cells(dict, 7, 0, 255);
        for &(r, c) in &lit[..k] {
            cells[r][c] = 255;
        }
        let (img, quad) = cell_page(m, |r, c| cells[r][c]);
        assert_eq!(
            decode(&img, dict, quad, 0).is_some(),
            k == 2,
            "{k} bright cells"
        );
    }
    // every cell of the ring counts: each one bright beside two others is three too many
    let last = m - 1;
    let ring: Vec<(usize, usize)> = (0..m)
        .flat_map(|r| (0..m).map(move |c| (r, c)))
        .filter(|&(r, c)| r == 0 || c == 0 || r == last || c == last)
        .collect();
    assert_eq!(ring.len(), 4 * (m - 1));
    for &q in &ring {
        let mut cells = marker_cells(dict, 7, 0, 255);
        for &(r, c) in [(0, 1), (0, 2), (0, 3)].iter().filter(|&&p| p != q).take(2) {
            cells[r][c] = 255;
        }
        cells[q.0][q.1] = 255;
        let (img, quad) = cell_page(m, |r, c| cells[r][c]);
        assert_eq!(decode(&img, dict, quad, 0), None, "bright {q:?}");
    }
    // flipped bits: corrected up to the bound given, reported as errors
    let mut cells = marker_cells(dict, 7, 0, 255);
    for (r, c) in [(1, 1), (3, 4), (6, 2)] {
        cells[r][c] = 255 - cells[r][c];
    }
    let (img, quad) = cell_page(m, |r, c| cells[r][c]);
    assert_eq!(decode(&img, dict, quad, 2), None);
    let det = decode(&img, dict, quad, 3).unwrap();
    assert_eq!((det.id, det.bit_errors), (7, 3));
}

/// A page `w` × `h` of 255 with markers of `dict` (ids, top-left corners of their black squares
/// in pixels, cell sizes in pixels), pixel-aligned; with each marker's corners (the outer edges
/// of its black square).
fn page(
    w: usize,
    h: usize,
    dict: &MarkerDictionary,
    markers: &[(usize, (usize, usize), usize)],
) -> (GrayImage, Vec<[DVec2; 4]>) {
    let mut data = vec![255u8; w * h];
    let mut corners = Vec::new();
    for &(id, (x0, y0), cell) in markers {
        let img = dict.render(id, cell as u32).unwrap();
        let s = img.width as usize;
        for y in 0..s {
            for x in 0..s {
                data[(y0 + y - cell) * w + x0 + x - cell] = img.data[y * s + x];
            }
        }
        let (lo, side) = ((x0 as f64 - 0.5, y0 as f64 - 0.5), (s - 2 * cell) as f64);
        corners.push([
            dv(lo.0, lo.1),
            dv(lo.0 + side, lo.1),
            dv(lo.0 + side, lo.1 + side),
            dv(lo.0, lo.1 + side),
        ]);
    }
    (GrayImage::new(w as u32, h as u32, data).unwrap(), corners)
}

#[test]
fn every_marker_is_reported_once_with_its_corners() {
    let dict = MarkerDictionary::standard();
    // two markers of 6-cell squares (cells of 12 and 16 px), far from the origin and from
    // each other; all three passes find each, and each is reported once
    let (img, want) = page(420, 300, dict, &[(3, (230, 150), 12), (7, (60, 90), 16)]);
    let found = detect_markers(&img, dict, &DetectorParams::default()).unwrap();
    assert_eq!(found.len(), 2, "{found:?}");
    for (id, corners) in [(3, want[0]), (7, want[1])] {
        let det = found.iter().find(|d| d.id == id).unwrap();
        assert_eq!(det.bit_errors, 0);
        assert!(max_corner_error(det.corners, corners) < 0.05, "{det:?}");
    }
    // each pass alone finds both
    for r in [6, 16, 48] {
        let params = DetectorParams {
            window_radii: vec![r],
            ..Default::default()
        };
        assert_eq!(
            detect_markers(&img, dict, &params).unwrap().len(),
            2,
            "r {r}"
        );
    }
    // two markers side by side, quiet zones touching: still two
    let (img, _) = page(300, 150, dict, &[(1, (30, 30), 12), (2, (30 + 96, 30), 12)]);
    let ids: Vec<_> = detect_markers(&img, dict, &DetectorParams::default())
        .unwrap()
        .iter()
        .map(|d| d.id)
        .collect();
    assert!(ids == [1, 2] || ids == [2, 1], "{ids:?}");
}

#[test]
fn detection_honours_its_parameters() {
    let dict = MarkerDictionary::standard();
    // a black square of 6 cells of 8 px = 48 px: found at a minimum side of 48, not at 51
    let (img, _) = page(160, 160, dict, &[(4, (50, 50), 8)]);
    let count = |p: DetectorParams| detect_markers(&img, dict, &p).unwrap().len();
    for (min, n) in [(4.0, 1), (48.0, 1), (51.0, 0)] {
        let p = DetectorParams {
            min_side_px: min,
            ..Default::default()
        };
        assert_eq!(count(p), n, "min side {min}");
    }
    // without edge refinement the corners are the pixel hull's: the corner pixels' centres,
    // half a pixel inside the square's edges
    let p = DetectorParams {
        refine_edges: false,
        ..Default::default()
    };
    let det = detect_markers(&img, dict, &p).unwrap()[0];
    let hull = [
        dv(50.0, 50.0),
        dv(97.0, 50.0),
        dv(97.0, 97.0),
        dv(50.0, 97.0),
    ];
    assert_eq!(det.corners, hull);
    // a window radius of 0 is taken as 1; the largest accepted is 1450
    let one = |r: u32| {
        let p = DetectorParams {
            window_radii: vec![r],
            ..Default::default()
        };
        detect_markers(&img, dict, &p)
    };
    assert_eq!(one(0).unwrap(), one(1).unwrap());
    assert!(one(1450).is_ok());
    assert!(matches!(
        one(1451),
        Err(MathError::InvalidParameter {
            name: "window_radii",
            ..
        })
    ));
    // an image without pixels is an error, not a panic
    for (w, h) in [(0, 5), (5, 0), (0, 0)] {
        let empty = GrayImage {
            width: w,
            height: h,
            data: Vec::new(),
        };
        assert!(matches!(
            detect_markers(&empty, dict, &DetectorParams::default()),
            Err(MathError::DimensionMismatch { .. })
        ));
    }
}

/// Flipped bits are corrected up to the dictionary's bound unless a bound is given.
#[test]
fn bit_errors_are_corrected_up_to_the_bound() {
    let dict = MarkerDictionary::by_name("apriltag-36h11").unwrap();
    let t = dict.correctable_bits() as usize;
    assert!(t >= 2);
    let m = dict.bits() as usize + 2;
    let found = |flips: usize, bound: Option<u32>| {
        let mut cells = marker_cells(dict, 11, 0, 255);
        for k in 0..flips {
            let (r, c) = (1 + k % (m - 2), 1 + (3 * k) % (m - 2));
            cells[r][c] = 255 - cells[r][c];
        }
        // cells of 10 px on a page with a 20 px quiet zone
        let (img, _) = cell_page(m, |r, c| cells[r][c]);
        let p = DetectorParams {
            max_bit_errors: bound,
            ..Default::default()
        };
        detect_markers(&img, dict, &p)
            .unwrap()
            .iter()
            .map(|d| (d.id, d.bit_errors))
            .collect::<Vec<_>>()
    };
    assert_eq!(found(t, None), [(11, t as u32)]);
    assert_eq!(found(t, Some(t as u32 - 1)), []);
    assert_eq!(found(1, Some(1)), [(11, 1)]);
}

/// A marker turned and placed at a sub-pixel position, each pixel the mean of 8 × 8 samples
/// of the printed cells in linear light, encoded with `gamma`; its black square's corners.
fn drawn_marker(
    dict: &MarkerDictionary,
    id: usize,
    cell_px: f64,
    angle_deg: f64,
    origin: DVec2,
    gamma: f64,
) -> (GrayImage, [DVec2; 4]) {
    let printed = dict.render(id, 1).unwrap(); // one pixel a cell, quiet zone included
    let cells = printed.width as f64;
    let turn = DMat2::from_angle(angle_deg.to_radians()) * cell_px;
    let back = turn.inverse();
    let img = supersampled(200, 200, 8, gamma, |p| {
        let q = back * (p - origin);
        if q.x >= 0.0 && q.y >= 0.0 && q.x < cells && q.y < cells {
            printed.data[q.y as usize * printed.width as usize + q.x as usize] as f64
        } else {
            255.0
        }
    });
    let (a, b) = (1.0, cells - 1.0);
    let corners = [dv(a, a), dv(b, a), dv(b, b), dv(a, b)].map(|c| origin + turn * c);
    (img, corners)
}

#[test]
fn edges_are_found_in_linear_light() {
    let dict = MarkerDictionary::standard();
    let (img, truth) = drawn_marker(dict, 9, 15.0, 12.0, dv(60.3, 30.6), 2.2);
    let err = |gamma: f64| {
        let p = DetectorParams {
            edge_gamma: gamma,
            ..Default::default()
        };
        let found = detect_markers(&img, dict, &p).unwrap();
        assert_eq!(found.len(), 1);
        assert_eq!(found[0].id, 9);
        max_corner_error(found[0].corners, truth)
    };
    let (matched, linear) = (err(2.2), err(1.0));
    eprintln!("corner error {matched} px in linear light, {linear} px in encoded values");
    assert!(matched < 0.05, "{matched}");
    assert!(
        linear > 2.0 * matched && linear > 0.08,
        "{linear} vs {matched}"
    );
}
