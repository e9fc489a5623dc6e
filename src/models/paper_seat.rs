//! The seed paper's crew-seat controllers on [`CrewSeat`]: its
//! pole-placement design (Fig. 5) reproduced in the paper's own realization
//! and moved to the physical coordinates, a DLQR design with integral action
//! (Bryson weights), and the floor-step response that checks both against
//! the requirements of Section 5. `examples/paper` prints these and
//! `tests/paper.rs` pins them.
//!
//! ```
//! use lumped::models::{paper_seat, CrewSeat};
//!
//! let seat = CrewSeat::DEFAULT;
//! let design = paper_seat::paper_design(&seat)?;
//! let step = paper_seat::floor_step(&seat, Some(&design.gain_direct))?;
//! assert!(paper_seat::meets_requirements(&step));
//! # Ok::<(), lumped::Error>(())
//! ```

use super::CrewSeat;
use crate::control::{augment_integral_names, dlqr, place};
use crate::metrics::{StepInfo, StepInfoSettings};
use crate::simulate::{self, StepSettings};
use crate::{Discretization, Result, SecondOrderModel, StateSpace};
use nalgebra::{Complex, DMatrix};

/// Sampling time of the paper's controller (s).
pub const TS: f64 = 0.0005;
/// Height of the floor step (m).
pub const STEP: f64 = 0.01;
/// Length of the step records (s).
pub const DURATION: f64 = 6.0;
/// The two closed-loop poles the paper adds to the three plant zeros.
pub const EXTRA_POLES: [f64; 2] = [0.9992, 0.5];

/// Bryson weights of the DLQR design: the largest acceptable travel,
/// integral of travel and actuator force (each weight is one over its square).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bryson {
    /// Largest acceptable travel `U1 - U2` (m).
    pub travel: f64,
    /// Largest acceptable integral of the travel (m s).
    pub integral: f64,
    /// Largest acceptable actuator force (N).
    pub force: f64,
}

/// Travel 0.2 mm (the 2 % settling band of a 0.01 m step), integral
/// 1e-5 m s, force 5 kN.
pub const BRYSON: Bryson = Bryson {
    travel: 2e-4,
    integral: 1e-5,
    force: 5_000.0,
};

/// The paper's design as printed in Fig. 5, and the same design on the
/// generated model.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperDesign {
    /// Zeros of the discrete plant from `u` to `U1 - U2` (paper's `z`).
    pub zeros: Vec<Complex<f64>>,
    /// Requested closed-loop poles: the zeros, 0.9992 and 0.5.
    pub poles: Vec<Complex<f64>>,
    /// Gain in the paper's realization (paper's `K`).
    pub gain_tutorial: DMatrix<f64>,
    /// `K_t T`: the same gain on `[U1, U2, v1, v2, xi]`.
    pub gain_transformed: DMatrix<f64>,
    /// The gain placed directly on the generated model.
    pub gain_direct: DMatrix<f64>,
    /// Closed-loop poles with `gain_direct` on the generated model.
    pub closed_loop: Vec<Complex<f64>>,
    /// Zeros of the generated model's discrete `u -> U1 - U2`.
    pub zeros_generated: Vec<Complex<f64>>,
    /// Largest `|T^-1 A_t T - A|` entry (continuous), a check of `T`.
    pub similarity_residual: f64,
}

fn sorted(mut v: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
    v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    v
}

/// The generated seat model, discrete at `TS`, inputs `[w, u]`, output travel.
fn generated_discrete(seat: &CrewSeat) -> Result<StateSpace> {
    seat.proper()?
        .select_names(&["w", "u"], &["travel"])?
        .discretize(TS, Discretization::Zoh)
}

/// The discrete seat model (the generated one, or the tutorial realization)
/// with an integrator of the travel: states `[.., int(travel)]`.
fn with_integral(plant: &StateSpace) -> Result<StateSpace> {
    augment_integral_names(plant, &["travel"])
}

/// The actuator-force column of `B`.
fn force_column(sys: &StateSpace) -> Result<DMatrix<f64>> {
    Ok(sys.select_names(&["u"], &["travel"])?.b)
}

