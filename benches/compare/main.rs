//! Rust side of the comparison harness: runs workloads W1-W5 through the
//! general `lumped` API and W2, W5 through the fixed-size baseline, times each
//! with the protocol of `benches/compare/workloads.py` and prints one JSON
//! document on stdout. Run by `benches/compare/run.sh`
//! (`cargo bench -p lumped-benches --bench compare`); see docs/performance.md.

#[allow(dead_code)] // shared with the criterion benches, which use other parts
#[path = "../common/mod.rs"]
mod common;

#[allow(dead_code)] // result fields are kept for the caller and read only through black_box
#[path = "../baseline/mod.rs"]
mod baseline;

#[allow(dead_code)] // the simulation sweep is a criterion bench only
#[path = "../general/mod.rs"]
mod general;

#[path = "../frequency_domain/mod.rs"]
mod frequency_domain;

use std::hint::black_box;
use std::sync::OnceLock;
use std::time::Instant;

use common::json;

/// Timing protocol shared with the Python side: one warm-up call, then calls
/// until `BUDGET_S` seconds were spent and `MIN_REPS` calls made, or `MAX_REPS`.
const BUDGET_S: f64 = 1.0;
const MIN_REPS: usize = 5;
const MAX_REPS: usize = 2000;

/// Median seconds per call and the number of timed calls.
fn median_seconds<T>(mut work: impl FnMut() -> T) -> (f64, usize) {
    black_box(work());
    let mut samples = Vec::with_capacity(MAX_REPS);
    let mut spent = 0.0;
    while samples.len() < MAX_REPS {
        let t0 = Instant::now();
        black_box(work());
        let dt = t0.elapsed().as_secs_f64();
        samples.push(dt);
        spent += dt;
        if spent >= BUDGET_S && samples.len() >= MIN_REPS {
            break;
        }
    }
    samples.sort_by(f64::total_cmp);
    let n = samples.len();
    let median = if n % 2 == 1 {
        samples[n / 2]
    } else {
        0.5 * (samples[n / 2 - 1] + samples[n / 2])
    };
    (median, n)
}

/// One workload: its name and either a result (timed) or why it is left out.
struct Entry {
    name: String,
    outcome: Result<(f64, usize, String), String>,
}

/// Time `work` and record the JSON of its checked numbers.
fn run<T, E: std::fmt::Display>(
    name: &str,
    mut work: impl FnMut() -> Result<T, E>,
    check: impl Fn(&T) -> String,
) -> Option<Entry> {
    if FILTER
        .get()
        .and_then(Option::as_deref)
        .is_some_and(|f| !name.contains(f))
    {
        return None;
    }
    let outcome = match work() {
        Ok(first) => {
            let (median, reps) = median_seconds(&mut work);
            Ok((median, reps, check(&first)))
        }
        Err(e) => Err(format!("failed: {e}")),
    };
    Some(Entry {
        name: name.to_owned(),
        outcome,
    })
}

/// Substring that selects the workloads to run (all when unset).
static FILTER: OnceLock<Option<String>> = OnceLock::new();

fn entry_json(e: &Entry) -> String {
    match &e.outcome {
        Ok((median, reps, check)) => json::object(&[
            ("name", json::string(&e.name)),
            ("median_s", json::num(*median)),
            ("reps", reps.to_string()),
            ("check", check.clone()),
        ]),
        Err(why) => json::object(&[
            ("name", json::string(&e.name)),
            ("missing", json::string(why)),
        ]),
    }
}

fn main() {
    // `cargo bench` passes `--bench`; a filter argument selects workloads by substring.
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with("--"));
    FILTER.get_or_init(|| filter);
    let mut entries = general_entries();
    entries.extend(frequency_entries());
    entries.extend(baseline_entries());
    entries.extend(seat_entries());
    entries.extend(cab_entries());
    entries.extend(comfort_entries());
    let results: Vec<String> = entries.iter().map(entry_json).collect();
    let versions = json::object(&[
        ("nalgebra", json::string("0.35")),
        (
            "profile",
            json::string(if cfg!(debug_assertions) {
                "debug"
            } else {
                "optimized"
            }),
        ),
    ]);
    println!(
        "{}",
        json::object(&[
            ("side", json::string("rust")),
            ("versions", versions),
            ("results", format!("[{}]", results.join(","))),
        ])
    );
}

