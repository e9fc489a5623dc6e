//! Loop margins against python-control's `stability_margins`
//! (`fixtures/make_margins_fixtures.py`, every crossing also polished with
//! mpmath to 50 digits), closed forms, and the typed error of a MIMO system.

// Infinite margins, the ends 0 and pi / ts of the range and |1 + d| of a
// static gain are exact values, compared exactly.
#![allow(clippy::float_cmp)]

use lumped_model::{Error, StateSpace};
use nalgebra::DMatrix;
use serde_json::Value;

mod common;
use common::{fixture, matrix};

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn rel(x: f64, y: f64) -> f64 {
    if x == y {
        0.0
    } else {
        (x - y).abs() / y.abs().max(f64::MIN_POSITIVE)
    }
}

fn system(case: &Value) -> StateSpace {
    let m = |k: &str| matrix(&case[k]);
    let (a, b, c, d) = (m("a"), m("b"), m("c"), m("d"));
    match case["ts"].as_f64() {
        Some(ts) => StateSpace::new_discrete(a, b, c, d, ts).unwrap(),
        None => StateSpace::new(a, b, c, d).unwrap(),
    }
}

/// A discrete frequency above the Nyquist frequency, as its image below it.
fn fold(w: f64, ts: Option<f64>) -> f64 {
    match ts {
        Some(ts) if w > std::f64::consts::PI / ts => 2.0 * std::f64::consts::PI / ts - w,
        _ => w,
    }
}

/// The computed value nearest to `want`, with its index.
fn nearest(got: &[f64], want: f64) -> (usize, f64) {
    got.iter()
        .enumerate()
        .map(|(i, &g)| (i, g))
        .min_by(|a, b| rel(a.1, want).total_cmp(&rel(b.1, want)))
        .unwrap_or_else(|| panic!("no crossing near {want} in {got:?}"))
}

