//! What a design problem minimises or limits: the [`Criterion`] trait and
//! its first implementation, [`RideRms`].

use crate::comfort::Weighting;
use crate::road::RoadInput;
use crate::sensitivity::{LowRankSpectral, SpectralOutput, SpectralRule, spectral_gradients};
use crate::{Error, Result, SecondOrderModel};

/// A criterion's value at one design and its gradient with respect to the
/// varied parameters (in the user's units: `∂value/∂p_j`, in the order the
/// parameters were given).
///
/// # Examples
///
/// ```
/// use lumped_model::design::Evaluation;
/// let e = Evaluation { value: 0.5, gradient: vec![-1e-5, 2e-4] };
/// assert_eq!(e.gradient.len(), 2);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The value (an r.m.s., a frequency, a mass...).
    pub value: f64,
    /// `∂value/∂p_j` for each varied parameter.
    pub gradient: Vec<f64>,
}

/// A smooth function of a model that a [`Problem`](super::Problem)
/// minimises ([`minimise`](super::Problem::minimise)) or keeps below a limit
/// ([`subject_to`](super::Problem::subject_to), with `value <= limit()`).
///
/// Implement it for criteria of your own: a name for messages, the value
/// and its gradient by the varied parameters (exact if possible:
/// [`SecondOrderModel::derivative`] gives the model's exact parameter
/// derivatives), and, for a constraint, the limit. Values must be positive
/// for an objective (it is scaled by its value at the start) and for a
/// constraint (it is read as `value / limit - 1 <= 0`).
///
/// # Examples
///
/// The static deflection of a spring under a load, limited:
///
/// ```
/// use lumped_model::design::{Criterion, Evaluation};
/// use lumped_model::{Result, SecondOrderModel};
///
/// struct Sag { load: f64, limit: f64 }
/// impl<M: SecondOrderModel> Criterion<M> for Sag {
///     fn name(&self) -> String { "sag".into() }
///     fn limit(&self) -> Option<f64> { Some(self.limit) }
///     fn evaluate(&mut self, model: &M, parameters: &[&str]) -> Result<Evaluation> {
///         let k = model.parameter("k")?;
///         let gradient = parameters
///             .iter()
///             .map(|p| if *p == "k" { -self.load / (k * k) } else { 0.0 })
///             .collect();
///         Ok(Evaluation { value: self.load / k, gradient })
///     }
/// }
/// let sag = Sag { load: 100.0, limit: 0.01 };
/// assert_eq!(Criterion::<lumped_model::SecondOrderSystem>::limit(&sag), Some(0.01));
/// ```
pub trait Criterion<M: SecondOrderModel> {
    /// A name for results and errors (`"ride_rms(seat_acc, Wk)"`).
    fn name(&self) -> String;

    /// The limit of a constraint `value <= limit`; `None` for an objective.
    fn limit(&self) -> Option<f64> {
        None
    }

    /// Called once at the starting design, before any evaluation: build
    /// what the evaluations share (a quadrature rule). The default does
    /// nothing.
    ///
    /// # Errors
    ///
    /// Whatever makes the criterion unusable on this model (an unknown
    /// output).
    fn prepare(&mut self, model: &M, parameters: &[&str]) -> Result<()> {
        let _ = (model, parameters);
        Ok(())
    }

    /// The value at `model` and its gradient by `parameters`.
    ///
    /// # Errors
    ///
    /// The model's or the criterion's errors at this design.
    fn evaluate(&mut self, model: &M, parameters: &[&str]) -> Result<Evaluation>;

    /// At the optimum: the relative difference between the value the
    /// optimisation used and a reference (for [`RideRms`], its quadrature
    /// rule against the adaptive [`ride_rms`](crate::comfort::ride_rms)),
    /// and whether a finer approximation was made for a new solve (when
    /// the difference is above the criterion's tolerance). The default:
    /// exact, `(0, false)`.
    ///
    /// # Errors
    ///
    /// The reference's errors.
    fn verify(&mut self, model: &M) -> Result<(f64, bool)> {
        let _ = model;
        Ok((0.0, false))
    }

    /// The [`RideRms`] this is, if it is one: a problem evaluates every
    /// r.m.s. on one road on one factorization per frequency.
    #[doc(hidden)]
    fn as_ride_rms(&self) -> Option<&RideRms> {
        None
    }
}

