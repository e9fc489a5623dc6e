//! Step metrics: the single-DoF analytic oracle on simulated steps, records
//! with known metrics, disturbance rejection, and errors.

use std::f64::consts::PI;

use approx::assert_relative_eq;
use lumped_model::metrics::{StepInfo, StepInfoSettings};
use lumped_model::simulate::{self, StepSettings};
use lumped_model::{Error, SecondOrderModel, StateSpace};
use nalgebra::DMatrix;

mod common;
use common::single_dof;

/// Step in the force of m x'' + c x' + k x = f, scaled so that the static deflection equals the step.
fn oscillator_step(
    wn: f64,
    zeta: f64,
    amplitude: f64,
    duration: f64,
    h: f64,
) -> (Vec<f64>, Vec<f64>) {
    let m = 1.0;
    let (c, k) = (2.0 * zeta * wn * m, wn * wn * m);
    let sys = single_dof(m, c, k)
        .with_force_inputs(["f"], DMatrix::from_element(1, 1, k))
        .unwrap();
    let r = simulate::step(
        &sys.physical().unwrap(),
        &StepSettings::new(0, duration)
            .with_amplitude(amplitude)
            .with_time_step(h),
    )
    .unwrap();
    (r.time().as_slice().to_vec(), r.output_at(0).unwrap())
}

#[test]
fn single_dof_step_overshoot_matches_the_analytic_value() {
    for (wn, zeta) in [(10.0, 0.1), (2.0 * PI, 0.3), (50.0, 0.6)] {
        let amplitude = 0.05;
        let h = 1e-4;
        let (t, y) = oscillator_step(wn, zeta, amplitude, 12.0 / (zeta * wn), h);
        // the static deflection is known exactly: use it as the final value
        let info = StepInfo::new(
            &t,
            &y,
            &StepInfoSettings::new(amplitude).with_final_value(amplitude),
        )
        .unwrap();
        let from_last = StepInfo::new(&t, &y, &StepInfoSettings::new(amplitude)).unwrap();
        let root = (1.0 - zeta * zeta).sqrt();
        let overshoot = 100.0 * (-zeta * PI / root).exp();
        assert_relative_eq!(info.overshoot_percent(), overshoot, max_relative = 1e-5);
        let wd = wn * root;
        assert!(
            (info.peak_time() - PI / wd).abs() <= h,
            "peak at {} vs {}",
            info.peak_time(),
            PI / wd
        );
        assert_relative_eq!(
            info.peak(),
            amplitude * (1.0 + overshoot / 100.0),
            max_relative = 1e-6
        );
        // after 12 time constants the last sample is within exp(-12) of it
        assert_relative_eq!(from_last.final_value(), amplitude, max_relative = 1e-5);
        assert_relative_eq!(
            from_last.overshoot_percent(),
            overshoot,
            max_relative = 1e-4
        );
        assert_relative_eq!(info.undershoot_percent(), 0.0, epsilon = 1e-9);
        // settling inside the 2 % band happens before the envelope bound
        // exp(-zeta wn t) / sqrt(1 - zeta^2) = 0.02, and after the first peak
        let bound = -(0.02 * root).ln() / (zeta * wn);
        let settling = info.settling_time().unwrap();
        assert!(
            settling <= bound + h && settling > PI / wd,
            "settling {settling} vs bound {bound}"
        );
        // rise time: between the analytic crossings of 10 % and 90 % within two steps
        let rise = info.rise_time().unwrap();
        let crossing = |level: f64| {
            let f = |t: f64| {
                1.0 - (-zeta * wn * t).exp() * ((wd * t).cos() + zeta / root * (wd * t).sin())
                    - level
            };
            let (mut lo, mut hi) = (0.0, PI / wd);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if f(mid) < 0.0 { lo = mid } else { hi = mid }
            }
            lo
        };
        assert!(
            (rise - (crossing(0.9) - crossing(0.1))).abs() < 1e-6,
            "rise {rise}"
        );
    }
}

