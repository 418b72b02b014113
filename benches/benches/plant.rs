//! The plant derivative, one RK4 step and the mixer; the rigid-body
//! plant's derivative and RK4 step beside the paper plant's.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{UnitQuaternion, Vector4};
use quadsmc_benches::{cycle, paper_inputs};
use quadsmc_core::frame::Frame;
use quadsmc_core::model::integrator::step_plant;
use quadsmc_core::model::rigid_body::{MotorLag, RigidBody, RigidBodyState};
use quadsmc_core::{Actuator, Lumped, Mixer, PaperSinusoids, Params, Plant};

fn plant(c: &mut Criterion) {
    let params = Params::<f64>::paper();
    let plant = Plant::new(&params);
    let states: Vec<_> = paper_inputs::<f64>(1024)
        .into_iter()
        .map(|x| x.state)
        .collect();
    let u = Vector4::new(21.0, 1.5, -2.0, 0.3);
    let delta = Lumped::from_array([0.3, -0.2, 0.1, 0.5, -0.4, 0.2]);
    let mut next = cycle(&states);
    c.bench_function("plant/derivative/f64", |b| {
        b.iter(|| {
            let s = next()?;
            Some(plant.derivative(
                black_box(s),
                black_box(&u),
                black_box(120.0),
                black_box(&delta),
            ))
        })
    });
    let act = Actuator::Ideal(Mixer::new(&params)).apply(&u);
    let dist = PaperSinusoids::paper();
    c.bench_function("plant/rk4_step/f64", |b| {
        b.iter(|| {
            let s = next()?;
            Some(step_plant(
                &plant,
                &dist,
                black_box(&act),
                black_box(1.0),
                black_box(s),
                1e-3,
                1,
            ))
        })
    });
    // The same states as a rigid body (Euler rates taken as body rates,
    // rotors near hover), with motor lag, commanded toward the same u.
    let lag = MotorLag {
        tau_up: 0.03,
        tau_down: 0.03,
    };
    let Ok(body) = RigidBody::new(&params, Frame::Plus, Some(lag)) else {
        return;
    };
    let rigid: Vec<_> = states
        .iter()
        .map(|s| RigidBodyState {
            pos: s.pos,
            vel: s.vel,
            att: UnitQuaternion::from_euler_angles(s.att.x, s.att.y, s.att.z),
            rate: s.rate,
            rotors: Vector4::new(390.0, 400.0, 405.0, 395.0),
        })
        .collect();
    let command = Mixer::new(&params).rotor_speeds(&u).speeds;
    let mut next_rigid = cycle(&rigid);
    c.bench_function("plant/rigid_body/derivative/f64", |b| {
        b.iter(|| {
            let s = next_rigid()?;
            Some(body.derivative(black_box(s), black_box(&command), black_box(&delta)))
        })
    });
    c.bench_function("plant/rigid_body/rk4_step/f64", |b| {
        b.iter(|| {
            let s = next_rigid()?;
            Some(body.step(
                &dist,
                black_box(&command),
                black_box(1.0),
                black_box(s),
                1e-3,
                1,
            ))
        })
    });
    let limited = Actuator::Limited(Mixer::new(&params));
    c.bench_function("mixer/limited/f64", |b| {
        b.iter(|| black_box(limited.apply(black_box(&u))))
    });
}

criterion_group!(benches, plant);
criterion_main!(benches);
