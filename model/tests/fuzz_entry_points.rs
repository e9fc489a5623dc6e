//! Random systems through every runtime entry point: no panic, and no `Ok`
//! holding NaN or an infinity (docs/reliability.md).
//!
//! Systems have 0 to 5 states and 0 to 2 inputs and outputs; entries are
//! mostly moderate, with zeros, NaN, infinities, values near `f64::MAX` and
//! subnormals mixed in; one case in three has a field edited to the wrong
//! shape after construction (the fields of `StateSpace` are public). Stiff
//! systems (poles spread over up to 16 decades, real or lightly damped
//! pairs, coupled by a well-conditioned similarity) go through the
//! frequency-domain, norm, Riccati and interconnection entry points as well;
//! records and roads with extreme magnitudes through the comfort and road
//! modules. A panic is caught and reported with the input that caused it.

use std::fmt::Debug;
use std::panic::{AssertUnwindSafe, catch_unwind};

use lumped_model::comfort::{self, Exposure, RunningRms, Weighting};
use lumped_model::control;
use lumped_model::metrics::{StepInfo, StepInfoSettings};
use lumped_model::modal::{self, DampedMode, DampedModes, UndampedModes};
use lumped_model::road::{Iso8608, Profile, RoadEvent, RoadEvents, RoadInput};
use lumped_model::simulate::{self, Response, StepSettings};
use lumped_model::{
    Discretization, FeedbackSign, FrequencyResponse, OutputMap, Result, SecondOrderSystem,
    StateSpace, connect, feedback, parallel, series,
};
use nalgebra::{Complex, DMatrix, DVector};
use proptest::prelude::*;

mod common;
use common::proptest_config;

/// Whether every number a result holds is finite.
trait AllFinite {
    fn all_finite(&self) -> bool;
}

impl AllFinite for f64 {
    fn all_finite(&self) -> bool {
        self.is_finite()
    }
}

impl AllFinite for bool {
    fn all_finite(&self) -> bool {
        true
    }
}

impl AllFinite for DMatrix<f64> {
    fn all_finite(&self) -> bool {
        self.iter().all(|v| v.is_finite())
    }
}

impl AllFinite for DVector<f64> {
    fn all_finite(&self) -> bool {
        self.iter().all(|v| v.is_finite())
    }
}

