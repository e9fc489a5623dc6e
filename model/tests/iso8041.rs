//! The ISO 8041 self-check against the standard's printed tables: the
//! saw-tooth signal bursts of ISO 8041-1:2017, 5.9 (Table 6) through
//! `Weighting::filter` and `Exposure`, compared with the indications of
//! Tables 8 (whole body) and 9 (low frequency, `Wf`) within the printed
//! tolerances (`fixtures/iso8041_signal_burst.json`, transcribed from the
//! standard; its `source` says where).

use lumped_model::Error;
use lumped_model::comfort::{Exposure, RunningRms, SawtoothBurst, ToneBurst, Weighting};
use serde_json::Value;

mod common;
use common::fixture;

fn weighting(name: &str) -> Option<Weighting> {
    match name {
        "Wb" => Some(Weighting::Wb),
        "Wc" => Some(Weighting::Wc),
        "Wd" => Some(Weighting::Wd),
        "We" => Some(Weighting::We),
        "Wf" => Some(Weighting::Wf),
        "Wj" => Some(Weighting::Wj),
        "Wk" => Some(Weighting::Wk),
        // the band-limiting rows and Wm, Wh are not weightings of `lumped`
        _ => None,
    }
}

/// Our five indications of `signal` sampled at `fs` through `w`.
fn ours(signal: SawtoothBurst, w: Weighting, fs: f64) -> [(&'static str, f64); 5] {
    let x = signal.samples(fs).expect("valid signal");
    let e = Exposure::new(&w.filter(&x, fs).expect("valid rate"), fs).expect("finite");
    [
        ("rms", e.rms()),
        ("vdv", e.vdv()),
        ("mtvv_linear", e.mtvv(RunningRms::Linear)),
        ("mtvv_exponential", e.mtvv(RunningRms::Exponential)),
        ("msdv", e.msdv()),
    ]
}

/// Our indications of one printed row: (column, ours, printed, tolerance).
fn indications(
    row: &Value,
    tolerance: &Value,
    signal: SawtoothBurst,
    w: Weighting,
    fs: f64,
) -> Vec<(String, f64, f64, f64)> {
    let mut out = Vec::new();
    for (key, ours) in ours(signal, w, fs) {
        if let Some(printed) = row[key].as_f64() {
            let tol = tolerance[key].as_f64().expect("tolerance") / 100.0;
            out.push((key.to_owned(), ours, printed, tol));
        }
    }
    out
}

/// One compared cell: weighting, burst length, column, ours, printed.
type Cell = (Weighting, Option<u32>, String, f64, f64);

/// Checks every row of `table` we have a weighting for against the printed
/// tolerance; returns the cells and the largest relative difference.
fn check_table(table: &str, fs: f64, signal: fn(Option<u32>) -> SawtoothBurst) -> (Vec<Cell>, f64) {
    let data = fixture("iso8041_signal_burst.json");
    let tolerance = &data["tolerance_percent"];
    let mut rows = Vec::new();
    let mut worst = 0.0_f64;
    for row in data[table].as_array().expect("rows") {
        let Some(w) = weighting(row["row"].as_str().expect("name")) else {
            continue;
        };
        let cycles = row["cycles"]
            .as_u64()
            .map(|c| u32::try_from(c).expect("small"));
        for (key, ours, printed, tol) in indications(row, tolerance, signal(cycles), w, fs) {
            let rel = ours / printed - 1.0;
            assert!(
                rel.abs() <= tol,
                "{w:?} {cycles:?} {key}: {ours} vs {printed} within {tol}"
            );
            worst = worst.max(rel.abs());
            rows.push((w, cycles, key, ours, printed));
        }
    }
    (rows, worst)
}

fn report(rows: &[Cell]) {
    for (w, cycles, key, ours, printed) in rows {
        let signal = cycles.map_or("continuous".to_owned(), |c| {
            format!("{c} cycle{}", if c == 1 { "" } else { "s" })
        });
        eprintln!(
            "| {w:?} | {signal} | {key} | {ours:.5} | {printed} | {:+.2} % |",
            100.0 * (ours / printed - 1.0)
        );
    }
}

// The printed tolerance is 10 % (VDV 12 %); every cell is also held to
// the 2.5 % our indications reach, so that a regression shows before it
// leaves the tolerance. What remains is the printed rounding (three
// significant figures, up to 0.8 % for a cell such as 0.0116) and cells of
// the integrating weightings We, Wd and Wf that a second, independent
// reproduction of the tables also misses by about 2 % (see docs/comfort.md).
const HELD_TO: f64 = 0.025;

#[test]
fn whole_body_saw_tooth_bursts_meet_table_8() {
    // 8 kHz: the vertical fall of the saw-tooth is sampled finely enough
    // that the indications of the integrating weightings settle (at 1 kHz
    // We moves by 3 % with the phase of the falls against the samples)
    let (rows, worst) = check_table("table_8_whole_body", 8000.0, SawtoothBurst::whole_body);
    report(&rows);
    eprintln!(
        "Table 8: {} cells, worst {:.2} %",
        rows.len(),
        100.0 * worst
    );
    assert_eq!(rows.len(), 6 * 6 * 4);
    assert!(worst <= HELD_TO, "worst {worst}");
}

#[test]
fn low_frequency_saw_tooth_bursts_meet_table_9() {
    let (rows, worst) = check_table("table_9_low_frequency", 100.0, SawtoothBurst::low_frequency);
    report(&rows);
    eprintln!(
        "Table 9: {} cells, worst {:.2} %",
        rows.len(),
        100.0 * worst
    );
    assert_eq!(rows.len(), 6 * 2);
    assert!(worst <= HELD_TO, "worst {worst}");
}

/// The largest relative difference between our indications (all five
/// quantities) and the exact analog ones of `make_iso8041_fixtures.py`.
fn against_exact(fs_whole_body: f64, fs_low: f64) -> f64 {
    let data = fixture("iso8041_signal_burst_exact.json");
    let mut worst = 0.0_f64;
    for row in data["rows"].as_array().expect("rows") {
        let name = row["weighting"].as_str().expect("name");
        let w = weighting(name).expect("a weighting of lumped");
        let cycles = row["cycles"]
            .as_u64()
            .map(|c| u32::try_from(c).expect("small"));
        let (signal, fs) = if w == Weighting::Wf {
            (SawtoothBurst::low_frequency(cycles), fs_low)
        } else {
            (SawtoothBurst::whole_body(cycles), fs_whole_body)
        };
        for (key, ours) in ours(signal, w, fs) {
            let exact = row[key].as_f64().expect("number");
            let rel = ours / exact - 1.0;
            eprintln!("{name} {cycles:?} {key}: ours {ours:.6} exact {exact:.6} {rel:+.1e}");
            worst = worst.max(rel.abs());
        }
    }
    worst
}

#[test]
fn the_indications_are_those_of_the_analog_weighting() {
    // the same 8 kHz and 100 Hz as against the printed tables; what remains
    // (4.1e-3 at worst, We and Wd with 2 cycles) is the vertical fall, which
    // the sampled record carries as a one-sample ramp: the integrating
    // weightings see the area of each cycle shifted by up to 1/fs
    let worst = against_exact(8000.0, 100.0);
    eprintln!("against the exact analog indications: worst {:.2e}", worst);
    assert!(worst < 5e-3, "{worst}");
}

#[test]
fn the_saw_tooth_has_the_shape_of_figure_3() {
    let s = SawtoothBurst::whole_body(Some(1));
    let period = 2.0 * std::f64::consts::PI / 100.0;
    // an upward zero crossing at the start, the ramp, the fall at half a period
    assert!(s.at(1.0).abs() < f64::MIN_POSITIVE);
    assert!((s.at(1.0 + 0.1 * period) - 0.2).abs() < 1e-12);
    assert!((s.at(1.0 + 0.499_999 * period) - 1.0).abs() < 1e-5);
    assert!((s.at(1.0 + 0.5 * period) + 1.0).abs() < 1e-12);
    assert!((s.at(1.0 + 0.75 * period) + 0.5).abs() < 1e-12);
    assert!(s.at(1.0 + 1.000_001 * period).abs() < f64::MIN_POSITIVE);
    // six bursts: at 1, 11, ..., 51 s, none at 61 s (past the record)
    for k in 0..6 {
        assert!(s.at(1.0 + 10.0 * f64::from(k) + 0.25 * period) > 0.49);
    }
    assert!(s.at(60.0).abs() < f64::MIN_POSITIVE);
    // the continuous saw-tooth from 0: r.m.s. 1/√3 of a unit ramp
    let fs = 4000.0;
    let x = SawtoothBurst::whole_body(None).samples(fs).expect("valid");
    assert_eq!(x.len(), 240_000);
    let rms = (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
    assert!((rms - 1.0 / 3f64.sqrt()).abs() < 1e-3, "{rms}");
    let low = SawtoothBurst::low_frequency(Some(2));
    assert_eq!((low.start, low.period, low.duration), (40.0, 400.0, 2400.0));
    assert!(SawtoothBurst::low_frequency(None).start.abs() < f64::MIN_POSITIVE);
    let hand = SawtoothBurst::hand_arm(Some(4));
    assert_eq!(
        (hand.omega, hand.start, hand.period, hand.duration),
        (500.0, 0.2, 2.0, 12.0)
    );
}

#[test]
fn bad_saw_tooth_records_are_typed_errors() {
    let s = SawtoothBurst::whole_body(Some(4));
    for fs in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            s.samples(fs),
            Err(Error::InvalidArgument {
                name: "saw-tooth burst",
                ..
            })
        ));
    }
    let long = SawtoothBurst {
        duration: 1e12,
        ..s
    };
    assert!(matches!(
        long.samples(1000.0),
        Err(Error::TooLarge {
            what: "saw-tooth burst",
            ..
        })
    ));
    let negative = SawtoothBurst { start: -1.0, ..s };
    assert!(matches!(
        negative.samples(1000.0),
        Err(Error::InvalidArgument {
            name: "saw-tooth burst",
            ..
        })
    ));
    let nan = SawtoothBurst {
        amplitude: f64::NAN,
        ..s
    };
    assert!(matches!(
        nan.samples(1000.0),
        Err(Error::InvalidArgument {
            name: "saw-tooth burst",
            ..
        })
    ));
}

