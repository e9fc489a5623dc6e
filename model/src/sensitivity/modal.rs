//! Exact derivatives of natural frequencies and mass-normalized mode shapes
//! with respect to one parameter.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use crate::modal::{self, UndampedModes};
use crate::{Error, ModelDerivative, Result, SecondOrderModel, check};

/// Relative gap `|λj - λk| / λmax` below which two eigenvalues are treated as
/// one repeated eigenvalue: their individual shapes are not differentiable
/// (any rotation within the pair is a mode), their frequencies are, as the
/// eigenvalues of the projected derivative.
pub const REPEATED_TOLERANCE: f64 = 1e-8;

/// Derivatives of the undamped modes of `M q'' + K q = 0` with respect to one
/// parameter `p`: `dω_j/dp` for every mode, and `dφ_j/dp` of the
/// mass-normalized shapes where the frequency is simple.
///
/// With `λ_j = ω_j²` and `φ_j' M φ_k = δ_jk`, the eigenvalue derivative is
/// `dλ_j = φ_j' (dK - λ_j dM) φ_j` and, because the `n` shapes are a complete
/// basis, the shape derivative is exactly
///
/// ```text
/// dφ_j = Σ_{k≠j} φ_k φ_k'(dK - λ_j dM)φ_j / (λ_j - λ_k)  -  ½ (φ_j' dM φ_j) φ_j
/// ```
///
/// (the last term keeps `φ_j' M φ_j = 1`; Fox and Kapoor, "Rates of change of
/// eigenvalues and eigenvectors", AIAA J. 6, 1968). For a group of repeated
/// frequencies (relative gap below [`REPEATED_TOLERANCE`]) the frequency
/// derivatives are the eigenvalues of `Φ_g'(dK - λ dM)Φ_g` over the group
/// (sorted ascending, as the modes are), and the shape derivatives of the
/// group are not defined: [`shape`](Self::shape) says so.
///
/// # Examples
///
/// ```
/// use lumped_model::{ModelDerivative, OutputMap, sensitivity};
/// use nalgebra::DMatrix;
///
/// // one mass m = 2 on a spring k = 8: ω = sqrt(k/m) = 2, dω/dk = 1/(2 m ω) = 1/8
/// let (m, k) = (DMatrix::from_element(1, 1, 2.0), DMatrix::from_element(1, 1, 8.0));
/// let d = ModelDerivative::new("k", DMatrix::zeros(1, 1), DMatrix::zeros(1, 1),
///     DMatrix::from_element(1, 1, 1.0), DMatrix::zeros(1, 0), DMatrix::zeros(1, 0),
///     DMatrix::zeros(1, 0), OutputMap::zeros(0, 1, 0, 0))?;
/// let s = sensitivity::modes(&m, &k, &d)?;
/// assert!((s.angular_frequencies()[0] - 0.125).abs() < 1e-15);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ModeSensitivity {
    parameter: String,
    d_omega: DVector<f64>,
    d_shapes: DMatrix<f64>,
    simple: Vec<bool>,
}

impl ModeSensitivity {
    /// The parameter differentiated by.
    pub fn parameter(&self) -> &str {
        &self.parameter
    }

    /// `dω_j/dp` (rad/s per unit of the parameter), in the order of the modes.
    pub fn angular_frequencies(&self) -> &DVector<f64> {
        &self.d_omega
    }

    /// `df_j/dp` (Hz per unit of the parameter).
    pub fn frequencies_hz(&self) -> DVector<f64> {
        &self.d_omega / (2.0 * std::f64::consts::PI)
    }

    /// `dφ_j/dp` of the mass-normalized shape of mode `j`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] for a mode index out of range, and
    /// [`Error::Unsupported`] for a mode whose frequency is repeated (its
    /// shape is not a differentiable function of the parameter).
    pub fn shape(&self, mode: usize) -> Result<DVector<f64>> {
        check::indices("mode", &[mode], self.simple.len())?;
        if !self.simple[mode] {
            return Err(Error::Unsupported {
                reason: format!(
                    "mode {mode} has a repeated frequency: its shape has no derivative \
                     (any combination within the group is a mode)"
                ),
            });
        }
        Ok(self.d_shapes.column(mode).into_owned())
    }

    /// Whether the frequency of `mode` is simple (its shape derivative exists).
    pub fn is_simple(&self, mode: usize) -> bool {
        self.simple.get(mode).copied().unwrap_or(false)
    }
}

