//! ISO 2631-1 weightings and exposure values: the standard's printed
//! reference values, scipy's evaluation of the analog weightings, the
//! sampled filter against the analog response, and sine tone bursts on the
//! ISO 8041 timing against exact analog references (`fixtures/comfort_iso8041.json`,
//! made by `fixtures/make_comfort_fixtures.py`). The standard's own test, the
//! saw-tooth bursts against its printed tables, is `tests/iso8041.rs`.

use std::f64::consts::PI;

use lumped_model::Error;
use lumped_model::comfort::{Exposure, RunningRms, ToneBurst, Weighting};
use nalgebra::Complex;
use serde_json::Value;

mod common;
use common::fixture;

fn weighting(name: &str) -> Weighting {
    match name {
        "Wb" => Weighting::Wb,
        "Wc" => Weighting::Wc,
        "Wd" => Weighting::Wd,
        "We" => Weighting::We,
        "Wf" => Weighting::Wf,
        "Wj" => Weighting::Wj,
        "Wk" => Weighting::Wk,
        other => panic!("unknown weighting {other}"),
    }
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

#[test]
fn weightings_have_the_printed_values_at_the_reference_frequency() {
    let data = fixture("comfort_iso8041.json");
    let printed = &data["printed"];
    // printed to four significant figures: half a unit of the last one
    for (name, half_unit) in [
        ("Wb", 5e-5),
        ("Wc", 5e-5),
        ("Wd", 5e-5),
        ("We", 5e-6),
        ("Wj", 5e-4),
    ] {
        let value = printed[name].as_f64().expect("number");
        let ours = weighting(name).response(100.0 / (2.0 * PI)).norm();
        assert!(
            (ours - value).abs() <= half_unit,
            "{name}: {ours} vs {value}"
        );
    }
}

#[test]
fn weightings_agree_with_scipy_freqs() {
    let data = fixture("comfort_iso8041.json");
    for (name, table) in data["freqs"].as_object().expect("object") {
        let w = weighting(name);
        let f = numbers(&table["f_hz"]);
        let re = numbers(&table["re"]);
        let im = numbers(&table["im"]);
        for k in 0..f.len() {
            let expected = Complex::new(re[k], im[k]);
            let ours = w.response(f[k]);
            assert!(
                (ours - expected).norm() <= 1e-12 * expected.norm(),
                "{name} at {} Hz: {ours} vs {expected}",
                f[k]
            );
        }
    }
}

/// The steady-state complex gain of the sampled filter at `f`: a unit sine
/// through `filter`, then a least-squares fit of `a sin + b cos` over the
/// second half of a record long enough for the transient to die out.
fn measured_response(w: Weighting, fs: f64, f: f64, settle: f64) -> Complex<f64> {
    let n = (2.0 * settle * fs) as usize;
    let omega = 2.0 * PI * f;
    let x: Vec<f64> = (0..n).map(|k| (omega * k as f64 / fs).sin()).collect();
    let y = w.filter(&x, fs).expect("valid");
    let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    // fit over the second half, leaving the last few samples (linear
    // continuation past the end of the record)
    for (k, yk) in y.iter().enumerate().take(n - 4).skip(n / 2) {
        let (s, c) = (omega * k as f64 / fs).sin_cos();
        ss += s * s;
        sc += s * c;
        cc += c * c;
        ys += yk * s;
        yc += yk * c;
    }
    let det = ss * cc - sc * sc;
    Complex::new((ys * cc - yc * sc) / det, (yc * ss - ys * sc) / det)
}

#[test]
fn the_sampled_filter_meets_the_analog_weighting() {
    // (weighting, fs, settling time, bound up to fs/10, bound up to fs/4)
    let cases = [
        (Weighting::Wk, 1000.0, 10.0, 1.1e-4, 2.2e-2),
        (Weighting::Wk, 400.0, 10.0, 1.1e-4, 2.2e-2),
        (Weighting::Wd, 1000.0, 10.0, 1.1e-4, 2.2e-2),
        (Weighting::Wb, 2000.0, 10.0, 1.1e-4, 2.2e-2),
        (Weighting::Wj, 1000.0, 10.0, 3.6e-4, 1.3e-2),
        (Weighting::Wf, 10.0, 60.0, 1.1e-4, 2.2e-2),
    ];
    for (w, fs, settle, band, quarter) in cases {
        let low: f64 = if w == Weighting::Wf { 0.02 } else { 0.2 };
        let mut worst = (0.0_f64, 0.0_f64);
        for i in 0..=24 {
            let f = low * (fs / 4.0 / low).powf(f64::from(i) / 24.0);
            let exact = w.response(f);
            let err = (measured_response(w, fs, f, settle) - exact).norm() / exact.norm();
            if f <= fs / 10.0 {
                worst.0 = worst.0.max(err);
            }
            worst.1 = worst.1.max(err);
        }
        eprintln!(
            "{w:?} at {fs} Hz: relative error {:.2e} up to fs/10, {:.2e} up to fs/4",
            worst.0, worst.1
        );
        assert!(
            worst.0 <= band && worst.1 <= quarter,
            "{w:?} at {fs}: {worst:?}"
        );
    }
}

#[test]
fn iso8041_tone_bursts_give_the_analog_indications() {
    let data = fixture("comfort_iso8041.json");
    eprintln!("weighting cycles quantity ours reference relative-difference");
    for case in data["bursts"].as_array().expect("array") {
        let w = weighting(case["weighting"].as_str().expect("name"));
        let cycles = case["cycles"].as_u64().map(|c| c as u32);
        let duration = case["duration"].as_f64().expect("number");
        let signal = if w == Weighting::Wf {
            ToneBurst::motion_sickness(duration)
        } else {
            ToneBurst::whole_body(cycles)
        };
        assert!((signal.omega - case["omega"].as_f64().expect("number")).abs() < 1e-12);
        let fs = if w == Weighting::Wf { 50.0 } else { 1000.0 };
        let x = signal.samples(fs).expect("valid");
        let e = Exposure::new(&w.filter(&x, fs).expect("valid"), fs).expect("valid");
        let quantities = [
            ("rms", e.rms()),
            ("vdv", e.vdv()),
            ("mtvv_linear", e.mtvv(RunningRms::Linear)),
            ("mtvv_exponential", e.mtvv(RunningRms::Exponential)),
            ("msdv", e.msdv()),
        ];
        for (key, ours) in quantities {
            let reference = case[key].as_f64().expect("number");
            let rel = (ours - reference) / reference;
            eprintln!("{w:?} {cycles:?} {key} {ours:.6} {reference:.6} {rel:+.1e}");
            assert!(
                rel.abs() < 5e-4,
                "{w:?} {cycles:?} {key}: {ours} vs {reference}"
            );
        }
    }
}

#[test]
fn bad_signals_and_rates_are_typed_errors() {
    let w = Weighting::Wk;
    assert!(matches!(
        w.filter(&[], 1000.0),
        Err(Error::InvalidArgument { name: "signal", .. })
    ));
    assert!(matches!(
        w.filter(&[0.0, f64::NAN], 1000.0),
        Err(Error::NonFinite {
            what: "signal",
            row: 1,
            ..
        })
    ));
    for fs in [399.0, 0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(w.filter(&[1.0; 8], fs), Err(Error::SamplingRateTooLow { minimum, .. }) if (minimum - 400.0).abs() < 1e-12),
            "fs = {fs}"
        );
    }
    assert!(Weighting::Wf.filter(&[1.0; 8], 2.6).is_ok());
    for burst in [
        ToneBurst::whole_body(Some(1)).samples(0.0),
        ToneBurst::motion_sickness(f64::NAN).samples(10.0),
    ] {
        assert!(matches!(
            burst,
            Err(Error::InvalidArgument {
                name: "tone burst",
                ..
            })
        ));
    }
}

