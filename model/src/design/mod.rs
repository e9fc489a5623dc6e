//! Design optimisation over named parameters of any generated model.
//!
//! A [`Problem`] takes a model by value, the parameters to vary with their
//! bounds, one objective and any number of constraints ([`Criterion`]s:
//! [`RideRms`], [`StaticDeflection`], [`PeakOutput`]), and [`solve`](Problem::solve)s for the
//! constrained optimum with exact gradients.
//!
//! # The problem
//!
//! ```text
//! minimise    F(p)                      p = (p_1 .. p_n), the varied parameters
//! subject to  G_i(p) <= L_i             i = 1 .. m
//!             lo_j <= p_j <= hi_j       0 < lo_j < hi_j
//! ```
//!
//! * **Log scaling.** The variables are `x_j = ln p_j`, so the bounds are
//!   `ln lo_j <= x_j <= ln hi_j` and every parameter must be positive. In
//!   logarithms a unit step is a factor `e` whatever the parameter's size,
//!   and `∂F/∂x_j = p_j ∂F/∂p_j` is an elasticity: stiffnesses of `1e5` N/m
//!   and dampings of `1e3` N s/m are equally scaled.
//! * **Scaled functions.** The solver minimises `f(x) = F(p)/F(p₀)` (`p₀`
//!   the model's parameters on entry) subject to `c_i(x) = G_i(p)/L_i - 1
//!   <= 0`: every function is of order one at the start.
//! * **Gradients.** Each [`Criterion`] gives its value and `∂/∂p_j`;
//!   [`RideRms`] from the compiler's exact parameter derivatives by
//!   [`spectral_gradients`](crate::sensitivity::spectral_gradients), every
//!   r.m.s. on one road on one factorization per frequency.
//! * **Optimiser.** Sequential quadratic programming: at each iterate the
//!   convex QP `min ∇f'd + ½ d'Bd` subject to `c + ∇c'd <= t`, `t >= 0`
//!   (an elastic relaxation, penalised by `ρ t`, so that the QP is always
//!   feasible) and the bounds on `x + d`, solved by a primal-dual
//!   interior-point method; `B` a damped BFGS approximation of the
//!   Lagrangian's Hessian (Powell's damping keeps it positive definite);
//!   an Armijo line search on the l1 merit function `f + ν Σ max(0, c_i)`
//!   with a second-order correction of the full step (against the Maratos
//!   effect). Every trial point is inside the bounds.
//! * **Stop.** When the KKT residual
//!   `max(|∇f + Σ λ_i ∇c_i + ν_u - ν_l|_∞, max c_i⁺, max |λ_i c_i|, max |ν_j (x_j - bound_j)|)`
//!   of the scaled problem, with the multipliers of the last QP, is below
//!   [`Problem::tolerance`] ([`DEFAULT_TOLERANCE`], `1e-9`: relative to the
//!   objective at the start, per unit of `ln p`), or, when the line search
//!   finds no descent left at working precision, below
//!   [`STALL_FACTOR`] times it; at most [`MAX_ITERATIONS`] iterations.
//! * **Multipliers in the user's units.** For a constraint active at the
//!   optimum, [`ConstraintState::multiplier`] is `-dF*/dL_i = λ_i F(p₀)/L_i`:
//!   how much the objective would fall per unit of limit gained (m/s² per
//!   m for an acceleration under a travel limit). For a parameter on a
//!   bound, [`BoundState::multiplier`] is `|ν_j| F(p₀)/p_j`: how much the
//!   objective would fall per unit the bound moves outward.
//! * **Quadrature.** [`RideRms`] integrates on a fixed
//!   [`SpectralRule`] chosen at the start
//!   within [`RIDE_TOLERANCE`] of the adaptive
//!   [`ride_rms`](crate::comfort::ride_rms); at the optimum the rule is
//!   checked again ([`Optimum::quadrature_error`]) and, if above the
//!   tolerance, refined and the problem solved again from there.
//!
//! * **Cost.** Sizes are small (a few to ~20 parameters): the QP is dense,
//!   and the time is in the evaluations. On the 7-DoF truck of `lumped`'s
//!   `tests/design_ride.rs` (seat stiffness and damping and cab-mount
//!   damping, one travel limit) a solve takes 12 evaluations on a 208-node
//!   rule (`tests/design_scipy.py` solves the same problem with scipy's
//!   SLSQP; the performance guide has the timings). No dependency beyond
//!   `nalgebra`.
//!
//! # Examples
//!
//! A body on a spring and a damper over a class-C road at 20 m/s (`Body`
//! is a hand-written model with the parameters `k` and `c`; a model
//! declared with `lumped::model!` has the same methods generated): the
//! spring and damper that minimise the Wk-weighted r.m.s. acceleration
//! with the r.m.s. spring travel at most 1 cm.
//!
//! ```
//! use lumped_model::comfort::Weighting;
//! use lumped_model::design::{Problem, RideRms, Side};
//! use lumped_model::road::{Iso8608, RoadInput};
//! # use lumped_model::design::doc_support::Body;
//!
//! let road = RoadInput::iso8608(Iso8608::C, 20.0).wheel_at("road", 0.0);
//! let optimum = Problem::new(Body::default())
//!     .vary("k", 5_000.0, 100_000.0)
//!     .vary("c", 100.0, 10_000.0)
//!     .minimise(RideRms::new(&road, "acc").weighted(Weighting::Wk))
//!     .subject_to(RideRms::new(&road, "travel").at_most(0.01))
//!     .solve()?;
//! // the softest spring, and the damping that holds the travel at 1 cm
//! assert_eq!(optimum.bounds()[0].active, Some(Side::Lower));
//! assert!((optimum.value("c")? - 2021.29).abs() < 0.01);
//! let travel = &optimum.constraints()[0];
//! assert!(travel.active && (travel.value - 0.01).abs() < 1e-9);
//! assert!(optimum.kkt_residual() <= 1e-9);
//! # Ok::<(), lumped_model::Error>(())
//! ```
//!
//! The crate `lumped`'s `examples/ride.rs` and `tests/design_*.rs` optimise
//! models declared with `model!`.

