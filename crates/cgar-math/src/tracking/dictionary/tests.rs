//! The dictionaries: distances against the export script's own (numpy) figures, rotation by
//! hand, correction up to the distance's capacity, bad input.

use super::*;
use crate::random::SplitMix64;

/// The distances the export script computed with numpy from OpenCV's bits (an oracle apart
/// from [`MarkerDictionary::new`]'s own count).
#[test]
fn opencv_dictionaries_have_the_distances_numpy_found() {
    for (name, len, bits, want) in [
        ("aruco-4x4-50", 50, 4, opencv::ARUCO_4X4_50_MIN_DISTANCE),
        ("aruco-5x5-100", 100, 5, opencv::ARUCO_5X5_100_MIN_DISTANCE),
        ("aruco-6x6-250", 250, 6, opencv::ARUCO_6X6_250_MIN_DISTANCE),
        (
            "apriltag-36h11",
            587,
            6,
            opencv::APRILTAG_36H11_MIN_DISTANCE,
        ),
    ] {
        let d = MarkerDictionary::by_name(name).unwrap();
        assert_eq!((d.name(), d.len(), d.bits()), (name, len, bits));
        assert_eq!(d.min_distance(), want, "{name}");
        assert_eq!(d.correctable_bits(), (want - 1) / 2, "{name}");
        // built once
        assert!(std::ptr::eq(d, MarkerDictionary::by_name(name).unwrap()));
    }
    // the table in the module docs
    let c: Vec<u32> = MarkerDictionary::NAMES
        .iter()
        .map(|n| MarkerDictionary::by_name(n).unwrap().correctable_bits())
        .collect();
    assert_eq!(c, [1, 1, 3, 5, 5]);
}

#[test]
fn cgar_dictionary_is_well_separated() {
    let d = MarkerDictionary::standard();
    assert!(std::ptr::eq(d, MarkerDictionary::by_name("cgar").unwrap()));
    assert_eq!((d.len(), d.bits(), d.name()), (50, 4, "cgar"));
    for i in 0..d.len() {
        let a = d.code(i).unwrap();
        assert!((5..=11).contains(&a.count_ones()));
        let mut r = a;
        for turn in 0..4 {
            if turn > 0 {
                assert!((r ^ a).count_ones() >= 4);
            }
            for j in i + 1..d.len() {
                assert!((r ^ d.code(j).unwrap()).count_ones() >= 4);
            }
            r = rotate_code(r, 4);
        }
        assert_eq!(r, a, "four quarter turns are the identity");
        assert_eq!(d.identify(a ^ 1, 1), Some((i, 0, 1)));
    }
    // the recomputed distance agrees with the generator's bound
    let rebuilt = MarkerDictionary::new(
        "again",
        4,
        &(0..50).map(|i| d.code(i).unwrap()).collect::<Vec<_>>(),
    )
    .unwrap();
    assert!(rebuilt.min_distance() >= 4);
    assert!(d.code(50).is_err());
    assert!(d.render(0, 0).is_err());
}

/// A 3×3 code by hand: the top row lit (bits 0, 1, 2) turns clockwise into the right column
/// (bits 2, 5, 8); the top-left cell alone into the top-right one.
#[test]
fn rotation_by_hand() {
    assert_eq!(rotate_code(0b000_000_111, 3), 0b100_100_100);
    assert_eq!(rotate_code(0b1, 3), 0b100);
    assert_eq!(rotate_code(0b1, 4), 0b1000);
    // 4×4: cell (0, 1) (bit 1) goes to (1, 3) (bit 7)
    assert_eq!(rotate_code(0b10, 4), 1 << 7);
    // 6×6: cell (5, 0) (bit 30) goes to (0, 0)
    assert_eq!(rotate_code(1 << 30, 6), 1);
}

/// Up to ⌊(d − 1)/2⌋ flipped bits of any code under any rotation are identified as that id
/// and rotation; the observed turns are how often the printed code was turned.
#[test]
fn errors_up_to_the_capacity_are_corrected_for_every_id_and_rotation() {
    let mut rng = SplitMix64::new(3);
    for name in MarkerDictionary::NAMES {
        let d = MarkerDictionary::by_name(name).unwrap();
        let n = d.bits();
        let cap = d.correctable_bits();
        for id in 0..d.len() {
            let mut turned = d.code(id).unwrap();
            for turns in 0..4 {
                let mut noisy = turned;
                let mut flipped = 0;
                while flipped < cap {
                    let bit = 1u64 << (rng.next_u64() % (n * n) as u64);
                    if (noisy ^ turned) & bit == 0 {
                        noisy ^= bit;
                        flipped += 1;
                    }
                }
                assert_eq!(
                    d.identify(noisy, cap),
                    Some((id, turns, cap)),
                    "{name} id {id} turned {turns}"
                );
                turned = rotate_code(turned, n);
            }
        }
    }
}

#[test]
fn bad_dictionaries_are_refused() {
    let err = MarkerDictionary::by_name("aruco-7x7-1000").unwrap_err();
    assert_eq!(
        err.to_string(),
        "unknown marker dictionary \"aruco-7x7-1000\"; known: cgar, aruco-4x4-50, \
         aruco-5x5-100, aruco-6x6-250, apriltag-36h11"
    );
    assert!(MarkerDictionary::new("x", 2, &[1]).is_err());
    assert!(MarkerDictionary::new("x", 9, &[1]).is_err());
    assert!(MarkerDictionary::new("x", 4, &[]).is_err());
    assert!(MarkerDictionary::new("x", 4, &[1 << 16]).is_err());
    // a code and its own rotation: 1 and 8 are the same marker turned
    assert!(matches!(
        MarkerDictionary::new("x", 4, &[1, 8]),
        Err(MathError::Degenerate(_))
    ));
    // a rotation-symmetric code is ambiguous in its rotation
    assert!(MarkerDictionary::new("x", 4, &[0xffff]).is_err());
    // by hand: cell (0, 0) alone differs from its turns (0, 3), (3, 3), (3, 0) in 2 bits;
    // cells (1, 1) + (1, 2) turn into (1, 2) + (2, 2), 2 bits apart; across the two, ≥ 3
    let d = MarkerDictionary::new("x", 4, &[0b1, 0b110_0000]).unwrap();
    assert_eq!((d.min_distance(), d.correctable_bits()), (2, 0));
    let d = MarkerDictionary::new("x", 4, &[0b1]).unwrap();
    assert_eq!(d.min_distance(), 2);
}