impl AllFinite for Complex<f64> {
    fn all_finite(&self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
}

impl<T: AllFinite> AllFinite for Vec<T> {
    fn all_finite(&self) -> bool {
        self.iter().all(AllFinite::all_finite)
    }
}

impl AllFinite for StateSpace {
    fn all_finite(&self) -> bool {
        [&self.a, &self.b, &self.c, &self.d]
            .iter()
            .all(|m| m.all_finite())
            && self.ts.is_none_or(f64::is_finite)
    }
}

impl AllFinite for UndampedModes {
    fn all_finite(&self) -> bool {
        self.angular_frequencies().all_finite()
            && self.shapes().all_finite()
            && self.energy_shares().all_finite()
    }
}

impl AllFinite for DampedModes {
    fn all_finite(&self) -> bool {
        self.modes().iter().all(AllFinite::all_finite)
            && (0..self.len()).all(|i| {
                self.shape(i)
                    .is_some_and(|v| v.iter().all(AllFinite::all_finite))
            })
    }
}

impl AllFinite for DampedMode {
    fn all_finite(&self) -> bool {
        // A discrete pole at z = 0 (deadbeat) is documented as s = -inf:
        // natural frequency infinite, damping ratio 1, time constant 0.
        let deadbeat = self.eigenvalue() == Complex::new(0.0, 0.0);
        self.eigenvalue().all_finite()
            && (deadbeat
                || (self.continuous_eigenvalue().all_finite()
                    && self.natural_frequency().is_finite()
                    && self.damping_ratio().is_finite()
                    && self.time_constant().is_none_or(f64::is_finite)))
    }
}

impl AllFinite for control::RiccatiSolution {
    fn all_finite(&self) -> bool {
        self.x().all_finite()
            && self.gain().all_finite()
            && self.closed_loop_poles().iter().all(AllFinite::all_finite)
            && self.residual().is_finite()
    }
}

impl AllFinite for FrequencyResponse {
    fn all_finite(&self) -> bool {
        (0..self.omega().len()).all(|k| self.at(k).iter().all(AllFinite::all_finite))
    }
}

impl<A: AllFinite, B: AllFinite> AllFinite for (A, B) {
    fn all_finite(&self) -> bool {
        self.0.all_finite() && self.1.all_finite()
    }
}

impl<T: AllFinite> AllFinite for Option<T> {
    fn all_finite(&self) -> bool {
        self.as_ref().is_none_or(AllFinite::all_finite)
    }
}

impl AllFinite for Exposure {
    fn all_finite(&self) -> bool {
        let running = [RunningRms::Linear, RunningRms::Exponential];
        [
            self.rms(),
            self.vdv(),
            self.msdv(),
            self.peak(),
            self.duration(),
        ]
        .iter()
        .all(|v| v.is_finite())
            && self.crest_factor().all_finite()
            && self.vdv_ratio().all_finite()
            && running.iter().all(|&kind| {
                self.mtvv(kind).is_finite()
                    && self.mtvv_ratio(kind).all_finite()
                    && self.running_rms(kind).all_finite()
            })
    }
}

impl AllFinite for Response {
    fn all_finite(&self) -> bool {
        self.time().all_finite() && self.states().all_finite() && self.outputs().all_finite()
    }
}

impl AllFinite for StepInfo {
    fn all_finite(&self) -> bool {
        [
            self.peak(),
            self.peak_time(),
            self.overshoot_percent(),
            self.undershoot_percent(),
            self.final_value(),
            self.settling_time().unwrap_or(0.0),
            self.rise_time().unwrap_or(0.0),
        ]
        .iter()
        .all(|v| v.is_finite())
    }
}

/// Runs `f`; a panic or an `Ok` holding a non-finite number fails the case
/// with the entry point's name and the input.
fn probe<T: AllFinite>(
    name: &str,
    input: &dyn Debug,
    f: impl FnOnce() -> Result<T>,
) -> std::result::Result<(), TestCaseError> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Err(_) => Err(TestCaseError::fail(format!("{name} panicked on {input:?}"))),
        Ok(Ok(value)) if !value.all_finite() => Err(TestCaseError::fail(format!(
            "{name} returned Ok holding NaN or infinity on {input:?}"
        ))),
        Ok(_) => Ok(()),
    }
}

/// Entries: mostly moderate, sometimes zero or extreme.
fn entry() -> impl Strategy<Value = f64> {
    prop_oneof![
        12 => -10.0..10.0_f64,
        2 => Just(0.0),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(-f64::MAX),
        1 => Just(1e-300),
        1 => Just(5e-324),
        1 => -1e150..1e150_f64,
    ]
}

/// An `rows x cols` matrix of [`entry`] values; mostly finite, since one
/// NaN already decides the outcome.
fn matrix(rows: usize, cols: usize) -> impl Strategy<Value = DMatrix<f64>> {
    prop_oneof![
        3 => proptest::collection::vec(-10.0..10.0_f64, rows * cols),
        1 => proptest::collection::vec(entry(), rows * cols),
    ]
    .prop_map(move |v| DMatrix::from_vec(rows, cols, v))
}