/// A record whose samples would exceed the memory budget (4 GiB, the bound
/// of a simulation response) is a typed error before anything is allocated:
/// 6e8 samples of the whole-body signal at 10 MHz, 4.8 GB.
#[test]
fn a_record_beyond_the_memory_budget_is_refused_before_allocation() {
    let fs = 1e7;
    for result in [
        SawtoothBurst::whole_body(Some(1)).samples(fs),
        ToneBurst::whole_body(Some(1)).samples(fs),
    ] {
        match result {
            Err(Error::TooLarge { bytes, limit, .. }) => {
                assert_eq!(bytes, 600_000_000 * 8);
                assert_eq!(limit, 1 << 32);
            }
            other => panic!("{:?}", other.map(|x| x.len())),
        }
    }
    // 1e12 samples and an overflowing duration x rate are the same error
    let huge = SawtoothBurst {
        duration: 1e300,
        ..SawtoothBurst::low_frequency(None)
    };
    for fs in [1e3, 1e300] {
        assert!(matches!(huge.samples(fs), Err(Error::TooLarge { .. })));
    }
    // just within the budget is fine (and small rates give short records)
    assert_eq!(
        SawtoothBurst::hand_arm(Some(1))
            .samples(1e-3)
            .map(|x| x.len()),
        Ok(0)
    );
}

/// Bursts longer than their repetition period cannot be laid out (each
/// would be cut and restarted at the next period's start): a typed error,
/// for the largest cycle count too; zero cycles is a silent record.
#[test]
fn a_burst_longer_than_its_period_is_refused() {
    for cycles in [160, u32::MAX] {
        // 160 cycles of 62.8 ms are 10.05 s, more than the 10 s period
        let saw = SawtoothBurst::whole_body(Some(cycles));
        let tone = ToneBurst::whole_body(Some(cycles));
        assert!(
            matches!(
                saw.samples(100.0),
                Err(Error::InvalidArgument {
                    name: "saw-tooth burst",
                    ..
                })
            ),
            "{cycles}"
        );
        assert!(matches!(
            tone.samples(100.0),
            Err(Error::InvalidArgument {
                name: "tone burst",
                ..
            })
        ));
    }
    // 159 cycles (9.99 s) fit
    assert_eq!(
        SawtoothBurst::whole_body(Some(159))
            .samples(100.0)
            .map(|x| x.len()),
        Ok(6000)
    );
    let silent = SawtoothBurst::whole_body(Some(0)).samples(100.0);
    assert!(silent.is_ok_and(|x| x.iter().all(|v| *v == 0.0)));
}
