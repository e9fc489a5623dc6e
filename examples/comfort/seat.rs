//! Seat optimisation: the seat suspension's stiffness and damping that
//! minimise the occupant's ISO 2631-1 Wk-weighted r.m.s. head acceleration
//! `a_w` on a stationary ISO 8608 road, with the r.m.s. seat travel inside a
//! limit and the parameters inside bounds.
//!
//! # The problem
//!
//! ```text
//! minimise    a_w(k, c) = sqrt( ∫₀^∞ |Σ_i H_head,i(j2πf) e^{-j2πf τ_i}|² G(f) |Wk(j2πf)|² df )
//! subject to  σ_travel(k, c) <= σ_max,      k_min <= k <= k_max,   c_min <= c <= c_max
//! ```
//!
//! with `G` the road's temporal PSD, `τ_i` the wheel delays and `σ_travel`
//! the unweighted r.m.s. of the seat deflection under the same road
//! ([`SeatModel`] names the parameters and outputs of each model).
//!
//! * **Variables** `x = (ln k, ln c)`: both are positive and span decades;
//!   in logarithms the problem is well scaled (a unit step is a factor `e`
//!   whatever the parameter's size) and the gradient `p ∂a_w/∂p` is an
//!   elasticity.
//! * **Objective and gradient**: both integrals are sums over one fixed set
//!   of quadrature nodes ([`ride_nodes`]), so they are smooth functions of
//!   the parameters, and their exact gradients come from
//!   [`spectral_gradients`] (one factorization per node for both outputs,
//!   one adjoint solve per node and output for both parameters, from the
//!   compiler's exact parameter derivatives), not from differences.
//! * **Constraints** (argmin has none): an augmented Lagrangian outer loop
//!   (Nocedal & Wright, *Numerical Optimization*, 2nd ed., §17.4, the
//!   inequality form of Powell-Hestenes-Rockafellar) around argmin's L-BFGS
//!   with a More-Thuente line search, on the scaled objective
//!   `a_w / a_w(start)`, the travel constraint `σ/σ_max - 1 <= 0` and the
//!   four bounds `±(x_j - bound) <= 0`, multipliers updated by
//!   `λ <- max(0, λ + μ g)`, the penalty `μ` raised tenfold whenever the
//!   violation does not fall by four. L-BFGS because the objective is smooth
//!   with a cheap exact gradient and has two variables: quasi-Newton
//!   converges superlinearly where a derivative-free method needs hundreds
//!   of evaluations; the augmented Lagrangian (rather than a pure penalty)
//!   converges to the exact constrained optimum with a bounded penalty, and
//!   its multipliers are the KKT multipliers ([`SeatOptimum::kkt_residual`]
//!   checks them).
//! * **Default travel limit** (an assumption: there is no measured stroke
//!   for this seat): a suspension seat's stroke of ±50 mm (typical of
//!   off-road and military vehicle seats, whose strokes are ±50-75 mm),
//!   with the travel Gaussian under a random road: keeping `3σ` inside the
//!   stroke gives `σ_max = 50/3 = 16.7 mm` (the stroke is exceeded 0.27 % of
//!   the time). [`SeatLimits::from_stroke`] takes another stroke.
//! * **Default bounds** `k ∈ [5, 200] kN/m`, `c ∈ [50, 20 000] N s/m`: the
//!   seat-occupant frequency from about 1.4 to 9 Hz with a 65 kg occupant
//!   (softer seats bottom out on terrain, stiffer ones are not suspension
//!   seats) and damping ratios from under 0.02 to above 2; both models'
//!   defaults lie inside.
//!
//! Crate choice: argmin 0.11 is the maintained general optimisation crate
//! of the Rust ecosystem (L-BFGS, Nelder-Mead and line searches behind one
//! `Executor`, on plain `Vec<f64>`), used here without its default features;
//! it and rayon are dev-dependencies, so that the library stays light.

#![allow(dead_code)] // each includer (example, test, bench) uses a part

use std::cell::{Cell, RefCell};
use std::f64::consts::PI;
use std::fmt;

use argmin::core::{CostFunction, Executor, Gradient, State};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::neldermead::NelderMead;
use argmin::solver::quasinewton::LBFGS;
use lumped::SecondOrderModel;
use lumped::comfort::Weighting;
use lumped::models::{CrewSeat, VehicleCrew};
use lumped::nalgebra::{Complex, DVector};
use lumped::road::{Iso8608, RoadInput};
use lumped::sensitivity::{SpectralNode, SpectralOutput, spectral_gradients};

