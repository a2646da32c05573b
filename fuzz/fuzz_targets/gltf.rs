//! glTF bytes (.glb when they start with the binary magic, .gltf JSON otherwise) → both glTF
//! loaders: cgar-render's models and cgar-sim's skins and clips. A panic anywhere below them
//! (nothing catches one) or a loaded model that breaks the oracle's invariants is a crash.
#![no_main]

use libfuzzer_sys::fuzz_target;

mod common;
#[path = "../../tests/support/loader_oracle.rs"]
mod loader_oracle;

fuzz_target!(|data: &[u8]| {
    let name = if data.starts_with(b"glTF") {
        "in.glb"
    } else {
        "in.gltf"
    };
    if let Some(p) = common::scratch(name, data)
        && let Err(broken) = loader_oracle::load_and_check(&p)
    {
        panic!("{broken}");
    }
});
