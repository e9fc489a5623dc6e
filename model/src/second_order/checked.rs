//! Validation of a second-order model before any numerics touch it.
//!
//! Every analysis of a [`SecondOrderModel`] starts here, so that a generated
//! model and the runtime struct fail in the same way on the same defect.

use nalgebra::{Cholesky, DMatrix, DVector, Dyn};

use crate::{Error, OutputMap, Result, SecondOrderModel, check};

/// Relative size below which a Cholesky pivot of `M` counts as zero.
///
/// A pivot `L[j][j]^2` smaller than `n * eps * M[j][j]` means the mass matrix
/// is singular to working precision (a coordinate without inertia).
const PIVOT_TOLERANCE: f64 = f64::EPSILON;

/// Cholesky factor of a symmetric positive definite matrix, after checking
/// shape, finiteness and symmetry.
///
/// Fails with [`Error::NotPositiveDefinite`] when a pivot is not positive or
/// is negligible against the diagonal entry it came from.
///
/// A diagonal matrix (point masses on their own coordinates, the common
/// case) is its own factorization, `L = diag(sqrt(m_jj))` with the pivots
/// `m_jj`: it is factored in `O(n)` instead of `O(n^3)`, so that a chain of a
/// thousand masses does not pay for a dense factorization it does not need.
pub(crate) fn cholesky_spd(what: &'static str, m: &DMatrix<f64>) -> Result<Cholesky<f64, Dyn>> {
    let n = check::square(what, m)?;
    check::finite(what, m)?;
    check::symmetric(what, m)?;
    if is_diagonal(m) {
        let diagonal = m.diagonal();
        if diagonal.iter().any(|&d| negligible_pivot(d, d, n)) {
            return Err(Error::NotPositiveDefinite { what });
        }
        let l = DMatrix::from_diagonal(&diagonal.map(f64::sqrt));
        // L is lower triangular with a positive diagonal: a valid factor.
        return Ok(Cholesky::pack_dirty(l));
    }
    let chol = Cholesky::new(m.clone()).ok_or(Error::NotPositiveDefinite { what })?;
    let l = chol.l_dirty();
    for j in 0..n {
        if negligible_pivot(l[(j, j)] * l[(j, j)], m[(j, j)], n) {
            return Err(Error::NotPositiveDefinite { what });
        }
    }
    Ok(chol)
}

/// Whether a Cholesky pivot `L[j][j]^2` is not positive or negligible
/// against the diagonal entry `M[j][j]` it came from (finite input: a NaN
/// pivot cannot occur).
fn negligible_pivot(pivot: f64, diagonal: f64, n: usize) -> bool {
    pivot <= n as f64 * PIVOT_TOLERANCE * diagonal.abs()
}

/// Whether every off-diagonal entry of the square matrix `m` is zero.
pub(crate) fn is_diagonal(m: &DMatrix<f64>) -> bool {
    let n = m.nrows();
    // `abs() <= 0.0` is an exact zero test that also rejects NaN.
    (0..n).all(|j| (0..n).all(|i| i == j || m[(i, j)].abs() <= 0.0))
}

/// Order of the mass matrix `m`: fails with [`Error::Shape`] unless it is
/// square with at least one row (a model has at least one coordinate).
pub(crate) fn mass_order(m: &DMatrix<f64>) -> Result<usize> {
    let n = check::square("M", m)?;
    if n == 0 {
        return Err(Error::Shape {
            what: "M",
            expected: "at least 1x1".to_owned(),
            rows: 0,
            cols: 0,
        });
    }
    Ok(n)
}

/// Fails with [`Error::Shape`] unless `m` is `rows x cols`, then with
/// [`Error::NonFinite`] on NaN or infinity.
pub(crate) fn matrix(what: &'static str, m: &DMatrix<f64>, rows: usize, cols: usize) -> Result<()> {
    check::shape(what, m, rows, cols)?;
    check::finite(what, m)
}

/// Fails with [`Error::InvalidArgument`] unless there are `expected` names, all distinct.
pub(crate) fn names<S: AsRef<str>>(what: &'static str, names: &[S], expected: usize) -> Result<()> {
    if names.len() != expected {
        return Err(Error::InvalidArgument {
            name: what,
            reason: format!("expected {expected} names, got {}", names.len()),
        });
    }
    for (i, a) in names.iter().enumerate() {
        if names[..i].iter().any(|b| b.as_ref() == a.as_ref()) {
            return Err(Error::InvalidArgument {
                name: what,
                reason: format!("duplicate name `{}`", a.as_ref()),
            });
        }
    }
    Ok(())
}

