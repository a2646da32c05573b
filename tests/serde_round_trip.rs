//! Every serde parameter struct of cgar-math, cgar-sim and cgar-render survives JSON and back
//! (feature `serde`: `cargo test -p cgar --features serde --test serde_round_trip`).
#![allow(clippy::unwrap_used, clippy::panic)]

use cgar::glam::{DVec2, Vec3};
use cgar::math::camera::{GpuCamera, Intrinsics};
use cgar::math::tracking::smoothing::OneEuroParams;
use cgar::math::tracking::{DetectorParams, Pinhole};
use cgar::render::ar::ArParams;
use cgar::render::renderer::{DirectionalLight, Material, PointLight};
use cgar::render::shading::ShadingModel;
use cgar::render::texture::Filter;
use cgar::sim::anim::ik::{
    CcdParams, DampedLeastSquaresParams, FabrikParams, GradientDescentParams,
};
use cgar::sim::cloth::{ClothIntegrator, ClothParams, Sphere};
use cgar::sim::deformable::{PhyxelParams, Plasticity, ShapeMatchingParams};
use cgar::sim::integrator::Integrator;
use cgar::sim::particles::{Emitter, Forces, ParticleParams};
use cgar::sim::rigid::WorldParams;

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
fn math_parameter_structs_round_trip() {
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

#[test]
fn sim_parameter_structs_round_trip() {
    round_trip("Emitter", &Emitter::default());
    round_trip(
        "Forces",
        &Forces {
            wind: Vec3::new(1.0, 0.0, -0.5),
            ..Forces::default()
        },
    );
    round_trip("ParticleParams", &ParticleParams::default());
    round_trip(
        "ParticleParams (RK4)",
        &ParticleParams {
            integrator: Integrator::Rk4,
            ..ParticleParams::default()
        },
    );
    round_trip("ClothParams<f32>", &ClothParams::<f32>::default());
    let cloth = ClothParams::<f64> {
        integrator: ClothIntegrator::Implicit,
        sphere: Some(Sphere {
            center: [0.0, -0.5, 0.25],
            radius: 0.3,
        }),
        ground: Some(-1.0),
        ..ClothParams::default()
    };
    round_trip("ClothParams<f64> (implicit, sphere)", &cloth);
    round_trip("WorldParams", &WorldParams::default());
    let world = WorldParams {
        gravity: DVec2::new(0.0, -1.62),
        ..WorldParams::default()
    };
    round_trip("WorldParams (moon)", &world);
    round_trip("ShapeMatchingParams", &ShapeMatchingParams::default());
    round_trip("PhyxelParams", &PhyxelParams::default());
    round_trip("Plasticity", &Plasticity::default());
    round_trip("GradientDescentParams", &GradientDescentParams::default());
    round_trip("CcdParams", &CcdParams::default());
    round_trip(
        "DampedLeastSquaresParams",
        &DampedLeastSquaresParams::default(),
    );
    round_trip("FabrikParams", &FabrikParams::default());
}

#[test]
fn render_parameter_structs_round_trip() {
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