#[test]
fn matches_python_control() {
    let fx = fixture("margins.json");
    for case in fx["cases"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let sys = system(case);
        let m = sys.stability_margins().unwrap();
        // python-control's polynomial roots, or its FRD fallback (the seat:
        // 6.6e-8; random loop 11: 5e-9 in a gain crossing, 1.7e-8 in its phase
        // margin, where mpmath agrees with the computed values to 1e-14)
        let frd = case["method"] == "frd";
        let pc_tol = if name.contains("crew seat") {
            1e-6
        } else if frd {
            1e-7
        } else {
            1e-8
        };
        let (mut worst_mp, mut worst_pc) = (0.0_f64, 0.0_f64);

        // phase crossings; python-control also returns spurious ones far out
        // where |L| ~ 1e-30 (gain margin 1e29), which are not crossings
        let (w_pc, gm_pc) = (floats(&case["w_180"]), floats(&case["gm"]));
        let (w_mp, gm_mp) = (floats(&case["w_180_mp"]), floats(&case["gm_mp"]));
        let mut matched = Vec::new();
        for i in 0..w_mp.len() {
            if gm_mp[i] > 1e10 {
                continue;
            }
            let (j, w) = nearest(m.phase_crossings(), w_mp[i]);
            matched.push(j);
            let gm = m.gain_margins()[j];
            worst_mp = worst_mp.max(rel(w, w_mp[i])).max(rel(gm, gm_mp[i]));
            worst_pc = worst_pc.max(rel(w, w_pc[i])).max(rel(gm, gm_pc[i]));
        }
        // any further crossing of a discrete loop is at an end of the range:
        // python-control leaves out z = -1, and its FRD fallback starts above
        // w = 0 (random loop 11: L(1) = -1.447)
        let mut extra = Vec::new();
        for (j, &w) in m.phase_crossings().iter().enumerate() {
            if !matched.contains(&j) {
                let ts = sys
                    .ts
                    .unwrap_or_else(|| panic!("{name}: extra crossing {w}"));
                assert!(w == 0.0 || w == std::f64::consts::PI / ts, "{name}: {w}");
                extra.push(w);
            }
        }

        let (w_pc, pm_pc) = (floats(&case["wc"]), floats(&case["pm"]));
        let (w_mp, pm_mp) = (floats(&case["wc_mp"]), floats(&case["pm_mp"]));
        assert_eq!(m.gain_crossings().len(), w_mp.len(), "{name}");
        for i in 0..w_mp.len() {
            let (w, pm) = (m.gain_crossings()[i], m.phase_margins()[i]);
            // a phase margin is compared relative to 180 degrees (one of them is 0)
            worst_mp = worst_mp
                .max(rel(w, w_mp[i]))
                .max((pm - pm_mp[i]).abs() / 180.0);
            worst_pc = worst_pc
                .max(rel(w, w_pc[i]))
                .max((pm - pm_pc[i]).abs() / 180.0);
        }

        // the summary as python-control picks it: the gain margin closest to
        // one in ratio; a crossing at an end that it does not see may be closer
        let gm_min = case["gm_min"].as_f64().unwrap_or(f64::INFINITY);
        let pm_min = case["pm_min"].as_f64().unwrap_or(f64::INFINITY);
        let closest = m
            .gain_margins()
            .iter()
            .copied()
            .min_by(|a, b| a.ln().abs().total_cmp(&b.ln().abs()))
            .unwrap_or(f64::INFINITY);
        assert_eq!(m.gain_margin(), closest, "{name}");
        if let Some(w) = m.phase_crossover().filter(|w| extra.contains(w)) {
            eprintln!(
                "{name}: gain margin {} at the end w = {w} (python-control {gm_min})",
                m.gain_margin()
            );
        } else if gm_min.is_finite() {
            assert!(
                rel(m.gain_margin(), gm_min) < pc_tol,
                "{name}: gm {}",
                m.gain_margin()
            );
            let wpc = case["wpc"].as_f64().unwrap();
            assert!(rel(m.phase_crossover().unwrap(), wpc) < pc_tol, "{name}");
        } else {
            assert_eq!(m.gain_margin(), f64::INFINITY, "{name}");
            assert_eq!(m.phase_crossover(), None, "{name}");
        }
        if pm_min.is_finite() {
            assert!((m.phase_margin() - pm_min).abs() < 180.0 * pc_tol, "{name}");
            let wgc = case["wgc"].as_f64().unwrap();
            assert!(rel(m.gain_crossover().unwrap(), wgc) < pc_tol, "{name}");
        } else {
            assert_eq!(m.phase_margin(), f64::INFINITY, "{name}");
            assert_eq!(m.gain_crossover(), None, "{name}");
        }

        // python-control's stationary minima of |1 + L| (not from its FRD
        // fallback, which reports the ripple of an interpolation)
        if !frd {
            let (w_pc, sm_pc) = (floats(&case["wstab"]), floats(&case["sm"]));
            let minima: Vec<f64> = m.stability_margin_minima().iter().map(|x| x.0).collect();
            // its discrete minima come from scipy's `minimize` (value to about
            // 1e-9, place to about 1e-6), the continuous ones from polynomial roots
            let (w_tol, tol) = if sys.ts.is_some() {
                (1e-5, 1e-8)
            } else {
                (1e-6, 1e-10)
            };
            for (w, sm) in w_pc.iter().zip(&sm_pc) {
                // its discrete search runs over 0 <= w ts <= 2 pi: fold the
                // image above the Nyquist frequency back
                let w = &fold(*w, sys.ts);
                if let Some(ts) = sys.ts {
                    // a minimum at an end of the range (z = 1 or -1), which
                    // its `minimize` approaches to about 1e-3, is not an
                    // interior one; it bounds the margin, found at that end
                    let nyquist = std::f64::consts::PI / ts;
                    if *w < 1e-2 * nyquist || *w > (1.0 - 1e-2) * nyquist {
                        assert!(m.stability_margin() <= sm + 1e-8, "{name}");
                        let at = m.stability_margin_frequency();
                        assert!(at == 0.0 || at == nyquist, "{name}: {at}");
                        continue;
                    }
                }
                let (j, got) = nearest(&minima, *w);
                assert!(
                    rel(got, *w) < w_tol,
                    "{name}: minimum at {got}, python-control {w}"
                );
                let value = m.stability_margin_minima()[j].1;
                assert!(
                    (value - sm).abs() < tol * sm.max(1.0),
                    "{name}: {value} vs {sm}"
                );
            }
        }

        // the stability margin, where python-control finds an interior minimum
        if let Some(sm_mp) = case["sm_mp"].as_f64() {
            let wms_mp = fold(case["wms_mp"].as_f64().unwrap(), sys.ts);
            let (mut sm, mut wms) = (m.stability_margin(), m.stability_margin_frequency());
            if sm < sm_mp * (1.0 - 1e-12) - 1e-14 {
                // smaller at an end of the range, which python-control does
                // not search (random loop 11: |1 + L(1)| = 0.447 below its
                // interior 0.920); its minimum is then an interior one here
                let nyquist = sys.ts.map_or(f64::INFINITY, |ts| std::f64::consts::PI / ts);
                assert!(wms == 0.0 || wms == nyquist, "{name}: {sm} at {wms}");
                eprintln!(
                    "{name}: stability margin {sm} at the end w = {wms} (python-control {sm_mp})"
                );
                let minima: Vec<f64> = m.stability_margin_minima().iter().map(|x| x.0).collect();
                let (j, w) = nearest(&minima, wms_mp);
                (sm, wms) = (m.stability_margin_minima()[j].1, w);
            }
            let sm_err = (sm - sm_mp).abs() / sm_mp.max(1e-3);
            let wms_err = (wms - wms_mp).abs() / wms_mp.abs().max(1.0);
            eprintln!(
                "{name}: crossings vs mpmath {worst_mp:.1e}, vs python-control {worst_pc:.1e}; \
                 stability margin {sm_err:.1e} at {wms_err:.1e}"
            );
            assert!(sm_err < 1e-12, "{name}: stability margin {sm_err:e}");
            // a minimum is flat: its place is known to about sqrt(eps)
            assert!(wms_err < 1e-6, "{name}: its frequency {wms_err:e}");
        } else {
            eprintln!(
                "{name}: crossings vs mpmath {worst_mp:.1e}, vs python-control {worst_pc:.1e}"
            );
        }
        assert!(worst_mp < 1e-12, "{name}: {worst_mp:e} from mpmath");
        assert!(
            worst_pc < pc_tol,
            "{name}: {worst_pc:e} from python-control"
        );
    }
}

