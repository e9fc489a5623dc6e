//! Criterion benches of workloads W1-W5 (docs/performance.md), through the
//! general `lumped` API and, for W1, W2 and W5, through the hand-written
//! fixed-size baseline.
//!
//! ```text
//! cargo bench -p lumped-benches --bench workloads            # all
//! cargo bench -p lumped-benches --bench workloads -- w2      # one group
//! ```

#[allow(dead_code)] // shared with the comparison harness, which uses other parts
mod common;

#[allow(dead_code)] // result fields are kept for the caller and read only through black_box
mod baseline;

#[allow(dead_code)] // shared with the comparison harness
mod general;

use std::hint::black_box;
use std::time::Duration;

use criterion::measurement::WallTime;
use criterion::{
    BenchmarkGroup, BenchmarkId, Criterion, SamplingMode, Throughput, criterion_group,
    criterion_main,
};

/// Short settings for the millisecond-scale workloads.
fn quick<'a>(c: &'a mut Criterion, name: &str) -> BenchmarkGroup<'a, WallTime> {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    group
}

fn w1(c: &mut Criterion) {
    let mut group = quick(c, "w1_vehicle_crew_modal");
    group.bench_function("general", |b| b.iter(|| black_box(general::w1())));
    group.bench_function("fixed_size_baseline", |b| {
        b.iter(|| black_box(baseline::vehicle::w1()))
    });
    group.finish();
}

fn w2(c: &mut Criterion) {
    let mut group = quick(c, "w2_seat_zoh_dlqr_step");
    group.bench_function("general", |b| b.iter(|| black_box(general::w2())));
    group.bench_function("fixed_size_baseline", |b| {
        b.iter(|| black_box(baseline::seat::w2()))
    });
    group.finish();

    // The stages of W2, to show where the general path spends its time.
    let mut group = quick(c, "w2_stages");
    group.bench_function("general/zoh_and_augment", |b| {
        b.iter(|| black_box(general::seat()))
    });
    group.bench_function("baseline/zoh_and_augment", |b| {
        b.iter(|| black_box(baseline::seat::discretize()))
    });
    if let (Ok(seat), Some(fixed)) = (general::seat(), baseline::seat::discretize()) {
        group.bench_function("general/dlqr", |b| {
            b.iter(|| black_box(general::lqr_gain(&seat)))
        });
        group.bench_function("baseline/dlqr", |b| {
            b.iter(|| black_box(baseline::seat::lqr_gain(&fixed)))
        });
        if let Ok(design) = general::w2() {
            group.bench_function("general/closed_loop_step", |b| {
                b.iter(|| black_box(general::closed_loop_step(&seat, &design.gain)))
            });
        }
        if let Ok(closed) = general::w2().and_then(|d| general::closed_loop(&seat, &d.gain)) {
            group.bench_function("general/simulate_step_only", |b| {
                b.iter(|| black_box(general::floor_step(&closed)))
            });
            if let Ok(response) = general::floor_step(&closed) {
                group.bench_function("general/step_info_only", |b| {
                    b.iter(|| black_box(general::floor_step_info(&response)))
                });
            }
        }
        if let Some(design) = baseline::seat::w2() {
            group.bench_function("baseline/closed_loop_step", |b| {
                b.iter(|| black_box(baseline::seat::step(&fixed, &design.gain)))
            });
        }
    }
    group.finish();
}

fn w3(c: &mut Criterion) {
    let mut group = quick(c, "w3_dare");
    for n in common::DARE_SIZES {
        let system = common::dare_system(n);
        if n >= 100 {
            group
                .sample_size(10)
                .measurement_time(Duration::from_secs(5));
        }
        group.bench_with_input(BenchmarkId::from_parameter(n), &system, |b, s| {
            b.iter(|| black_box(general::w3(s)))
        });
    }
    group.finish();
}

fn w4(c: &mut Criterion) {
    let mut group = c.benchmark_group("w4_chain_undamped");
    group.warm_up_time(Duration::from_millis(500));
    for n in common::CHAIN_SIZES {
        let (m, k) = common::chain_matrices(n);
        if n >= 1000 {
            // seconds per call: flat sampling, the minimum sample count
            group
                .sampling_mode(SamplingMode::Flat)
                .sample_size(10)
                .measurement_time(Duration::from_secs(20));
        } else {
            group
                .sample_size(20)
                .measurement_time(Duration::from_secs(3));
        }
        group.bench_with_input(BenchmarkId::from_parameter(n), &(m, k), |b, (m, k)| {
            b.iter(|| black_box(general::w4(m, k)))
        });
    }
    group.finish();
}

