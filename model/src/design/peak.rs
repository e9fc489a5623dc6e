//! A time-domain criterion: the peak of an output over a simulated record.

use nalgebra::DMatrix;

use super::criterion::{Criterion, Evaluation};
use crate::simulate;
use crate::{Error, OutputMap, Result, SecondOrderModel, check};

/// Default step of the central differences, in the logarithm of each
/// parameter (a factor `e^(±1e-3)`, 0.1 %).
///
/// ```
/// assert_eq!(lumped_model::design::PEAK_STEP, 1e-3);
/// ```
pub const PEAK_STEP: f64 = 1e-3;

/// The peak `max_k |y(t_k)|` of the output `y` of the model's free (linear)
/// regime over an input record: a stroke checked in the time domain rather
/// than through an r.m.s. (three sigma of a Gaussian travel is exceeded
/// 0.27 % of the time, and a record of a minute crosses it many times).
///
/// The record is simulated exactly at its samples, from rest, with the
/// inputs linear between samples, by [`piecewise`](crate::simulate::piecewise)
/// on the model with its end-stops removed (so any output, accelerations
/// through dampers included, can be taken). The model's end-stops are not
/// simulated: with the peak below a
/// stroke the stops are never reached and the free regime is the exact
/// response, and the free regime keeps the peak a smooth function of the
/// parameters where a simulation with contacts would clip it at the
/// buffer. The gradient is by central differences in `ln p_j` (the
/// [`Problem`](super::Problem)'s own scaling): `∂v/∂p_j = (v(p_j e^h) -
/// v(p_j e^-h)) / (2 h p_j)`, `h` = [`PEAK_STEP`] unless set, two
/// simulations per varied parameter. The peak of a sampled record is only
/// piecewise smooth (the sample that peaks can change), so a problem with
/// this criterion should stop at a looser [`Problem::tolerance`](super::Problem::tolerance)
/// (of order `1e-5`) than the default.
///
/// # Examples
///
/// ```
/// use lumped_model::design::{Criterion, PeakOutput};
/// # use lumped_model::design::doc_support::Body;
/// use nalgebra::DMatrix;
///
/// // a 1 cm step of the road under the body (400 kg, 20 kN/m, 1500 N s/m)
/// let record = DMatrix::from_fn(1, 2001, |_, k| if k == 0 { 0.0 } else { 0.01 });
/// let mut peak = PeakOutput::new("travel", 1e-3, record).at_most(0.02);
/// let e = peak.evaluate(&Body::default(), &["k", "c"])?;
/// // the spring's deflection starts at the full step and decays
/// assert!((e.value - 0.01).abs() < 1e-3, "{}", e.value);
/// assert_eq!(Criterion::<Body>::limit(&peak), Some(0.02));
/// assert_eq!(e.gradient.len(), 2);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct PeakOutput {
    output: String,
    ts: f64,
    record: DMatrix<f64>,
    limit: Option<f64>,
    step: f64,
}

impl PeakOutput {
    /// The peak of `output` over `record` sampled every `ts` seconds (one
    /// row per input of the model in the order of
    /// [`proper_input_names`](SecondOrderModel::proper_input_names), one
    /// column per sample).
    ///
    /// ```
    /// use lumped_model::design::PeakOutput;
    /// use nalgebra::DMatrix;
    /// let p = PeakOutput::new("travel", 1e-3, DMatrix::zeros(1, 10));
    /// assert_eq!(p.output(), "travel");
    /// ```
    pub fn new(output: &str, ts: f64, record: DMatrix<f64>) -> Self {
        Self {
            output: output.to_owned(),
            ts,
            record,
            limit: None,
            step: PEAK_STEP,
        }
    }

    /// Makes it a constraint: the peak at most `limit`.
    ///
    /// ```
    /// use lumped_model::design::{Criterion, PeakOutput};
    /// # use lumped_model::design::doc_support::Body;
    /// use nalgebra::DMatrix;
    /// let p = PeakOutput::new("travel", 1e-3, DMatrix::zeros(1, 10)).at_most(0.05);
    /// assert_eq!(Criterion::<Body>::limit(&p), Some(0.05));
    /// ```
    pub fn at_most(mut self, limit: f64) -> Self {
        self.limit = Some(limit);
        self
    }

    /// The step `h` of the central differences in `ln p` ([`PEAK_STEP`] by default).
    ///
    /// ```
    /// use lumped_model::design::PeakOutput;
    /// use nalgebra::DMatrix;
    /// let p = PeakOutput::new("travel", 1e-3, DMatrix::zeros(1, 10)).step(1e-4);
    /// assert_eq!(p.difference_step(), 1e-4);
    /// ```
    pub fn step(mut self, h: f64) -> Self {
        self.step = h;
        self
    }

    /// The output whose peak is taken.
    pub fn output(&self) -> &str {
        &self.output
    }

    /// The step of the central differences in `ln p`.
    pub fn difference_step(&self) -> f64 {
        self.step
    }

