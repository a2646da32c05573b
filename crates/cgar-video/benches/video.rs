//! Time per frame of the synthetic camera (the live-AR scene's source when there is no camera
//! or video): `synthetic_640x480/marker` (the default single marker) and `…/board` (the
//! calibration board), each one `next_frame` at the sway's next pose.
#![allow(clippy::expect_used, missing_docs)]

use cgar_math::tracking::MarkerBoardParams;
use cgar_video::{FrameSource, SyntheticCamera, SyntheticParams};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn synthetic(c: &mut Criterion) {
    let mut group = c.benchmark_group("synthetic_640x480");
    for (name, board) in [
        ("marker", None),
        ("board", Some(MarkerBoardParams::default())),
    ] {
        let mut cam = SyntheticCamera::new(SyntheticParams {
            board,
            ..SyntheticParams::default()
        })
        .expect("camera");
        group.bench_function(name, |b| {
            b.iter(|| {
                let f = cam.next_frame().expect("frame").expect("never ends");
                black_box(f.data[f.data.len() / 2])
            })
        });
    }
    group.finish();
}

criterion_group!(benches, synthetic);
criterion_main!(benches);