/// ISO 2631-1 eq. (2) for the piecewise-constant record (sample `k` held
/// over `[k/fs, (k+1)/fs)`), from the cumulative integral `C(t) = ∫₀^t a²`,
/// linear between the sample edges: `[(C(t0) - C(t0 - τ)) / τ]^½` at
/// `t0 = (k+1)/fs`, `C = 0` before the record.
fn linear_running_reference(x: &[f64], fs: f64, tau: f64) -> Vec<f64> {
    let mut c = vec![0.0];
    for v in x {
        c.push(c[c.len() - 1] + v * v / fs);
    }
    let at = |t: f64| -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        let j = (t * fs).floor() as usize;
        c[j] + (t * fs - j as f64) * x[j] * x[j] / fs
    };
    (0..x.len())
        .map(|k| {
            let t0 = (k + 1) as f64 / fs;
            ((c[k + 1] - at(t0 - tau)) / tau).sqrt()
        })
        .collect()
}

/// A deterministic record with shocks and a slow swell (an LCG's noise).
fn test_record(n: usize) -> Vec<f64> {
    let mut state = 12_345_u64;
    (0..n)
        .map(|k| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let noise = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            let shock = if k % 97 == 13 { 6.0 } else { 0.0 };
            noise + shock + (k as f64 * 0.01).sin()
        })
        .collect()
}