/// Default relative tolerance of a [`RideRms`]'s quadrature rule against
/// [`ride_rms`](crate::comfort::ride_rms), at the start and at the optimum.
///
/// # Examples
///
/// ```
/// use lumped_model::design::{RideRms, RIDE_TOLERANCE};
/// use lumped_model::road::{Iso8608, RoadInput};
/// let road = RoadInput::iso8608(Iso8608::C, 15.0).wheel_at("w", 0.0);
/// assert_eq!(RideRms::new(&road, "x").rule_tolerance(), RIDE_TOLERANCE);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub const RIDE_TOLERANCE: f64 = 1e-6;

/// The r.m.s. of a model's output under a stationary random road,
/// optionally frequency weighted: the integral of
/// [`ride_rms`](crate::comfort::ride_rms) on a fixed [`SpectralRule`]
/// chosen at the starting design (the coarsest level within
/// [`tolerance`](Self::tolerance) of `ride_rms`, [`RIDE_TOLERANCE`] by
/// default) and checked again at the optimum, its exact gradient from
/// [`spectral_gradients`].
///
/// # Examples
///
/// ```
/// use lumped_model::comfort::Weighting;
/// use lumped_model::design::RideRms;
/// use lumped_model::road::{Iso8608, RoadInput};
///
/// let road = RoadInput::iso8608(Iso8608::C, 15.0).wheel_at("front", 0.0);
/// let travel = RideRms::new(&road, "seat_travel").at_most(0.02);
/// assert_eq!(travel.limit_value(), Some(0.02));
/// let comfort = RideRms::new(&road, "seat_acc").weighted(Weighting::Wk);
/// assert_eq!(comfort.output(), "seat_acc");
/// assert_eq!(comfort.weighting(), Some(Weighting::Wk));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RideRms {
    road: RoadInput,
    output: String,
    weighting: Option<Weighting>,
    limit: Option<f64>,
    tolerance: f64,
    rule: Option<SpectralRule>,
}

impl RideRms {
    /// The unweighted r.m.s. of `output` under `road` (copied).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::comfort::Weighting;
    /// use lumped_model::design::RideRms;
    /// use lumped_model::road::{Iso8608, RoadInput};
    /// let road = RoadInput::iso8608(Iso8608::C, 15.0).wheel_at("road", 0.0);
    /// let r = RideRms::new(&road, "acc");
    /// assert_eq!((r.output(), r.weighting(), r.limit_value()), ("acc", None, None));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn new(road: &RoadInput, output: &str) -> Self {
        Self {
            road: road.clone(),
            output: output.to_owned(),
            weighting: None,
            limit: None,
            tolerance: RIDE_TOLERANCE,
            rule: None,
        }
    }

    /// Frequency weighted by `weighting` (ISO 2631-1 `Wk` for vertical
    /// whole-body vibration).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::comfort::Weighting;
    /// use lumped_model::design::RideRms;
    /// use lumped_model::road::{Iso8608, RoadInput};
    /// let road = RoadInput::iso8608(Iso8608::C, 15.0).wheel_at("road", 0.0);
    /// assert_eq!(RideRms::new(&road, "acc").weighted(Weighting::Wk).weighting(), Some(Weighting::Wk));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn weighted(mut self, weighting: Weighting) -> Self {
        self.weighting = Some(weighting);
        self
    }

    /// A constraint: the r.m.s. at most `limit` (the output's unit).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::comfort::Weighting;
    /// use lumped_model::design::RideRms;
    /// use lumped_model::road::{Iso8608, RoadInput};
    /// let road = RoadInput::iso8608(Iso8608::C, 15.0).wheel_at("road", 0.0);
    /// assert_eq!(RideRms::new(&road, "travel").at_most(0.01).limit_value(), Some(0.01));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn at_most(mut self, limit: f64) -> Self {
        self.limit = Some(limit);
        self
    }

    /// The relative tolerance of the quadrature rule against `ride_rms`.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::comfort::Weighting;
    /// use lumped_model::design::RideRms;
    /// use lumped_model::road::{Iso8608, RoadInput};
    /// let road = RoadInput::iso8608(Iso8608::C, 15.0).wheel_at("road", 0.0);
    /// assert_eq!(RideRms::new(&road, "acc").tolerance(1e-8).rule_tolerance(), 1e-8);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }

    /// The output.
    pub fn output(&self) -> &str {
        &self.output
    }

    /// The weighting.
    pub fn weighting(&self) -> Option<Weighting> {
        self.weighting
    }

    /// The limit, for a constraint.
    pub fn limit_value(&self) -> Option<f64> {
        self.limit
    }

    /// The road.
    pub fn road(&self) -> &RoadInput {
        &self.road
    }

    /// The relative tolerance of the rule.
    pub fn rule_tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The quadrature rule, once prepared.
    pub fn rule(&self) -> Option<&SpectralRule> {
        self.rule.as_ref()
    }

    pub(crate) fn label(&self) -> String {
        match self.weighting {
            Some(w) => format!("ride_rms({}, {w:?})", self.output),
            None => format!("ride_rms({})", self.output),
        }
    }
}

