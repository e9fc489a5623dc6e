//! The symmetric eigensolver behind the undamped modes: nalgebra's
//! `SymmetricEigen`, and with the cargo feature `large-modal` faer's
//! self-adjoint eigensolver (sequential) for large matrices.
//!
//! Both reduce to tridiagonal form by Householder reflections; faer's blocked
//! reduction and divide-and-conquer tridiagonal solver are about 3x faster
//! at order 1000, while below `FAER_MIN_ORDER` nalgebra's unblocked code
//! is as fast and needs no copy into another matrix type. faer and its
//! matrix-multiply stack take most of a clean build, so they are optional.

#[cfg(feature = "large-modal")]
use faer::diag::Diag;
#[cfg(feature = "large-modal")]
use faer::dyn_stack::{MemBuffer, MemStack};
#[cfg(feature = "large-modal")]
use faer::linalg::evd::{self, ComputeEigenvectors};
#[cfg(feature = "large-modal")]
use faer::{Mat, Par};
use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::tridiagonal::{self, Tridiagonal};
use crate::{Error, Result};

/// Order from which [`decompose`] uses faer (feature `large-modal`): measured crossover of the two
/// solvers on the chain stiffness matrix (single-threaded, release build).
#[cfg(feature = "large-modal")]
pub(crate) const FAER_MIN_ORDER: usize = 128;

/// Iteration budget of nalgebra's symmetric QR per unit of order.
const EIGEN_ITERATIONS_PER_ORDER: usize = 100;

/// Name reported in [`Error::NoConvergence`].
const ALGORITHM: &str = "symmetric eigensolver";

/// Which implementation solves the symmetric eigenproblem.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Backend {
    /// nalgebra's `SymmetricEigen` (implicit symmetric QR).
    Nalgebra,
    /// faer's self-adjoint eigendecomposition, `Par::Seq`.
    #[cfg(feature = "large-modal")]
    Faer,
}

impl Backend {
    /// The faster backend for a matrix of order `n`.
    #[cfg(feature = "large-modal")]
    pub(crate) fn for_order(n: usize) -> Self {
        if n >= FAER_MIN_ORDER {
            Self::Faer
        } else {
            Self::Nalgebra
        }
    }

    /// The only backend without the feature `large-modal`.
    #[cfg(not(feature = "large-modal"))]
    pub(crate) fn for_order(_n: usize) -> Self {
        Self::Nalgebra
    }
}

/// Eigenvalues `lambda` and orthonormal eigenvectors `Z` (columns) of a
/// symmetric matrix `A = Z diag(lambda) Z'`, in no particular order.
pub(crate) struct SymmetricDecomposition {
    /// The eigenvalues.
    pub(crate) values: DVector<f64>,
    /// The eigenvectors, one column per eigenvalue.
    pub(crate) vectors: DMatrix<f64>,
}

/// Eigendecomposition of the symmetric, finite, square matrix `a` with the
/// given backend; a tridiagonal `a` (exact zeros outside the three central
/// diagonals: a chain of masses) goes to the `O(n^2)` tridiagonal solver
/// instead, and back to the backend whenever that one declines (large
/// clusters of close eigenvalues, see `linalg::tridiagonal`).
///
/// # Errors
///
/// [`Error::NoConvergence`] if the iteration stalls.
pub(crate) fn decompose(a: DMatrix<f64>, backend: Backend) -> Result<SymmetricDecomposition> {
    if let Some(decomposition) = Tridiagonal::detect(&a).and_then(tridiagonal::decompose) {
        return Ok(decomposition);
    }
    match backend {
        Backend::Nalgebra => with_nalgebra(a),
        #[cfg(feature = "large-modal")]
        Backend::Faer => with_faer(&a),
    }
}

fn with_nalgebra(a: DMatrix<f64>) -> Result<SymmetricDecomposition> {
    let max_iter = EIGEN_ITERATIONS_PER_ORDER * a.nrows() + 100;
    let eigen = SymmetricEigen::try_new(a, f64::EPSILON, max_iter).ok_or(Error::NoConvergence {
        algorithm: ALGORITHM,
        iterations: max_iter,
        residual: f64::NAN,
    })?;
    Ok(SymmetricDecomposition {
        values: eigen.eigenvalues,
        vectors: eigen.eigenvectors,
    })
}

#[cfg(feature = "large-modal")]
fn with_faer(a: &DMatrix<f64>) -> Result<SymmetricDecomposition> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(Error::Shape {
            what: "M^-1 K",
            expected: "square".to_owned(),
            rows: n,
            cols: a.ncols(),
        });
    }
    // faer reads only the lower triangle; a copy by element keeps the
    // bridge free of layout assumptions (the cost is O(n^2) against O(n^3)).
    let source = Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)]);
    let mut values = Diag::<f64>::zeros(n);
    let mut vectors = Mat::<f64>::zeros(n, n);
    let par = Par::Seq;
    let params = Default::default();
    let mut buffer = MemBuffer::new(evd::self_adjoint_evd_scratch::<f64>(
        n,
        ComputeEigenvectors::Yes,
        par,
        params,
    ));
    evd::self_adjoint_evd(
        source.as_ref(),
        values.as_mut(),
        Some(vectors.as_mut()),
        par,
        MemStack::new(&mut buffer),
        params,
    )
    .map_err(|_| Error::NoConvergence {
        algorithm: ALGORITHM,
        // faer does not report its iteration count
        iterations: 0,
        residual: f64::NAN,
    })?;
    let values = values.column_vector();
    Ok(SymmetricDecomposition {
        values: DVector::from_fn(n, |i, _| values[i]),
        vectors: DMatrix::from_fn(n, n, |i, j| vectors[(i, j)]),
    })
}