mod criterion;
#[doc(hidden)]
pub mod doc_support;
mod peak;
mod sqp;
mod static_load;

use std::fmt;

pub use criterion::{Criterion, Evaluation, RIDE_TOLERANCE, RideRms};
pub use peak::{PEAK_STEP, PeakOutput};
pub use static_load::{STANDARD_GRAVITY, StaticDeflection};

use crate::sensitivity::LowRankSpectral;
use crate::sensitivity::SpectralRule;
use crate::state_space::names::position;
use crate::{Error, Result, SecondOrderModel};
use criterion::ride_values_by;

/// Default KKT tolerance of [`Problem::solve`] (scaled problem).
///
/// # Examples
///
/// ```
/// # let optimum = lumped_model::design::doc_support::solved()?;
/// assert!(optimum.kkt_residual() <= lumped_model::design::DEFAULT_TOLERANCE);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub const DEFAULT_TOLERANCE: f64 = 1e-9;
/// Constraint values within this of the limit (relative) and parameters
/// within this of a bound (in `ln p`) count as active.
///
/// # Examples
///
/// ```
/// # let optimum = lumped_model::design::doc_support::solved()?;
/// assert!((optimum.bounds()[0].value / 5_000.0).ln() <= lumped_model::design::ACTIVE_TOLERANCE);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub const ACTIVE_TOLERANCE: f64 = 1e-7;
/// A solve whose line search finds no descent left (the merit function
/// flat to working precision) ends with its point when the KKT residual is
/// within this factor of the tolerance ([`Optimum::kkt_residual`] says
/// how close), and with [`DesignError::NoConvergence`] otherwise.
///
/// # Examples
///
/// ```
/// assert_eq!(lumped_model::design::STALL_FACTOR, 1e3);
/// ```
pub const STALL_FACTOR: f64 = 1e3;
/// Most SQP iterations of one solve.
///
/// # Examples
///
/// ```
/// # let optimum = lumped_model::design::doc_support::solved()?;
/// assert!(optimum.iterations() <= lumped_model::design::MAX_ITERATIONS);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub const MAX_ITERATIONS: usize = 200;

/// What is wrong with a design problem.
///
/// # Examples
///
/// ```
/// use lumped_model::design::DesignError;
/// let e = DesignError::Infeasible { constraint: "ride_rms(travel)".into(), limit: 1e-4, best: 7e-4 };
/// assert_eq!(e.to_string(), "infeasible: constraint ride_rms(travel) <= 0.0001 cannot hold inside the bounds (best 0.0007)");
/// assert!(matches!(lumped_model::Error::from(e), lumped_model::Error::Design(_)));
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum DesignError {
    /// [`Problem::minimise`] was never called.
    NoObjective,
    /// No parameter to vary.
    NothingToVary,
    /// A parameter varied twice.
    DuplicateParameter {
        /// The parameter.
        parameter: String,
    },
    /// Bounds that are not `0 < lower < upper`, finite (log-scaled).
    Bounds {
        /// The parameter.
        parameter: String,
        /// Lower bound given.
        lower: f64,
        /// Upper bound given.
        upper: f64,
    },
    /// The model's value of a parameter is outside its bounds.
    StartOutsideBounds {
        /// The parameter.
        parameter: String,
        /// Its value in the model.
        value: f64,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// A constraint's limit that is not positive and finite.
    Limit {
        /// The constraint.
        constraint: String,
        /// The limit given.
        limit: f64,
    },
    /// A constraint without a limit (`RideRms::at_most`).
    NoLimit {
        /// The constraint.
        constraint: String,
    },
    /// An objective with a limit (a constraint passed to `minimise`).
    ObjectiveWithLimit {
        /// The objective.
        objective: String,
    },
    /// No design inside the bounds meets a constraint.
    Infeasible {
        /// The constraint.
        constraint: String,
        /// Its limit.
        limit: f64,
        /// Its smallest value inside the bounds (the other constraints
        /// ignored).
        best: f64,
    },
    /// A criterion's value is not positive and finite at the start.
    BadValue {
        /// The criterion.
        criterion: String,
        /// Its value.
        value: f64,
    },
    /// The optimum's quadrature rule is not within tolerance of the
    /// adaptive integral, even at the finest rule.
    Quadrature {
        /// The criterion.
        criterion: String,
        /// The relative difference.
        difference: f64,
    },
    /// The SQP stopped without meeting the KKT tolerance.
    NoConvergence {
        /// Iterations performed.
        iterations: usize,
        /// KKT residual reached.
        kkt_residual: f64,
    },
}

impl fmt::Display for DesignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DesignError::NoObjective => write!(f, "nothing to minimise (call minimise)"),
            DesignError::NothingToVary => write!(f, "no parameter to vary (call vary)"),
            DesignError::DuplicateParameter { parameter } => {
                write!(f, "parameter `{parameter}` varied twice")
            }
            DesignError::Bounds {
                parameter,
                lower,
                upper,
            } => write!(
                f,
                "parameter `{parameter}`: bounds [{lower}, {upper}] must be finite with 0 < lower < upper (log-scaled)"
            ),
            DesignError::StartOutsideBounds {
                parameter,
                value,
                lower,
                upper,
            } => write!(
                f,
                "parameter `{parameter}` = {value} is outside its bounds [{lower}, {upper}]"
            ),
            DesignError::Limit { constraint, limit } => write!(
                f,
                "constraint {constraint}: limit {limit} must be positive and finite"
            ),
            DesignError::NoLimit { constraint } => {
                write!(f, "constraint {constraint} has no limit (at_most)")
            }
            DesignError::ObjectiveWithLimit { objective } => write!(
                f,
                "objective {objective} has a limit: pass it to subject_to"
            ),
            DesignError::Infeasible {
                constraint,
                limit,
                best,
            } => write!(
                f,
                "infeasible: constraint {constraint} <= {limit} cannot hold inside the bounds (best {best})"
            ),
            DesignError::BadValue { criterion, value } => write!(
                f,
                "criterion {criterion} = {value} at the start: must be positive and finite"
            ),
            DesignError::Quadrature {
                criterion,
                difference,
            } => write!(
                f,
                "criterion {criterion}: the quadrature rule differs from the adaptive integral by {difference:e} at the optimum"
            ),
            DesignError::NoConvergence {
                iterations,
                kkt_residual,
            } => write!(
                f,
                "no convergence after {iterations} SQP iterations (KKT residual {kkt_residual:e})"
            ),
        }
    }
}