#[test]
fn the_linear_running_rms_integrates_over_exactly_tau() {
    // a constant 1 m/s² reads 1 whatever τ fs (the cases: 1.0911,
    // 1.0954, 1.1547, 0.9995 before, from round(τ fs) samples over τ fs)
    for (fs, tau) in [
        (2.52_f64, 1.0_f64),
        (10.0, 0.25),
        (3.0, 0.5),
        (400.4, 1.0),
        (1000.0, 1.0),
        (8000.0, 0.125),
        (0.5, 1.0), // τ fs = 0.5: half of the latest sample
    ] {
        let n = (10.0 * tau * fs).ceil() as usize + 5;
        // τ = 1 s is the default (and the only way to τ fs < 1)
        let e = Exposure::new(&vec![1.0; n], fs).unwrap();
        let e = if (tau - 1.0).abs() < f64::EPSILON {
            e
        } else {
            e.with_integration_time(tau).unwrap()
        };
        let mtvv = e.mtvv(RunningRms::Linear);
        assert!((mtvv - 1.0).abs() < 1e-14, "fs {fs}, tau {tau}: {mtvv}");
        let ratio = e.mtvv_ratio(RunningRms::Linear).unwrap();
        assert!((ratio - 1.0).abs() < 1e-14, "fs {fs}, tau {tau}: {ratio}");
    }
    // against the cumulative integral, whole and fractional τ fs
    let x = test_record(700);
    for (fs, tau) in [
        (100.0, 0.25),
        (100.0, 0.255),
        (2.52, 1.0),
        (3.0, 0.5),
        (10.0, 0.25),
        (400.4, 1.0),
        (7.0, 1.0 / 7.0),
        (1000.0, 1.0), // longer than the record: the integral from 0 throughout
    ] {
        let e = Exposure::new(&x, fs)
            .unwrap()
            .with_integration_time(tau)
            .unwrap();
        let ours = e.running_rms(RunningRms::Linear);
        let reference = linear_running_reference(&x, fs, tau);
        // compared in a², relative to the whole integral over τ (the
        // reference's differences of a cumulative sum round to that)
        let whole = x.iter().map(|v| v * v).sum::<f64>() / fs / tau;
        let worst = ours
            .iter()
            .zip(&reference)
            .map(|(a, b)| (a * a - b * b).abs() / whole)
            .fold(0.0, f64::max);
        assert!(worst < 1e-14, "fs {fs}, tau {tau}: {worst:e}");
        let mtvv = reference.iter().fold(0.0_f64, |m, v| m.max(*v));
        assert!((e.mtvv(RunningRms::Linear) / mtvv - 1.0).abs() < 1e-13);
        assert!((e.mtvv_ratio(RunningRms::Linear).unwrap() - mtvv / e.rms()).abs() < 1e-12);
    }
    // the same convention as rms: over the whole record the running value is a_w
    for fs in [100.0, 2.52, 400.4] {
        let e = Exposure::new(&x, fs).unwrap();
        let whole = e.duration();
        let r = e.with_integration_time(whole).unwrap();
        let last = r.running_rms(RunningRms::Linear)[x.len() - 1];
        assert!(
            (last / r.rms() - 1.0).abs() < 1e-14,
            "fs {fs}: {last} vs {}",
            r.rms()
        );
    }
}

