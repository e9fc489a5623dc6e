//! The static deflection of a model's output under its own weight or a
//! steady force: [`StaticDeflection`], a [`Criterion`] with an exact
//! gradient (a seat's sag under its occupant, a suspension's ride-height
//! loss under payload).

use nalgebra::DVector;

use super::{Criterion, Evaluation};
use crate::{Error, Result, SecondOrderModel};

/// Standard gravity (m/s²), the default of
/// [`StaticDeflection::under_gravity`].
///
/// # Examples
///
/// ```
/// assert_eq!(lumped_model::design::STANDARD_GRAVITY, 9.80665);
/// ```
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// What loads the model statically.
#[derive(Debug, Clone, PartialEq)]
enum Load {
    /// Every mass under gravity `g` (m/s²).
    Gravity(f64),
    /// A constant value on a named force input.
    Force { input: String, value: f64 },
}

/// The magnitude of a named output's static value, `|y|`, under gravity or
/// a constant force (the road at rest, `w = 0`), and its exact gradient by
/// the varied parameters: an objective, or with
/// [`at_most`](Self::at_most) a constraint of a
/// [`Problem`](super::Problem).
///
/// * **Gravity** ([`under_gravity`](Self::under_gravity)): the load is
///   `-g M r`, `r` the static shape of the model when every displacement
///   input is raised by one unit (`K r = -Kw 1`): the rigid vertical
///   translation of a model standing on its displacement inputs, so that a
///   rotation coordinate carries no weight and a mass on a lever its share.
///   The output is read at `K q = -g M r`.
/// * **Force** ([`under_force`](Self::under_force)): `K q = Fu_j F` and
///   `y = Q q + U_j F` for the force input `j` at the value `F`.
///
/// The gradient differentiates the same solves with the compiler's
/// parameter derivatives ([`SecondOrderModel::derivative`]): exact, one
/// extra solve per parameter.
///
/// # Examples
///
/// A 400 kg body on a spring `k`: its static sag `m g / k` (`Body`, the
/// module's hand-written model, has the parameters `k` and `c` and the
/// output `travel`); limited to 0.1 m, the soft spring an optimiser wants
/// is decided by the sag.
///
/// ```
/// use lumped_model::design::{Problem, RideRms, StaticDeflection, STANDARD_GRAVITY};
/// use lumped_model::comfort::Weighting;
/// use lumped_model::road::{Iso8608, RoadInput};
/// # use lumped_model::design::doc_support::Body;
///
/// let sag = StaticDeflection::under_gravity("travel");
/// let body = Body::default(); // k = 20 kN/m
/// assert!((sag.deflection(&body)?.abs() - 400.0 * STANDARD_GRAVITY / 20_000.0).abs() < 1e-12);
///
/// let road = RoadInput::iso8608(Iso8608::C, 20.0).wheel_at("road", 0.0);
/// let optimum = Problem::new(body)
///     .vary("k", 5_000.0, 100_000.0)
///     .vary("c", 100.0, 10_000.0)
///     .minimise(RideRms::new(&road, "acc").weighted(Weighting::Wk))
///     .subject_to(RideRms::new(&road, "travel").at_most(0.01))
///     .subject_to(StaticDeflection::under_gravity("travel").at_most(0.1))
///     .solve()?;
/// // k = m g / 0.1 m, the sag on its bound
/// assert!((optimum.value("k")? - 400.0 * STANDARD_GRAVITY / 0.1).abs() < 1e-3);
/// assert!(optimum.constraints()[1].active);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct StaticDeflection {
    output: String,
    load: Load,
    limit: Option<f64>,
}

