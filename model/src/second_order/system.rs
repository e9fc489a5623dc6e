//! A plain runtime second-order model: matrices, names and outputs held as data.

use nalgebra::DMatrix;

use super::checked;
use crate::{EndStop, Error, OutputMap, Result, SecondOrderModel, check};

/// A second-order model `M q'' + C q' + K q = -Kw w - Cw w' + Fu u` held as
/// plain matrices, for models built at run time (the `model!` macro builds
/// them at compile time).
///
/// Start from [`SecondOrderSystem::new`] and add inputs, outputs and names
/// with the `with_*` methods; each checks its arguments against what is
/// already there, so declare inputs before outputs. Until
/// [`with_outputs`](SecondOrderSystem::with_outputs) is called, the outputs
/// are the displacements of all coordinates, named like the coordinates.
///
/// # Examples
///
/// ```
/// use lumped_model::{SecondOrderModel, SecondOrderSystem};
/// use nalgebra::DMatrix;
///
/// let sys = SecondOrderSystem::new(
///     DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, 1.0]),
///     DMatrix::zeros(2, 2),
///     DMatrix::from_row_slice(2, 2, &[3.0, -1.0, -1.0, 1.0]),
/// )?
/// .with_force_inputs(["f"], DMatrix::from_column_slice(2, 1, &[1.0, 0.0]))?;
/// assert_eq!(sys.coordinate_names(), ["q0", "q1"]);
/// assert_eq!(sys.output_names(), ["q0", "q1"]);
/// assert_eq!(sys.physical()?.n_inputs(), 1);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SecondOrderSystem {
    m: DMatrix<f64>,
    c: DMatrix<f64>,
    k: DMatrix<f64>,
    kw: DMatrix<f64>,
    cw: DMatrix<f64>,
    fu: DMatrix<f64>,
    coordinate_names: Vec<String>,
    displacement_input_names: Vec<String>,
    force_input_names: Vec<String>,
    /// Declared outputs; `None` means "the displacement of every coordinate".
    outputs: Option<(Vec<String>, OutputMap)>,
    /// End-stops, open in the matrices above.
    stops: Vec<EndStop>,
}

impl SecondOrderSystem {
    /// A model `M q'' + C q' + K q = 0` without inputs; coordinates named `q0, q1, ...`.
    ///
    /// # Errors
    ///
    /// [`Error::Shape`](crate::Error::Shape) with `what` `"M"`, `"C"` or `"K"`
    /// unless all three are square of the same order (at least 1),
    /// [`Error::NonFinite`](crate::Error::NonFinite),
    /// [`Error::NotSymmetric`](crate::Error::NotSymmetric),
    /// [`Error::NotPositiveDefinite`](crate::Error::NotPositiveDefinite) with
    /// `what: "M"` when the mass matrix is singular or indefinite.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{Error, SecondOrderSystem};
    /// use nalgebra::DMatrix;
    ///
    /// let singular = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0]);
    /// let err = SecondOrderSystem::new(singular, DMatrix::zeros(2, 2), DMatrix::identity(2, 2))
    ///     .unwrap_err();
    /// assert_eq!(err, Error::NotPositiveDefinite { what: "M" });
    /// ```
    pub fn new(m: DMatrix<f64>, c: DMatrix<f64>, k: DMatrix<f64>) -> Result<Self> {
        let n = checked::mass_order(&m)?;
        checked::matrix("C", &c, n, n)?;
        checked::matrix("K", &k, n, n)?;
        checked::cholesky_spd("M", &m)?;
        check::symmetric("C", &c)?;
        check::symmetric("K", &k)?;
        Ok(Self {
            m,
            c,
            k,
            kw: DMatrix::zeros(n, 0),
            cw: DMatrix::zeros(n, 0),
            fu: DMatrix::zeros(n, 0),
            coordinate_names: (0..n).map(|i| format!("q{i}")).collect(),
            displacement_input_names: Vec::new(),
            force_input_names: Vec::new(),
            outputs: None,
            stops: Vec::new(),
        })
    }

