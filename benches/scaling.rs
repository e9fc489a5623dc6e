//! How cost grows with the model: the design-loop family of
//! `benches/common/models.rs` (seat-in-vehicle models of 2, 5, 9 and 18 DoF,
//! 4 to 36 states, declared with `model!`) through the same calls at every
//! size: the damped modal analysis, a 1,000-frequency response of the
//! travel to the floor, the exact ride r.m.s. of the travel on a class C
//! road at 20 m/s, and the design objective a `design::Problem` evaluates
//! at each step (`RideRms` on its quadrature rule, value and gradient by
//! the seat's `ks` and `cs`). The exponents in docs/performance.md are
//! fitted to these medians.
//!
//! `cargo bench -p lumped-benches --bench scaling`

#[allow(dead_code)] // shared with the other benches, which use other parts
#[path = "common/mod.rs"]
mod common;

use std::hint::black_box;

use common::models::{Seat2, Seat5, Seat9, Seat18};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use lumped::SecondOrderModel;
use lumped::comfort::ride_rms;
use lumped::design::{Criterion as DesignCriterion, RideRms};
use lumped::modal::damped_of;
use lumped::road::{Iso8608, RoadInput};

/// The parameters the design objective differentiates by.
const VARIED: [&str; 2] = ["ks", "cs"];

fn road() -> RoadInput {
    RoadInput::iso8608(Iso8608::C, 20.0).wheel_at("w", 0.0)
}

fn sizes<M: SecondOrderModel + Clone + 'static>(c: &mut Criterion, model: M, dofs: usize) {
    let road = road();
    let omega: Vec<f64> = (0..1000)
        .map(|k| 10f64.powf(-1.0 + 4.0 * k as f64 / 999.0))
        .collect();
    let Ok(plant) = model.physical() else {
        return;
    };
    let travel = plant.select_names(&["w"], &["travel"]);
    let mut group = c.benchmark_group("scaling");
    group.sample_size(20);
    group.bench_function(BenchmarkId::new("damped_modes", dofs), |b| {
        b.iter(|| black_box(damped_of(&plant)))
    });
    if let Ok(pair) = travel {
        group.bench_function(BenchmarkId::new("frequency_response_1000", dofs), |b| {
            b.iter(|| black_box(pair.frequency_response(&omega)))
        });
    }
    group.bench_function(BenchmarkId::new("ride_rms", dofs), |b| {
        b.iter(|| black_box(ride_rms(&model, &road, "travel", None)))
    });
    let mut objective = RideRms::new(&road, "travel");
    if DesignCriterion::<M>::prepare(&mut objective, &model, &VARIED).is_ok() {
        group.bench_function(BenchmarkId::new("design_objective", dofs), |b| {
            b.iter(|| black_box(objective.evaluate(&model, &VARIED)))
        });
    }
    group.finish();
}

fn scaling(c: &mut Criterion) {
    sizes(c, Seat2::DEFAULT, 2);
    sizes(c, Seat5::DEFAULT, 5);
    sizes(c, Seat9::DEFAULT, 9);
    sizes(c, Seat18::DEFAULT, 18);
}

criterion_group!(benches, scaling);
criterion_main!(benches);