impl StaticDeflection {
    /// The static value of `output` under the model's weight at
    /// [`STANDARD_GRAVITY`].
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::design::StaticDeflection;
    /// # use lumped_model::design::doc_support::Body;
    /// let sag = StaticDeflection::under_gravity("travel");
    /// assert_eq!(sag.output(), "travel");
    /// // the spring is compressed: the deflection is negative
    /// assert!(sag.deflection(&Body::default())? < 0.0);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn under_gravity(output: &str) -> Self {
        Self {
            output: output.to_owned(),
            load: Load::Gravity(STANDARD_GRAVITY),
            limit: None,
        }
    }

    /// The same criterion at the gravity `g` (m/s²; a model in other units,
    /// or a load factor: `2 g` for a 2 g landing).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::design::StaticDeflection;
    /// # use lumped_model::design::doc_support::Body;
    /// let one = StaticDeflection::under_gravity("travel");
    /// let two = StaticDeflection::under_gravity("travel").gravity(2.0 * 9.80665);
    /// let body = Body::default();
    /// assert!((two.deflection(&body)? / one.deflection(&body)? - 2.0).abs() < 1e-12);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn gravity(mut self, g: f64) -> Self {
        if let Load::Gravity(v) = &mut self.load {
            *v = g;
        }
        self
    }

    /// The static value of `output` under the constant force `value` (N) on
    /// the force input `input` (no gravity).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::design::StaticDeflection;
    /// use lumped_model::{OutputMap, SecondOrderSystem};
    /// use nalgebra::DMatrix;
    ///
    /// // a spring of 1 kN/m pushed by 50 N: 5 cm
    /// let mut x = OutputMap::zeros(1, 1, 0, 1);
    /// x.q[(0, 0)] = 1.0;
    /// let spring = SecondOrderSystem::new(
    ///     DMatrix::from_element(1, 1, 1.0),
    ///     DMatrix::from_element(1, 1, 10.0),
    ///     DMatrix::from_element(1, 1, 1000.0),
    /// )?
    /// .with_force_inputs(["push"], DMatrix::from_element(1, 1, 1.0))?
    /// .with_outputs(["x"], x)?;
    /// let d = StaticDeflection::under_force("x", "push", 50.0).deflection(&spring)?;
    /// assert!((d - 0.05).abs() < 1e-15);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn under_force(output: &str, input: &str, value: f64) -> Self {
        Self {
            output: output.to_owned(),
            load: Load::Force {
                input: input.to_owned(),
                value,
            },
            limit: None,
        }
    }

    /// As a constraint: `|y| <= limit` (in the output's unit, > 0).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::design::{Criterion, StaticDeflection};
    /// # use lumped_model::design::doc_support::Body;
    /// let sag = StaticDeflection::under_gravity("travel").at_most(0.05);
    /// assert_eq!(Criterion::<Body>::limit(&sag), Some(0.05));
    /// ```
    pub fn at_most(mut self, limit: f64) -> Self {
        self.limit = Some(limit);
        self
    }

    /// The output this criterion reads.
    pub fn output(&self) -> &str {
        &self.output
    }

    /// The signed static value of the output on `model` (a compression is
    /// negative for a `deflection` output whose first point is above).
    ///
    /// # Errors
    ///
    /// [`Error::UnknownName`] for an output or force input the model lacks;
    /// [`Error::WrongInputKind`] for a force named by a displacement input;
    /// [`Error::InvalidArgument`] for gravity on a model without
    /// displacement inputs (nothing holds it up) or a non-finite load;
    /// [`Error::Singular`] (`"K"`) when the model has a free rigid-body
    /// motion.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::design::StaticDeflection;
    /// # use lumped_model::design::doc_support::Body;
    /// let err = StaticDeflection::under_gravity("sag").deflection(&Body::default());
    /// assert!(matches!(err, Err(lumped_model::Error::UnknownName { .. })));
    /// ```
    pub fn deflection<M: SecondOrderModel + ?Sized>(&self, model: &M) -> Result<f64> {
        Ok(self.solve(model, &[])?.0)
    }

    /// The signed value and its derivatives by `parameters`.
    fn solve<M: SecondOrderModel + ?Sized>(
        &self,
        model: &M,
        parameters: &[&str],
    ) -> Result<(f64, Vec<f64>)> {
        let names = model.output_names();
        let o = names
            .iter()
            .position(|n| *n == self.output)
            .ok_or_else(|| Error::UnknownName {
                kind: "output",
                name: self.output.clone(),
                known: names.iter().map(|s| (*s).to_owned()).collect(),
            })?;
        let k = model.k();
        let lu = k.clone().lu();
        let solve = |rhs: &DVector<f64>| lu.solve(rhs).ok_or(Error::Singular { what: "K" });
        let out = model.outputs();
        let q_row = out.q.row(o).transpose();
        match &self.load {
            Load::Gravity(g) => {
                if !g.is_finite() {
                    return Err(non_finite("gravity", *g));
                }
                let n_w = model.displacement_input_names().len();
                if n_w == 0 {
                    return Err(Error::InvalidArgument {
                        name: "load",
                        reason: "gravity needs displacement inputs to stand on (the model has none); use under_force".to_owned(),
                    });
                }
                let ones = DVector::from_element(n_w, 1.0);
                let m = model.m();
                let r = solve(&(-(model.kw() * &ones)))?;
                let f = -(&m * &r) * *g;
                let q = solve(&f)?;
                let y = q_row.dot(&q);
                let gradient = parameters
                    .iter()
                    .map(|p| {
                        let d = model.derivative(p)?;
                        let dr = solve(&(-(d.kw() * &ones) - d.k() * &r))?;
                        let df = -(d.m() * &r + &m * &dr) * *g;
                        let dq = solve(&(df - d.k() * &q))?;
                        Ok(d.outputs().q.row(o).transpose().dot(&q) + q_row.dot(&dq))
                    })
                    .collect::<Result<Vec<f64>>>()?;
                Ok((y, gradient))
            }
            Load::Force { input, value } => {
                if !value.is_finite() {
                    return Err(non_finite("force", *value));
                }
                let j = force_index(model, input)?;
                let fu = model.fu();
                let q = solve(&(fu.column(j) * *value))?;
                let y = q_row.dot(&q) + out.u[(o, j)] * value;
                let gradient = parameters
                    .iter()
                    .map(|p| {
                        let d = model.derivative(p)?;
                        let dq = solve(&(d.fu().column(j) * *value - d.k() * &q))?;
                        let dy = d.outputs().q.row(o).transpose().dot(&q)
                            + q_row.dot(&dq)
                            + d.outputs().u[(o, j)] * value;
                        Ok(dy)
                    })
                    .collect::<Result<Vec<f64>>>()?;
                Ok((y, gradient))
            }
        }
    }
}