/// A system with `n` states, `m` inputs, `p` outputs, continuous or sampled,
/// possibly with a field edited afterwards to a wrong shape or a bad `ts`.
fn system() -> impl Strategy<Value = StateSpace> {
    (0..6_usize, 0..3_usize, 0..3_usize, 0..6_usize).prop_flat_map(|(n, m, p, edit)| {
        let ts = prop_oneof![
            3 => Just(None),
            2 => (1e-4..1.0_f64).prop_map(Some),
            1 => prop_oneof![Just(0.0), Just(-1.0), Just(f64::NAN), Just(f64::INFINITY)].prop_map(Some),
        ];
        // edit 0: B gets a row too many; 1: C a column too few; 2: D the
        // wrong width; otherwise shapes agree.
        let (b_rows, c_cols, d_cols) = match edit {
            0 => (n + 1, n, m),
            1 => (n, n.saturating_sub(1), m),
            2 => (n, n, m + 1),
            _ => (n, n, m),
        };
        (matrix(n, n), matrix(b_rows, m), matrix(p, c_cols), matrix(p, d_cols), ts)
            .prop_map(move |(a, b, c, d, ts)| {
                // a valid system edited in place through its public fields,
                // as a user would
                let mut sys = StateSpace::new(
                    DMatrix::zeros(n, n),
                    DMatrix::zeros(n, m),
                    DMatrix::zeros(p, n),
                    DMatrix::zeros(p, m),
                )
                .expect("zero system of consistent shapes");
                (sys.a, sys.b, sys.c, sys.d, sys.ts) = (a, b, c, d, ts);
                sys
            })
    })
}

/// Square symmetric positive semi-definite-ish pairs for the undamped modes:
/// `G G' + shift I` for `M`, any symmetric matrix for `K`.
fn mass_stiffness() -> impl Strategy<Value = (DMatrix<f64>, DMatrix<f64>)> {
    (0..6_usize).prop_flat_map(|n| {
        (matrix(n, n), matrix(n, n), -1.0..2.0_f64).prop_map(move |(g, k, shift)| {
            let m = &g * g.transpose() + DMatrix::identity(n, n) * shift;
            let k = (&k + k.transpose()) * 0.5;
            (m, k)
        })
    })
}