    /// Sets the displacement inputs `w`: their names and the couplings `Kw`, `Cw` (`n x n_w`).
    ///
    /// Replaces earlier displacement inputs.
    ///
    /// # Errors
    ///
    /// [`Error::Shape`](crate::Error::Shape) with `what` `"Kw"` or `"Cw"`,
    /// [`Error::NonFinite`](crate::Error::NonFinite),
    /// [`Error::InvalidArgument`](crate::Error::InvalidArgument) when the number
    /// of names is not `n_w` or a name repeats, and `Error::Shape` with
    /// `"outputs.w"` when outputs declared earlier do not have `n_w` columns there.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{SecondOrderModel, SecondOrderSystem};
    /// use nalgebra::DMatrix;
    ///
    /// // mass on a spring k to the ground motion w: deflection q - w, so Kw = -k
    /// let sys = SecondOrderSystem::new(
    ///     DMatrix::from_element(1, 1, 1.0),
    ///     DMatrix::zeros(1, 1),
    ///     DMatrix::from_element(1, 1, 10.0),
    /// )?
    /// .with_displacement_inputs(["road"], DMatrix::from_element(1, 1, -10.0), DMatrix::zeros(1, 1))?;
    /// assert_eq!(sys.displacement_input_names(), ["road"]);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_displacement_inputs<I>(
        mut self,
        names: I,
        kw: DMatrix<f64>,
        cw: DMatrix<f64>,
    ) -> Result<Self>
    where
        I: IntoIterator,
        I::Item: Into<String>,
    {
        let (n, n_w) = (self.n_coordinates(), kw.ncols());
        checked::matrix("Kw", &kw, n, n_w)?;
        checked::matrix("Cw", &cw, n, n_w)?;
        let names = super::owned_names(names);
        checked::names("displacement_input_names", &names, n_w)?;
        if let Some((_, out)) = &self.outputs {
            checked::output_map(out, n, n_w, self.fu.ncols())?;
        }
        self.kw = kw;
        self.cw = cw;
        self.displacement_input_names = names;
        Ok(self)
    }

    /// Sets the force inputs `u`: their names and the distribution `Fu` (`n x n_u`).
    ///
    /// Replaces earlier force inputs.
    ///
    /// # Errors
    ///
    /// [`Error::Shape`](crate::Error::Shape) with `what: "Fu"`,
    /// [`Error::NonFinite`](crate::Error::NonFinite),
    /// [`Error::InvalidArgument`](crate::Error::InvalidArgument) for a wrong
    /// number of names or a duplicate, `Error::Shape` with `"outputs.u"` when
    /// outputs declared earlier disagree.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{SecondOrderModel, SecondOrderSystem};
    /// use nalgebra::DMatrix;
    ///
    /// let sys = SecondOrderSystem::new(
    ///     DMatrix::identity(2, 2),
    ///     DMatrix::zeros(2, 2),
    ///     DMatrix::identity(2, 2),
    /// )?
    /// // an actuator pushing the two masses apart
    /// .with_force_inputs(["u"], DMatrix::from_column_slice(2, 1, &[1.0, -1.0]))?;
    /// assert_eq!(sys.fu()[(1, 0)], -1.0);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_force_inputs<I>(mut self, names: I, fu: DMatrix<f64>) -> Result<Self>
    where
        I: IntoIterator,
        I::Item: Into<String>,
    {
        let (n, n_u) = (self.n_coordinates(), fu.ncols());
        checked::matrix("Fu", &fu, n, n_u)?;
        let names = super::owned_names(names);
        checked::names("force_input_names", &names, n_u)?;
        if let Some((_, out)) = &self.outputs {
            checked::output_map(out, n, self.kw.ncols(), n_u)?;
        }
        self.fu = fu;
        self.force_input_names = names;
        Ok(self)
    }

    /// Sets the outputs `y = Cq q + Cv q' + Ca q'' + Dw w + Dwd w' + Du u` and their names.
    ///
    /// # Errors
    ///
    /// [`Error::Shape`](crate::Error::Shape) with `what` `"outputs.q"`, ...,
    /// `"outputs.u"` when a block does not match the coordinates and inputs
    /// declared so far, [`Error::NonFinite`](crate::Error::NonFinite),
    /// [`Error::InvalidArgument`](crate::Error::InvalidArgument) for a wrong
    /// number of names or a duplicate.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{OutputMap, SecondOrderModel, SecondOrderSystem};
    /// use nalgebra::DMatrix;
    ///
    /// let mut travel = OutputMap::zeros(1, 2, 0, 0);
    /// travel.q[(0, 0)] = 1.0;
    /// travel.q[(0, 1)] = -1.0;
    /// let sys = SecondOrderSystem::new(
    ///     DMatrix::identity(2, 2),
    ///     DMatrix::zeros(2, 2),
    ///     DMatrix::identity(2, 2),
    /// )?
    /// .with_outputs(["travel"], travel)?;
    /// assert_eq!(sys.output_names(), ["travel"]);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_outputs<I>(mut self, names: I, outputs: OutputMap) -> Result<Self>
    where
        I: IntoIterator,
        I::Item: Into<String>,
    {
        checked::output_map(
            &outputs,
            self.n_coordinates(),
            self.kw.ncols(),
            self.fu.ncols(),
        )?;
        let names = super::owned_names(names);
        checked::names("output_names", &names, outputs.n_outputs())?;
        self.outputs = Some((names, outputs));
        Ok(self)
    }

    /// Names the coordinates (default `q0, q1, ...`).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`](crate::Error::InvalidArgument) unless there
    /// are exactly `n` distinct names.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{SecondOrderModel, SecondOrderSystem};
    /// use nalgebra::DMatrix;
    ///
    /// let sys = SecondOrderSystem::new(DMatrix::identity(2, 2), DMatrix::zeros(2, 2), DMatrix::identity(2, 2))?
    ///     .with_coordinate_names(["seat", "occupant"])?;
    /// assert_eq!(sys.coordinate_names(), ["seat", "occupant"]);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_coordinate_names<I>(mut self, names: I) -> Result<Self>
    where
        I: IntoIterator,
        I::Item: Into<String>,
    {
        let names = super::owned_names(names);
        checked::names("coordinate_names", &names, self.n_coordinates())?;
        self.coordinate_names = names;
        Ok(self)
    }

    /// Sets the end-stops ([`EndStop`]), replacing earlier ones; the
    /// matrices stay those of the free regime. Declare the displacement
    /// inputs first: each stop's `w` has one coefficient per input.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`](crate::Error::InvalidArgument) (`"end_stops"`)
    /// for a stop whose coefficients do not have `n` and `n_w` entries or are
    /// not finite, whose `q` coefficients are all zero, whose stiffness is not
    /// positive and finite, damping not non-negative and finite, or a
    /// clearance negative or NaN or both infinite, and for a repeated name.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{EndStop, Error, SecondOrderModel, SecondOrderSystem};
    /// use nalgebra::DMatrix;
    ///
    /// let sys = SecondOrderSystem::new(DMatrix::identity(1, 1), DMatrix::zeros(1, 1), DMatrix::identity(1, 1))?;
    /// let bad = EndStop::symmetric("stop", vec![1.0], vec![], -1.0, 0.0, 0.1);
    /// assert!(matches!(sys.clone().with_end_stops([bad]), Err(Error::InvalidArgument { name: "end_stops", .. })));
    /// let good = EndStop::symmetric("stop", vec![1.0], vec![], 1.0e3, 2.0, 0.1);
    /// assert_eq!(sys.with_end_stops([good])?.end_stops().len(), 1);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_end_stops<I>(mut self, stops: I) -> Result<Self>
    where
        I: IntoIterator<Item = EndStop>,
    {
        let stops: Vec<EndStop> = stops.into_iter().collect();
        check_end_stops(&stops, self.n_coordinates(), self.kw.ncols())?;
        self.stops = stops;
        Ok(self)
    }

    /// Number of coordinates `n`.
    pub fn n_coordinates(&self) -> usize {
        self.m.nrows()
    }

    /// The mass matrix `M`, borrowed.
    pub fn mass(&self) -> &DMatrix<f64> {
        &self.m
    }

    /// The damping matrix `C`, borrowed.
    pub fn damping(&self) -> &DMatrix<f64> {
        &self.c
    }

    /// The stiffness matrix `K`, borrowed.
    pub fn stiffness(&self) -> &DMatrix<f64> {
        &self.k
    }

    /// The default output map: the displacement of every coordinate.
    fn coordinate_outputs(&self) -> OutputMap {
        let n = self.n_coordinates();
        let mut out = OutputMap::zeros(n, n, self.kw.ncols(), self.fu.ncols());
        out.q.fill_with_identity();
        out
    }
}

