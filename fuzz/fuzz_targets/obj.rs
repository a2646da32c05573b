//! OBJ bytes → cgar-render's model loader: an error or a model, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

mod common;

fuzz_target!(|data: &[u8]| {
    common::default_panic_hook();
    if let Some(p) = common::scratch("in.obj", data) {
        let _ = cgar_render::loaders::load_model(&p);
    }
});