    /// The peak `max_k |y(t_k)|` of the output of `model`'s free regime.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] with `name: "ts"` or `"step"` unless
    /// positive and finite, [`Error::Shape`] (`"record"`) unless the record
    /// has one row per input and at least one column, [`Error::NonFinite`]
    /// for the record, [`Error::UnknownName`] for an output the model
    /// lacks, and the errors of the model's realization and of the
    /// simulation.
    ///
    /// ```
    /// use lumped_model::design::PeakOutput;
    /// # use lumped_model::design::doc_support::Body;
    /// use nalgebra::DMatrix;
    /// let p = PeakOutput::new("travel", 1e-3, DMatrix::zeros(1, 10));
    /// assert_eq!(p.peak(&Body::default())?, 0.0);
    /// assert!(PeakOutput::new("travel", 1e-3, DMatrix::zeros(2, 10)).peak(&Body::default()).is_err());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn peak<M: SecondOrderModel + ?Sized>(&self, model: &M) -> Result<f64> {
        check::sampling_time(self.ts)?;
        if !(self.step > 0.0 && self.step.is_finite()) {
            return Err(Error::InvalidArgument {
                name: "step",
                reason: format!("must be positive and finite (got {})", self.step),
            });
        }
        let names = model.proper_input_names();
        if self.record.nrows() != names.len() || self.record.ncols() == 0 {
            return Err(Error::Shape {
                what: "record",
                expected: format!(
                    "{} rows (the inputs {names:?}) and at least one column",
                    names.len()
                ),
                rows: self.record.nrows(),
                cols: self.record.ncols(),
            });
        }
        check::finite("record", &self.record)?;
        let r = simulate::piecewise(&FreeRegime(model), self.ts, &self.record)?;
        Ok(r.output(&self.output)?
            .iter()
            .fold(0.0, |m, y| m.max(y.abs())))
    }
}

/// A model without its end-stops: its free regime.
struct FreeRegime<'a, M: ?Sized>(&'a M);

impl<M: SecondOrderModel + ?Sized> SecondOrderModel for FreeRegime<'_, M> {
    fn m(&self) -> DMatrix<f64> {
        self.0.m()
    }
    fn c(&self) -> DMatrix<f64> {
        self.0.c()
    }
    fn k(&self) -> DMatrix<f64> {
        self.0.k()
    }
    fn kw(&self) -> DMatrix<f64> {
        self.0.kw()
    }
    fn cw(&self) -> DMatrix<f64> {
        self.0.cw()
    }
    fn fu(&self) -> DMatrix<f64> {
        self.0.fu()
    }
    fn coordinate_names(&self) -> Vec<&str> {
        self.0.coordinate_names()
    }
    fn displacement_input_names(&self) -> Vec<&str> {
        self.0.displacement_input_names()
    }
    fn force_input_names(&self) -> Vec<&str> {
        self.0.force_input_names()
    }
    fn output_names(&self) -> Vec<&str> {
        self.0.output_names()
    }
    fn outputs(&self) -> OutputMap {
        self.0.outputs()
    }
}

impl<M: SecondOrderModel> Criterion<M> for PeakOutput {
    fn name(&self) -> String {
        format!("peak |{}|", self.output)
    }

    fn limit(&self) -> Option<f64> {
        self.limit
    }

    fn prepare(&mut self, model: &M, _parameters: &[&str]) -> Result<()> {
        self.peak(model).map(|_| ())
    }

    fn evaluate(&mut self, model: &M, parameters: &[&str]) -> Result<Evaluation> {
        let value = self.peak(model)?;
        let h = self.step;
        let gradient = parameters
            .iter()
            .map(|name| {
                let p = model.parameter(name)?;
                let up = self.peak(&model.with_parameter(name, p * h.exp())?)?;
                let down = self.peak(&model.with_parameter(name, p * (-h).exp())?)?;
                Ok((up - down) / (2.0 * h * p))
            })
            .collect::<Result<Vec<f64>>>()?;
        Ok(Evaluation { value, gradient })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::doc_support::Body;

    #[test]
    fn the_difference_gradient_converges_and_errors_are_typed() {
        let record = DMatrix::from_fn(1, 3001, |_, k| 0.01 * (k as f64 * 1e-3 * 9.0).sin());
        let mut p = PeakOutput::new("travel", 1e-3, record.clone());
        let body = Body::default();
        let e = p.evaluate(&body, &["k", "c"]).unwrap();
        let mut narrow = PeakOutput::new("travel", 1e-3, record).step(1e-4);
        let w = narrow.evaluate(&body, &["k", "c"]).unwrap();
        for (a, b) in e.gradient.iter().zip(&w.gradient) {
            assert!((a - b).abs() <= 1e-4 * b.abs(), "{a} {b}");
        }
        // the 9 rad/s road is above the 7.07 rad/s body mode: a stiffer
        // spring brings the mode nearer and travels more; more damping less
        assert!(
            e.gradient[0] > 0.0 && e.gradient[1] < 0.0,
            "{:?}",
            e.gradient
        );
        match PeakOutput::new("nope", 1e-3, DMatrix::zeros(1, 3)).peak(&body) {
            Err(Error::UnknownName { name, .. }) => assert_eq!(name, "nope"),
            other => panic!("{other:?}"),
        }
        match PeakOutput::new("travel", -1.0, DMatrix::zeros(1, 3)).peak(&body) {
            Err(Error::InvalidArgument { name, .. }) => assert_eq!(name, "ts"),
            other => panic!("{other:?}"),
        }
        match PeakOutput::new("travel", 1e-3, DMatrix::zeros(1, 3))
            .step(0.0)
            .peak(&body)
        {
            Err(Error::InvalidArgument { name, .. }) => assert_eq!(name, "step"),
            other => panic!("{other:?}"),
        }
        match PeakOutput::new("travel", 1e-3, DMatrix::zeros(3, 3)).peak(&body) {
            Err(Error::Shape { what, rows, .. }) => assert_eq!((what, rows), ("record", 3)),
            other => panic!("{other:?}"),
        }
    }
}