/// Derivatives of the modes of `(m, k)` with respect to the parameter of `d`.
///
/// # Errors
///
/// As [`modal::undamped`] for `(m, k)`; [`Error::Shape`] when `d` belongs to
/// a model of another size; [`Error::Unsupported`] when a mode is rigid (a
/// zero frequency has no derivative `dω = dλ / 2ω`).
pub fn modes(m: &DMatrix<f64>, k: &DMatrix<f64>, d: &ModelDerivative) -> Result<ModeSensitivity> {
    let modes = modal::undamped(m, k)?;
    from_modes(&modes, d)
}

/// Derivatives of the modes of a model with respect to its parameter `name`,
/// from the model's exact [`derivative`](SecondOrderModel::derivative).
///
/// # Errors
///
/// As [`SecondOrderModel::derivative`] (an unknown parameter lists the
/// known ones) and [`modes`].
///
/// # Examples
///
/// ```
/// use lumped_model::{SecondOrderSystem, sensitivity};
/// use nalgebra::DMatrix;
///
/// // a model without parameters cannot be differentiated
/// let sys = SecondOrderSystem::new(DMatrix::from_element(1, 1, 1.0), DMatrix::zeros(1, 1), DMatrix::from_element(1, 1, 1.0))?;
/// assert!(sensitivity::modes_of(&sys, "k").is_err());
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn modes_of<S: SecondOrderModel + ?Sized>(model: &S, name: &str) -> Result<ModeSensitivity> {
    let d = model.derivative(name)?;
    let modes = modal::undamped_of(model)?;
    from_modes(&modes, &d)
}

/// The derivatives from modes already computed.
fn from_modes(modes: &UndampedModes, d: &ModelDerivative) -> Result<ModeSensitivity> {
    let phi = modes.shapes();
    let n = phi.nrows();
    check::shape("dK", d.k(), n, n)?;
    let omega = modes.angular_frequencies();
    if let Some(j) = omega.iter().position(|w| *w <= 0.0) {
        return Err(Error::Unsupported {
            reason: format!("mode {j} is rigid: a zero frequency has no derivative"),
        });
    }
    let lambda = omega.map(|w| w * w);
    let scale = lambda.amax();
    // Φ' dK Φ and Φ' dM Φ: every derivative below is an entry of these.
    let dk = phi.transpose() * d.k() * phi;
    let dm = phi.transpose() * d.m() * phi;
    let groups = repeated_groups(&lambda, scale);
    let mut d_lambda = DVector::zeros(n);
    let mut simple = vec![true; n];
    for group in &groups {
        if group.len() == 1 {
            let j = group[0];
            d_lambda[j] = dk[(j, j)] - lambda[j] * dm[(j, j)];
            continue;
        }
        // The derivatives of a repeated λ are the eigenvalues of the
        // projected pencil derivative over the group's basis.
        let mean = group.iter().map(|&j| lambda[j]).sum::<f64>() / group.len() as f64;
        let g = DMatrix::from_fn(group.len(), group.len(), |a, b| {
            let (j, k) = (group[a], group[b]);
            let v = dk[(j, k)] - mean * dm[(j, k)];
            let w = dk[(k, j)] - mean * dm[(k, j)];
            0.5 * (v + w)
        });
        let mut values: Vec<f64> = SymmetricEigen::new(g).eigenvalues.iter().copied().collect();
        values.sort_by(f64::total_cmp);
        for (&j, v) in group.iter().zip(values) {
            d_lambda[j] = v;
            simple[j] = false;
        }
    }
    let d_omega = DVector::from_fn(n, |j, _| d_lambda[j] / (2.0 * omega[j]));
    let mut d_shapes = DMatrix::zeros(n, n);
    for j in (0..n).filter(|&j| simple[j]) {
        let mut coefficients = DVector::zeros(n);
        for k in (0..n).filter(|&k| k != j) {
            coefficients[k] = (dk[(k, j)] - lambda[j] * dm[(k, j)]) / (lambda[j] - lambda[k]);
        }
        coefficients[j] = -0.5 * dm[(j, j)];
        d_shapes.set_column(j, &(phi * coefficients));
    }
    check::finite("mode shape derivatives", &d_shapes)?;
    Ok(ModeSensitivity {
        parameter: d.parameter().to_owned(),
        d_omega,
        d_shapes,
        simple,
    })
}

/// Consecutive indices of the ascending `lambda` whose relative gaps are
/// below [`REPEATED_TOLERANCE`] of `scale`, as groups (singletons for simple
/// eigenvalues).
fn repeated_groups(lambda: &DVector<f64>, scale: f64) -> Vec<Vec<usize>> {
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for j in 0..lambda.len() {
        match groups.last_mut() {
            Some(last)
                if (lambda[j] - lambda[last[last.len() - 1]]).abs()
                    <= REPEATED_TOLERANCE * scale =>
            {
                last.push(j);
            }
            _ => groups.push(vec![j]),
        }
    }
    groups
}
