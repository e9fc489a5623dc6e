//! Simulation cost per sample from 2 to 64 states, `simulate::step` (the
//! general `DMatrix` path) against the hand-written fixed-size loop of
//! `baseline/sweep.rs`, on one discrete system per size (10,001 samples),
//! and the same step without the state record (`without_states`); then the
//! same two steps on a system of the same order with two inputs and two
//! outputs (`common::sweep_system_two`, the shape of the design loop's
//! closed loops on the two-output models), stepped on its first input.
//!
//! ```text
//! cargo bench -p lumped-benches --bench sweep          # every size
//! cargo bench -p lumped-benches --bench sweep -- 2 8     # some sizes
//! ```
//!
//! The two are run alternately, 21 times each, and the table gives the
//! fastest run of each as ns per sample: on a shared machine the minimum is
//! the figure least disturbed by other work (criterion's `sim_sweep` group
//! in `workloads.rs` measures the same pairs with its own statistics).

#[allow(dead_code)] // shared with the other benches, which use other parts
mod common;

#[allow(dead_code)] // shared with the other benches
mod baseline;

#[allow(dead_code)] // shared with the other benches
mod general;

use std::hint::black_box;
use std::time::Instant;

/// Runs of each side per size.
const RUNS: usize = 21;

fn seconds(work: impl FnOnce()) -> f64 {
    let t0 = Instant::now();
    work();
    t0.elapsed().as_secs_f64()
}

fn main() {
    let samples = common::SWEEP_SAMPLES;
    println!(
        "states  general ns/sample  baseline ns/sample  general/baseline  general GFLOP/s  outputs-only ns/sample  2x2 ns/sample  2x2 outputs-only ns/sample"
    );
    // `cargo bench` passes `--bench`; numbers select sizes
    let only: Vec<usize> = std::env::args().filter_map(|a| a.parse().ok()).collect();
    for n in common::SWEEP_SIZES {
        if !(only.is_empty() || only.contains(&n)) {
            continue;
        }
        let sys = common::sweep_system(n);
        let Ok(ss) = general::sweep_state_space(&sys) else {
            println!("{n:6}  (system refused)");
            continue;
        };
        let Ok(two) = general::sweep_state_space(&common::sweep_system_two(n)) else {
            println!("{n:6}  (two-output system refused)");
            continue;
        };
        let (mut general_min, mut baseline_min) = (f64::INFINITY, f64::INFINITY);
        let (mut outputs_min, mut two_min, mut two_outputs_min) =
            (f64::INFINITY, f64::INFINITY, f64::INFINITY);
        for _ in 0..RUNS {
            let g = seconds(|| {
                black_box(general::sweep_step(&ss, 1.0, samples).ok());
            });
            let b = seconds(|| {
                black_box(baseline::sweep::step_any(&sys, 1.0, samples));
            });
            let o = seconds(|| {
                black_box(general::sweep_step_outputs(&ss, 1.0, samples).ok());
            });
            let t = seconds(|| {
                black_box(general::sweep_step(&two, 1.0, samples).ok());
            });
            let to = seconds(|| {
                black_box(general::sweep_step_outputs(&two, 1.0, samples).ok());
            });
            outputs_min = outputs_min.min(o);
            two_min = two_min.min(t);
            two_outputs_min = two_outputs_min.min(to);
            general_min = general_min.min(g);
            baseline_min = baseline_min.min(b);
        }
        let per = |s: f64| s / samples as f64 * 1e9;
        // one multiply and one add per entry of [A b; c 0] and sample
        let flops = 2.0 * ((n + 1) * (n + 1)) as f64;
        println!(
            "{n:6}  {:17.1}  {:18.1}  {:16.2}  {:15.2}  {:22.1}  {:13.1}  {:26.1}",
            per(general_min),
            per(baseline_min),
            general_min / baseline_min,
            flops / per(general_min),
            per(outputs_min),
            per(two_min),
            per(two_outputs_min)
        );
    }
}