#[test]
fn first_order_rise_time_is_ln9_tau() {
    let tau = 0.2;
    let sys = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0 / tau),
        DMatrix::from_element(1, 1, 1.0 / tau),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    let r = simulate::step(
        &sys,
        &StepSettings::new(0, 3.0)
            .with_amplitude(-2.0)
            .with_time_step(1e-4),
    )
    .unwrap();
    let info = StepInfo::from_response(&r, 0, &StepInfoSettings::new(-2.0).with_final_value(-2.0))
        .unwrap();
    // linear interpolation of an exponential between samples 1e-4 apart
    assert_relative_eq!(
        info.rise_time().unwrap(),
        9.0_f64.ln() * tau,
        max_relative = 1e-6
    );
    // 2 % settling of a first-order lag: -ln(0.02) tau
    assert!((info.settling_time().unwrap() - (-(0.02_f64).ln() * tau)).abs() < 2e-4);
    assert_relative_eq!(info.overshoot_percent(), 0.0, epsilon = 0.0);
    assert_relative_eq!(info.peak(), r.outputs()[(0, r.len() - 1)], epsilon = 0.0);
}

#[test]
fn a_record_with_known_metrics() {
    let t = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6];
    let y = [0.0, -0.2, 0.6, 1.3, 0.9, 1.05, 1.0];
    let info = StepInfo::new(&t, &y, &StepInfoSettings::new(2.0).with_band(0.05)).unwrap();
    assert_relative_eq!(info.final_value(), 1.0, epsilon = 0.0);
    // relative to the stated amplitude 2, not the final value 1
    assert_relative_eq!(info.overshoot_percent(), 15.0, epsilon = 1e-12);
    assert_relative_eq!(info.undershoot_percent(), 10.0, epsilon = 1e-12);
    assert_relative_eq!(info.peak(), 1.3, epsilon = 0.0);
    assert_relative_eq!(info.peak_time(), 0.3, epsilon = 0.0);
    // band 0.05 * 2 = 0.1: last outside at 0.4 (0.9 is at the edge, not outside), so from 0.4
    assert_eq!(info.settling_time(), Some(0.4));
    // 10 % (0.1) crossed between 0.1 and 0.2 at 0.1375; 90 % (0.9) between 0.2 and 0.3 at 0.24286
    let expected = (0.2 + 0.1 * 0.3 / 0.7) - (0.1 + 0.1 * 0.3 / 0.8);
    assert_relative_eq!(info.rise_time().unwrap(), expected, epsilon = 1e-12);
}

#[test]
fn disturbance_rejection_is_measured_against_the_step() {
    // travel after a 0.1 m floor step: returns to zero, largest excursion 0.0045
    let t: Vec<f64> = (0..6).map(|k| k as f64 * 0.5).collect();
    let y = [0.0, -0.0045, 0.003, -0.001, 0.0005, 0.0];
    let settings = StepInfoSettings::new(0.1).with_final_value(0.0);
    let info = StepInfo::new(&t, &y, &settings).unwrap();
    assert_relative_eq!(info.overshoot_percent(), 4.5, epsilon = 1e-12);
    assert_relative_eq!(info.undershoot_percent(), 0.0, epsilon = 0.0);
    assert_eq!(info.rise_time(), None);
    assert_relative_eq!(info.peak(), -0.0045, epsilon = 0.0);
    // 2 % of 0.1 = 0.002: last outside at t = 1.0
    assert_eq!(info.settling_time(), Some(1.5));
    // a tighter band never settles inside this record until its last sample
    let tight = StepInfo::new(&t, &y, &settings.with_band(0.001)).unwrap();
    assert_eq!(tight.settling_time(), Some(2.5));
    // and one that ends outside the band does not settle at all
    let y2 = [0.0, -0.0045, 0.003, -0.001, 0.0005, 0.004];
    assert_eq!(
        StepInfo::new(&t, &y2, &settings).unwrap().settling_time(),
        None
    );
}

#[test]
fn a_response_inside_the_band_throughout_settles_at_once() {
    let info = StepInfo::new(
        &[0.0, 1.0, 2.0],
        &[1.0, 1.001, 1.0],
        &StepInfoSettings::new(1.0),
    )
    .unwrap();
    assert_eq!(info.settling_time(), Some(0.0));
    assert_eq!(info.rise_time(), None); // no net motion
}