impl std::error::Error for DesignError {}

impl From<DesignError> for Error {
    fn from(e: DesignError) -> Self {
        Error::Design(e)
    }
}

/// A varied parameter and its bounds.
#[derive(Debug, Clone, PartialEq)]
struct Varied {
    name: String,
    lower: f64,
    upper: f64,
}

/// A design optimisation problem on the model `M` (see the [module
/// documentation](self) for the mathematics).
///
/// # Examples
///
/// ```
/// # use lumped_model::design::doc_support::Body;
/// use lumped_model::design::{DesignError, Problem};
/// let err = Problem::new(Body::default()).vary("k", 5e3, 1e5).solve().unwrap_err();
/// assert_eq!(err, DesignError::NoObjective.into());
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub struct Problem<M: SecondOrderModel> {
    model: M,
    varied: Vec<Varied>,
    objective: Option<Box<dyn Criterion<M>>>,
    constraints: Vec<Box<dyn Criterion<M>>>,
    tolerance: f64,
}

impl<M: SecondOrderModel> fmt::Debug for Problem<M> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Problem")
            .field("varied", &self.varied)
            .field("objective", &self.objective.as_ref().map(|o| o.name()))
            .field(
                "constraints",
                &self
                    .constraints
                    .iter()
                    .map(|c| c.name())
                    .collect::<Vec<_>>(),
            )
            .field("tolerance", &self.tolerance)
            .finish_non_exhaustive()
    }
}