#[test]
fn the_additional_methods_follow_the_exact_running_rms() {
    // [1, 1, 0, 0] at 3 Hz, τ = 0.5 s (1.5 samples): MTVV = 1 (one sample
    // and half of the other, over 1.5), a_w = 1/√2, ratio √2 < 1.5. Two whole
    // samples over 1.5 made it 1.1547 √2 = 1.633 and called for the method.
    let e = Exposure::new(&[1.0, 1.0, 0.0, 0.0], 3.0)
        .unwrap()
        .with_integration_time(0.5)
        .unwrap();
    assert!((e.mtvv(RunningRms::Linear) - 1.0).abs() < 1e-15);
    let ratio = e.mtvv_ratio(RunningRms::Linear).unwrap();
    assert!((ratio - 2f64.sqrt()).abs() < 1e-15, "{ratio}");
    assert!(!e.additional_methods().mtvv);
    // one more zero sample: √(5/2) = 1.58 > 1.5, the method is called for
    let e = Exposure::new(&[1.0, 1.0, 0.0, 0.0, 0.0], 3.0)
        .unwrap()
        .with_integration_time(0.5)
        .unwrap();
    assert!((e.mtvv_ratio(RunningRms::Linear).unwrap() - 2.5f64.sqrt()).abs() < 1e-15);
    assert!(e.additional_methods().mtvv);
}

#[test]
fn the_exponential_running_rms_has_no_bias_at_fractional_tau_fs() {
    // constant 1 from rest: 1 - e^{-t0/τ} at t0 = (k+1)/fs, exactly eq. (3)
    // for the held samples, whole or fractional τ fs
    for (fs, tau) in [
        (2.52_f64, 1.0_f64),
        (3.0, 0.5),
        (400.4, 1.0),
        (1000.0, 0.125),
    ] {
        let n = (8.0 * tau * fs).ceil() as usize;
        let e = Exposure::new(&vec![1.0; n], fs)
            .unwrap()
            .with_integration_time(tau)
            .unwrap();
        for (k, r) in e.running_rms(RunningRms::Exponential).iter().enumerate() {
            let t0 = (k + 1) as f64 / fs;
            let exact = (1.0 - (-t0 / tau).exp()).sqrt();
            assert!(
                (r - exact).abs() < 1e-14,
                "fs {fs}, tau {tau}, k {k}: {r} vs {exact}"
            );
        }
    }
    // a long τ: 1 - α from expm1, not 1 - e^{-x} (which loses ~1e-10 here)
    let fs = 1e6;
    let e = Exposure::new(&[1.0; 10], fs)
        .unwrap()
        .with_integration_time(1.0)
        .unwrap();
    let r = e.running_rms(RunningRms::Exponential)[0];
    let exact = (-(-1e-6_f64).exp_m1()).sqrt();
    assert!((r / exact - 1.0).abs() < 1e-15, "{r} vs {exact}");
}

/// The reason of an `Error::Unsupported`, or a panic naming what came instead.
fn unsupported<T: std::fmt::Debug>(r: Result<T, Error>) -> String {
    match r {
        Err(Error::Unsupported { reason }) => reason,
        other => panic!("expected Error::Unsupported, got {other:?}"),
    }
}