fn lag3(k: f64) -> StateSpace {
    StateSpace::new(
        DMatrix::from_row_slice(3, 3, &[-1.0, 1.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0, -1.0]),
        DMatrix::from_row_slice(3, 1, &[0.0, 0.0, 1.0]),
        DMatrix::from_row_slice(1, 3, &[k, 0.0, 0.0]),
        DMatrix::zeros(1, 1),
    )
    .unwrap()
}

#[test]
fn closed_forms() {
    // k / (s + 1)^3: phase crossing at sqrt 3 where |L| = k / 8, for any k
    for k in [0.5, 2.0, 7.9, 20.0] {
        let m = lag3(k).stability_margins().unwrap();
        assert!(rel(m.phase_crossover().unwrap(), 3f64.sqrt()) < 1e-14);
        assert!(rel(m.gain_margin(), 8.0 / k) < 1e-13, "{k}");
        if k > 1.0 {
            let wc = (k.powf(2.0 / 3.0) - 1.0).sqrt();
            assert!(rel(m.gain_crossover().unwrap(), wc) < 1e-13, "{k}");
            let pm = 180.0 - 3.0 * wc.atan().to_degrees();
            assert!((m.phase_margin() - pm).abs() < 1e-11, "{k}");
        } else {
            // below one everywhere: no gain crossing
            assert_eq!(m.gain_crossover(), None);
            assert_eq!(m.phase_margin(), f64::INFINITY);
        }
    }
    // -0.5 / (s + 1): L(0) = -0.5 is a phase crossing at w = 0, and |1 + L|
    // is smallest there (python-control reports no stability margin, as
    // |1 + L| has no interior minimum)
    let neg = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, -0.5),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    let m = neg.stability_margins().unwrap();
    assert_eq!(m.phase_crossings(), [0.0]);
    assert!(rel(m.gain_margin(), 2.0) < 1e-15);
    assert!(rel(m.stability_margin(), 0.5) < 1e-15);
    assert_eq!(m.stability_margin_frequency(), 0.0);
    assert!(m.stability_margin_minima().is_empty());
    // a static gain below one: nothing crosses, the margin is |1 + d|
    let gain = StateSpace::new(
        DMatrix::zeros(0, 0),
        DMatrix::zeros(0, 1),
        DMatrix::zeros(1, 0),
        DMatrix::from_element(1, 1, 0.25),
    )
    .unwrap();
    let m = gain.stability_margins().unwrap();
    assert!(m.phase_crossings().is_empty() && m.gain_crossings().is_empty());
    assert_eq!(m.stability_margin(), 1.25);
}