fn non_finite(what: &str, v: f64) -> Error {
    Error::InvalidArgument {
        name: "load",
        reason: format!("the {what} must be finite, got {v}"),
    }
}

/// The column of force input `name`.
fn force_index<M: SecondOrderModel + ?Sized>(model: &M, name: &str) -> Result<usize> {
    let forces = model.force_input_names();
    if let Some(j) = forces.iter().position(|n| *n == name) {
        return Ok(j);
    }
    if model.displacement_input_names().contains(&name) {
        return Err(Error::WrongInputKind {
            name: name.to_owned(),
            reason: "a static load is a force input, not a displacement input",
        });
    }
    Err(Error::UnknownName {
        kind: "input",
        name: name.to_owned(),
        known: forces.iter().map(|s| (*s).to_owned()).collect(),
    })
}

impl<M: SecondOrderModel> Criterion<M> for StaticDeflection {
    fn name(&self) -> String {
        match &self.load {
            Load::Gravity(_) => format!("static({}, gravity)", self.output),
            Load::Force { input, value } => format!("static({}, {input} = {value})", self.output),
        }
    }

    fn limit(&self) -> Option<f64> {
        self.limit
    }

    fn prepare(&mut self, model: &M, _parameters: &[&str]) -> Result<()> {
        self.solve(model, &[]).map(|_| ())
    }

    fn evaluate(&mut self, model: &M, parameters: &[&str]) -> Result<Evaluation> {
        let (y, gradient) = self.solve(model, parameters)?;
        // |y| and its derivative sign(y) dy/dp (a sag keeps its sign over a design)
        let sign = if y < 0.0 { -1.0 } else { 1.0 };
        Ok(Evaluation {
            value: y.abs(),
            gradient: gradient.into_iter().map(|g| sign * g).collect(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::doc_support::Body;
    use crate::{OutputMap, SecondOrderSystem};
    use nalgebra::DMatrix;

    /// Two masses in series on springs k1 (to the road) and k2: the upper
    /// spring carries m2 g, the lower (m1 + m2) g.
    fn chain(k1: f64, k2: f64) -> SecondOrderSystem {
        let mut out = OutputMap::zeros(2, 2, 1, 0);
        out.q[(0, 0)] = -1.0;
        out.q[(0, 1)] = 1.0; // upper spring: x2 - x1
        out.q[(1, 0)] = 1.0; // lower spring: x1 - w
        out.w[(1, 0)] = -1.0;
        SecondOrderSystem::new(
            DMatrix::from_row_slice(2, 2, &[30.0, 0.0, 0.0, 70.0]),
            DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1.0]),
            DMatrix::from_row_slice(2, 2, &[k1 + k2, -k2, -k2, k2]),
        )
        .unwrap()
        .with_displacement_inputs(
            ["w"],
            DMatrix::from_row_slice(2, 1, &[-k1, 0.0]),
            DMatrix::zeros(2, 1),
        )
        .unwrap()
        .with_outputs(["upper", "lower"], out)
        .unwrap()
    }

    #[test]
    fn series_springs_carry_the_weight_above_them() {
        let g = STANDARD_GRAVITY;
        let m = chain(2.0e4, 5.0e3);
        let upper = StaticDeflection::under_gravity("upper")
            .deflection(&m)
            .unwrap();
        let lower = StaticDeflection::under_gravity("lower")
            .deflection(&m)
            .unwrap();
        assert!((upper + 70.0 * g / 5.0e3).abs() < 1e-14);
        assert!((lower + 100.0 * g / 2.0e4).abs() < 1e-14);
    }

    #[test]
    fn the_gradient_is_m_g_over_k_squared() {
        // d|y|/dk = -m g / k^2 for the body on its spring
        let body = Body {
            k: 12_345.0,
            c: 700.0,
        };
        let mut sag = StaticDeflection::under_gravity("travel");
        let e = Criterion::<Body>::evaluate(&mut sag, &body, &["k", "c"]).unwrap();
        let mg = 400.0 * STANDARD_GRAVITY;
        assert!((e.value - mg / body.k).abs() < 1e-14);
        assert!((e.gradient[0] + mg / (body.k * body.k)).abs() < 1e-15);
        assert!(e.gradient[1].abs() < 1e-18); // c carries no static load
    }

    #[test]
    fn bad_loads_are_errors() {
        let body = Body::default();
        let force = StaticDeflection::under_force("travel", "road", 10.0).deflection(&body);
        assert!(matches!(force, Err(Error::WrongInputKind { .. })));
        let force = StaticDeflection::under_force("travel", "push", 10.0).deflection(&body);
        assert!(matches!(
            force,
            Err(Error::UnknownName { kind: "input", .. })
        ));
        let g = StaticDeflection::under_gravity("travel")
            .gravity(f64::NAN)
            .deflection(&body);
        assert!(matches!(
            g,
            Err(Error::InvalidArgument { name: "load", .. })
        ));
    }
}