/// The rendered image has N + 4 cells a side: white quiet zone, black border, the bits.
#[test]
fn render_lays_out_the_cells() {
    let d = MarkerDictionary::by_name("aruco-5x5-100").unwrap();
    let img = d.render(7, 2).unwrap();
    assert_eq!((img.width, img.height), (18, 18));
    let code = d.code(7).unwrap();
    let cell = |r: u32, c: u32| img.data[((2 * r) * 18 + 2 * c) as usize];
    for i in 0..9 {
        assert_eq!(cell(0, i), 255);
        assert_eq!(cell(1, i.clamp(1, 7)), 0);
    }
    for r in 0..5 {
        for c in 0..5 {
            let want = if code >> (r * 5 + c) & 1 == 1 { 255 } else { 0 };
            assert_eq!(cell(r + 2, c + 2), want, "cell {r} {c}");
        }
    }
}

/// The distance over every pair of codes under every rotation and every code against its own
/// turns, counted here pair by pair.
fn distance_by_brute_force(codes: &[u64], n: u32) -> u32 {
    let turns = |c: u64| {
        let mut out = [c; 4];
        for t in 1..4 {
            out[t] = rotate_code(out[t - 1], n);
        }
        out
    };
    let mut best = u32::MAX;
    for (i, &a) in codes.iter().enumerate() {
        for (t, ta) in turns(a).into_iter().enumerate() {
            for (j, &b) in codes.iter().enumerate() {
                if i != j || t != 0 {
                    best = best.min((ta ^ b).count_ones());
                }
            }
        }
    }
    best
}

#[test]
fn the_distance_is_the_least_over_all_pairs_and_turns() {
    let d = MarkerDictionary::standard();
    let codes: Vec<u64> = (0..d.len()).map(|i| d.code(i).unwrap()).collect();
    let rebuilt = MarkerDictionary::new("again", 4, &codes).unwrap();
    assert_eq!(rebuilt.min_distance(), distance_by_brute_force(&codes, 4));
    // random dictionaries of 3×3 to 8×8 codes, where a close pair can be anywhere
    let mut rng = SplitMix64::new(9);
    for n in 3..=8u32 {
        for _ in 0..5 {
            let mask = if n == 8 { u64::MAX } else { (1 << (n * n)) - 1 };
            let codes: Vec<u64> = (0..2 + rng.below(6))
                .map(|_| rng.next_u64() & mask)
                .collect();
            let want = distance_by_brute_force(&codes, n);
            match MarkerDictionary::new("random", n, &codes) {
                Ok(d) => assert_eq!(d.min_distance(), want, "{n}: {codes:x?}"),
                Err(e) => assert_eq!(want, 0, "{e}"),
            }
        }
    }
}

/// Of two codes within the bound, the nearer one is the match; of two as near, the first.
#[test]
fn identify_takes_the_nearest_code() {
    // 4×4: A = the top row (bits 0..=3), B = cells (2, 0..=2) (bits 8, 9, 10). The top row's
    // first two cells (bits 0, 1) are 2 bits from A, 5 from B and 3 from B turned once (cells
    // (0..=2, 1): bits 1, 5, 9)
    let (a, b) = (0b1111u64, 0b0111u64 << 8);
    let obs = 0b0011;
    let d = MarkerDictionary::new("x", 4, &[a, b]).unwrap();
    assert_eq!(d.identify(obs, 2), Some((0, 0, 2)));
    assert_eq!(d.identify(obs, 1), None);
    // listed the other way round, B (5 and 3) is met first and A still wins
    let d = MarkerDictionary::new("x", 4, &[b, a]).unwrap();
    assert_eq!(d.identify(obs, 6), Some((1, 0, 2)));
    assert_eq!(d.identify(obs, 3), Some((1, 0, 2)));
    // a tie: C = bits 4, 5 and D = bits 9, 10 are both 2 bits from bits 4, 9 (so is D turned
    // once, bits 5, 9): the first one met, C as printed, is the match
    let (c, dd) = (0b11u64 << 4, 0b11u64 << 9);
    let d = MarkerDictionary::new("x", 4, &[c, dd]).unwrap();
    assert_eq!(d.identify(1 << 4 | 1 << 9, 2), Some((0, 0, 2)));
}

#[test]
fn codes_fill_n_squared_bits() {
    // 8×8 codes use all 64 bits; 7×7 codes 49
    assert!(MarkerDictionary::new("x", 8, &[1 << 63 | 1 << 1]).is_ok());
    assert!(MarkerDictionary::new("x", 7, &[1 << 48 | 1 << 1]).is_ok());
    assert!(matches!(
        MarkerDictionary::new("x", 7, &[1 << 49 | 1 << 1]),
        Err(MathError::InvalidParameter { .. })
    ));
    let d = MarkerDictionary::by_name("aruco-4x4-50").unwrap();
    assert!(d.render(0, 512).is_ok());
    assert!(d.render(0, 513).is_err());
    assert!(d.render(50, 4).is_err());
    assert!(d.render(49, 4).is_ok());
}