/// A model with a seat suspension to optimise: the names of its stiffness
/// and damping parameters, of the output to minimise and of the seat
/// travel, and how to read and set the two parameters.
pub trait SeatModel: SecondOrderModel + Clone + Send + Sync {
    /// Names of the seat stiffness (N/m) and damping (N s/m) parameters.
    const SEAT: [&'static str; 2];
    /// Output whose weighted r.m.s. is minimised (an acceleration).
    const OBJECTIVE: &'static str;
    /// Output whose r.m.s. is limited (the seat travel, m).
    const TRAVEL: &'static str;
    /// The seat `[stiffness, damping]`.
    fn seat(&self) -> [f64; 2];
    /// The same model with the seat `[stiffness, damping]`.
    fn with_seat(&self, seat: [f64; 2]) -> Self;
}

impl SeatModel for VehicleCrew {
    const SEAT: [&'static str; 2] = ["k5", "c5"];
    const OBJECTIVE: &'static str = "head_acc";
    const TRAVEL: &'static str = "seat_travel";
    fn seat(&self) -> [f64; 2] {
        [self.k5, self.c5]
    }
    fn with_seat(&self, [k5, c5]: [f64; 2]) -> Self {
        Self { k5, c5, ..*self }
    }
}

impl SeatModel for CrewSeat {
    const SEAT: [&'static str; 2] = ["ks", "cs"];
    const OBJECTIVE: &'static str = "occupant_acc";
    const TRAVEL: &'static str = "travel";
    fn seat(&self) -> [f64; 2] {
        [self.ks, self.cs]
    }
    fn with_seat(&self, [ks, cs]: [f64; 2]) -> Self {
        Self { ks, cs, ..*self }
    }
}

/// Why a seat optimisation failed.
#[derive(Debug)]
pub enum SeatError {
    /// The model, road or spectral analysis rejected its input.
    Model(lumped::Error),
    /// Limits that cannot hold (non-positive, non-finite or empty bounds).
    Limits(String),
    /// The optimiser failed.
    Solver(String),
}

impl fmt::Display for SeatError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SeatError::Model(e) => write!(f, "seat optimisation: {e}"),
            SeatError::Limits(why) => write!(f, "seat limits: {why}"),
            SeatError::Solver(why) => write!(f, "seat optimiser: {why}"),
        }
    }
}

impl std::error::Error for SeatError {}

impl From<lumped::Error> for SeatError {
    fn from(e: lumped::Error) -> Self {
        SeatError::Model(e)
    }
}

/// The travel limit and the bounds of a seat optimisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeatLimits {
    /// Largest r.m.s. seat travel (m).
    pub travel_rms: f64,
    /// Stiffness bounds `(min, max)` (N/m).
    pub stiffness: (f64, f64),
    /// Damping bounds `(min, max)` (N s/m).
    pub damping: (f64, f64),
}

impl SeatLimits {
    /// The assumed half-stroke of the seat (m): ±50 mm (see the module
    /// documentation).
    pub const DEFAULT_HALF_STROKE: f64 = 0.05;

    /// The limits for a seat of half-stroke `half_stroke` (m): r.m.s.
    /// travel `half_stroke / 3` (3σ inside the stroke), default bounds.
    pub fn from_stroke(half_stroke: f64) -> Self {
        Self {
            travel_rms: half_stroke / 3.0,
            stiffness: (5.0e3, 2.0e5),
            damping: (50.0, 2.0e4),
        }
    }

    fn checked(&self) -> Result<(), SeatError> {
        let ok = |(lo, hi): (f64, f64)| lo.is_finite() && hi.is_finite() && 0.0 < lo && lo < hi;
        if self.travel_rms.is_finite()
            && self.travel_rms > 0.0
            && ok(self.stiffness)
            && ok(self.damping)
        {
            Ok(())
        } else {
            Err(SeatError::Limits(format!(
                "the travel limit must be positive and finite and each bound 0 < min < max, got {self:?}"
            )))
        }
    }

    /// Bounds of `x = (ln k, ln c)`: `[(lo, hi); 2]`.
    fn log_bounds(&self) -> [(f64, f64); 2] {
        [
            (self.stiffness.0.ln(), self.stiffness.1.ln()),
            (self.damping.0.ln(), self.damping.1.ln()),
        ]
    }
}

impl Default for SeatLimits {
    fn default() -> Self {
        Self::from_stroke(Self::DEFAULT_HALF_STROKE)
    }
}

/// The paper's 40 km/h (m/s).
pub const PAPER_SPEED: f64 = 40.0 / 3.6;

/// An ISO 8608 road of `class` under [`VehicleCrew`] at `speed` (m/s): the
/// front wheel `a1` meets it first, the rear `a2` the wheelbase `l1 + l2`
/// later.
pub fn vehicle_road(model: &VehicleCrew, class: Iso8608, speed: f64) -> RoadInput {
    RoadInput::iso8608(class, speed)
        .wheel_at("a1", 0.0)
        .wheel_at("a2", model.l1 + model.l2)
}