proptest! {
    #![proptest_config(proptest_config(1200, 0x5eed_f022))]

    #[test]
    fn state_space_entry_points(sys in system(), k_gain in matrix(2, 5), t in matrix(5, 5)) {
        let s = &sys;
        probe("poles", s, || s.poles())?;
        probe("zeros", s, || s.zeros())?;
        probe("dc_gain", s, || s.dc_gain())?;
        probe("discretize(Zoh)", s, || s.discretize(0.01, Discretization::Zoh))?;
        probe("discretize(Tustin)", s, || s.discretize(0.01, Discretization::Tustin))?;
        probe("select", s, || s.select(&[0], &[0]))?;
        probe("state_feedback", s, || s.state_feedback(&k_gain))?;
        probe("similarity", s, || s.similarity(&t))?;
        probe("with_outputs", s, || s.with_outputs(s.c.clone(), s.d.clone()))?;
        probe("modal::damped_of", s, || modal::damped_of(s))?;
        probe("modal::damped", &s.a, || modal::damped(&s.a))?;
        probe("modal::damped_discrete", &s.a, || modal::damped_discrete(&s.a, 0.01))?;
        probe("control::augment_integral", s, || control::augment_integral(s, &[0]))?;
        probe("control::is_controllable", s, || control::is_controllable(&s.a, &s.b))?;
        probe("control::is_stabilizable", s, || control::is_stabilizable(&s.a, &s.b))?;
        probe("control::staircase", s, || control::staircase(&s.a, &s.b).map(|st| st.a().clone()))?;
    }

    #[test]
    fn control_entry_points(sys in system(), q in matrix(5, 5), r in matrix(2, 2)) {
        let (a, b) = (&sys.a, &sys.b);
        let n = a.nrows();
        let q = q.view((0, 0), (n.min(5), n.min(5))).into_owned();
        let q = &q * q.transpose();
        let m = b.ncols().min(2);
        let r = r.view((0, 0), (m, m)).into_owned();
        let r = &r * r.transpose() + DMatrix::identity(m, m);
        let input = (&sys, &q, &r);
        probe("control::dare", &input, || control::dare(a, b, &q, &r))?;
        probe("control::dlqr", &input, || control::dlqr(a, b, &q, &r))?;
        let poles: Vec<Complex<f64>> = (0..n).map(|j| Complex::new(0.1 * j as f64, 0.0)).collect();
        probe("control::place", &input, || control::place(a, b, &poles))?;
    }

    #[test]
    fn simulation_entry_points(sys in system(), x0 in matrix(5, 1)) {
        let s = &sys;
        let step = StepSettings::new(0, 0.05).with_time_step(0.01);
        probe("simulate::step", s, || simulate::step(s, &step))?;
        let u = DMatrix::from_element(s.b.ncols(), 4, 1.0);
        let x0 = DVector::from_iterator(s.a.nrows(), x0.iter().copied().take(s.a.nrows()));
        probe("simulate::lsim", s, || simulate::lsim(s, &u, Some(&x0)))?;
        probe("simulate::lsim_continuous", s, || {
            simulate::lsim_continuous(s, &u, 0.01, None, simulate::InputHold::Zoh)
        })?;
        let outputs_only = step.without_states();
        probe("simulate::step without states", s, || simulate::step(s, &outputs_only))?;
        probe("simulate::lsim_outputs", s, || simulate::lsim_outputs(s, &u, Some(&x0)))?;
        probe("simulate::lsim_continuous_outputs", s, || {
            simulate::lsim_continuous_outputs(s, &u, 0.01, None, simulate::InputHold::Linear)
        })?;
    }

    #[test]
    fn undamped_modes((m, k) in mass_stiffness()) {
        probe("modal::undamped", &(&m, &k), || modal::undamped(&m, &k))?;
    }

    #[test]
    fn step_metrics(
        y in proptest::collection::vec(entry(), 1..8),
        amplitude in entry(),
        band in prop_oneof![Just(0.02), Just(1e-300), Just(0.999), entry()],
        final_value in proptest::option::of(entry()),
    ) {
        let t: Vec<f64> = (0..y.len()).map(|k| k as f64 * 0.1).collect();
        let mut settings = StepInfoSettings::new(amplitude).with_band(band);
        if let Some(v) = final_value {
            settings = settings.with_final_value(v);
        }
        probe("StepInfo::new", &(&y, &settings), || StepInfo::new(&t, &y, &settings))?;
    }
}

/// A magnitude `10^u` with `u` uniform in `[-8, 8]`: pole scales of a stiff
/// model, from a soft mount to a stiff part.
fn decade() -> impl Strategy<Value = f64> {
    (-8.0..8.0_f64).prop_map(|u| 10f64.powf(u))
}