impl<M: SecondOrderModel + Clone + 'static> Problem<M> {
    /// A problem on `model`, whose parameters are the starting design.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::design::Problem;
    /// use lumped_model::SecondOrderSystem;
    /// use nalgebra::DMatrix;
    ///
    /// let sys = SecondOrderSystem::new(DMatrix::from_element(1, 1, 1.0), DMatrix::zeros(1, 1), DMatrix::from_element(1, 1, 1.0))?;
    /// let err = Problem::new(sys).solve().unwrap_err();
    /// assert_eq!(err, lumped_model::design::DesignError::NoObjective.into());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn new(model: M) -> Self {
        Self {
            model,
            varied: Vec::new(),
            objective: None,
            constraints: Vec::new(),
            tolerance: DEFAULT_TOLERANCE,
        }
    }

    /// Varies the parameter `name` (one of the model's
    /// [`parameter_names`](SecondOrderModel::parameter_names)) within
    /// `[lower, upper]`, `0 < lower < upper` (log-scaled); its value in
    /// the model is the start.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::design::doc_support::Body;
    /// use lumped_model::comfort::Weighting;
    /// use lumped_model::design::{DesignError, Problem, RideRms};
    /// use lumped_model::road::{Iso8608, RoadInput};
    /// let road = RoadInput::iso8608(Iso8608::C, 20.0).wheel_at("road", 0.0);
    /// let err = Problem::new(Body::default())
    ///     .vary("k", 100_000.0, 5_000.0) // inverted
    ///     .minimise(RideRms::new(&road, "acc"))
    ///     .solve()
    ///     .unwrap_err();
    /// assert!(matches!(err, lumped_model::Error::Design(DesignError::Bounds { .. })));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn vary(mut self, name: &str, lower: f64, upper: f64) -> Self {
        self.varied.push(Varied {
            name: name.to_owned(),
            lower,
            upper,
        });
        self
    }

    /// Minimises `objective` (replacing any earlier one).
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::design::doc_support::Body;
    /// use lumped_model::comfort::Weighting;
    /// use lumped_model::design::{DesignError, Problem, RideRms};
    /// use lumped_model::road::{Iso8608, RoadInput};
    /// let road = RoadInput::iso8608(Iso8608::C, 20.0).wheel_at("road", 0.0);
    /// let err = Problem::new(Body::default())
    ///     .vary("k", 5_000.0, 100_000.0)
    ///     .minimise(RideRms::new(&road, "travel").at_most(0.01)) // a constraint
    ///     .solve()
    ///     .unwrap_err();
    /// assert!(matches!(err, lumped_model::Error::Design(DesignError::ObjectiveWithLimit { .. })));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn minimise(mut self, objective: impl Criterion<M> + 'static) -> Self {
        self.objective = Some(Box::new(objective));
        self
    }

    /// Adds the constraint `constraint <= its limit`.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::design::doc_support::Body;
    /// use lumped_model::comfort::Weighting;
    /// use lumped_model::design::{DesignError, Problem, RideRms};
    /// use lumped_model::road::{Iso8608, RoadInput};
    /// let road = RoadInput::iso8608(Iso8608::C, 20.0).wheel_at("road", 0.0);
    /// let err = Problem::new(Body::default())
    ///     .vary("k", 5_000.0, 100_000.0)
    ///     .minimise(RideRms::new(&road, "acc").weighted(Weighting::Wk))
    ///     .subject_to(RideRms::new(&road, "travel")) // no limit
    ///     .solve()
    ///     .unwrap_err();
    /// assert!(matches!(err, lumped_model::Error::Design(DesignError::NoLimit { .. })));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn subject_to(mut self, constraint: impl Criterion<M> + 'static) -> Self {
        self.constraints.push(Box::new(constraint));
        self
    }

    /// The KKT tolerance of the stop ([`DEFAULT_TOLERANCE`]).
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::design::doc_support::Body;
    /// use lumped_model::comfort::Weighting;
    /// use lumped_model::design::{DesignError, Problem, RideRms};
    /// use lumped_model::road::{Iso8608, RoadInput};
    /// let road = RoadInput::iso8608(Iso8608::C, 20.0).wheel_at("road", 0.0);
    /// let optimum = Problem::new(Body::default())
    ///     .vary("c", 100.0, 10_000.0)
    ///     .minimise(RideRms::new(&road, "acc").weighted(Weighting::Wk))
    ///     .tolerance(1e-6)
    ///     .solve()?;
    /// assert!(optimum.kkt_residual() <= 1e-6);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }

    fn checked(&self) -> Result<(Vec<f64>, Vec<f64>, Vec<f64>)> {
        if self.objective.is_none() {
            return Err(DesignError::NoObjective.into());
        }
        if self.varied.is_empty() {
            return Err(DesignError::NothingToVary.into());
        }
        let (mut x0, mut lo, mut hi) = (Vec::new(), Vec::new(), Vec::new());
        for (j, v) in self.varied.iter().enumerate() {
            if self.varied[..j].iter().any(|w| w.name == v.name) {
                return Err(DesignError::DuplicateParameter {
                    parameter: v.name.clone(),
                }
                .into());
            }
            let value = self.model.parameter(&v.name)?;
            if !(v.lower.is_finite() && v.upper.is_finite() && v.lower > 0.0 && v.lower < v.upper) {
                return Err(DesignError::Bounds {
                    parameter: v.name.clone(),
                    lower: v.lower,
                    upper: v.upper,
                }
                .into());
            }
            if !(value >= v.lower && value <= v.upper) {
                return Err(DesignError::StartOutsideBounds {
                    parameter: v.name.clone(),
                    value,
                    lower: v.lower,
                    upper: v.upper,
                }
                .into());
            }
            x0.push(value.ln());
            lo.push(v.lower.ln());
            hi.push(v.upper.ln());
        }
        if let Some(o) = &self.objective
            && o.limit().is_some()
        {
            return Err(DesignError::ObjectiveWithLimit {
                objective: o.name(),
            }
            .into());
        }
        for c in &self.constraints {
            match c.limit() {
                None => {
                    return Err(DesignError::NoLimit {
                        constraint: c.name(),
                    }
                    .into());
                }
                Some(l) if !(l.is_finite() && l > 0.0) => {
                    return Err(DesignError::Limit {
                        constraint: c.name(),
                        limit: l,
                    }
                    .into());
                }
                Some(_) => {}
            }
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(Error::InvalidArgument {
                name: "tolerance",
                reason: format!("must be positive and finite, got {}", self.tolerance),
            });
        }
        Ok((x0, lo, hi))
    }

    /// Solves the problem from the model's parameters.
    ///
    /// # Errors
    ///
    /// [`Error::Design`] with the [`DesignError`] naming what is wrong:
    /// no objective or parameter, a parameter twice, bounds that are not
    /// `0 < lower < upper`, a start outside its bounds, a constraint
    /// without a positive limit, an infeasible constraint (with its best
    /// value inside the bounds), no convergence; [`Error::UnknownName`]
    /// for a parameter or output the model lacks; the model's and the
    /// criteria's errors.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::design::doc_support::Body;
    /// use lumped_model::comfort::Weighting;
    /// use lumped_model::design::{DesignError, Problem, RideRms};
    /// use lumped_model::road::{Iso8608, RoadInput};
    /// let road = RoadInput::iso8608(Iso8608::C, 20.0).wheel_at("road", 0.0);
    /// let optimum = Problem::new(Body::default())
    ///     .vary("k", 5_000.0, 100_000.0)
    ///     .vary("c", 100.0, 10_000.0)
    ///     .minimise(RideRms::new(&road, "acc").weighted(Weighting::Wk))
    ///     .subject_to(RideRms::new(&road, "travel").at_most(0.01))
    ///     .solve()?;
    /// assert_eq!(optimum.active_constraints().count(), 1);
    /// assert!(optimum.kkt_residual() <= 1e-9);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn solve(self) -> Result<Optimum<M>> {
        let (x0, lower, upper) = self.checked()?;
        let Problem {
            model,
            varied,
            objective,
            constraints,
            tolerance,
        } = self;
        let names: Vec<String> = varied.iter().map(|v| v.name.clone()).collect();
        let mut criteria: Vec<Box<dyn Criterion<M>>> = Vec::with_capacity(1 + constraints.len());
        criteria.extend(objective);
        criteria.extend(constraints);
        let mut engine = Engine::new(model, names, criteria)?;
        engine.bounds = varied.iter().map(|v| (v.lower, v.upper)).collect();
        let start = engine.values(&x0)?;
        for (i, v) in start.iter().enumerate() {
            if !(v.value.is_finite() && v.value > 0.0) {
                return Err(DesignError::BadValue {
                    criterion: engine.criteria[i].name(),
                    value: v.value,
                }
                .into());
            }
        }
        let scale = start[0].value;
        let settings = sqp::Settings {
            tolerance,
            max_iterations: MAX_ITERATIONS,
        };
        let mut x = x0.clone();
        let mut iterations = 0;
        let mut evaluations = 0;
        let mut solves = 0;
        loop {
            solves += 1;
            let mut eval = |x: &[f64]| engine.point(x, scale);
            let s = sqp::solve(&mut eval, &x, &lower, &upper, settings)?;
            iterations += s.iterations;
            evaluations += s.evaluations;
            match s.status {
                sqp::Status::Converged => {}
                sqp::Status::Infeasible => return Err(engine.infeasible(&s, &lower, &upper)),
                sqp::Status::Stalled => {
                    if s.point.c.iter().any(|c| *c > 1e-6) {
                        return Err(engine.infeasible(&s, &lower, &upper));
                    }
                    // no descent left at working precision, within
                    // STALL_FACTOR of the tolerance: the optimum, its
                    // residual reported
                    if s.kkt.is_nan() || s.kkt > STALL_FACTOR * tolerance {
                        return Err(DesignError::NoConvergence {
                            iterations,
                            kkt_residual: s.kkt,
                        }
                        .into());
                    }
                }
            }
            x.clone_from(&s.point.x);
            let model = engine.model_at(&x)?;
            let (difference, refined) = engine.verify(&x, &model)?;
            if refined && solves < 4 {
                continue;
            }
            if difference.1 > engine.tolerance_of(difference.0) {
                return Err(DesignError::Quadrature {
                    criterion: engine.criteria[difference.0].name(),
                    difference: difference.1,
                }
                .into());
            }
            return Ok(engine.optimum(
                model,
                &s,
                scale,
                &lower,
                &upper,
                iterations,
                evaluations,
                difference.1,
            ));
        }
    }
}