/// An ISO 8608 road of `class` at `speed` (m/s) under the floor `w` of
/// [`CrewSeat`] (the 2-DoF seat alone: its floor moves as the road).
pub fn floor_road(class: Iso8608, speed: f64) -> RoadInput {
    RoadInput::iso8608(class, speed).wheel_at("w", 0.0)
}

/// A composite 8-point Gauss-Legendre rule in frequency for [`ride_nodes`]:
/// panels of `log_steps.0` in `ln f` from `band.0` to `low`, of
/// `log_steps.1` in `ln f` but at most `delay_step / τ_max` Hz (a fraction
/// of a period of the delays' oscillation `cos(2π f τ)`) from `low` to
/// `high`, and of `log_steps.2` in `ln f` from `high` to `band.1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quadrature {
    /// Lowest and highest frequency (Hz).
    pub band: (f64, f64),
    /// Panel lengths in `ln f` below `low`, between `low` and `high`, above `high`.
    pub log_steps: (f64, f64, f64),
    /// End of the low band (Hz).
    pub low: f64,
    /// End of the band that resolves the delays (Hz).
    pub high: f64,
    /// Panel length in `f` times the longest delay, between `low` and `high`.
    pub delay_step: f64,
}

impl Quadrature {
    /// The rule of the optimisation (856 nodes at 40 km/h, 1072 at
    /// 20 km/h on the two-wheel vehicle): within 1e-7 of the integral on
    /// the report's roads (against [`Quadrature::FINE`] and
    /// `comfort::ride_rms`, which agree to 1e-11). Below 0.1 mHz the
    /// integrands fall at least as `f³`, above 1 kHz the occupant's
    /// response has fallen by more than 15 decades.
    pub const DEFAULT: Self = Self {
        band: (1e-4, 1e3),
        log_steps: (0.5, 0.08, 0.5),
        low: 0.1,
        high: 40.0,
        delay_step: 0.5,
    };

    /// A rule about three times finer (2536 nodes at 40 km/h), within
    /// 1e-9 of `comfort::ride_rms`, for checks.
    pub const FINE: Self = Self {
        band: (1e-4, 1e3),
        log_steps: (0.25, 0.04, 0.25),
        low: 0.1,
        high: 100.0,
        delay_step: 0.25,
    };
}

/// Eight-point Gauss-Legendre on [-1, 1]: positive nodes and their weights.
const GL_X: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
const GL_W: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];
/// The quadrature nodes of `∫₀^∞ |Σ_i H_i e^{-jωτ_i}|² G(f) |W|² df` for
/// [`spectral_gradients`]: at each node `ω = 2πf`, the weight
/// `w_q G(f) |W(j2πf)|²` (`None`: unweighted) and the input combination
/// `e^{-jωτ_i}` on each wheel's displacement input.
///
/// The same integrand as `lumped::comfort::ride_rms`, on the fixed `rule`
/// ([`Quadrature`]), so that the objective is a smooth function of the
/// parameters, which an adaptive rule is not.
///
/// # Errors
///
/// `lumped::Error::InvalidArgument` for a
/// non-positive speed or a negative position; `UnknownName` for a wheel that
/// is not a displacement input of the model; the road's PSD errors.
pub fn ride_nodes<M: SecondOrderModel + ?Sized>(
    model: &M,
    road: &RoadInput,
    weighting: Option<Weighting>,
    rule: &Quadrature,
) -> lumped::Result<Vec<SpectralNode>> {
    let names = model.displacement_input_names();
    let n_inputs = names.len() + model.force_input_names().len();
    let mut wheels = Vec::with_capacity(road.wheels().len());
    for wheel in road.wheels() {
        let Some(i) = names.iter().position(|n| *n == wheel.input) else {
            return Err(lumped::Error::UnknownName {
                kind: "input",
                name: wheel.input.clone(),
                known: names.iter().map(|s| (*s).to_owned()).collect(),
            });
        };
        let delay = road.delay(wheel);
        if !(delay.is_finite() && delay >= 0.0) {
            return Err(lumped::Error::InvalidArgument {
                name: "position",
                reason: format!(
                    "wheel {}: position must be finite and >= 0, got {}",
                    wheel.input, wheel.position
                ),
            });
        }
        wheels.push((i, delay));
    }
    let longest = wheels.iter().map(|w| w.1).fold(0.0, f64::max);
    let max_width = if longest > 0.0 {
        rule.delay_step / longest
    } else {
        f64::INFINITY
    };
    let mut nodes = Vec::new();
    let mut a = rule.band.0;
    while a < rule.band.1 {
        let b = if a < rule.low {
            (a * rule.log_steps.0.exp()).min(rule.low)
        } else if a < rule.high {
            (a + (a * rule.log_steps.1.exp_m1()).min(max_width)).min(rule.high)
        } else {
            (a * rule.log_steps.2.exp()).min(rule.band.1)
        };
        let (mid, half) = ((a + b) / 2.0, (b - a) / 2.0);
        for (x, w) in GL_X.iter().zip(&GL_W) {
            for f in [mid - half * x, mid + half * x] {
                let omega = 2.0 * PI * f;
                let shaping = weighting.map_or(1.0, |wt| wt.response(f).norm_sqr());
                let mut inputs = DVector::from_element(n_inputs, Complex::new(0.0, 0.0));
                for &(i, delay) in &wheels {
                    inputs[i] += Complex::from_polar(1.0, -omega * delay);
                }
                nodes.push(SpectralNode {
                    omega,
                    weight: w * half * road.temporal_psd(f)? * shaping,
                    inputs,
                });
            }
        }
        a = b;
    }
    Ok(nodes)
}

