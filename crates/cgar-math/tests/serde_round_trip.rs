//! Every serde parameter struct of cgar-math survives JSON and back (feature `serde`).
#![cfg(feature = "serde")]
#![allow(clippy::unwrap_used, clippy::panic)]

use cgar_math::camera::{GpuCamera, Intrinsics};
use cgar_math::tracking::smoothing::OneEuroParams;
use cgar_math::tracking::{DetectorParams, Pinhole};

/// JSON → struct → JSON: the value read back equals the value written, and writing it again
/// gives the same JSON; a field the struct does not have, and a field the file lacks, are
/// errors that name the field.
fn round_trip<T>(name: &str, value: &T)
where
    T: serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug,
{
    let json = serde_json::to_value(value).unwrap();
    let text = serde_json::to_string_pretty(&json).unwrap();
    let back: T = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
    assert_eq!(&back, value, "{name}");
    assert_eq!(serde_json::to_value(&back).unwrap(), json, "{name}");
    if let serde_json::Value::Object(fields) = &json {
        let mut extra = fields.clone();
        extra.insert("no_such_field".into(), serde_json::Value::Bool(true));
        let e = serde_json::from_value::<T>(serde_json::Value::Object(extra)).unwrap_err();
        assert!(e.to_string().contains("no_such_field"), "{name}: {e}");
        let first = fields.keys().next().unwrap().clone();
        let mut missing = fields.clone();
        missing.remove(&first);
        let e = serde_json::from_value::<T>(serde_json::Value::Object(missing)).unwrap_err();
        assert!(e.to_string().contains(&first), "{name}: {e}");
    }
}

#[test]
fn parameter_structs_round_trip() {
    round_trip("GpuCamera", &GpuCamera::default());
    let camera = GpuCamera {
        fovy: 0.7,
        near: 0.05,
        ..GpuCamera::default()
    };
    round_trip("GpuCamera (changed)", &camera);
    round_trip(
        "Intrinsics",
        &Intrinsics::from_fovx(1024, 768, 1.0).unwrap(),
    );
    round_trip(
        "Pinhole",
        &Pinhole::new(800.0, 810.0, 320.0, 240.0).unwrap(),
    );
    round_trip("OneEuroParams", &OneEuroParams::default());
    round_trip("DetectorParams", &DetectorParams::default());
}
