//! Every serde parameter struct of cgar-sim survives JSON and back (feature `serde`).
#![cfg(feature = "serde")]
#![allow(clippy::unwrap_used, clippy::panic)]

use cgar_sim::anim::ik::{
    CcdParams, DampedLeastSquaresParams, FabrikParams, GradientDescentParams,
};
use cgar_sim::cloth::{ClothIntegrator, ClothParams, Sphere};
use cgar_sim::deformable::{PhyxelParams, Plasticity, ShapeMatchingParams};
use cgar_sim::integrator::Integrator;
use cgar_sim::particles::{Emitter, Forces, ParticleParams};
use cgar_sim::rigid::WorldParams;
use glam::{DVec2, Vec3};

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
