//! Criterion bench of the exact simulation with end-stops: 60 s of a class-D
//! road at 2 kHz (120 000 samples, both wheels, 40 km/h, where the Table 3
//! seat reaches its stops) on the nine-DoF crew with end-stops on the seat
//! mount (`VehicleCrewWithStops`, the physical reading of Table 3); the same
//! on class E (many impacts); and the class-D record through
//! `lsim_continuous` without the stops, for comparison.
//!
//! ```text
//! cargo bench -p lumped-benches --bench piecewise
//! ```

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use lumped::SecondOrderModel;
use lumped::models::VehicleCrewWithStops;
use lumped::nalgebra::DMatrix;
use lumped::road::{Iso8608, Profile};
use lumped::simulate::{self, InputHold};

/// Road inputs `[a1; a2]` of `seconds` at `fs` Hz and `speed` m/s over a
/// class-`class` profile (first-order shaped, 0.01 cycle/m cut-off), the rear
/// wheel `(l1 + l2) / speed` behind the front one.
pub fn road(class: Iso8608, speed: f64, seconds: f64, fs: f64, seed: u64) -> DMatrix<f64> {
    let model = VehicleCrewWithStops::DEFAULT;
    let len = (seconds * fs) as usize + 1;
    let delay = ((model.l1 + model.l2) / speed * fs).round() as usize;
    let z = Profile::shaped_samples(class, 0.01, speed / fs, len + delay, seed).unwrap();
    DMatrix::from_fn(2, len, |i, k| if i == 0 { z[k + delay] } else { z[k] })
}

fn piecewise(c: &mut Criterion) {
    let model = VehicleCrewWithStops::DEFAULT.with_suspension_values_swapped();
    let fs = 2000.0;
    let inputs = road(Iso8608::D, 40.0 / 3.6, 60.0, fs, 7);
    let rough = road(Iso8608::E, 40.0 / 3.6, 60.0, fs, 7);
    for (name, record) in [("D", &inputs), ("E", &rough)] {
        let r = simulate::piecewise(&model, 1.0 / fs, record).unwrap();
        println!(
            "class {name}, 40 km/h, 60 s at 2 kHz: {} events, {} impacts, peak penetration {:.2} mm",
            r.events().len(),
            r.stops()[0].contacts,
            1e3 * r.stops()[0].peak_penetration
        );
    }
    let proper = model.proper().unwrap();
    let mut group = c.benchmark_group("piecewise");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(4));
    group.bench_function("vehicle_crew_stops_class_d_60s_2khz", |b| {
        b.iter(|| black_box(simulate::piecewise(&model, 1.0 / fs, &inputs).unwrap()))
    });
    group.bench_function("vehicle_crew_stops_class_e_60s_2khz", |b| {
        b.iter(|| black_box(simulate::piecewise(&model, 1.0 / fs, &rough).unwrap()))
    });
    group.bench_function("vehicle_crew_lsim_continuous_60s_2khz", |b| {
        b.iter(|| {
            black_box(
                simulate::lsim_continuous(&proper, &inputs, 1.0 / fs, None, InputHold::Linear)
                    .unwrap(),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, piecewise);
criterion_main!(benches);