/// One seat design evaluated: the weighted r.m.s. of the objective output
/// (`a_w`, m/s²), the r.m.s. travel (m), and their gradients with respect
/// to `(ln k, ln c)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeatPoint {
    /// Seat `[stiffness, damping]`.
    pub seat: [f64; 2],
    /// Weighted r.m.s. of the objective output (m/s²).
    pub head_aw: f64,
    /// R.m.s. seat travel (m).
    pub travel_rms: f64,
    /// `∂a_w/∂ln k`, `∂a_w/∂ln c`.
    pub head_gradient: [f64; 2],
    /// `∂σ/∂ln k`, `∂σ/∂ln c`.
    pub travel_gradient: [f64; 2],
}

/// A seat optimisation problem: a model, the nodes of its two spectral
/// integrals on one road (the travel's, and the objective's weighting on
/// them), and the limits.
#[derive(Debug, Clone)]
pub struct SeatProblem<M: SeatModel> {
    model: M,
    nodes: Vec<SpectralNode>,
    /// `|Wk(j2πf)|²` at each node: the objective's weights over the travel's.
    wk: Vec<f64>,
    limits: SeatLimits,
}

impl<M: SeatModel> SeatProblem<M> {
    /// The problem of `model`'s seat on `road` within `limits`.
    ///
    /// # Errors
    ///
    /// [`SeatError::Limits`] for limits that cannot hold; the errors of
    /// [`ride_nodes`] and of the model's checks.
    pub fn new(model: &M, road: &RoadInput, limits: &SeatLimits) -> Result<Self, SeatError> {
        limits.checked()?;
        let nodes = ride_nodes(model, road, None, &Quadrature::DEFAULT)?;
        let wk = nodes
            .iter()
            .map(|n| Weighting::Wk.response(n.omega / (2.0 * PI)).norm_sqr())
            .collect();
        Ok(Self {
            model: model.clone(),
            nodes,
            wk,
            limits: *limits,
        })
    }

    /// The model at its starting seat.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The limits.
    pub fn limits(&self) -> &SeatLimits {
        &self.limits
    }

    /// The number of quadrature nodes of each integral.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// The objective's and the travel's mean squares and their gradients
    /// by `parameters` at `seat`, on one factorization per node.
    fn spectra(
        &self,
        seat: [f64; 2],
        parameters: &[&str],
    ) -> Result<[lumped::sensitivity::SpectralGradient; 2], SeatError> {
        checked_seat(seat)?;
        let model = self.model.with_seat(seat);
        let outputs = [
            SpectralOutput {
                name: M::OBJECTIVE,
                weights: Some(&self.wk),
            },
            SpectralOutput {
                name: M::TRAVEL,
                weights: None,
            },
        ];
        let [head, travel]: [_; 2] = spectral_gradients(&model, &outputs, &self.nodes, parameters)?
            .try_into()
            .map_err(|_| SeatError::Solver("two objectives expected".to_owned()))?;
        Ok([head, travel])
    }

    /// `a_w`, the travel and their exact gradients at `seat = [k, c]`.
    ///
    /// # Errors
    ///
    /// The errors of [`spectral_gradients`] (a non-physical seat).
    pub fn evaluate(&self, seat: [f64; 2]) -> Result<SeatPoint, SeatError> {
        let [head, travel] = self.spectra(seat, &M::SEAT)?;
        let rms_and_log_gradient = |j: f64, g: &[f64]| {
            let rms = j.sqrt();
            (
                rms,
                [seat[0] * g[0] / (2.0 * rms), seat[1] * g[1] / (2.0 * rms)],
            )
        };
        let (head_aw, head_gradient) = rms_and_log_gradient(head.value(), head.gradient());
        let (travel_rms, travel_gradient) = rms_and_log_gradient(travel.value(), travel.gradient());
        let finite = [head_aw, travel_rms]
            .iter()
            .chain(&head_gradient)
            .chain(&travel_gradient)
            .all(|v| v.is_finite());
        if !finite || head_aw == 0.0 || travel_rms == 0.0 {
            return Err(SeatError::Model(lumped::Error::InvalidArgument {
                name: "seat",
                reason: format!("the spectral objective is zero or not finite at {seat:?}"),
            }));
        }
        Ok(SeatPoint {
            seat,
            head_aw,
            travel_rms,
            head_gradient,
            travel_gradient,
        })
    }