#[test]
fn exposures_of_tiny_and_huge_records_are_exact() {
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    // [1e-90; 2] at 100 Hz: VDV = 1e-90 (2/100)^¼ = 3.76e-91 (was 0: the
    // fourth powers underflowed); [1e-170; 2]: a_w = 1e-170 (was 0, and no
    // crest factor); [1e160; 2]: representable values (was refused)
    for a in [1e-90, 1e-170, 1e160, 1e-300, 1e300] {
        let e = Exposure::new(&[a, -a], 100.0).unwrap();
        assert!(rel(e.rms(), a) < 1e-15, "{a}: rms {}", e.rms());
        assert!(
            rel(e.vdv(), a * 0.02_f64.powf(0.25)) < 1e-15,
            "{a}: vdv {}",
            e.vdv()
        );
        assert!(
            rel(e.msdv(), a * 0.02_f64.sqrt()) < 1e-15,
            "{a}: msdv {}",
            e.msdv()
        );
        assert!(rel(e.crest_factor().unwrap(), 1.0) < 1e-15);
        // τ = 1 s at 100 Hz: the whole 0.02 s record over 1 s
        assert!(rel(e.mtvv(RunningRms::Linear), a * 0.02_f64.sqrt()) < 1e-15);
        assert!(rel(e.vdv_ratio().unwrap(), 1.0) < 1e-15);
    }
    assert!(
        (Exposure::new(&[1e-90; 2], 100.0).unwrap().vdv() - 3.760_603_093_086_394e-91).abs()
            < 1e-105
    );
    // a subnormal record: the values as exact as the subnormal grid allows
    let e = Exposure::new(&[1e-320; 4], 100.0).unwrap();
    assert_eq!(e.rms().to_bits(), 1e-320_f64.to_bits());
    assert!(rel(e.vdv(), 1e-320 * 0.04_f64.powf(0.25)) < 2e-3);
    // every value of a scaled record is the scaled value of the record
    let x = test_record(3000);
    let base = Exposure::new(&x, 400.4).unwrap();
    for s in [1e-250, 1e-200, 1e200, 1e250] {
        let y: Vec<f64> = x.iter().map(|v| v * s).collect();
        let e = Exposure::new(&y, 400.4).unwrap();
        for (what, ours, exact) in [
            ("rms", e.rms(), base.rms() * s),
            ("vdv", e.vdv(), base.vdv() * s),
            ("msdv", e.msdv(), base.msdv() * s),
            ("peak", e.peak(), base.peak() * s),
            (
                "mtvv",
                e.mtvv(RunningRms::Linear),
                base.mtvv(RunningRms::Linear) * s,
            ),
            (
                "mtvv exp",
                e.mtvv(RunningRms::Exponential),
                base.mtvv(RunningRms::Exponential) * s,
            ),
            (
                "crest",
                e.crest_factor().unwrap(),
                base.crest_factor().unwrap(),
            ),
            (
                "vdv ratio",
                e.vdv_ratio().unwrap(),
                base.vdv_ratio().unwrap(),
            ),
            (
                "mtvv ratio",
                e.mtvv_ratio(RunningRms::Linear).unwrap(),
                base.mtvv_ratio(RunningRms::Linear).unwrap(),
            ),
        ] {
            assert!(
                ours.is_finite() && rel(ours, exact) < 1e-13,
                "{s:e} {what}: {ours:e} vs {exact:e}"
            );
        }
        assert_eq!(e.additional_methods(), base.additional_methods());
    }
}

#[test]
fn exposures_that_f64_cannot_hold_are_refused_by_name() {
    // VDV = 1e300 (2e300)^¼ overflows
    let reason = unsupported(Exposure::new(&[1e300; 2], 1e-300));
    assert!(reason.contains("VDV of the record overflows"), "{reason}");
    // VDV = 1.2e305 is representable, MSDV = 1e300 (2e20)^½ is not
    let reason = unsupported(Exposure::new(&[1e300; 2], 1e-20));
    assert!(reason.contains("MSDV of the record overflows"), "{reason}");
    // VDV = 1e-300 (2e-300)^¼ = 1.2e-375 rounds to zero
    let reason = unsupported(Exposure::new(&[1e-300; 2], 1e300));
    assert!(reason.contains("VDV of the record underflows"), "{reason}");
    // the running r.m.s. over a window of 1e300 samples of 1e-200 m/s²
    let e = Exposure::new(&[1e-200; 2], 1e10).unwrap();
    let reason = unsupported(e.with_integration_time(1e290));
    assert!(
        reason.contains("running r.m.s. of the record underflows"),
        "{reason}"
    );
}