impl SecondOrderModel for SecondOrderSystem {
    fn m(&self) -> DMatrix<f64> {
        self.m.clone()
    }
    fn c(&self) -> DMatrix<f64> {
        self.c.clone()
    }
    fn k(&self) -> DMatrix<f64> {
        self.k.clone()
    }
    fn kw(&self) -> DMatrix<f64> {
        self.kw.clone()
    }
    fn cw(&self) -> DMatrix<f64> {
        self.cw.clone()
    }
    fn fu(&self) -> DMatrix<f64> {
        self.fu.clone()
    }
    fn coordinate_names(&self) -> Vec<&str> {
        self.coordinate_names.iter().map(String::as_str).collect()
    }
    fn displacement_input_names(&self) -> Vec<&str> {
        self.displacement_input_names
            .iter()
            .map(String::as_str)
            .collect()
    }
    fn force_input_names(&self) -> Vec<&str> {
        self.force_input_names.iter().map(String::as_str).collect()
    }
    fn output_names(&self) -> Vec<&str> {
        match &self.outputs {
            Some((names, _)) => names.iter().map(String::as_str).collect(),
            None => self.coordinate_names(),
        }
    }
    fn outputs(&self) -> OutputMap {
        match &self.outputs {
            Some((_, out)) => out.clone(),
            None => self.coordinate_outputs(),
        }
    }
    fn end_stops(&self) -> Vec<EndStop> {
        self.stops.clone()
    }
}