    /// `a_w` and the travel only (no gradient) at `seat`.
    ///
    /// # Errors
    ///
    /// As [`evaluate`](Self::evaluate).
    pub fn values(&self, seat: [f64; 2]) -> Result<(f64, f64), SeatError> {
        let [head, travel] = self.spectra(seat, &[])?;
        Ok((head.value().sqrt(), travel.value().sqrt()))
    }

    /// The five constraints `g(x) <= 0` at `x = (ln k, ln c)` from the
    /// travel: `σ/σ_max - 1`, `x_0 - ln k_max`, `ln k_min - x_0`,
    /// `x_1 - ln c_max`, `ln c_min - x_1`, and their gradients.
    fn constraints(&self, x: [f64; 2], travel: f64, dtravel: [f64; 2]) -> [(f64, [f64; 2]); 5] {
        let [(k_lo, k_hi), (c_lo, c_hi)] = self.limits.log_bounds();
        let s = self.limits.travel_rms;
        [
            (travel / s - 1.0, [dtravel[0] / s, dtravel[1] / s]),
            (x[0] - k_hi, [1.0, 0.0]),
            (k_lo - x[0], [-1.0, 0.0]),
            (x[1] - c_hi, [0.0, 1.0]),
            (c_lo - x[1], [0.0, -1.0]),
        ]
    }
}

fn checked_seat(seat: [f64; 2]) -> Result<(), SeatError> {
    if seat.iter().all(|v| v.is_finite() && *v > 0.0) {
        Ok(())
    } else {
        Err(SeatError::Model(lumped::Error::InvalidArgument {
            name: "seat",
            reason: format!("stiffness and damping must be positive and finite, got {seat:?}"),
        }))
    }
}

/// The constraints, as [`SeatOptimum::active`] names them.
pub const CONSTRAINTS: [&str; 5] = ["travel", "k max", "k min", "c max", "c min"];

/// Constraint values within this of zero count as active.
pub const ACTIVE_TOLERANCE: f64 = 1e-6;

/// The result of a seat optimisation.
#[derive(Debug, Clone, PartialEq)]
pub struct SeatOptimum {
    /// The starting design.
    pub before: SeatPoint,
    /// The optimum.
    pub after: SeatPoint,
    /// Multipliers of the [`CONSTRAINTS`] (of the scaled problem
    /// `a_w / a_w(start)`); the bounds are enforced by a change of
    /// variables, so only the travel's comes from the optimiser, the others
    /// are 0 here and follow from [`SeatOptimum::kkt_residual`].
    pub multipliers: [f64; 5],
    /// Largest constraint violation at the optimum (relative units).
    pub violation: f64,
    /// Outer (augmented Lagrangian) iterations.
    pub outer_iterations: usize,
    /// Objective + gradient evaluations.
    pub evaluations: usize,
}

impl SeatOptimum {
    /// Names of the constraints active at the optimum.
    pub fn active(&self, problem: &SeatProblem<impl SeatModel>) -> Vec<&'static str> {
        let x = log_of(self.after.seat);
        problem
            .constraints(x, self.after.travel_rms, self.after.travel_gradient)
            .iter()
            .zip(CONSTRAINTS)
            .filter(|((g, _), _)| *g > -ACTIVE_TOLERANCE)
            .map(|(_, name)| name)
            .collect()
    }

    /// The KKT residual at the optimum: `|∇F + Σ λ_i ∇g_i| / |∇F|` with
    /// `F = a_w` and the non-negative multipliers `λ` of the active
    /// constraints that minimise it (non-negative least squares over the
    /// active set, by enumeration of its subsets); `|∇F|` itself (relative
    /// to `a_w`) when no constraint is active. Zero at an exact KKT point.
    pub fn kkt_residual(&self, problem: &SeatProblem<impl SeatModel>) -> f64 {
        let p = &self.after;
        let x = log_of(p.seat);
        let gf = p.head_gradient;
        let active: Vec<[f64; 2]> = problem
            .constraints(x, p.travel_rms, p.travel_gradient)
            .iter()
            .filter(|(g, _)| *g > -ACTIVE_TOLERANCE)
            .map(|(_, dg)| *dg)
            .collect();
        let norm = |v: [f64; 2]| v[0].hypot(v[1]);
        let mut best = norm(gf);
        // every subset of the active set: least squares on it, kept when its multipliers are >= 0
        for mask in 1..(1usize << active.len()) {
            let cols: Vec<[f64; 2]> = (0..active.len())
                .filter(|i| mask & (1 << i) != 0)
                .map(|i| active[i])
                .collect();
            if let Some(r) = nonnegative_residual(gf, &cols) {
                best = best.min(r);
            }
        }
        let scale = if active.is_empty() {
            p.head_aw
        } else {
            norm(gf)
        };
        best / scale
    }
}