/// One group of [`RideRms`] on one road: one rule, one spectral call.
struct RideGroup {
    members: Vec<usize>,
    rule: SpectralRule,
    weights: Vec<Option<Vec<f64>>>,
    /// The rule's per-node solutions at a base design, updated at the
    /// others (the varied parameters touch few coordinates).
    low_rank: LowRankSpectral,
}

/// How many evaluated points an [`Engine`] remembers.
const REMEMBERED: usize = 4;

/// The evaluations of a problem.
struct Engine<M: SecondOrderModel> {
    model: M,
    names: Vec<String>,
    criteria: Vec<Box<dyn Criterion<M>>>,
    groups: Vec<RideGroup>,
    /// The bounds as given.
    bounds: Vec<(f64, f64)>,
    /// The last points evaluated and their values (at most
    /// [`REMEMBERED`]): the SQP's start, the optimum's check and the
    /// infeasibility search ask for them again.
    last: Vec<(Vec<f64>, Vec<Evaluation>)>,
}

impl<M: SecondOrderModel + Clone + 'static> Engine<M> {
    fn new(model: M, names: Vec<String>, mut criteria: Vec<Box<dyn Criterion<M>>>) -> Result<Self> {
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let mut groups: Vec<RideGroup> = Vec::new();
        let mut grouped = vec![false; criteria.len()];
        for i in 0..criteria.len() {
            if grouped[i] {
                continue;
            }
            let Some(r) = criteria[i].as_ride_rms() else {
                continue;
            };
            let members: Vec<usize> = (i..criteria.len())
                .filter(|&k| {
                    criteria[k]
                        .as_ride_rms()
                        .is_some_and(|o| o.road() == r.road())
                })
                .collect();
            let outputs: Vec<(&str, Option<crate::comfort::Weighting>)> = members
                .iter()
                .filter_map(|&k| {
                    criteria[k]
                        .as_ride_rms()
                        .map(|o| (o.output(), o.weighting()))
                })
                .collect();
            let tolerance = members
                .iter()
                .filter_map(|&k| criteria[k].as_ride_rms().map(RideRms::rule_tolerance))
                .fold(f64::INFINITY, f64::min);
            let rule = SpectralRule::for_ride(&model, r.road(), &outputs, tolerance)?;
            let weights = outputs.iter().map(|(_, w)| rule.weights(*w)).collect();
            for &k in &members {
                grouped[k] = true;
            }
            groups.push(RideGroup {
                members,
                rule,
                weights,
                low_rank: LowRankSpectral::new(),
            });
        }
        for (i, c) in criteria.iter_mut().enumerate() {
            if !grouped[i] {
                c.prepare(&model, &refs)?;
            }
        }
        Ok(Self {
            model,
            names,
            criteria,
            groups,
            bounds: Vec::new(),
            last: Vec::new(),
        })
    }

    fn model_at(&self, x: &[f64]) -> Result<M> {
        let mut m = self.model.clone();
        for (name, x) in self.names.iter().zip(x) {
            m = m.with_parameter(name, x.exp())?;
        }
        Ok(m)
    }

    /// Every criterion's value and gradient by `p` at `x = ln p`.
    fn values(&mut self, x: &[f64]) -> Result<Vec<Evaluation>> {
        if let Some((_, v)) = self.last.iter().find(|(at, _)| at.as_slice() == x) {
            return Ok(v.clone());
        }
        let model = self.model_at(x)?;
        let v = self.values_of(&model)?;
        if self.last.len() == REMEMBERED {
            self.last.remove(0);
        }
        self.last.push((x.to_vec(), v.clone()));
        Ok(v)
    }

    fn values_of(&mut self, model: &M) -> Result<Vec<Evaluation>> {
        let refs: Vec<&str> = self.names.iter().map(String::as_str).collect();
        let mut out: Vec<Option<Evaluation>> = vec![None; self.criteria.len()];
        let criteria = &self.criteria;
        for g in &mut self.groups {
            let outputs: Vec<(&str, Option<&[f64]>)> = g
                .members
                .iter()
                .zip(&g.weights)
                .filter_map(|(&k, w)| {
                    criteria[k]
                        .as_ride_rms()
                        .map(|o| (o.output(), w.as_deref()))
                })
                .collect();
            let v = ride_values_by(model, &g.rule, &outputs, &refs, Some(&mut g.low_rank))?;
            for (&k, e) in g.members.iter().zip(v) {
                out[k] = Some(e);
            }
        }
        let mut all = Vec::with_capacity(out.len());
        for (k, o) in out.into_iter().enumerate() {
            match o {
                Some(e) => all.push(e),
                None => all.push(self.criteria[k].evaluate(model, &refs)?),
            }
        }
        Ok(all)
    }

    /// The scaled problem's point at `x`.
    fn point(&mut self, x: &[f64], scale: f64) -> Result<sqp::Point> {
        let v = self.values(x)?;
        let p: Vec<f64> = x.iter().map(|x| x.exp()).collect();
        let log_gradient = |e: &Evaluation, s: f64| -> Vec<f64> {
            e.gradient.iter().zip(&p).map(|(g, p)| g * p / s).collect()
        };
        let mut c = Vec::with_capacity(v.len() - 1);
        let mut a = Vec::with_capacity(v.len() - 1);
        for (k, e) in v.iter().enumerate().skip(1) {
            let limit = self.criteria[k].limit().unwrap_or(1.0);
            c.push(e.value / limit - 1.0);
            a.push(log_gradient(e, limit));
        }
        Ok(sqp::Point {
            x: x.to_vec(),
            f: v[0].value / scale,
            g: log_gradient(&v[0], scale),
            c,
            a,
        })
    }

    fn tolerance_of(&self, k: usize) -> f64 {
        self.criteria[k]
            .as_ride_rms()
            .map_or(RIDE_TOLERANCE, RideRms::rule_tolerance)
    }

    /// The largest relative difference of a criterion against its
    /// reference at `model` (`(criterion, difference)`), and whether a rule
    /// was refined.
    fn verify(&mut self, x: &[f64], model: &M) -> Result<((usize, f64), bool)> {
        let mut worst = (0, 0.0);
        let mut refined = false;
        // the rule's values at the optimum: the last evaluation's
        let values = self.values(x)?;
        for g in &mut self.groups {
            let mut refine = false;
            for &k in &g.members {
                let Some(r) = self.criteria[k].as_ride_rms() else {
                    continue;
                };
                let v = &values[k];
                let exact =
                    crate::comfort::ride_rms(model, g.rule.road(), r.output(), r.weighting())?;
                let e = (v.value / exact - 1.0).abs();
                if e > worst.1 {
                    worst = (k, e);
                }
                refine |= e > r.rule_tolerance();
            }
            if refine && g.rule.level() < crate::sensitivity::MAX_LEVEL {
                g.rule = SpectralRule::with_band(
                    model,
                    g.rule.road(),
                    g.rule.level() + 1,
                    g.rule.band(),
                )?;
                let rule = &g.rule;
                g.weights = g
                    .members
                    .iter()
                    .map(|&k| {
                        self.criteria[k]
                            .as_ride_rms()
                            .and_then(|r| rule.weights(r.weighting()))
                    })
                    .collect();
                g.low_rank = LowRankSpectral::new();
                refined = true;
            }
        }
        let grouped: Vec<usize> = self.groups.iter().flat_map(|g| g.members.clone()).collect();
        for (k, c) in self.criteria.iter_mut().enumerate() {
            if grouped.contains(&k) {
                continue;
            }
            let (e, r) = c.verify(model)?;
            if e > worst.1 {
                worst = (k, e);
            }
            refined |= r;
        }
        if refined {
            self.last.clear();
        }
        Ok((worst, refined))
    }

    /// The error of an infeasible problem: the most violated constraint at
    /// `s`, and its smallest value inside the bounds.
    fn infeasible(&mut self, s: &sqp::Solution, lower: &[f64], upper: &[f64]) -> Error {
        let (i, _) = s
            .point
            .c
            .iter()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |m, (i, c)| if *c > m.1 { (i, *c) } else { m },
            );
        let k = i + 1;
        let limit = self.criteria[k].limit().unwrap_or(f64::NAN);
        let name = self.criteria[k].name();
        // minimise the constraint alone over the bounds
        let mut eval = |x: &[f64]| -> Result<sqp::Point> {
            let v = self.values(x)?;
            let p: Vec<f64> = x.iter().map(|x| x.exp()).collect();
            Ok(sqp::Point {
                x: x.to_vec(),
                f: v[k].value / limit,
                g: v[k]
                    .gradient
                    .iter()
                    .zip(&p)
                    .map(|(g, p)| g * p / limit)
                    .collect(),
                c: Vec::new(),
                a: Vec::new(),
            })
        };
        let best = sqp::solve(
            &mut eval,
            &s.point.x,
            lower,
            upper,
            sqp::Settings {
                tolerance: 1e-9,
                max_iterations: MAX_ITERATIONS,
            },
        )
        .map_or((s.point.c[i] + 1.0) * limit, |b| b.point.f * limit);
        DesignError::Infeasible {
            constraint: name,
            limit,
            best,
        }
        .into()
    }

    #[allow(clippy::too_many_arguments)]
    fn optimum(
        &mut self,
        model: M,
        s: &sqp::Solution,
        scale: f64,
        lower: &[f64],
        upper: &[f64],
        iterations: usize,
        evaluations: usize,
        quadrature_error: f64,
    ) -> Optimum<M> {
        let values: Vec<f64> = s.point.x.iter().map(|x| x.exp()).collect();
        let bounds = self
            .names
            .iter()
            .enumerate()
            .map(|(j, name)| {
                let at_lower = s.point.x[j] - lower[j] <= ACTIVE_TOLERANCE;
                let at_upper = upper[j] - s.point.x[j] <= ACTIVE_TOLERANCE;
                BoundState {
                    parameter: name.clone(),
                    value: values[j],
                    lower: self.bounds.get(j).map_or(lower[j].exp(), |b| b.0),
                    upper: self.bounds.get(j).map_or(upper[j].exp(), |b| b.1),
                    active: if at_lower {
                        Some(Side::Lower)
                    } else if at_upper {
                        Some(Side::Upper)
                    } else {
                        None
                    },
                    multiplier: s.bounds[j].abs() * scale / values[j],
                }
            })
            .collect();
        let constraints = s
            .point
            .c
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let k = i + 1;
                let limit = self.criteria[k].limit().unwrap_or(f64::NAN);
                ConstraintState {
                    name: self.criteria[k].name(),
                    value: (c + 1.0) * limit,
                    limit,
                    active: c.abs() <= ACTIVE_TOLERANCE
                        || s.lambda[i] > 0.0 && *c > -ACTIVE_TOLERANCE,
                    multiplier: s.lambda[i] * scale / limit,
                }
            })
            .collect();
        Optimum {
            model,
            parameters: self.names.clone(),
            values,
            objective: s.point.f * scale,
            start_objective: scale,
            bounds,
            constraints,
            kkt_residual: s.kkt,
            iterations,
            evaluations,
            quadrature_error,
        }
    }
}