/// Checks end-stops against a model of `n` coordinates and `n_w`
/// displacement inputs ([`SecondOrderSystem::with_end_stops`]).
pub(crate) fn check_end_stops(stops: &[EndStop], n: usize, n_w: usize) -> Result<()> {
    let fail = |stop: &EndStop, why: String| {
        Err(Error::InvalidArgument {
            name: "end_stops",
            reason: format!("end-stop `{}`: {why}", stop.name),
        })
    };
    for (i, stop) in stops.iter().enumerate() {
        if stop.q.len() != n || stop.w.len() != n_w {
            return fail(
                stop,
                format!(
                    "needs {n} coefficients on q and {n_w} on w, got {} and {}",
                    stop.q.len(),
                    stop.w.len()
                ),
            );
        }
        if !stop.q.iter().chain(&stop.w).all(|v| v.is_finite()) {
            return fail(stop, "a coefficient is not finite".to_owned());
        }
        if stop.q.iter().all(|v| *v == 0.0) {
            return fail(stop, "its deflection involves no coordinate".to_owned());
        }
        if !(stop.k.is_finite() && stop.k > 0.0) {
            return fail(
                stop,
                format!("stiffness must be positive and finite, got {}", stop.k),
            );
        }
        if !(stop.c.is_finite() && stop.c >= 0.0) {
            return fail(
                stop,
                format!("damping must be non-negative and finite, got {}", stop.c),
            );
        }
        if !(stop.lower >= 0.0 && stop.upper >= 0.0) {
            return fail(
                stop,
                format!(
                    "clearances must be non-negative, got {} and {}",
                    stop.lower, stop.upper
                ),
            );
        }
        if stop.lower.is_infinite() && stop.upper.is_infinite() {
            return fail(
                stop,
                "both clearances are infinite: the stop never acts".to_owned(),
            );
        }
        if stops[..i].iter().any(|other| other.name == stop.name) {
            return fail(stop, "the name repeats".to_owned());
        }
    }
    Ok(())
}