/// W6: the seat optimisation of examples/comfort on the 9-DoF model
/// (Table 3 with Kf/Cf interchanged), class C at 40 km/h, from the paper's
/// seat, by `lumped::design` (its quadrature rule chosen inside the timing).
fn seat_entries() -> Vec<Entry> {
    use lumped::comfort::Weighting;
    use lumped::design::{Problem, RideRms};
    use lumped::models::VehicleCrew;
    use lumped::road::{Iso8608, RoadInput};
    let model = VehicleCrew::DEFAULT.with_suspension_values_swapped();
    let road = RoadInput::iso8608(Iso8608::C, 40.0 / 3.6)
        .wheel_at("a1", 0.0)
        .wheel_at("a2", model.l1 + model.l2);
    run(
        "W6 seat optimisation",
        || {
            Problem::new(model)
                .vary("k5", 5.0e3, 2.0e5)
                .vary("c5", 50.0, 2.0e4)
                .minimise(RideRms::new(&road, "head_acc").weighted(Weighting::Wk))
                .subject_to(RideRms::new(&road, "seat_travel").at_most(0.05 / 3.0))
                .solve()
        },
        |o| {
            json::object(&[
                (
                    "seat_opt",
                    json::nums([
                        o.value("k5").unwrap_or(f64::NAN),
                        o.value("c5").unwrap_or(f64::NAN),
                    ]),
                ),
                ("seat_aw", json::num(o.objective())),
            ])
        },
    )
    .into_iter()
    .collect()
}

/// O7: an unseen design optimisation, the 7-DoF cab of
/// `common::models::Cab7` (seat stiffness and damping, cab-mount
/// stiffness; the seat travel limited) on a class-C road, by
/// `lumped::design` (its quadrature rule chosen inside the timing).
fn cab_entries() -> Vec<Entry> {
    use common::models::Cab7;
    use lumped::comfort::Weighting;
    use lumped::design::{Problem, RideRms};
    use lumped::road::{Iso8608, RoadInput};
    let road = RoadInput::iso8608(Iso8608::C, common::O7_SPEED).wheel_at("w", 0.0);
    run(
        "O7 design optimisation 7 DoF",
        || {
            let mut problem = Problem::new(Cab7::DEFAULT);
            for (name, lower, upper) in common::O7_BOUNDS {
                problem = problem.vary(name, lower, upper);
            }
            problem
                .minimise(RideRms::new(&road, "head_acc").weighted(Weighting::Wk))
                .subject_to(RideRms::new(&road, "seat_travel").at_most(common::O7_TRAVEL_LIMIT))
                .solve()
        },
        |o| {
            let values = common::O7_BOUNDS.map(|(name, _, _)| o.value(name).unwrap_or(f64::NAN));
            let travel = o.constraints().first().map_or(f64::NAN, |c| c.value);
            json::object(&[
                ("o7_opt", json::nums(values)),
                ("o7_aw", json::num(o.objective())),
                ("o7_travel", json::num(travel)),
            ])
        },
    )
    .into_iter()
    .collect()
}

fn baseline_entries() -> Vec<Entry> {
    let none = || "fixed-size baseline: a factorization failed";
    [
        run(
            "W2 baseline",
            || baseline::seat::w2().ok_or_else(none),
            check_design_w2,
        ),
        run(
            "W5 baseline",
            || baseline::seat::w5().ok_or_else(none),
            check_pipeline,
        ),
    ]
    .into_iter()
    .flatten()
    .collect()
}

fn check_design_w2(d: &baseline::seat::Design) -> String {
    let m = d.metrics.to_json();
    // the W2 check flattens the metrics next to the gain
    let inner = m.trim_start_matches('{').trim_end_matches('}');
    format!(
        "{{\"gain\":{},{inner}}}",
        json::nums(d.gain.iter().copied())
    )
}

fn check_pipeline(p: &baseline::seat::Pipeline) -> String {
    let mut zeros = p.zeros;
    zeros.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    json::object(&[
        (
            "undamped_hz",
            json::nums(p.modal.undamped_hz.iter().copied()),
        ),
        ("lqr_gain", json::nums(p.lqr.gain.iter().copied())),
        ("lqr_step", p.lqr.metrics.to_json()),
        ("zeros_re", json::nums(zeros.iter().map(|z| z.re))),
        ("zeros_im", json::nums(zeros.iter().map(|z| z.im))),
        ("place_gain", json::nums(p.place.gain.iter().copied())),
        ("place_step", p.place.metrics.to_json()),
    ])
}