#[test]
fn metrics_reject_bad_input() {
    let s = StepInfoSettings::new(1.0);
    let bad = |t: &[f64], y: &[f64], s: &StepInfoSettings| StepInfo::new(t, y, s).unwrap_err();
    assert!(matches!(
        bad(&[], &[], &s),
        Error::InvalidArgument { name: "signal", .. }
    ));
    assert!(matches!(
        bad(&[0.0, 1.0], &[0.0], &s),
        Error::InvalidArgument { name: "time", .. }
    ));
    assert_eq!(
        bad(&[0.0, 1.0], &[0.0, f64::NAN], &s),
        Error::NonFinite {
            what: "signal",
            row: 1,
            col: 0
        }
    );
    assert_eq!(
        bad(&[f64::INFINITY, 1.0], &[0.0, 0.0], &s),
        Error::NonFinite {
            what: "time",
            row: 0,
            col: 0
        }
    );
    assert!(matches!(
        bad(&[0.0, 0.0], &[0.0, 1.0], &s),
        Error::InvalidArgument { name: "time", .. }
    ));
    assert!(matches!(
        bad(&[0.0, 1.0], &[0.0, 1.0], &StepInfoSettings::new(0.0)),
        Error::InvalidArgument {
            name: "amplitude",
            ..
        }
    ));
    assert!(matches!(
        bad(&[0.0, 1.0], &[0.0, 1.0], &StepInfoSettings::new(f64::NAN)),
        Error::InvalidArgument {
            name: "amplitude",
            ..
        }
    ));
    for band in [0.0, -0.1, 1.0, f64::NAN] {
        assert!(matches!(
            bad(&[0.0, 1.0], &[0.0, 1.0], &s.with_band(band)),
            Error::InvalidArgument { name: "band", .. }
        ));
    }
    assert!(matches!(
        bad(&[0.0, 1.0], &[0.0, 1.0], &s.with_final_value(f64::NAN)),
        Error::InvalidArgument {
            name: "final_value",
            ..
        }
    ));
    assert!(matches!(
        bad(&[0.0, 1.0], &[0.0, 1.0], &s.with_rise_limits(0.9, 0.1)),
        Error::InvalidArgument { name: "rise", .. }
    ));
    let sys = StateSpace::new_discrete(
        DMatrix::from_element(1, 1, 0.5),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
        0.1,
    )
    .unwrap();
    let r = simulate::step(&sys, &StepSettings::new(0, 1.0)).unwrap();
    assert!(matches!(
        StepInfo::from_response(&r, 1, &s).unwrap_err(),
        Error::InvalidArgument { name: "output", .. }
    ));
}

/// The metrics written out from their definitions, one pass each: the
/// oracle for the fused passes of [`StepInfo`].
struct Reference {
    peak: f64,
    peak_time: f64,
    overshoot_percent: f64,
    undershoot_percent: f64,
    settling_time: Option<f64>,
    rise_time: Option<f64>,
}

fn reference(t: &[f64], y: &[f64], amplitude: f64, band: f64, yf: Option<f64>) -> Reference {
    let scale = amplitude.abs();
    let band = band * scale;
    let y0 = y[0];
    let yf = yf.unwrap_or(y[y.len() - 1]);
    let mut k_peak = 0;
    let mut peak = 0.0_f64;
    for (k, &v) in y.iter().enumerate() {
        if v.abs() > peak.abs() {
            (k_peak, peak) = (k, v);
        }
    }
    let moves = (yf - y0).abs() > band;
    let d = (yf - y0).signum();
    let largest = |f: &dyn Fn(f64) -> f64| y.iter().map(|&v| f(v)).fold(0.0_f64, f64::max);
    let (over, under) = if moves {
        (largest(&|v| d * (v - yf)), largest(&|v| -d * (v - y0)))
    } else {
        (largest(&|v| (v - yf).abs()), 0.0)
    };
    let settling_time = match y.iter().rposition(|&v| (v - yf).abs() > band) {
        None => Some(t[0]),
        Some(k) => t.get(k + 1).copied(),
    };
    let crossing = |level: f64| {
        let k = y.iter().position(|&v| d * (v - level) >= 0.0)?;
        if k == 0 {
            return Some(t[0]);
        }
        Some(t[k - 1] + (t[k] - t[k - 1]) * (level - y[k - 1]) / (y[k] - y[k - 1]))
    };
    let rise_time = if moves {
        crossing(y0 + 0.1 * (yf - y0))
            .zip(crossing(y0 + 0.9 * (yf - y0)))
            .map(|(low, high)| high - low)
    } else {
        None
    };
    Reference {
        peak,
        peak_time: t[k_peak],
        overshoot_percent: 100.0 * over / scale,
        undershoot_percent: 100.0 * under / scale,
        settling_time,
        rise_time,
    }
}

