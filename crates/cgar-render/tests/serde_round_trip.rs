//! Every serde parameter struct of cgar-render survives JSON and back (feature `serde`).
#![cfg(feature = "serde")]
#![allow(clippy::unwrap_used, clippy::panic)]

use cgar_render::ar::ArParams;
use cgar_render::renderer::{DirectionalLight, Material, PointLight};
use cgar_render::shading::ShadingModel;
use cgar_render::texture::Filter;
use glam::Vec3;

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
    round_trip("Material", &Material::default());
    round_trip("PointLight", &PointLight::default());
    let lamp = PointLight {
        color: Vec3::new(1.0, 0.5, 0.2),
        range: 3.0,
        ..PointLight::default()
    };
    round_trip("PointLight (coloured)", &lamp);
    round_trip("DirectionalLight", &DirectionalLight::default());
    round_trip("ArParams", &ArParams::default());
    for filter in Filter::ALL {
        round_trip("Filter", &filter);
    }
    for model in [
        ShadingModel::PerPixel,
        ShadingModel::Gouraud,
        ShadingModel::Flat,
    ] {
        round_trip("ShadingModel", &model);
    }
}