/// Which bound of a parameter.
///
/// # Examples
///
/// ```
/// # let optimum = lumped_model::design::doc_support::solved()?;
/// use lumped_model::design::Side;
/// assert_eq!(optimum.bounds()[0].active, Some(Side::Lower));
/// assert_eq!(optimum.bounds()[1].active, None);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The lower bound.
    Lower,
    /// The upper bound.
    Upper,
}

/// A varied parameter at the optimum.
///
/// # Examples
///
/// ```
/// # let optimum = lumped_model::design::doc_support::solved()?;
/// let c = &optimum.bounds()[1];
/// assert_eq!((c.parameter.as_str(), c.lower, c.upper), ("c", 100.0, 10_000.0));
/// assert_eq!(c.multiplier, 0.0_f64.max(c.multiplier)); // non-negative
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct BoundState {
    /// The parameter.
    pub parameter: String,
    /// Its optimal value.
    pub value: f64,
    /// Its lower bound.
    pub lower: f64,
    /// Its upper bound.
    pub upper: f64,
    /// The bound it is on (within [`ACTIVE_TOLERANCE`] in `ln p`), if any.
    pub active: Option<Side>,
    /// How much the objective would fall per unit (of the parameter) the
    /// active bound moves outward, `|ν_j| F(p₀)/p_j`; 0 off the bounds.
    pub multiplier: f64,
}