#[test]
fn discrete_nyquist_crossing() {
    // L(z) = k / z: phase -w ts, real and negative at the Nyquist frequency
    // only, |L| = k everywhere (python-control reports no phase crossing)
    let ts = 0.01;
    let k = 0.4;
    let delay = StateSpace::new_discrete(
        DMatrix::zeros(1, 1),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, k),
        DMatrix::zeros(1, 1),
        ts,
    )
    .unwrap();
    let m = delay.stability_margins().unwrap();
    let nyquist = std::f64::consts::PI / ts;
    assert_eq!(m.phase_crossings(), [nyquist]);
    assert!(rel(m.gain_margin(), 1.0 / k) < 1e-15);
    assert!(rel(m.stability_margin(), 1.0 - k) < 1e-15);
    assert_eq!(m.stability_margin_frequency(), nyquist);
    // a discrete integrator k ts / (z - 1): |L| = 1 where 2 sin(w ts / 2) = k ts,
    // phase -90 - w ts / 2 degrees there
    let k = 20.0;
    let integ = StateSpace::new_discrete(
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, k * ts),
        DMatrix::zeros(1, 1),
        ts,
    )
    .unwrap();
    let m = integ.stability_margins().unwrap();
    let wc = 2.0 * (k * ts / 2.0).asin() / ts;
    assert!(rel(m.gain_crossover().unwrap(), wc) < 1e-13);
    let pm = 90.0 - (wc * ts / 2.0).to_degrees();
    assert!((m.phase_margin() - pm).abs() < 1e-11);
    // phase -180 at Nyquist, |L(-1)| = k ts / 2
    assert_eq!(m.phase_crossings(), [nyquist]);
    assert!(rel(m.gain_margin(), 2.0 / (k * ts)) < 1e-14);
}

#[test]
fn multiple_input_or_output_is_an_error() {
    let sys = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0),
        DMatrix::from_element(1, 2, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 2),
    )
    .unwrap();
    match sys.stability_margins().unwrap_err() {
        Error::InvalidArgument { name, reason } => {
            assert_eq!(name, "sys");
            assert!(reason.contains("1 outputs and 2 inputs"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
}

fn tf2(num: f64, den: [f64; 3]) -> StateSpace {
    // num / (s^2 + den[1] s + den[2]) with den[0] = 1, companion form
    StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -den[2], -den[1]]),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
        DMatrix::from_row_slice(1, 2, &[num, 0.0]),
        DMatrix::zeros(1, 1),
    )
    .unwrap()
}

#[test]
fn degenerate_loops_as_python_control() {
    // 1 / s^2: L = -1 / w^2 real and negative everywhere; python-control
    // reports no phase crossing, a gain crossing at 1 with PM 0 (and SM 0)
    let m = tf2(1.0, [1.0, 0.0, 0.0]).stability_margins().unwrap();
    assert!(m.phase_crossings().is_empty());
    assert_eq!(m.gain_crossings().len(), 1);
    assert!(rel(m.gain_crossover().unwrap(), 1.0) < 1e-14);
    assert!(m.phase_margin().abs() < 1e-12);
    assert!(m.stability_margin() < 1e-14);
    // 1 / (s^2 + 1): an undamped pole on the axis, L real; gain crossing at
    // sqrt 2 where L = -1
    let m = tf2(1.0, [1.0, 0.0, 1.0]).stability_margins().unwrap();
    assert!(m.phase_crossings().is_empty());
    assert_eq!(m.gain_crossings().len(), 1);
    assert!(rel(m.gain_crossover().unwrap(), 2f64.sqrt()) < 1e-14);
    assert!(m.phase_margin().abs() < 1e-12);
    assert!(m.stability_margin() < 1e-14);
    // 2 / (s (s^2 + 1)): L purely imaginary, a pole on the axis at 1;
    // python-control: no phase crossing, |L| = 1 at 1.52137971 with PM -90
    let osc = StateSpace::new(
        DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0]),
        DMatrix::from_row_slice(3, 1, &[0.0, 0.0, 1.0]),
        DMatrix::from_row_slice(1, 3, &[2.0, 0.0, 0.0]),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    let m = osc.stability_margins().unwrap();
    assert!(m.phase_crossings().is_empty(), "{:?}", m.phase_crossings());
    // w (w^2 - 1) = 2 above the pole: w = 1.5213797068045676
    assert_eq!(m.gain_crossings().len(), 1, "{:?}", m.gain_crossings());
    assert!(rel(m.gain_crossover().unwrap(), 1.521_379_706_804_567_6) < 1e-14);
    assert!((m.phase_margin() + 90.0).abs() < 1e-10);
    // the all-pass (1 - s) / (1 + s): |L| = 1 everywhere, no gain crossing;
    // L(0) = 1, so no phase crossing at 0 either (python-control: none)
    let allpass = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 2.0),
        DMatrix::from_element(1, 1, -1.0),
    )
    .unwrap();
    let m = allpass.stability_margins().unwrap();
    assert!(m.gain_crossings().is_empty(), "{:?}", m.gain_crossings());
    assert!(m.phase_crossings().is_empty(), "{:?}", m.phase_crossings());
    // |1 + L| = 2 / |1 + jw| falls to |1 + D| = 0 as w -> infinity
    assert_eq!(m.stability_margin(), 0.0);
    assert_eq!(m.stability_margin_frequency(), f64::INFINITY);
}

