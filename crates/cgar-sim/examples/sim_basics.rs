//! Ordinary use of cgar-sim, printed: a particle under gravity by two integrators, a hanging
//! cloth, a fire, a box coming to rest, a skinned arm and an IK chain reaching (and failing to
//! reach) a target.
//!
//! ```text
//! cargo run --release -p cgar-sim --example sim_basics
//! ```

use cgar_sim::SimError;
use cgar_sim::anim::ik::{
    CcdParams, Chain, ChainAxes, DampedLeastSquaresParams, ccd, damped_least_squares,
};
use cgar_sim::anim::skeleton::Skeleton;
use cgar_sim::anim::skinning::{bone_matrices, bone_segments, nearest_bone_weights, skin_lbs};
use cgar_sim::cloth::{Cloth, ClothIntegrator};
use cgar_sim::particles::ParticleSystem;
use cgar_sim::rigid::{RigidBody2d, Shape, World2d, WorldParams};
use glam::{DVec2, DVec3, Vec3};

fn main() -> Result<(), SimError> {
    // Skript 8.1.4: a 32² cloth, implicit Euler at frame-sized steps
    let mut cloth = Cloth::<f32>::grid(32, 32)
        .spacing(0.03)
        .pin_top_corners()
        .build()?;
    cloth.params.integrator = ClothIntegrator::Implicit;
    for _ in 0..120 {
        cloth.step(1.0 / 60.0)?;
    }
    println!(
        "cloth: after 2 s the free corner (0, 31) hangs at y = {:.3} m",
        cloth.position(0, 31)[1]
    );
    if let Err(e) = cloth.step(f32::NAN) {
        println!("cloth: a step of NaN seconds is refused: {e}");
    }

    // Skript 8.1.1: the fire preset
    let mut fire = ParticleSystem::fire(Vec3::ZERO)?;
    for _ in 0..120 {
        fire.step(1.0 / 60.0)?;
    }
    println!("fire: {} particles alive after 2 s", fire.particles.len());

    // Skript 8.2: a box dropped on the ground
    let mut world = World2d::new(WorldParams::default());
    world.add(RigidBody2d::fixed(
        Shape::Rectangle {
            width: 10.0,
            height: 1.0,
        },
        DVec2::new(0.0, -0.5),
    )?);
    let b = world.add(
        RigidBody2d::new(
            Shape::Rectangle {
                width: 1.0,
                height: 1.0,
            },
            2.0,
        )?
        .at(DVec2::new(0.0, 3.0), 0.3),
    );
    for _ in 0..300 {
        world.step(1.0 / 60.0)?;
    }
    let body = &world.bodies[b];
    println!(
        "rigid: the box rests at y = {:.3} m, angle {:.3} rad",
        body.position.y, body.angle
    );

    // Skript 6.2: a two-bone arm bent at the elbow moves the skin near the forearm
    let arm = Skeleton::chain(&[(1.0, Vec3::Z), (1.0, Vec3::Z)])?;
    let skin = [Vec3::new(0.5, 0.1, 0.0), Vec3::new(1.5, 0.1, 0.0)];
    let weights = nearest_bone_weights(&skin, &bone_segments(&arm, &arm.rest_pose())?)?;
    let bent = arm.pose_from_angles(&[0.0, 1.2])?;
    let mut out = [Vec3::ZERO; 2];
    skin_lbs(&skin, &weights, &bone_matrices(&arm, &bent)?, &mut out)?;
    println!("skinning: {:?} → {:.3?}", skin, out);

    // Skript 6.3: IK on a 6-link chain; an unreachable target gives the closest reach
    let chain = Chain::uniform(6, ChainAxes::Spatial)?;
    let near = damped_least_squares(
        &chain,
        DVec3::new(0.4, 0.5, 0.3),
        &[0.0; 6],
        &DampedLeastSquaresParams::default(),
    )?;
    println!(
        "ik (DLS): reached = {}, {} iterations, {:.1e} m off",
        near.reached, near.iterations, near.residual
    );
    let far = ccd(
        &chain,
        DVec3::new(3.0, 0.0, 0.0),
        &[0.0; 6],
        &CcdParams::default(),
    )?;
    println!(
        "ik (CCD): a target 3 m away is {} — {:.3} m short",
        if far.reached {
            "reached"
        } else {
            "out of reach"
        },
        far.residual
    );
    Ok(())
}