/// A constraint at the optimum.
///
/// # Examples
///
/// ```
/// # let optimum = lumped_model::design::doc_support::solved()?;
/// let travel = &optimum.constraints()[0];
/// assert_eq!(travel.limit, 0.01);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ConstraintState {
    /// The constraint's name ([`Criterion::name`]).
    pub name: String,
    /// Its value at the optimum.
    pub value: f64,
    /// Its limit.
    pub limit: f64,
    /// Whether it holds with equality (within [`ACTIVE_TOLERANCE`], relative).
    pub active: bool,
    /// How much the objective would fall per unit the limit rises,
    /// `λ_i F(p₀)/L_i`; 0 for an inactive constraint.
    pub multiplier: f64,
}

/// The solution of a [`Problem`].
///
/// # Examples
///
/// ```
/// # let optimum = lumped_model::design::doc_support::solved()?;
/// println!("k = {} N/m, a_w = {} m/s²", optimum.value("k")?, optimum.objective());
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum<M> {
    model: M,
    parameters: Vec<String>,
    values: Vec<f64>,
    objective: f64,
    start_objective: f64,
    bounds: Vec<BoundState>,
    constraints: Vec<ConstraintState>,
    kkt_residual: f64,
    iterations: usize,
    evaluations: usize,
    quadrature_error: f64,
}

impl<M> Optimum<M> {
    /// The optimal value of the varied parameter `name`.
    ///
    /// # Errors
    ///
    /// [`Error::UnknownName`] (`kind: "varied parameter"`) for a parameter
    /// that was not varied.
    ///
    /// # Examples
    ///
    /// ```
    /// # let optimum = lumped_model::design::doc_support::solved()?;
    /// assert!((optimum.value("k")? / 5_000.0 - 1.0).abs() < 1e-9); // on its lower bound
    /// assert!(optimum.value("m").is_err()); // not varied
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn value(&self, name: &str) -> Result<f64> {
        let j = position("varied parameter", &self.parameters, name)?;
        Ok(self.values[j])
    }

