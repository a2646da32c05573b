//! glTF bytes (.glb when they start with the binary magic, .gltf JSON otherwise) → both glTF
//! loaders: cgar-render's models and cgar-sim's skins and clips.
#![no_main]

use libfuzzer_sys::fuzz_target;

mod common;

fuzz_target!(|data: &[u8]| {
    common::default_panic_hook();
    let name = if data.starts_with(b"glTF") {
        "in.glb"
    } else {
        "in.gltf"
    };
    if let Some(p) = common::scratch(name, data) {
        let _ = cgar_render::loaders::load_model(&p);
        let _ = cgar_sim::anim::gltf::GltfSkins::load(&p);
    }
});