fn general_entries() -> Vec<Entry> {
    let mut entries: Vec<Entry> = [
        run("W1 vehicle-crew modal", general::w1, check_modal),
        run("W2 seat ZOH+DLQR+step", general::w2, |d| {
            check_design_general(d, "gain", true)
        }),
    ]
    .into_iter()
    .flatten()
    .collect();
    for n in common::DARE_SIZES {
        let system = common::dare_system(n);
        entries.extend(run(
            &format!("W3 DARE n={n}"),
            || general::w3(&system),
            |sol| {
                // row-major, as numpy's reshape(-1)
                json::object(&[("x", json::nums(sol.x().transpose().iter().copied()))])
            },
        ));
    }
    for n in common::CHAIN_SIZES {
        let (m, k) = common::chain_matrices(n);
        entries.extend(run(
            &format!("W4 chain N={n}"),
            || general::w4(&m, &k),
            |modes| {
                json::object(&[(
                    "undamped_hz",
                    json::nums(modes.frequencies_hz().iter().copied()),
                )])
            },
        ));
    }
    entries.extend(run(
        "W5 paper pipeline",
        general::w5,
        check_pipeline_general,
    ));
    entries.extend(family_entries());
    entries
}

/// The design-loop family (`common::models`), one row per model size.
fn family_entries() -> Vec<Entry> {
    use common::models::{Seat2, Seat5, Seat9, Seat18};
    [
        run(
            "D2 design loop 2 DoF",
            || general::design_loop(&Seat2::DEFAULT),
            check_family,
        ),
        run(
            "D5 design loop 5 DoF",
            || general::design_loop(&Seat5::DEFAULT),
            check_family,
        ),
        run(
            "D9 design loop 9 DoF",
            || general::design_loop(&Seat9::DEFAULT),
            check_family,
        ),
        run(
            "D18 design loop 18 DoF",
            || general::design_loop(&Seat18::DEFAULT),
            check_family,
        ),
    ]
    .into_iter()
    .flatten()
    .chain(unseen_entries())
    .collect()
}

/// The design loop on two models outside the family, with two inputs and
/// two outputs (`common::models::{SeatU5, CabU12}`).
fn unseen_entries() -> Vec<Entry> {
    use common::models::{CabU12, SeatU5};
    [
        run(
            "U5 design loop seat 5 DoF",
            || general::design_loop_two_outputs(&SeatU5::DEFAULT),
            check_family,
        ),
        run(
            "U12 design loop cab 12 DoF",
            || general::design_loop_two_outputs(&CabU12::DEFAULT),
            check_family,
        ),
    ]
    .into_iter()
    .flatten()
    .collect()
}

fn check_family(d: &general::FamilyDesign) -> String {
    json::object(&[
        (
            "undamped_hz",
            json::nums(d.modes.frequencies_hz().iter().copied()),
        ),
        ("gain", json::nums(d.gain.iter().copied())),
        ("step", info_json(&d.info)),
    ])
}

fn info_json(info: &lumped::metrics::StepInfo) -> String {
    json::object(&[
        ("peak", json::num(info.peak())),
        ("peak_time", json::num(info.peak_time())),
        ("overshoot_pct", json::num(info.overshoot_percent())),
        (
            "settling_time",
            json::num(info.settling_time().unwrap_or(f64::NAN)),
        ),
    ])
}

fn check_design_general(d: &general::Design, key: &str, flat: bool) -> String {
    let gain = json::nums(d.gain.iter().copied());
    let info = info_json(&d.info);
    if flat {
        let inner = info.trim_start_matches('{').trim_end_matches('}');
        format!("{{{}:{gain},{inner}}}", json::string(key))
    } else {
        json::object(&[(key, gain), ("step", info)])
    }
}