#[test]
fn weightings_filter_records_up_to_f64_max() {
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(f64::MIN_POSITIVE);
    let fs = 1000.0;
    // [MAX, -MAX, MAX] gave Ok([NaN, NaN, NaN]), [1e308, 1e308] Ok([3.9e290, -inf]):
    // the five-tap correction and the end continuation overflowed. The
    // filter is linear: the output is that of the record scaled by 2^-600
    // (filtered without any scaling), scaled back.
    for x in [
        vec![f64::MAX, -f64::MAX, f64::MAX],
        vec![1e308, 1e308],
        vec![1e308; 50],
        vec![-f64::MAX, 0.0, 3.0, f64::MAX, 1e-300],
    ] {
        for w in [Weighting::Wk, Weighting::Wd, Weighting::Wb] {
            let y = w.filter(&x, fs).unwrap();
            let small: Vec<f64> = x.iter().map(|v| v * 2f64.powi(-600)).collect();
            let reference: Vec<f64> = w
                .filter(&small, fs)
                .unwrap()
                .iter()
                .map(|v| v * 2f64.powi(600))
                .collect();
            assert!(y.iter().all(|v| v.is_finite()), "{w:?} {x:?}: {y:?}");
            for (a, b) in y.iter().zip(&reference) {
                assert!(rel(*a, *b) < 1e-15, "{w:?} {x:?}: {a:e} vs {b:e}");
            }
        }
    }
    // a 6.17 Hz sine (where |Wk| = 1.0545 is largest) of amplitude 0.9 MAX:
    // its weighted amplitude 0.949 MAX is representable and comes out
    let f = 6.17;
    let sine = |amplitude: f64| -> Vec<f64> {
        (0..20_000)
            .map(|k| amplitude * (2.0 * PI * f * k as f64 / fs).sin())
            .collect()
    };
    let y = Weighting::Wk.filter(&sine(0.9 * f64::MAX), fs).unwrap();
    let peak = y[10_000..].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let exact = 0.9 * Weighting::Wk.response(f).norm();
    assert!((peak / f64::MAX / exact - 1.0).abs() < 1e-4, "{peak:e}");
    // at 0.99 MAX the weighted sine (1.044 MAX) is not: a typed error
    match Weighting::Wk.filter(&sine(0.99 * f64::MAX), fs) {
        Err(Error::Unsupported { reason }) => {
            assert!(
                reason.contains("weighted signal overflows f64 at sample"),
                "{reason}"
            );
        }
        other => panic!("expected Error::Unsupported, got {other:?}"),
    }
    // tiny records, subnormals included: the scaled output of the unit record
    let unit = sine(1.0);
    let base = Weighting::Wk.filter(&unit, fs).unwrap();
    for s in [1e-200, 1e-300, 2f64.powi(-1040)] {
        let x: Vec<f64> = unit.iter().map(|v| v * s).collect();
        let y = Weighting::Wk.filter(&x, fs).unwrap();
        let scale = base.iter().fold(0.0_f64, |m, v| m.max(v.abs())) * s;
        let worst = y
            .iter()
            .zip(&base)
            .map(|(a, b)| (a - b * s).abs() / scale)
            .fold(0.0, f64::max);
        // 2^-1040 leaves the record 34 bits of the subnormal grid
        let tol = if s < f64::MIN_POSITIVE { 1e-9 } else { 1e-14 };
        assert!(worst < tol, "{s:e}: {worst:e}");
    }
}

#[test]
fn guidance_values_beyond_f64_are_refused_by_name() {
    use lumped_model::comfort::{AxisFactors, DailyExposure};
    let seated = AxisFactors::HEALTH_SEATED;
    // 1.4 * 1.5e308 overflowed: Ok(inf) and, for the VDV, Ok(NaN)
    let reason = unsupported(seated.vector_sum([1.5e308, 1.5e308, 0.0]));
    assert!(reason.contains("the vector sum overflows f64"), "{reason}");
    let reason = unsupported(seated.vector_sum_vdv([1.5e308; 3]));
    assert!(
        reason.contains("the VDV vector sum overflows f64"),
        "{reason}"
    );
    // representable sums near the top and the bottom of the range
    let a = AxisFactors::COMFORT_SEAT
        .vector_sum([1e308, 1e308, 0.0])
        .unwrap();
    assert!((a / (2f64.sqrt() * 1e308) - 1.0).abs() < 1e-15, "{a:e}");
    let tiny = AxisFactors {
        x: 1e-200,
        y: 1e-200,
        z: 1e-200,
    };
    let v = tiny.vector_sum_vdv([1e-100, 1e-100, 0.0]).unwrap();
    assert!(
        (v / (2f64.powf(0.25) * 1e-300) - 1.0).abs() < 1e-15,
        "{v:e}"
    );
    let reason = unsupported(tiny.vector_sum([1e-200, 0.0, 0.0]));
    assert!(reason.contains("the vector sum underflows f64"), "{reason}");
    // A(8) = a_w (T / 8 h)^½
    let reason = unsupported(DailyExposure::a8(1.5e308, 24.0));
    assert!(reason.contains("the A(8) overflows f64"), "{reason}");
    let reason = unsupported(DailyExposure::a8(1e-320, 1e-10));
    assert!(reason.contains("the A(8) underflows f64"), "{reason}");
    assert!((DailyExposure::a8(1e300, 2.0).unwrap() / 0.5e300 - 1.0).abs() < 1e-15);
}

