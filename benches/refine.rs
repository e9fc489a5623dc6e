//! Criterion benches of the seat optimisation of examples/comfort (through
//! `lumped::design`): one objective + gradient evaluation (the Wk-weighted
//! head a_w with its exact gradient over the fixed quadrature) on the 9-DoF
//! vehicle-crew model, and the whole optimisation from the paper's seat, on
//! class C at 40 km/h with the physical reading of Table 3.
//!
//! `cargo bench -p lumped-benches --bench refine`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lumped::comfort::Weighting;
use lumped::design::{Criterion as _, Problem, RideRms};
use lumped::models::VehicleCrew;
use lumped::road::{Iso8608, RoadInput};

fn bench(c: &mut Criterion) {
    let model = VehicleCrew::DEFAULT.with_suspension_values_swapped();
    let road = RoadInput::iso8608(Iso8608::C, 40.0 / 3.6)
        .wheel_at("a1", 0.0)
        .wheel_at("a2", model.l1 + model.l2);
    let seat = ["k5", "c5"];
    let mut objective = RideRms::new(&road, "head_acc").weighted(Weighting::Wk);
    lumped::design::Criterion::<VehicleCrew>::prepare(&mut objective, &model, &seat)
        .expect("a rule");
    let mut group = c.benchmark_group("refine");
    group.sample_size(10);
    group.bench_function("seat objective+gradient (9-DoF, C 40 km/h)", |b| {
        b.iter(|| {
            objective
                .evaluate(black_box(&model), &seat)
                .expect("evaluates")
        })
    });
    group.bench_function("seat optimisation (9-DoF, C 40 km/h)", |b| {
        b.iter(|| {
            Problem::new(black_box(model))
                .vary("k5", 5.0e3, 2.0e5)
                .vary("c5", 50.0, 2.0e4)
                .minimise(RideRms::new(&road, "head_acc").weighted(Weighting::Wk))
                .subject_to(RideRms::new(&road, "seat_travel").at_most(0.05 / 3.0))
                .solve()
                .expect("converges")
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