fn check_modal(m: &general::Modal) -> String {
    // damped modes ordered as the Python side: by natural frequency, then imaginary part
    let mut modes: Vec<(f64, f64, f64)> = m
        .damped
        .iter()
        .map(|d| (d.natural_frequency(), d.eigenvalue().im, d.damping_ratio()))
        .collect();
    modes.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    json::object(&[
        (
            "undamped_hz",
            json::nums(m.undamped.frequencies_hz().iter().copied()),
        ),
        ("damped_wn", json::nums(modes.iter().map(|d| d.0))),
        ("damped_zeta", json::nums(modes.iter().map(|d| d.2))),
    ])
}

fn check_pipeline_general(p: &general::Pipeline) -> String {
    let mut zeros = p.zeros.clone();
    zeros.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    json::object(&[
        (
            "undamped_hz",
            json::nums(p.modal.undamped.frequencies_hz().iter().copied()),
        ),
        ("lqr_gain", json::nums(p.lqr.gain.iter().copied())),
        ("lqr_step", info_json(&p.lqr.info)),
        ("zeros_re", json::nums(zeros.iter().map(|z| z.re))),
        ("zeros_im", json::nums(zeros.iter().map(|z| z.im))),
        ("place_gain", json::nums(p.place.gain.iter().copied())),
        ("place_step", info_json(&p.place.info)),
    ])
}

// ---------------------------------------------------------------- comfort
// C1: ride r.m.s. of the 9-DoF crew's head (Wk) over a class-C road at
// 10 m/s, two wheels 0.5 s apart; C2: Wk applied to 10 min of 1 kHz data.
// The Python side (workloads.py, same block name) integrates the same PSD with
// numpy and filters with scipy.signal.

/// The C2 record: 4 Hz plus 31 Hz sines, 600 s at 1 kHz.
fn comfort_signal() -> Vec<f64> {
    (0..600_000)
        .map(|k| {
            let t = k as f64 / 1000.0;
            (2.0 * std::f64::consts::PI * 4.0 * t).sin()
                + 0.3 * (2.0 * std::f64::consts::PI * 31.0 * t).sin()
        })
        .collect()
}

fn comfort_entries() -> Vec<Entry> {
    use lumped::comfort::{Weighting, ride_rms};
    use lumped::road::{Iso8608, RoadInput};
    let model = lumped::models::VehicleCrew::DEFAULT;
    let speed = 10.0;
    let road = RoadInput::iso8608(Iso8608::C, speed)
        .wheel_at("a1", 0.0)
        .wheel_at("a2", model.l1 + model.l2);
    let signal = comfort_signal();
    [
        run(
            "C1 ride rms 9-DoF head Wk",
            || ride_rms(&model, &road, "head_acc", Some(Weighting::Wk)),
            |v| json::object(&[("ride_rms", json::num(*v))]),
        ),
        run(
            "C2 Wk filter 10 min 1 kHz",
            || Weighting::Wk.filter(&signal, 1000.0),
            |y| {
                let rms = (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt();
                json::object(&[("weighted_rms", json::num(rms))])
            },
        ),
    ]
    .into_iter()
    .flatten()
    .collect()
}

/// F1-F3 (frequency response of one pair at 1,000 frequencies, `lyap`); the
/// checks are the magnitudes and, for F3, the solution row by row.
fn frequency_entries() -> Vec<Entry> {
    let omega = frequency_domain::omega();
    let magnitudes =
        |fr: &lumped::FrequencyResponse| json::object(&[("mag", json::nums(fr.magnitude(0, 0)))]);
    let mut entries = Vec::new();
    for (name, system) in [
        (
            "F1 vehicle-crew freqresp 1000",
            frequency_domain::vehicle_pair(),
        ),
        ("F2 chain-100 freqresp 1000", frequency_domain::chain_pair()),
    ] {
        entries.extend(match system {
            Ok(sys) => run(
                name,
                || frequency_domain::response(&sys, &omega),
                magnitudes,
            ),
            Err(e) => Some(Entry {
                name: name.to_owned(),
                outcome: Err(format!("failed: {e}")),
            }),
        });
    }
    let (a, q) = frequency_domain::lyap_system();
    entries.extend(run(
        &format!("F3 lyap n={}", frequency_domain::LYAP_N),
        || lumped::control::lyap(&a, &q),
        |x| json::object(&[("x", json::nums(x.transpose().iter().copied()))]),
    ));
    entries
}