#[test]
fn weighting_responses_are_finite_at_every_finite_frequency() {
    // s² overflowed beyond 1e154 rad/s: (inf + ...) / (inf + ...) = NaN
    for w in Weighting::ALL {
        for k in -300..=300 {
            let f = 10f64.powi(k);
            let h = w.response(f);
            assert!(
                h.re.is_finite() && h.im.is_finite(),
                "{w:?} at {f:e} Hz: {h}"
            );
        }
    }
    // Wj far above its band: Hh, Hs -> 1, Hl -> -ω2²/ω², |W| = (f2/f)²
    let h = Weighting::Wj.response(1e155).norm();
    assert!((h / 1e-306 - 1.0).abs() < 1e-12, "{h:e}");
    // Wk: Ht -> ω4² / (ω3 s) too, |W| = (f2/f)² f4² / (f3 f) = 1.25e5 / f³
    let h = Weighting::Wk.response(1e100).norm();
    assert!((h / 1.25e-295 - 1.0).abs() < 1e-12, "{h:e}");
    // the two forms of a factor meet at |s| = 1e50 rad/s
    let f = 1e50 / (2.0 * PI);
    for w in Weighting::ALL {
        let (below, above) = (w.response(f * (1.0 - 1e-15)), w.response(f * (1.0 + 1e-15)));
        assert!(
            (below - above).norm() <= 1e-14 * below.norm(),
            "{w:?}: {below} {above}"
        );
    }
}

/// Verdicts in words, and the health guidance from both readings of
/// ISO 2631-1 Annex B: the more severe decides, and which one is said.
#[test]
fn verdicts_read_as_words_and_combine_both_health_readings() {
    use lumped_model::comfort::{
        ComfortReaction, DailyExposure, EuLevel, HealthGuidance, HealthZone,
    };
    let words: Vec<String> = ComfortReaction::ALL.iter().map(|r| r.to_string()).collect();
    assert_eq!(
        words,
        [
            "not uncomfortable",
            "a little uncomfortable",
            "fairly uncomfortable",
            "uncomfortable",
            "very uncomfortable",
            "extremely uncomfortable"
        ]
    );
    assert_eq!(
        EuLevel::AboveLimit.to_string(),
        "above the daily exposure limit value"
    );
    // a short shocky day: r.m.s. 0.8 m/s² for 1 h is below the zone
    // (0.43 (8)^½ = 1.22 m/s² starts it) but a VDV of 20 is above its zone
    let g = HealthGuidance::new(0.8, 1.0, 20.0).expect("valid");
    assert_eq!(
        (g.by_rms(), g.by_vdv(), g.zone()),
        (
            HealthZone::BelowCaution,
            HealthZone::AboveCaution,
            HealthZone::AboveCaution
        )
    );
    assert_eq!(g.decided_by(), "VDV");
    // and the other way round: a long steady day decided by the r.m.s.
    let g = HealthGuidance::new(0.7, 8.0, 8.0).expect("valid");
    assert_eq!((g.zone(), g.decided_by()), (HealthZone::Caution, "r.m.s."));
    assert!(
        g.to_string()
            .starts_with("in the health guidance caution zone (by the r.m.s.; by the VDV: below")
    );
    // eVDV = 1.4 a_w T^1/4: 1 m/s² for 16 s gives 2.8 m/s^1.75
    let e = DailyExposure::estimated_vdv(1.0, 16.0).expect("valid");
    assert!((e - 2.8).abs() < 1e-15);
    assert!(matches!(
        DailyExposure::estimated_vdv(-1.0, 16.0),
        Err(lumped_model::Error::InvalidArgument { name: "a_w", .. })
    ));
    assert!(matches!(
        DailyExposure::daily_vdv(1.0, 0.0, 10.0),
        Err(lumped_model::Error::InvalidArgument {
            name: "record_seconds",
            ..
        })
    ));
    assert!(matches!(
        DailyExposure::estimated_vdv(f64::MAX, 1e300),
        Err(lumped_model::Error::Unsupported { .. })
    ));
    // repeating a record 16 times doubles its VDV
    let d = DailyExposure::daily_vdv(3.0, 60.0, 960.0).expect("valid");
    assert!((d - 6.0).abs() < 1e-14);
}
