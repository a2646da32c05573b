//! OBJ bytes → cgar-render's model loader: an error or a model that keeps the oracle's
//! invariants; a panic (nothing catches one) or a broken invariant is a crash.
#![no_main]

use libfuzzer_sys::fuzz_target;

mod common;
#[path = "../../tests/support/loader_oracle.rs"]
mod loader_oracle;

fuzz_target!(|data: &[u8]| {
    if let Some(p) = common::scratch("in.obj", data)
        && let Err(broken) = loader_oracle::load_and_check(&p)
    {
        panic!("{broken}");
    }
});