/// A stiff system: `T diag(blocks) T^-1` with real poles `-r` and pairs
/// `-zeta w +- j w` of scales spread over up to 16 decades (some marginal or
/// unstable), `T = I + 0.3 E` well conditioned; `B`, `C`, `D` moderate.
fn stiff_system() -> impl Strategy<Value = StateSpace> {
    (1..6_usize, 1..3_usize, 1..3_usize).prop_flat_map(|(n, m, p)| {
        let pole = (
            decade(),
            prop_oneof![
                4 => Just(None),
                3 => prop_oneof![Just(1e-4), Just(0.02), Just(0.7)].prop_map(Some),
            ],
            prop_oneof![8 => Just(1.0), 1 => Just(0.0), 1 => Just(-1.0)],
        );
        (
            proptest::collection::vec(pole, n),
            proptest::collection::vec(-1.0..1.0_f64, n * n),
            proptest::collection::vec(-10.0..10.0_f64, n * m),
            proptest::collection::vec(-10.0..10.0_f64, p * n),
            prop_oneof![3 => Just(0.0), 1 => -1.0..1.0_f64],
            prop_oneof![3 => Just(None), 1 => (1e-6..0.1_f64).prop_map(Some)],
        )
            .prop_map(move |(poles, e, b, c, d, ts)| {
                let mut a = DMatrix::zeros(n, n);
                let mut i = 0;
                for (scale, zeta, sign) in poles {
                    match zeta {
                        Some(z) if i + 1 < n => {
                            let re = -sign * z * scale;
                            let im = scale * (1.0 - z * z).sqrt();
                            a[(i, i)] = re;
                            a[(i + 1, i + 1)] = re;
                            a[(i, i + 1)] = im;
                            a[(i + 1, i)] = -im;
                            i += 2;
                        }
                        _ if i < n => {
                            a[(i, i)] = -sign * scale;
                            i += 1;
                        }
                        _ => {}
                    }
                }
                let t = DMatrix::identity(n, n) + DMatrix::from_vec(n, n, e) * 0.3;
                let a = match t.clone().try_inverse() {
                    Some(ti) => &t * a * ti,
                    None => a,
                };
                let (b, c) = (DMatrix::from_vec(n, m, b), DMatrix::from_vec(p, n, c));
                let d = DMatrix::from_element(p, m, d);
                let sys = StateSpace::new(a, b, c, d).expect("consistent shapes");
                match ts {
                    // a sampled system: the exact discretization of the stiff one,
                    // or the stiff matrix read as a discrete A (mostly unstable)
                    Some(ts) => sys.discretize(ts, Discretization::Zoh).unwrap_or_else(|_| {
                        let mut read_as_discrete = sys.clone();
                        read_as_discrete.ts = Some(ts);
                        read_as_discrete
                    }),
                    None => sys,
                }
            })
    })
}

/// Either a random (possibly edited, non-finite) system or a stiff one.
fn any_system() -> impl Strategy<Value = StateSpace> {
    prop_oneof![system(), stiff_system()]
}

/// Frequencies (rad/s) a Bode sweep might hold: 0, the extremes of `f64`,
/// a spread over decades, and now and then a bad value.
fn frequencies() -> impl Strategy<Value = Vec<f64>> {
    let omega = prop_oneof![
        2 => Just(0.0),
        6 => decade(),
        1 => Just(1e-300),
        1 => Just(1e300),
        1 => Just(f64::MAX),
        1 => prop_oneof![Just(f64::NAN), Just(-1.0), Just(f64::INFINITY)],
    ];
    proptest::collection::vec(omega, 0..6)
}

/// Records as a sensor might deliver them, and extreme ones: moderate,
/// tiny (down to subnormal), huge (up to `f64::MAX`), constant, with a NaN.
fn record() -> impl Strategy<Value = Vec<f64>> {
    let scale = prop_oneof![
        4 => Just(1.0),
        1 => Just(1e-170),
        1 => Just(1e-300),
        1 => Just(5e-324),
        1 => Just(1e160),
        1 => Just(1e300),
        1 => Just(f64::MAX),
    ];
    let values = prop_oneof![
        4 => proptest::collection::vec(-1.0..1.0_f64, 0..48),
        1 => (proptest::num::f64::NORMAL, 1..48_usize).prop_map(|(v, n)| vec![v.clamp(-1.0, 1.0); n]),
        1 => proptest::collection::vec(entry(), 0..8),
    ];
    (values, scale).prop_map(|(v, s)| v.into_iter().map(|x| x * s).collect())
}

/// A sampling rate: ordinary, at and below the weightings' minimum, extreme.
fn sampling_rate() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => prop_oneof![Just(1000.0), Just(400.0), Just(400.4), Just(2.52), Just(3.0), Just(10.0)],
        2 => 0.1..1e5_f64,
        1 => prop_oneof![Just(0.0), Just(-1.0), Just(f64::NAN), Just(1e300), Just(5e-324)],
    ]
}

fn class() -> impl Strategy<Value = Iso8608> {
    proptest::sample::select(Iso8608::ALL.to_vec())
}