/// The r.m.s. values and gradients (by `parameters`) of several outputs on
/// one rule: `sqrt(J)` and `∂J/∂p / (2 sqrt(J))`.
pub(crate) fn ride_values<M: SecondOrderModel + ?Sized>(
    model: &M,
    rule: &SpectralRule,
    outputs: &[(&str, Option<&[f64]>)],
    parameters: &[&str],
) -> Result<Vec<Evaluation>> {
    ride_values_by(model, rule, outputs, parameters, None)
}

/// [`ride_values`], by the updates of `low_rank` when given (its bases
/// built on the first call, for this rule, outputs and parameters).
pub(crate) fn ride_values_by<M: SecondOrderModel + ?Sized>(
    model: &M,
    rule: &SpectralRule,
    outputs: &[(&str, Option<&[f64]>)],
    parameters: &[&str],
    low_rank: Option<&mut LowRankSpectral>,
) -> Result<Vec<Evaluation>> {
    let spectral: Vec<SpectralOutput<'_>> = outputs
        .iter()
        .map(|(name, weights)| SpectralOutput {
            name,
            weights: *weights,
        })
        .collect();
    let all = match low_rank {
        Some(l) => l.evaluate(model, &spectral, rule.nodes(), parameters)?,
        None => spectral_gradients(model, &spectral, rule.nodes(), parameters)?,
    };
    all.iter()
        .zip(outputs)
        .map(|(j, (name, _))| {
            let rms = j.value().max(0.0).sqrt();
            if !(rms.is_finite() && rms > 0.0) {
                return Err(Error::InvalidArgument {
                    name: "output",
                    reason: format!("the r.m.s. of {name} is {rms}: not positive and finite"),
                });
            }
            Ok(Evaluation {
                value: rms,
                gradient: j.gradient().iter().map(|g| g / (2.0 * rms)).collect(),
            })
        })
        .collect()
}

impl<M: SecondOrderModel> Criterion<M> for RideRms {
    fn name(&self) -> String {
        self.label()
    }

    fn limit(&self) -> Option<f64> {
        self.limit
    }

    fn prepare(&mut self, model: &M, _parameters: &[&str]) -> Result<()> {
        self.rule = Some(SpectralRule::for_ride(
            model,
            &self.road,
            &[(&self.output, self.weighting)],
            self.tolerance,
        )?);
        Ok(())
    }

    fn evaluate(&mut self, model: &M, parameters: &[&str]) -> Result<Evaluation> {
        if self.rule.is_none() {
            Criterion::<M>::prepare(self, model, parameters)?;
        }
        let Some(rule) = &self.rule else {
            return Err(Error::InvalidArgument {
                name: "rule",
                reason: "no quadrature rule".to_owned(),
            });
        };
        let weights = rule.weights(self.weighting);
        let mut v = ride_values(
            model,
            rule,
            &[(&self.output, weights.as_deref())],
            parameters,
        )?;
        v.pop().ok_or_else(|| Error::InvalidArgument {
            name: "output",
            reason: "no value".to_owned(),
        })
    }

    fn verify(&mut self, model: &M) -> Result<(f64, bool)> {
        let Some(rule) = &self.rule else {
            return Ok((0.0, false));
        };
        let e = rule.relative_error(model, &self.output, self.weighting)?;
        if e <= self.tolerance {
            return Ok((e, false));
        }
        let level = rule.level() + 1;
        if level > crate::sensitivity::MAX_LEVEL {
            return Ok((e, false));
        }
        self.rule = Some(SpectralRule::with_band(
            model,
            &self.road,
            level,
            rule.band(),
        )?);
        Ok((e, true))
    }

    fn as_ride_rms(&self) -> Option<&RideRms> {
        Some(self)
    }
}