/// `min |g + Σ λ_i a_i|` over `λ` on one or two columns, when the
/// unconstrained least-squares `λ` are all non-negative.
fn nonnegative_residual(g: [f64; 2], cols: &[[f64; 2]]) -> Option<f64> {
    let r = |l: &[f64]| {
        let mut v = g;
        for (li, a) in l.iter().zip(cols) {
            v[0] += li * a[0];
            v[1] += li * a[1];
        }
        v[0].hypot(v[1])
    };
    match cols {
        [a] => {
            let l = -(g[0] * a[0] + g[1] * a[1]) / (a[0] * a[0] + a[1] * a[1]);
            (l >= 0.0).then(|| r(&[l]))
        }
        [a, b] => {
            let det = a[0] * b[1] - a[1] * b[0];
            if det.abs() < 1e-300 {
                return None;
            }
            let la = -(g[0] * b[1] - g[1] * b[0]) / det;
            let lb = -(a[0] * g[1] - a[1] * g[0]) / det;
            (la >= 0.0 && lb >= 0.0).then(|| r(&[la, lb]))
        }
        // in two variables, three active constraints leave no freedom: any two of them decide
        _ => None,
    }
}

fn log_of(seat: [f64; 2]) -> [f64; 2] {
    [seat[0].ln(), seat[1].ln()]
}

/// The bounds removed by the change of variables `x = lo + (hi - lo)(1 + sin z)/2`
/// (Box 1966): every `z` is inside the bounds, and a bound is reached where
/// `dx/dz = 0`, a stationary point in `z`, so an unconstrained method
/// converges onto it.
#[derive(Debug, Clone, Copy)]
struct BoxMap([(f64, f64); 2]);

impl BoxMap {
    fn x(&self, z: &[f64]) -> [f64; 2] {
        let at = |i: usize| {
            let (lo, hi) = self.0[i];
            lo + (hi - lo) * (1.0 + z[i].sin()) / 2.0
        };
        [at(0), at(1)]
    }

    fn dx_dz(&self, z: &[f64]) -> [f64; 2] {
        let at = |i: usize| {
            let (lo, hi) = self.0[i];
            (hi - lo) * z[i].cos() / 2.0
        };
        [at(0), at(1)]
    }

    fn z(&self, x: [f64; 2]) -> [f64; 2] {
        let at = |i: usize| {
            let (lo, hi) = self.0[i];
            (2.0 * (x[i] - lo) / (hi - lo) - 1.0)
                .clamp(-1.0, 1.0)
                .asin()
        };
        [at(0), at(1)]
    }
}

/// The augmented Lagrangian of the scaled problem in `z` at a fixed
/// multiplier of the travel constraint (the bounds are in the map).
struct Lagrangian<'a, M: SeatModel> {
    problem: &'a SeatProblem<M>,
    map: BoxMap,
    scale: f64,
    lambda: f64,
    mu: f64,
    cache: RefCell<Option<Cached>>,
    evaluations: &'a Cell<usize>,
}

/// The last point `z` with its Lagrangian and gradient (argmin asks for
/// the cost and the gradient at one point separately).
type Cached = ([f64; 2], f64, [f64; 2]);

impl<M: SeatModel> Lagrangian<'_, M> {
    fn at(&self, z: &[f64]) -> Result<(f64, [f64; 2]), argmin::core::Error> {
        let key = [z[0], z[1]];
        // the same bits: a cache hit, not a numerical comparison
        if let Some((cz, v, g)) = *self.cache.borrow()
            && cz.map(f64::to_bits) == key.map(f64::to_bits)
        {
            return Ok((v, g));
        }
        let x = self.map.x(z);
        let p = self
            .problem
            .evaluate([x[0].exp(), x[1].exp()])
            .map_err(|e| argmin::core::Error::msg(e.to_string()))?;
        self.evaluations.set(self.evaluations.get() + 1);
        let limit = self.problem.limits.travel_rms;
        let g = p.travel_rms / limit - 1.0;
        let shifted = (self.lambda + self.mu * g).max(0.0);
        let value = p.head_aw / self.scale
            + (shifted * shifted - self.lambda * self.lambda) / (2.0 * self.mu);
        let dx = self.map.dx_dz(z);
        let grad = [0, 1].map(|i| {
            (p.head_gradient[i] / self.scale + shifted * p.travel_gradient[i] / limit) * dx[i]
        });
        *self.cache.borrow_mut() = Some((key, value, grad));
        Ok((value, grad))
    }
}