#[test]
fn extreme_scales_do_not_fail() {
    // k / (s + 1)^3 with time scaled by 1e150 and 1e-150 (where the
    // frequency response of the unscaled system is refused as singular):
    // the crossings scale with it
    for scale in [1e150, 1e-150, 1e-300] {
        let base = lag3(2.0);
        let sys = StateSpace::new(
            &base.a * scale,
            &base.b * scale,
            base.c.clone(),
            base.d.clone(),
        )
        .unwrap();
        let m = sys.stability_margins().unwrap();
        assert!(
            rel(m.phase_crossover().unwrap(), 3f64.sqrt() * scale) < 1e-12,
            "{scale:e}"
        );
        assert!(rel(m.gain_margin(), 4.0) < 1e-12, "{scale:e}");
    }
}

#[test]
fn seat_lqg_loop_built_here_matches_the_fixture() {
    // the seat LQG loop of the fixture, built from lumped's own seat model
    // (proper realization, ZOH at 0.5 ms), dlqr, dlqe and Regulator; the loop
    // broken at the travel measurement is L = -K_reg(z) P(z)
    use lumped_model::control::{Regulator, dlqe, dlqr};
    use lumped_model::{Discretization, SecondOrderModel, series};
    let ts = 0.0005;
    let plant = common::crew_seat_model()
        .proper()
        .and_then(|p| p.discretize(ts, Discretization::Zoh))
        .unwrap();
    let iu = plant.input_index("u").unwrap();
    let bu = plant.b.columns(iu, 1).into_owned();
    let states = plant.state_names().to_vec();
    let force_only = StateSpace::new_discrete(
        plant.a.clone(),
        bu.clone(),
        plant.c.clone(),
        plant.d.columns(iu, 1).into_owned(),
        ts,
    )
    .and_then(|p| p.with_names(&states, ["u"], ["travel"]))
    .unwrap();
    let travel = &plant.c;
    let q = travel.transpose() * travel / 0.002_f64.powi(2) + DMatrix::identity(4, 4) * 1e-6;
    let lqr = dlqr(
        &plant.a,
        &bu,
        &q,
        &DMatrix::from_element(1, 1, 1.0 / 5000.0_f64.powi(2)),
    )
    .unwrap();
    let kf = dlqe(
        &plant.a,
        &bu,
        &plant.c,
        &DMatrix::from_element(1, 1, 100.0),
        &DMatrix::from_element(1, 1, 1e-10),
    )
    .unwrap();
    let reg = Regulator::new(&force_only, lqr.gain(), kf.gain())
        .build()
        .unwrap();
    let open = series(&force_only, &reg).unwrap();
    let lp =
        StateSpace::new_discrete(open.a.clone(), open.b.clone(), -&open.c, -&open.d, ts).unwrap();
    let m = lp.stability_margins().unwrap();
    let fx = fixture("margins.json");
    let case = fx["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"].as_str().unwrap().starts_with("crew seat"))
        .unwrap();
    let want = |k: &str| floats(&case[k])[0];
    let errs = [
        rel(m.phase_crossover().unwrap(), want("w_180_mp")),
        rel(m.gain_margin(), want("gm_mp")),
        rel(m.gain_crossover().unwrap(), want("wc_mp")),
        (m.phase_margin() - want("pm_mp")).abs() / 180.0,
    ];
    eprintln!(
        "seat LQG loop built here: gain margin {} at {} rad/s, phase margin {} deg at {} rad/s, \
         relative differences from the fixture {errs:?}",
        m.gain_margin(),
        m.phase_crossover().unwrap(),
        m.phase_margin(),
        m.gain_crossover().unwrap()
    );
    // two sampling codes and two Riccati solvers, under cheap control
    // (R = 4e-8), move the margins by about 1e-9 (measured: 3.5e-11 to 1.2e-9)
    assert!(errs.iter().all(|e| *e < 1e-8), "{errs:?}");
}