/// Reproduces Fig. 5 and moves the design onto the generated model: the
/// discrete zeros of `u -> U1 - U2` at [`TS`], the gain that places the
/// closed-loop poles on them and on [`EXTRA_POLES`] in the paper's
/// realization, the same gain through the change of coordinates, and the
/// gain placed directly on the generated model.
///
/// # Errors
///
/// The errors of the realization, discretization, zeros and placement
/// ([`Error`](crate::Error)); none for the paper's values.
///
/// # Examples
///
/// ```
/// use lumped::models::{paper_seat, CrewSeat};
///
/// let design = paper_seat::paper_design(&CrewSeat::DEFAULT)?;
/// assert!((design.zeros[0].re + 0.9477).abs() < 1e-4); // Fig. 5
/// assert!((design.gain_tutorial[(0, 4)] / 1e7 - 5.7996).abs() < 1e-4);
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn paper_design(seat: &CrewSeat) -> Result<PaperDesign> {
    let tutorial = seat
        .tutorial_realization()?
        .discretize(TS, Discretization::Zoh)?;
    let zeros = sorted(tutorial.select_names(&["u"], &["travel"])?.zeros()?);
    let mut poles = zeros.clone();
    poles.extend(EXTRA_POLES.iter().map(|&p| Complex::new(p, 0.0)));
    let aug_t = with_integral(&tutorial)?;
    let gain_tutorial = place(&aug_t.a, &force_column(&aug_t)?, &poles)?;

    let t = seat.tutorial_coordinates();
    let mut gain_transformed = DMatrix::zeros(1, 5);
    gain_transformed
        .columns_mut(0, 4)
        .copy_from(&(gain_tutorial.columns(0, 4) * &t));
    gain_transformed[(0, 4)] = gain_tutorial[(0, 4)];

    let generated = generated_discrete(seat)?;
    let zeros_generated = sorted(generated.select_names(&["u"], &["travel"])?.zeros()?);
    let aug = with_integral(&generated)?;
    let gain_direct = place(&aug.a, &force_column(&aug)?, &poles)?;
    let closed_loop = sorted(aug.state_feedback_on(&["u"], &gain_direct)?.poles()?);

    let a_t = seat.tutorial_realization()?.a;
    let a_p = seat.proper()?.a;
    let similarity_residual = (&a_t * &t - &t * &a_p).abs().max();
    Ok(PaperDesign {
        zeros,
        poles,
        gain_tutorial,
        gain_transformed,
        gain_direct,
        closed_loop,
        zeros_generated,
        similarity_residual,
    })
}

/// DLQR gain with integral action on the generated model (Bryson weights).
#[derive(Debug, Clone, PartialEq)]
pub struct LqrDesign {
    /// The gain `K` of `u = -K x` on `[U1, U2, v1, v2, xi]`.
    pub gain: DMatrix<f64>,
    /// The closed-loop poles, sorted by real then imaginary part.
    pub closed_loop: Vec<Complex<f64>>,
    /// The residual of the discrete Riccati equation.
    pub residual: f64,
}

/// The DLQR design on the generated model at [`TS`] with an integrator of
/// the travel: `Q = c'c / travel^2 + e5 e5' / integral^2`, `R = 1 /
/// force^2` on `[U1, U2, v1, v2, xi]`, `c` the travel row of `C`.
///
/// # Errors
///
/// The errors of the realization, discretization and
/// [`control::dlqr`](crate::control::dlqr).
///
/// # Examples
///
/// ```
/// use lumped::models::{paper_seat, CrewSeat};
///
/// let lqr = paper_seat::lqr_design(&CrewSeat::DEFAULT, &paper_seat::BRYSON)?;
/// assert!(lqr.residual < 1e-9 && lqr.closed_loop.iter().all(|p| p.norm() < 1.0));
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn lqr_design(seat: &CrewSeat, weights: &Bryson) -> Result<LqrDesign> {
    let aug = with_integral(&generated_discrete(seat)?)?;
    let force = aug.select_names(&["u"], &["travel"])?;
    let mut q = force.c.transpose() * &force.c / weights.travel.powi(2);
    let integral = aug.state_index("int(travel)")?;
    q[(integral, integral)] += weights.integral.powi(-2);
    let r = DMatrix::from_element(1, 1, weights.force.powi(-2));
    let lqr = dlqr(&force.a, &force.b, &q, &r)?;
    Ok(LqrDesign {
        gain: lqr.gain().clone(),
        closed_loop: sorted(lqr.closed_loop_poles().to_vec()),
        residual: lqr.residual(),
    })
}