fn w5(c: &mut Criterion) {
    let mut group = quick(c, "w5_paper_pipeline");
    group.bench_function("general", |b| b.iter(|| black_box(general::w5())));
    group.bench_function("fixed_size_baseline", |b| {
        b.iter(|| black_box(baseline::seat::w5()))
    });
    group.finish();

    // The stages W5 adds to W1 + W2.
    let mut group = quick(c, "w5_stages");
    if let (Ok(seat), Some(fixed)) = (general::seat(), baseline::seat::discretize()) {
        group.bench_function("general/zeros", |b| {
            b.iter(|| black_box(general::plant_zeros(&seat)))
        });
        group.bench_function("baseline/zeros", |b| {
            b.iter(|| black_box(baseline::seat::zeros(&fixed)))
        });
        if let Ok(zeros) = general::plant_zeros(&seat) {
            let poles = general::paper_poles(&zeros);
            group.bench_function("general/place", |b| {
                b.iter(|| black_box(general::place_gain(&seat, &poles)))
            });
        }
        if let Some(zeros) = baseline::seat::zeros(&fixed) {
            let poles = baseline::seat::paper_poles(&zeros);
            let bu = fixed.ba.column(0).into_owned();
            group.bench_function("baseline/place", |b| {
                b.iter(|| black_box(baseline::seat::place(&fixed.aa, &bu, &poles)))
            });
        }
    }
    group.finish();
}

/// Simulation cost per sample from 2 to 64 states: `simulate::step` (the
/// general path) against the hand-written fixed-size loop, and the same step
/// without the state record, 10,001 samples.
fn sim_sweep(c: &mut Criterion) {
    let mut group = quick(c, "sim_sweep");
    // 44 rows: short runs, each call is 10,001 samples
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    group.throughput(Throughput::Elements(common::SWEEP_SAMPLES as u64));
    for n in common::SWEEP_SIZES {
        let sys = common::sweep_system(n);
        let Ok(ss) = general::sweep_state_space(&sys) else {
            continue;
        };
        group.bench_with_input(BenchmarkId::new("general", n), &ss, |b, ss| {
            b.iter(|| black_box(general::sweep_step(ss, 1.0, common::SWEEP_SAMPLES)))
        });
        group.bench_with_input(BenchmarkId::new("baseline", n), &sys, |b, sys| {
            b.iter(|| black_box(baseline::sweep::step_any(sys, 1.0, common::SWEEP_SAMPLES)))
        });
        group.bench_with_input(BenchmarkId::new("outputs_only", n), &ss, |b, ss| {
            b.iter(|| black_box(general::sweep_step_outputs(ss, 1.0, common::SWEEP_SAMPLES)))
        });
    }
    group.finish();
}

/// The design loop of W2 (modes, ZOH at 1 kHz, integrator, DLQR, 10 s step,
/// metrics) on declared seat-in-vehicle models of 2, 5, 9 and 18 DoF.
fn family(c: &mut Criterion) {
    use common::models::{Seat2, Seat5, Seat9, Seat18};
    let mut group = quick(c, "design_loop");
    group.bench_function("dof_2", |b| {
        b.iter(|| black_box(general::design_loop(&Seat2::DEFAULT)))
    });
    group.bench_function("dof_5", |b| {
        b.iter(|| black_box(general::design_loop(&Seat5::DEFAULT)))
    });
    group.bench_function("dof_9", |b| {
        b.iter(|| black_box(general::design_loop(&Seat9::DEFAULT)))
    });
    group.bench_function("dof_18", |b| {
        b.iter(|| black_box(general::design_loop(&Seat18::DEFAULT)))
    });
    group.finish();

    // Where the loop spends its time, per model size.
    let mut group = quick(c, "design_loop_stages");
    stages(&mut group, "dof_2", &Seat2::DEFAULT);
    stages(&mut group, "dof_5", &Seat5::DEFAULT);
    stages(&mut group, "dof_9", &Seat9::DEFAULT);
    stages(&mut group, "dof_18", &Seat18::DEFAULT);
    group.finish();
}