fn weighting() -> impl Strategy<Value = Weighting> {
    proptest::sample::select(Weighting::ALL.to_vec())
}

/// Positive quantities from the ordinary to the absurd (speeds, spatial
/// frequencies, heights), and a few bad ones.
fn positive() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => decade(),
        1 => prop_oneof![Just(1e-300), Just(1e-200), Just(1e-160), Just(5e-324)],
        1 => prop_oneof![Just(1e300), Just(f64::MAX)],
        1 => prop_oneof![Just(0.0), Just(-1.0), Just(f64::NAN), Just(f64::INFINITY)],
    ]
}

/// A one-DoF body on a road (spring and damper to `road`), from a 1 kg part
/// to an 18 t body, on stiffness from a soft mount to a stiff part, with
/// displacement and acceleration outputs.
fn ride_model() -> impl Strategy<Value = SecondOrderSystem> {
    (
        decade(),
        decade(),
        prop_oneof![Just(1e-4), Just(0.02), Just(0.3), Just(2.0)],
    )
        .prop_filter_map("a valid body", |(m, k, zeta)| {
            let c = 2.0 * zeta * (k * m).sqrt();
            let mut z = OutputMap::zeros(2, 1, 1, 0);
            z.q[(0, 0)] = 1.0;
            z.a[(1, 0)] = 1.0;
            SecondOrderSystem::new(
                DMatrix::from_element(1, 1, m),
                DMatrix::from_element(1, 1, c),
                DMatrix::from_element(1, 1, k),
            )
            .and_then(|s| {
                s.with_displacement_inputs(
                    ["road"],
                    DMatrix::from_element(1, 1, -k),
                    DMatrix::from_element(1, 1, -c),
                )
            })
            .and_then(|s| s.with_outputs(["z", "acc"], z))
            .ok()
        })
}

