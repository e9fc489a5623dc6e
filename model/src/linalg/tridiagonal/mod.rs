//! Eigenvalues and eigenvectors of a symmetric tridiagonal matrix in
//! `O(n^2)` work, for the matrices that are tridiagonal already (a chain of
//! masses, and every generated model whose coordinates are numbered along
//! its springs): the dense path spends `O(n^3)` on a Householder reduction
//! and on accumulating every QR rotation into the eigenvectors.
//!
//! * [`Tridiagonal::detect`]: the diagonal and off-diagonal of a dense
//!   symmetric matrix whose bandwidth is at most 1 (exact zeros outside).
//! * [`values`]: the eigenvalues of each unreduced block by implicit QL
//!   with Wilkinson shifts, without vectors (`O(n^2)`).
//! * [`vectors`]: one eigenvector per eigenvalue by inverse iteration,
//!   re-orthogonalized within clusters of close eigenvalues (LAPACK's
//!   `dstein`).
//!
//! [`decompose`] returns `None` whenever the result could not be trusted or
//! would cost more than the dense path (clusters so large that their
//! re-orthogonalization is `O(n^3)`, a stalled iteration, a residual above
//! its bound); the caller then solves the dense problem.

mod values;
mod vectors;

use nalgebra::{DMatrix, DVector};

use super::symmetric_eigen::SymmetricDecomposition;

/// A symmetric tridiagonal matrix: `diagonal[i]` and `off[i]`, the entry
/// coupling rows `i` and `i + 1`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Tridiagonal {
    /// The diagonal, length `n`.
    pub(crate) diagonal: Vec<f64>,
    /// The off-diagonal, length `n - 1` (empty for `n <= 1`).
    pub(crate) off: Vec<f64>,
}

/// An unreduced block `start..end` of the matrix (all its off-diagonal
/// entries non-negligible).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Block {
    start: usize,
    end: usize,
}

impl Block {
    fn len(self) -> usize {
        self.end - self.start
    }
}

impl Tridiagonal {
    /// The tridiagonal part of the square symmetric `a`, or `None` when an
    /// entry outside the three central diagonals is not exactly zero.
    pub(crate) fn detect(a: &DMatrix<f64>) -> Option<Self> {
        let n = a.nrows();
        for (j, column) in a.column_iter().enumerate() {
            let column = column.as_slice();
            let band = j.saturating_sub(1)..(j + 2).min(n);
            if column[..band.start].iter().any(|&x| x != 0.0)
                || column[band.end..].iter().any(|&x| x != 0.0)
            {
                return None;
            }
        }
        Some(Self {
            diagonal: (0..n).map(|i| a[(i, i)]).collect(),
            off: (1..n).map(|i| a[(i, i - 1)]).collect(),
        })
    }

    fn order(&self) -> usize {
        self.diagonal.len()
    }

    /// Sets off-diagonal entries negligible against their neighbours'
    /// diagonal entries (`|e_i| <= eps sqrt(|d_i| |d_i+1|)`, as LAPACK's
    /// `dsteqr`) to zero, and returns the unreduced blocks.
    fn split(&mut self) -> Vec<Block> {
        let mut blocks = Vec::new();
        let mut start = 0;
        for i in 0..self.off.len() {
            let scale = self.diagonal[i].abs().sqrt() * self.diagonal[i + 1].abs().sqrt();
            if self.off[i].abs() <= f64::EPSILON * scale {
                self.off[i] = 0.0;
                blocks.push(Block { start, end: i + 1 });
                start = i + 1;
            }
        }
        blocks.push(Block {
            start,
            end: self.order(),
        });
        blocks
    }

    /// 1-norm of the block (largest absolute row sum).
    fn norm1(&self, block: Block) -> f64 {
        (block.start..block.end)
            .map(|i| {
                let left = if i > block.start {
                    self.off[i - 1]
                } else {
                    0.0
                };
                let right = if i + 1 < block.end { self.off[i] } else { 0.0 };
                self.diagonal[i].abs() + left.abs() + right.abs()
            })
            .fold(0.0, f64::max)
    }
}

/// Eigenvalues and orthonormal eigenvectors of `t`, or `None` when this
/// path cannot promise the accuracy of the dense one (see the module
/// documentation); the eigenvalues of each block ascending.
pub(crate) fn decompose(mut t: Tridiagonal) -> Option<SymmetricDecomposition> {
    let n = t.order();
    let blocks = t.split();
    let mut values = Vec::with_capacity(n);
    for &block in &blocks {
        let mut block_values = values::eigenvalues(
            &t.diagonal[block.start..block.end],
            &t.off[block.start..block.end - 1],
        )?;
        block_values.sort_by(f64::total_cmp);
        values.extend(block_values);
    }
    let vectors = vectors::eigenvectors(&t, &blocks, &values)?;
    Some(SymmetricDecomposition {
        values: DVector::from_vec(values),
        vectors,
    })
}

#[cfg(test)]
mod tests;