proptest::proptest! {
    #![proptest_config(proptest::test_runner::Config {
        cases: 64,
        rng_seed: proptest::test_runner::RngSeed::Fixed(7),
        ..proptest::test_runner::Config::default()
    })]

    /// Records on a coarse grid of levels, so that ties in magnitude,
    /// samples exactly on the band edge and on the rise levels all occur.
    #[test]
    fn fused_passes_equal_the_definitions(
        levels in proptest::collection::vec(-12_i32..=12, 1..120),
        steps in proptest::collection::vec(1_u32..4, 120),
        amplitude in proptest::sample::select(vec![1.0, -1.0, 0.5, -2.0]),
        band in proptest::sample::select(vec![0.02, 0.1, 0.25, 0.5]),
        final_value in proptest::option::of(-12_i32..=12),
    ) {
        let y: Vec<f64> = levels.iter().map(|&l| 0.1 * f64::from(l)).collect();
        let t: Vec<f64> = steps
            .iter()
            .take(y.len())
            .scan(0.0, |t, &s| {
                let now = *t;
                *t += 0.05 * f64::from(s);
                Some(now)
            })
            .collect();
        let yf = final_value.map(|l| 0.1 * f64::from(l));
        let mut settings = StepInfoSettings::new(amplitude).with_band(band);
        if let Some(yf) = yf {
            settings = settings.with_final_value(yf);
        }
        let info = StepInfo::new(&t, &y, &settings).unwrap();
        let want = reference(&t, &y, amplitude, band, yf);
        proptest::prop_assert!((info.peak() - want.peak).abs() <= 0.0);
        proptest::prop_assert!((info.peak_time() - want.peak_time).abs() <= 0.0);
        proptest::prop_assert!((info.overshoot_percent() - want.overshoot_percent).abs() <= 0.0);
        proptest::prop_assert!((info.undershoot_percent() - want.undershoot_percent).abs() <= 0.0);
        proptest::prop_assert_eq!(info.settling_time(), want.settling_time);
        proptest::prop_assert_eq!(info.rise_time(), want.rise_time);
    }
}

#[test]
fn each_output_of_a_response_is_read_in_place() {
    // three outputs of a damped oscillator (position, velocity, a mix):
    // the strided rows give what the copied rows give
    let sys = single_dof(1.0, 0.8, 40.0)
        .with_force_inputs(["f"], DMatrix::from_element(1, 1, 40.0))
        .unwrap()
        .physical()
        .unwrap();
    let mixed = StateSpace::new(
        sys.a.clone(),
        sys.b.clone(),
        DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 0.5, -0.2]),
        DMatrix::zeros(3, 1),
    )
    .unwrap();
    let r = simulate::step(
        &mixed,
        &StepSettings::new(0, 4.0)
            .with_amplitude(0.2)
            .with_time_step(1e-3),
    )
    .unwrap();
    let settings = StepInfoSettings::new(0.2);
    for output in 0..3 {
        let copied = StepInfo::new(
            r.time().as_slice(),
            &r.output_at(output).unwrap(),
            &settings,
        )
        .unwrap();
        assert_eq!(
            StepInfo::from_response(&r, output, &settings).unwrap(),
            copied
        );
    }
    // the position output really overshoots: the comparison is not vacuous
    let position = StepInfo::from_response(&r, 0, &settings).unwrap();
    assert!(position.overshoot_percent() > 10.0);
    assert!(position.rise_time().is_some());
    assert!(matches!(
        StepInfo::from_response(&r, 3, &settings).unwrap_err(),
        Error::InvalidArgument { name: "output", .. }
    ));
}

#[test]
fn a_diverging_response_is_reported_as_non_finite() {
    // y[k] = 1e300 * 10^k overflows at the second sample: the simulation
    // itself refuses to return it, and a record holding infinities given
    // to the metrics directly is reported where it first is not finite
    let sys = StateSpace::new_discrete(
        DMatrix::from_element(1, 1, 10.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
        0.1,
    )
    .unwrap();
    let x0 = nalgebra::DVector::from_element(1, 1e300);
    assert!(matches!(
        simulate::lsim(&sys, &DMatrix::zeros(1, 12), Some(&x0)),
        Err(Error::Unsupported { .. })
    ));
    let t: Vec<f64> = (0..12).map(|k| 0.1 * f64::from(k)).collect();
    let y: Vec<f64> = (0..12).map(|k| 1e300 * 10f64.powi(k)).collect();
    let err = StepInfo::new(&t, &y, &StepInfoSettings::new(1.0)).unwrap_err();
    assert!(
        matches!(err, Error::NonFinite { what: "signal", .. }),
        "{err:?}"
    );
}