proptest! {
    #![proptest_config(proptest_config(600, 0x5eed_f023))]

    #[test]
    fn frequency_and_norm_entry_points(sys in any_system(), omega in frequencies(), w in matrix(2, 2)) {
        let s = &sys;
        probe("frequency_response", &(s, &omega), || s.frequency_response(&omega))?;
        probe("dc_gain", s, || s.dc_gain())?;
        let m = s.b.ncols().min(2);
        let w = w.view((0, 0), (m, m)).into_owned();
        let w = &w * w.transpose();
        probe("covariance", &(s, &w), || s.covariance(&w))?;
        probe("h2_norm", s, || s.h2_norm())?;
        // the one documented infinity: the frequency of a continuous peak
        // reached only as omega -> inf (the gain of D)
        probe("hinf_norm", s, || {
            s.hinf_norm().map(|(peak, omega)| (peak, if omega == f64::INFINITY { 0.0 } else { omega }))
        })?;
    }

    #[test]
    fn lyapunov_and_riccati_entry_points(sys in any_system(), q in matrix(5, 5), r in matrix(2, 2)) {
        let (a, b) = (&sys.a, &sys.b);
        let n = a.nrows();
        let q = q.view((0, 0), (n.min(5), n.min(5))).into_owned();
        let q = &q * q.transpose();
        let m = b.ncols().min(2);
        let r = r.view((0, 0), (m, m)).into_owned();
        let r = &r * r.transpose() + DMatrix::identity(m, m);
        let input = (&sys, &q, &r);
        probe("control::lyap", &input, || control::lyap(a, &q))?;
        probe("control::dlyap", &input, || control::dlyap(a, &q))?;
        probe("control::lyap_factor", &input, || control::lyap_factor(a, b))?;
        probe("control::dlyap_factor", &input, || control::dlyap_factor(a, b))?;
        probe("control::care", &input, || control::care(a, b, &q, &r))?;
        probe("control::lqr", &input, || control::lqr(a, b, &q, &r))?;
    }

    #[test]
    fn interconnection_entry_points(g in any_system(), h in any_system()) {
        let pair = (&g, &h);
        probe("series", &pair, || series(&g, &h))?;
        probe("parallel", &pair, || parallel(&g, &h))?;
        probe("feedback", &pair, || feedback(&g, &h, FeedbackSign::Negative))?;
        probe("connect", &pair, || {
            let inputs: Vec<&str> = g.input_names().iter().map(String::as_str).collect();
            let outputs: Vec<&str> = h.output_names().iter().map(String::as_str).collect();
            connect(&[&g, &h], &inputs, &outputs)
        })?;
    }

    #[test]
    fn comfort_entry_points(x in record(), fs in sampling_rate(), w in weighting(), tau in positive()) {
        let input = (&x, fs, w);
        probe("Weighting::filter", &input, || w.filter(&x, fs))?;
        probe("Exposure::new", &input, || Exposure::new(&x, fs))?;
        probe("Exposure::with_integration_time", &(&input, tau), || {
            Exposure::new(&x, fs).and_then(|e| e.with_integration_time(tau))
        })?;
        probe("Weighting::filter then Exposure", &input, || {
            w.filter(&x, fs).and_then(|y| Exposure::new(&y, fs))
        })?;
    }

    #[test]
    fn road_entry_points(
        class in class(),
        n in positive(),
        speed in positive(),
        f in positive(),
        span in (positive(), positive(), positive()),
        height in prop_oneof![Just(1e308), Just(-f64::MAX), Just(0.1), Just(1e-300)],
        position in prop_oneof![Just(0.0), Just(0.3), Just(1e300)],
    ) {
        probe("Iso8608::psd", &(class, n), || class.psd(n))?;
        probe("Iso8608::temporal_psd", &(class, speed, f), || class.temporal_psd(speed, f))?;
        probe("Iso8608::shaping_filter", &(class, speed, f), || class.shaping_filter(speed, f))?;
        let (n_min, n_max, dn) = span;
        probe("Profile::sinusoids", &(class, span), || {
            Profile::sinusoids(class, n_min, n_min + n_max, dn, 1).map(|p| {
                let mut v = p.amplitudes().to_vec();
                v.push(p.variance());
                v.push(p.height(1.0));
                v
            })
        })?;
        probe("Profile::shaped_samples", &(class, n, span.1), || {
            Profile::shaped_samples(class, n, span.1, 3, 1)
        })?;
        let road = RoadInput::iso8608(class, speed).wheel_at("road", 0.0).wheel_at("rear", position);
        probe("RoadInput::temporal_psd", &(class, speed, f), || road.temporal_psd(f))?;
        let events = RoadEvents::new(speed)
            .wheel_at("road", 0.0)
            .wheel_at("rear", position)
            .event(RoadEvent::Step { height, start: 0.0 })
            .event(RoadEvent::Step { height, start: 0.0 })
            .event(RoadEvent::Cosine { height, length: span.0, start: 0.0 });
        probe("RoadInput::event_displacements", &(speed, height), || {
            events.event_displacements(&[0.0, 1.0, 1e300])
        })?;
    }
}

proptest! {
    // each case integrates a spectrum adaptively: fewer cases
    #![proptest_config(proptest_config(150, 0x5eed_f024))]

    #[test]
    fn ride_entry_points(
        body in ride_model(),
        class in class(),
        speed in positive(),
        f in proptest::collection::vec(positive(), 1..4),
        w in proptest::option::of(weighting()),
    ) {
        let road = RoadInput::iso8608(class, speed).wheel_at("road", 0.0);
        let input = (&body, class, speed, w);
        probe("comfort::ride_rms z", &input, || comfort::ride_rms(&body, &road, "z", w))?;
        probe("comfort::ride_rms acc", &input, || comfort::ride_rms(&body, &road, "acc", w))?;
        probe("comfort::ride_psd", &(&input, &f), || comfort::ride_psd(&body, &road, "acc", w, &f))?;
    }
}
