//! Criterion benches of ride comfort: the exact spectral ride r.m.s. of the
//! nine-DoF crew model over an ISO 8608 road with two delayed wheels, and the
//! Wk weighting applied to ten minutes of 1 kHz data.
//!
//! ```text
//! cargo bench -p lumped-benches --bench comfort
//! ```

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use lumped::comfort::{Weighting, ride_rms};
use lumped::models::VehicleCrew;
use lumped::road::{Iso8608, RoadInput};

fn ride(c: &mut Criterion) {
    let model = VehicleCrew::DEFAULT;
    let speed = 10.0;
    let road = RoadInput::iso8608(Iso8608::C, speed)
        .wheel_at("a1", 0.0)
        .wheel_at("a2", model.l1 + model.l2);
    let mut group = c.benchmark_group("comfort");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    group.bench_function("ride_rms_vehicle_crew_head_wk", |b| {
        b.iter(|| black_box(ride_rms(&model, &road, "head_acc", Some(Weighting::Wk))))
    });
    let fs = 1000.0;
    let signal: Vec<f64> = (0..600_000)
        .map(|k| {
            let t = k as f64 / fs;
            (2.0 * std::f64::consts::PI * 4.0 * t).sin()
                + 0.3 * (2.0 * std::f64::consts::PI * 31.0 * t).sin()
        })
        .collect();
    group.bench_function("wk_filter_10_min_1_khz", |b| {
        b.iter(|| black_box(Weighting::Wk.filter(&signal, fs)))
    });
    group.finish();
}

criterion_group!(benches, ride);
criterion_main!(benches);