/// Checks every matrix of an output map against the model sizes.
pub(crate) fn output_map(out: &OutputMap, n: usize, n_w: usize, n_u: usize) -> Result<()> {
    let p = out.n_outputs();
    matrix("outputs.q", &out.q, p, n)?;
    matrix("outputs.v", &out.v, p, n)?;
    matrix("outputs.a", &out.a, p, n)?;
    matrix("outputs.w", &out.w, p, n_w)?;
    matrix("outputs.wd", &out.wd, p, n_w)?;
    matrix("outputs.u", &out.u, p, n_u)
}

/// The matrices of a second-order model, checked, with the Cholesky factor of `M`.
pub(crate) struct CheckedModel {
    /// Mass matrix `M`.
    pub m: DMatrix<f64>,
    /// Damping matrix `C`.
    pub c: DMatrix<f64>,
    /// Stiffness matrix `K`.
    pub k: DMatrix<f64>,
    /// Stiffness coupling `Kw`.
    pub kw: DMatrix<f64>,
    /// Damping coupling `Cw`.
    pub cw: DMatrix<f64>,
    /// Force distribution `Fu`.
    pub fu: DMatrix<f64>,
    /// Output equation.
    pub out: OutputMap,
    /// Cholesky factor of `M`.
    pub chol: Cholesky<f64, Dyn>,
    /// The diagonal of that factor, `sqrt(m_ii)`, when `M` is diagonal: `M^-1 X`
    /// is then two divisions an entry instead of two triangular solves.
    diagonal_root: Option<DVector<f64>>,
    /// Coordinate names.
    pub coordinate_names: Vec<String>,
    /// Output names.
    pub output_names: Vec<String>,
    /// Displacement input names.
    pub w_names: Vec<String>,
}

impl CheckedModel {
    /// Reads and checks every matrix and name list of `model`.
    pub(crate) fn new<S: SecondOrderModel + ?Sized>(model: &S) -> Result<Self> {
        let m = model.m();
        let n = mass_order(&m)?;
        let (c, k, kw, cw, fu) = (model.c(), model.k(), model.kw(), model.cw(), model.fu());
        let (n_w, n_u) = (kw.ncols(), fu.ncols());
        matrix("C", &c, n, n)?;
        matrix("K", &k, n, n)?;
        matrix("Kw", &kw, n, n_w)?;
        matrix("Cw", &cw, n, n_w)?;
        matrix("Fu", &fu, n, n_u)?;
        check::symmetric("C", &c)?;
        check::symmetric("K", &k)?;
        let chol = cholesky_spd("M", &m)?;
        let diagonal_root = is_diagonal(&m).then(|| chol.l_dirty().diagonal());
        let out = model.outputs();
        output_map(&out, n, n_w, n_u)?;
        let coordinate_names = super::owned_names(model.coordinate_names());
        names("coordinate_names", &coordinate_names, n)?;
        let w_names = super::owned_names(model.displacement_input_names());
        names("displacement_input_names", &w_names, n_w)?;
        names("force_input_names", &model.force_input_names(), n_u)?;
        let output_names = super::owned_names(model.output_names());
        names("output_names", &output_names, out.n_outputs())?;
        Ok(Self {
            m,
            c,
            k,
            kw,
            cw,
            fu,
            out,
            chol,
            diagonal_root,
            coordinate_names,
            output_names,
            w_names,
        })
    }

    /// Number of coordinates `n`.
    pub(crate) fn n(&self) -> usize {
        self.k.nrows()
    }

    /// `M^-1 X` through the Cholesky factor.
    pub(crate) fn solve(&self, x: &DMatrix<f64>) -> DMatrix<f64> {
        match &self.diagonal_root {
            // the two triangular solves with a diagonal factor, entry by
            // entry: `(x / l) / l`, the same roundings as `Cholesky::solve`
            Some(root) => {
                let mut y = x.clone();
                for mut column in y.column_iter_mut() {
                    for (v, l) in column.iter_mut().zip(root.iter()) {
                        *v = *v / l / l;
                    }
                }
                y
            }
            None => self.chol.solve(x),
        }
    }
}