    /// The varied parameters' names and optimal values, in the order varied.
    ///
    /// # Examples
    ///
    /// ```
    /// # let optimum = lumped_model::design::doc_support::solved()?;
    /// let names: Vec<&str> = optimum.values().map(|(name, _)| name).collect();
    /// assert_eq!(names, ["k", "c"]);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn values(&self) -> impl Iterator<Item = (&str, f64)> {
        self.parameters
            .iter()
            .map(String::as_str)
            .zip(self.values.iter().copied())
    }

    /// The objective at the optimum (its own unit).
    pub fn objective(&self) -> f64 {
        self.objective
    }

    /// The objective at the start.
    pub fn start_objective(&self) -> f64 {
        self.start_objective
    }

    /// The model with the optimal parameters.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The model with the optimal parameters, by value.
    ///
    /// # Examples
    ///
    /// ```
    /// # let optimum = lumped_model::design::doc_support::solved()?;
    /// let body = optimum.into_model();
    /// assert!(body.c > 100.0 && body.c < 10_000.0);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn into_model(self) -> M {
        self.model
    }

    /// The KKT residual of the scaled problem at the optimum (see the
    /// [module documentation](self)).
    pub fn kkt_residual(&self) -> f64 {
        self.kkt_residual
    }

    /// Every varied parameter: value, bounds, active bound and multiplier.
    pub fn bounds(&self) -> &[BoundState] {
        &self.bounds
    }

    /// The parameters on a bound.
    ///
    /// # Examples
    ///
    /// ```
    /// # let optimum = lumped_model::design::doc_support::solved()?;
    /// let on: Vec<&str> = optimum.active_bounds().map(|b| b.parameter.as_str()).collect();
    /// assert_eq!(on, ["k"]);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn active_bounds(&self) -> impl Iterator<Item = &BoundState> {
        self.bounds.iter().filter(|b| b.active.is_some())
    }

    /// Every constraint: value, limit, whether active, multiplier.
    pub fn constraints(&self) -> &[ConstraintState] {
        &self.constraints
    }

    /// The constraints that hold with equality.
    ///
    /// # Examples
    ///
    /// ```
    /// # let optimum = lumped_model::design::doc_support::solved()?;
    /// assert_eq!(optimum.active_constraints().count(), 1);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn active_constraints(&self) -> impl Iterator<Item = &ConstraintState> {
        self.constraints.iter().filter(|c| c.active)
    }

    /// What decides the optimum, in words: each active bound (`"k on its
    /// lower bound"`) and each active constraint (its name), in the order
    /// given; empty for an interior optimum (decided by the objective
    /// alone). A design on a bound is one the bound chose: moving the bound
    /// moves the optimum (by the multiplier's rate).
    ///
    /// # Examples
    ///
    /// ```
    /// # let optimum = lumped_model::design::doc_support::solved()?;
    /// assert_eq!(optimum.decided_by(), ["k on its lower bound", "ride_rms(travel)"]);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn decided_by(&self) -> Vec<String> {
        let bounds = self.active_bounds().map(|b| {
            let side = match b.active {
                Some(Side::Upper) => "upper",
                _ => "lower",
            };
            format!("{} on its {side} bound", b.parameter)
        });
        bounds
            .chain(self.active_constraints().map(|c| c.name.clone()))
            .collect()
    }

    /// SQP iterations (over every solve).
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// Evaluations of the criteria with their gradients.
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// The largest relative difference, at the optimum, between a
    /// criterion's value as optimised and its reference (a [`RideRms`]'s
    /// rule against the adaptive `ride_rms`).
    pub fn quadrature_error(&self) -> f64 {
        self.quadrature_error
    }
}

/// A summary: the objective (and where it started), each varied parameter's
/// value, marked `(on its lower bound)` or `(on its upper bound)` with the
/// bound's multiplier when active, the active constraints with their
/// values, limits and multipliers, then the iterations, evaluations and KKT
/// residual.
///
/// # Examples
///
/// ```
/// # let optimum = lumped_model::design::doc_support::solved()?;
/// let text = optimum.to_string();
/// assert!(text.starts_with("objective: "));
/// assert!(text.contains("  k = 5000 (on its lower bound, multiplier "));
/// assert!(text.contains("  c = 2021\n"));
/// assert!(text.contains("  ride_rms(travel) = 0.01000 (limit 0.01000), multiplier "));
/// assert!(text.contains("KKT residual "));
/// # Ok::<(), lumped_model::Error>(())
/// ```
impl<M> fmt::Display for Optimum<M> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use crate::display::sig4;
        writeln!(
            f,
            "objective: {} (from {} at the start)",
            sig4(self.objective),
            sig4(self.start_objective),
        )?;
        writeln!(f, "parameters:")?;
        for (name, value) in self.values() {
            write!(f, "  {name} = {}", sig4(value))?;
            let bound = self.bounds.iter().find(|b| b.parameter == name);
            if let Some(b) = bound {
                let side = match b.active {
                    Some(Side::Lower) => Some("lower"),
                    Some(Side::Upper) => Some("upper"),
                    None => None,
                };
                if let Some(side) = side {
                    write!(
                        f,
                        " (on its {side} bound, multiplier {})",
                        sig4(b.multiplier)
                    )?;
                }
            }
            writeln!(f)?;
        }
        writeln!(f, "active constraints:")?;
        let mut any = false;
        for c in self.active_constraints() {
            any = true;
            writeln!(
                f,
                "  {} = {} (limit {}), multiplier {}",
                c.name,
                sig4(c.value),
                sig4(c.limit),
                sig4(c.multiplier),
            )?;
        }
        if !any {
            writeln!(f, "  none")?;
        }
        writeln!(
            f,
            "{} iterations, {} evaluations, KKT residual {}",
            self.iterations,
            self.evaluations,
            sig4(self.kkt_residual),
        )
    }
}