/// The stages of the design loop on one model: modes, ZOH and integrator,
/// DLQR, the step without and with the state record, the metrics.
fn stages(
    group: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    model: &impl lumped::SecondOrderModel,
) {
    group.bench_function(format!("{name}/modes"), |b| {
        b.iter(|| black_box(lumped::modal::undamped_of(model)))
    });
    group.bench_function(format!("{name}/zoh_and_integrator"), |b| {
        b.iter(|| black_box(general::family_plant(model)))
    });
    let Ok(aug) = general::family_plant(model) else {
        return;
    };
    group.bench_function(format!("{name}/dlqr"), |b| {
        b.iter(|| black_box(general::family_gain(&aug)))
    });
    let Ok(closed) = general::family_gain(&aug).and_then(|k| general::family_closed_loop(&aug, &k))
    else {
        return;
    };
    group.bench_function(format!("{name}/step_outputs_only"), |b| {
        b.iter(|| black_box(general::family_step(&closed, false)))
    });
    group.bench_function(format!("{name}/step_with_states"), |b| {
        b.iter(|| black_box(general::family_step(&closed, true)))
    });
    if let Ok(response) = general::family_step(&closed, false) {
        group.bench_function(format!("{name}/step_info"), |b| {
            b.iter(|| black_box(general::floor_step_info(&response)))
        });
    }
}

/// DARE of the W3 family at the orders of control design, n = 5 to 20, and
/// the DLQR of the design loop on 9 and 18 DoF (19 and 37 states).
fn dare_sweep(c: &mut Criterion) {
    use common::models::{Seat9, Seat18};
    let mut group = quick(c, "dare_sweep");
    for n in [5, 8, 11, 14, 17, 20] {
        let system = common::dare_system(n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &system, |b, s| {
            b.iter(|| black_box(general::w3(s)))
        });
    }
    for (name, problem) in [
        ("dlqr_dof_9", family_lqr_problem(&Seat9::DEFAULT)),
        ("dlqr_dof_18", family_lqr_problem(&Seat18::DEFAULT)),
    ] {
        let Ok([a, bu, q, r]) = problem else {
            continue;
        };
        group.bench_function(BenchmarkId::new(name, a.nrows()), |b| {
            b.iter(|| black_box(lumped::control::dlqr(&a, &bu, &q, &r)))
        });
    }
    group.finish();
}

/// The DLQR data of the design loop (`general::design_loop`): the ZOH
/// plant at 1 kHz with one integrator of the travel, `Q = q_y c'c + q_i e e'`.
fn family_lqr_problem(
    model: &impl lumped::SecondOrderModel,
) -> lumped::Result<[lumped::nalgebra::DMatrix<f64>; 4]> {
    use lumped::nalgebra::DMatrix;
    let plant = model
        .proper()?
        .select(&[0, 1], &[0])?
        .discretize(common::FAMILY_TS, lumped::Discretization::Zoh)?;
    let aug = lumped::control::augment_integral(&plant, &[0])?;
    let n = aug.n_states();
    let travel = aug.c.row(0).into_owned();
    let mut q = travel.transpose() * travel * common::FAMILY_Q_TRAVEL;
    q[(n - 1, n - 1)] += common::FAMILY_Q_INTEGRAL;
    let bu = aug.b.columns(1, 1).into_owned();
    Ok([aug.a, bu, q, DMatrix::from_element(1, 1, common::FAMILY_R)])
}

/// ZOH at 1 kHz of the design loop's plants (the proper realization of the
/// 2, 9 and 18 DoF models, inputs `[w, u]`, the travel as output).
fn zoh_sweep(c: &mut Criterion) {
    use common::models::{Seat2, Seat9, Seat18};
    use lumped::SecondOrderModel;
    let mut group = quick(c, "zoh_sweep");
    let plants = [
        ("dof_2", Seat2::DEFAULT.proper()),
        ("dof_9", Seat9::DEFAULT.proper()),
        ("dof_18", Seat18::DEFAULT.proper()),
    ];
    for (name, plant) in plants {
        let Ok(plant) = plant.and_then(|p| p.select(&[0, 1], &[0])) else {
            continue;
        };
        group.bench_function(BenchmarkId::new(name, plant.n_states()), |b| {
            b.iter(|| black_box(plant.discretize(common::FAMILY_TS, lumped::Discretization::Zoh)))
        });
    }
    group.finish();
}

criterion_group!(
    benches, w1, w2, w3, w4, w5, sim_sweep, family, dare_sweep, zoh_sweep
);
criterion_main!(benches);