impl<M: SeatModel> CostFunction for Lagrangian<'_, M> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, z: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        Ok(self.at(z)?.0)
    }
}

impl<M: SeatModel> Gradient for Lagrangian<'_, M> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    fn gradient(&self, z: &Vec<f64>) -> Result<Vec<f64>, argmin::core::Error> {
        Ok(self.at(z)?.1.to_vec())
    }
}

/// Outer iterations at most.
const MAX_OUTER: usize = 40;
/// Violation (relative units) at which the outer loop stops.
const FEASIBILITY: f64 = 1e-10;
/// Gradient tolerance of the last inner solve.
const TIGHT: f64 = 1e-11;
/// Largest penalty.
const MAX_MU: f64 = 1e9;

/// The seat of `model` that minimises its weighted r.m.s. head
/// acceleration on `road` within `limits`, from the model's own seat.
///
/// # Errors
///
/// The errors of [`SeatProblem::new`]; [`SeatError::Solver`] when the
/// optimiser fails or the travel limit cannot be met inside the bounds.
pub fn optimise_seat<M: SeatModel>(
    model: &M,
    road: &RoadInput,
    limits: &SeatLimits,
) -> Result<SeatOptimum, SeatError> {
    let problem = SeatProblem::new(model, road, limits)?;
    optimise(&problem, model.seat())
}

/// [`optimise_seat`] for the 9-DoF vehicle-crew model (`k5`, `c5`).
///
/// # Errors
///
/// As [`optimise_seat`].
pub fn optimise_vehicle_seat(
    model: &VehicleCrew,
    road: &RoadInput,
    limits: &SeatLimits,
) -> Result<SeatOptimum, SeatError> {
    optimise_seat(model, road, limits)
}

/// The augmented-Lagrangian L-BFGS optimisation of `problem` from `start`.
///
/// # Errors
///
/// As [`optimise_seat`].
pub fn optimise<M: SeatModel>(
    problem: &SeatProblem<M>,
    start: [f64; 2],
) -> Result<SeatOptimum, SeatError> {
    let before = problem.evaluate(start)?;
    let evaluations = Cell::new(1);
    let map = BoxMap(problem.limits.log_bounds());
    let mut z = map.z(log_of(start));
    let mut lambda = 0.0;
    let mut mu = 10.0;
    let mut previous_violation = f64::INFINITY;
    // inexact inner solves while the multiplier is far off
    let mut tolerance = 1e-6;
    for outer in 1..=MAX_OUTER {
        let lagrangian = Lagrangian {
            problem,
            map,
            scale: before.head_aw,
            lambda,
            mu,
            cache: RefCell::new(None),
            evaluations: &evaluations,
        };
        let solver = LBFGS::new(MoreThuenteLineSearch::new(), 7)
            .with_tolerance_grad(tolerance)
            .and_then(|s| s.with_tolerance_cost(1e-13))
            .map_err(|e| SeatError::Solver(e.to_string()))?;
        let run = Executor::new(lagrangian, solver)
            .configure(|state| state.param(z.to_vec()).max_iters(200))
            .run()
            .map_err(|e| SeatError::Solver(e.to_string()))?;
        let best = run
            .state()
            .get_best_param()
            .ok_or_else(|| SeatError::Solver("L-BFGS returned no point".to_owned()))?;
        let moved = (best[0] - z[0]).abs().max((best[1] - z[1]).abs());
        z = [best[0], best[1]];
        let x = map.x(&z);
        let p = problem.evaluate([x[0].exp(), x[1].exp()])?;
        evaluations.set(evaluations.get() + 1);
        let g = p.travel_rms / problem.limits.travel_rms - 1.0;
        let violation = g.max(0.0);
        let new = (lambda + mu * g).max(0.0);
        let change = (new - lambda).abs();
        lambda = new;
        let complementary = lambda == 0.0 || g.abs() <= 10.0 * FEASIBILITY;
        if violation <= FEASIBILITY
            && complementary
            && (moved <= 1e-8 || change <= 1e-8)
            && tolerance <= TIGHT
        {
            return Ok(SeatOptimum {
                before,
                after: p,
                multipliers: [lambda, 0.0, 0.0, 0.0, 0.0],
                violation,
                outer_iterations: outer,
                evaluations: evaluations.get(),
            });
        }
        tolerance = if lambda == 0.0 && violation == 0.0 {
            TIGHT // the travel limit is not active: one tight solve is the last
        } else {
            (tolerance * 0.01).max(TIGHT)
        };
        if violation > 0.25 * previous_violation {
            mu = (mu * 10.0).min(MAX_MU);
        }
        previous_violation = violation;
        // a violation of 0.1 % that a penalty of 1e6 cannot remove (its
        // gradient would outweigh the objective's a thousandfold): infeasible
        if mu >= 1e6 && violation > 1e-3 {
            return Err(SeatError::Solver(format!(
                "the travel limit {} m cannot be met inside the bounds (violation {violation:e} at {:?})",
                problem.limits.travel_rms, p.seat
            )));
        }
    }
    Err(SeatError::Solver(format!(
        "no convergence in {MAX_OUTER} augmented-Lagrangian iterations"
    )))
}