/// A floor-step response: time, travel `U1 - U2`, actuator force, metrics.
#[derive(Debug, Clone, PartialEq)]
pub struct StepRecord {
    /// Sample times (s).
    pub time: Vec<f64>,
    /// Travel `U1 - U2` (m).
    pub travel: Vec<f64>,
    /// Actuator force `u = -K x` (N).
    pub force: Vec<f64>,
    /// Step metrics of the travel, 2 % band of the step, final value 0.
    pub info: StepInfo,
    /// Settling time into the 5 % band (s; `None`: never settles).
    pub settle_5: Option<f64>,
}

impl StepRecord {
    /// Largest `|u|` (N).
    ///
    /// ```
    /// use lumped::models::{paper_seat, CrewSeat};
    ///
    /// let passive = paper_seat::floor_step(&CrewSeat::DEFAULT, None)?;
    /// assert_eq!(passive.peak_force(), 0.0);
    /// # Ok::<(), lumped::Error>(())
    /// ```
    pub fn peak_force(&self) -> f64 {
        self.force.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
    }
}

/// Step of [`STEP`] in the floor under the state feedback `u = -K x` on
/// `[U1, U2, v1, v2, xi]` (`None`: the passive seat, `u = 0`), simulated
/// for [`DURATION`] at [`TS`].
///
/// # Errors
///
/// [`Error::Shape`](crate::Error::Shape) for a gain that is not `1 x 5`;
/// the errors of the realization, simulation and metrics.
///
/// # Examples
///
/// ```
/// use lumped::models::{paper_seat, CrewSeat};
///
/// let passive = paper_seat::floor_step(&CrewSeat::DEFAULT, None)?;
/// assert!(passive.info.overshoot_percent() > 30.0);
/// assert!(!paper_seat::meets_requirements(&passive));
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn floor_step(seat: &CrewSeat, gain: Option<&DMatrix<f64>>) -> Result<StepRecord> {
    let aug = with_integral(&generated_discrete(seat)?)?;
    let k = gain
        .cloned()
        .unwrap_or_else(|| DMatrix::zeros(1, aug.n_states()));
    let closed = aug.state_feedback_on(&["u"], &k)?;
    let floor = closed.input_index("w")?;
    let response = simulate::step(
        &closed,
        &StepSettings::new(floor, DURATION).with_amplitude(STEP),
    )?;
    let time: Vec<f64> = response.time().iter().copied().collect();
    let travel = response.output("travel")?;
    let force: Vec<f64> = (0..response.len())
        .map(|i| -(&k * response.states().column(i))[(0, 0)])
        .collect();
    let band = |b: f64| {
        StepInfoSettings::new(STEP)
            .with_final_value(0.0)
            .with_band(b)
    };
    let info = StepInfo::new(&time, &travel, &band(0.02))?;
    let settle_5 = StepInfo::new(&time, &travel, &band(0.05))?.settling_time();
    Ok(StepRecord {
        time,
        travel,
        force,
        info,
        settle_5,
    })
}

/// The requirements of Section 5: overshoot below 5 % of the step, settling within 5 s.
///
/// ```
/// use lumped::models::{paper_seat, CrewSeat};
///
/// let seat = CrewSeat::DEFAULT;
/// let lqr = paper_seat::lqr_design(&seat, &paper_seat::BRYSON)?;
/// assert!(paper_seat::meets_requirements(&paper_seat::floor_step(&seat, Some(&lqr.gain))?));
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn meets_requirements(record: &StepRecord) -> bool {
    record.info.overshoot_percent() < 5.0 && record.info.settling_time().is_some_and(|t| t < 5.0)
}