/// The exact-penalty function `a_w/a_w0 + ρ max(0, σ/σ_max - 1)` in the
/// bounded variables `z` for a derivative-free check of the optimum (exact
/// for `ρ` above the multiplier).
struct Penalty<'a, M: SeatModel> {
    problem: &'a SeatProblem<M>,
    map: BoxMap,
    scale: f64,
    rho: f64,
}

impl<M: SeatModel> CostFunction for Penalty<'_, M> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, z: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        let x = self.map.x(z);
        let (head, travel) = self
            .problem
            .values([x[0].exp(), x[1].exp()])
            .map_err(|e| argmin::core::Error::msg(e.to_string()))?;
        let g = travel / self.problem.limits.travel_rms - 1.0;
        Ok(head / self.scale + self.rho * g.max(0.0))
    }
}

/// Nelder-Mead (argmin) on the exact penalty from `start`: a simplex of
/// `0.3` in `z`, restarted from its best vertex with a simplex ten times
/// smaller until it stops moving (a simplex can collapse on the penalty's
/// kink before it reaches the optimum along it). Returns the seat found.
///
/// # Errors
///
/// [`SeatError::Solver`] when Nelder-Mead fails; the model's errors.
pub fn nelder_mead<M: SeatModel>(
    problem: &SeatProblem<M>,
    start: [f64; 2],
    rho: f64,
) -> Result<[f64; 2], SeatError> {
    let scale = problem.values(problem.model.seat())?.0;
    let map = BoxMap(problem.limits.log_bounds());
    let mut z = map.z(log_of(start));
    let mut size = 0.3;
    for _ in 0..8 {
        let simplex = vec![z.to_vec(), vec![z[0] + size, z[1]], vec![z[0], z[1] + size]];
        let solver = NelderMead::new(simplex)
            .with_sd_tolerance(1e-13)
            .map_err(|e| SeatError::Solver(e.to_string()))?;
        let run = Executor::new(
            Penalty {
                problem,
                map,
                scale,
                rho,
            },
            solver,
        )
        .configure(|state| state.max_iters(1000))
        .run()
        .map_err(|e| SeatError::Solver(e.to_string()))?;
        let best = run
            .state()
            .get_best_param()
            .ok_or_else(|| SeatError::Solver("Nelder-Mead returned no point".to_owned()))?;
        let moved = (best[0] - z[0]).abs().max((best[1] - z[1]).abs());
        z = [best[0], best[1]];
        if moved < 1e-10 {
            break;
        }
        size = (size / 10.0).max(1e-6);
    }
    let x = map.x(&z);
    Ok([x[0].exp(), x[1].exp()])
}

/// One point of [`grid`]: the seat, `a_w` and the travel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridPoint {
    /// Seat `[stiffness, damping]`.
    pub seat: [f64; 2],
    /// Weighted r.m.s. of the objective output (m/s²).
    pub head_aw: f64,
    /// R.m.s. seat travel (m).
    pub travel_rms: f64,
}

/// The objective and travel on an `n × n` grid uniform in `(ln k, ln c)`
/// over the bounds (row-major in `k`).
///
/// # Errors
///
/// The model's errors.
pub fn grid<M: SeatModel>(problem: &SeatProblem<M>, n: usize) -> Result<Vec<GridPoint>, SeatError> {
    let [(k_lo, k_hi), (c_lo, c_hi)] = problem.limits.log_bounds();
    let at = |lo: f64, hi: f64, i: usize| (lo + (hi - lo) * i as f64 / (n - 1).max(1) as f64).exp();
    let mut points = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let seat = [at(k_lo, k_hi, i), at(c_lo, c_hi, j)];
            let (head_aw, travel_rms) = problem.values(seat)?;
            points.push(GridPoint {
                seat,
                head_aw,
                travel_rms,
            });
        }
    }
    Ok(points)
}
