//! Eigenvectors of a symmetric tridiagonal matrix by inverse iteration, as
//! LAPACK's `dstein` (Jessup and Ipsen, SIAM J. Sci. Stat. Comput. 13,
//! 1992): for each eigenvalue, an LU factorization with partial pivoting of
//! `T - lambda I` and a few solves from a pseudo-random start, each
//! vector re-orthogonalized by modified Gram-Schmidt after every solve
//! against the vectors already computed whose eigenvalues lie within
//! `1e-3 ‖T‖₁` of its own. Vectors further apart are orthogonal to about
//! `eps ‖T‖₁ / gap <= 1e3 eps` without it, the bound that lets `dstein`
//! skip vectors of other clusters; `dstein` orthogonalizes against the
//! whole chain of neighbours closer than that gap, which at the ends of a
//! chain's spectrum (a fifth of the modes each) makes the work `O(n^3)`.
//!
//! Work: `O(n)` a solve, and `O(k n)` for `k` eigenvalues within the gap.
//! When the clusters would make that `O(n^3)` ([`MAX_CLUSTER_WORK`]), when
//! an iteration does not converge, or when a vector's residual exceeds
//! [`RESIDUAL_BOUND`], the answer is `None`.

use nalgebra::DMatrix;

use super::{Block, Tridiagonal};

/// Solves allowed per eigenvector (`dstein`'s `MAXITS`).
const MAX_SOLVES: usize = 5;

/// Solves past the first one whose solution had grown enough (`dstein`'s
/// `EXTRA`): they refine the direction within a cluster.
const EXTRA_SOLVES: usize = 2;

/// A vector is re-orthogonalized against the vectors whose eigenvalues are
/// closer than this fraction of `‖T‖₁` to its own (`dstein`'s `ODM3`).
const CLUSTER_GAP: f64 = 1e-3;

/// Largest re-orthogonalization work, the number of pairs of eigenvalues
/// within [`CLUSTER_GAP`], as a fraction of `n^2 / 2`: beyond it the dense
/// path is faster.
const MAX_CLUSTER_WORK: f64 = 0.25;

/// Largest accepted residual `‖T z - lambda z‖_inf` of a unit vector `z`,
/// in units of `eps ‖T‖₁` (inverse iteration gives a few units).
const RESIDUAL_BOUND: f64 = 64.0;

/// One unit eigenvector per eigenvalue of `values` (ascending within each
/// block of `blocks`, in block order), as the columns of an `n x n` matrix;
/// `None` as the module documentation says.
pub(super) fn eigenvectors(
    t: &Tridiagonal,
    blocks: &[Block],
    values: &[f64],
) -> Option<DMatrix<f64>> {
    let n = t.order();
    let mut z = DMatrix::zeros(n, n);
    let mut random = uniform(0x5eed);
    let mut cluster_work = 0.0;
    for &block in blocks {
        let norm = t.norm1(block);
        let lambdas = &values[block.start..block.end];
        if block.len() == 1 {
            z[(block.start, block.start)] = 1.0;
            continue;
        }
        let mut window = block.start;
        let mut previous = f64::NEG_INFINITY;
        for (offset, &lambda) in lambdas.iter().enumerate() {
            let j = block.start + offset;
            while lambda - values[window] > CLUSTER_GAP * norm {
                window += 1;
            }
            cluster_work += (j - window) as f64;
            if cluster_work > MAX_CLUSTER_WORK * (n * n) as f64 / 2.0 {
                return None;
            }
            // coincident eigenvalues: a relative perturbation separates the
            // factorizations (dstein), the re-orthogonalization the vectors
            let shift = if offset > 0 {
                lambda.max(previous + 10.0 * f64::EPSILON * lambda.abs().max(f64::EPSILON * norm))
            } else {
                lambda
            };
            previous = shift;
            let x = inverse_iteration(t, block, shift, norm, &z, window..j, &mut random)?;
            if residual(t, block, lambda, &x) > RESIDUAL_BOUND * f64::EPSILON * norm {
                return None;
            }
            z.column_mut(j).as_mut_slice()[block.start..block.end].copy_from_slice(&x);
        }
    }
    Some(z)
}

/// The unit eigenvector of the block of `t` for `lambda`, orthogonalized
/// against the columns `cluster` of `z` (its eigenvalue's neighbours);
/// `None` if it does not converge.
fn inverse_iteration(
    t: &Tridiagonal,
    block: Block,
    lambda: f64,
    norm: f64,
    z: &DMatrix<f64>,
    cluster: std::ops::Range<usize>,
    random: &mut impl FnMut() -> f64,
) -> Option<Vec<f64>> {
    let size = block.len();
    let lu = ShiftedLu::new(
        &t.diagonal[block.start..block.end],
        &t.off[block.start..block.end - 1],
        lambda,
    );
    let mut x: Vec<f64> = (0..size).map(|_| random()).collect();
    // a solution this large (for a right-hand side scaled as below) means
    // T - lambda I amplified it as only an eigenvector direction does
    let converged = (0.1 / size as f64).sqrt();
    let scale = size as f64 * norm * f64::EPSILON.max(lu.last_pivot().abs());
    let mut grown = 0;
    for _ in 0..MAX_SOLVES {
        let top = amax(&x);
        if top == 0.0 || !top.is_finite() {
            return None;
        }
        x.iter_mut().for_each(|v| *v *= scale / top);
        lu.solve(&mut x);
        for i in cluster.clone() {
            let column = i * z.nrows();
            let other = &z.as_slice()[column + block.start..column + block.end];
            let dot = dot(&x, other);
            x.iter_mut().zip(other).for_each(|(a, b)| *a -= dot * b);
        }
        if amax(&x) >= converged {
            grown += 1;
            if grown > EXTRA_SOLVES {
                let length = x.iter().map(|v| v * v).sum::<f64>().sqrt();
                if !(length > 0.0 && length.is_finite()) {
                    return None;
                }
                x.iter_mut().for_each(|v| *v /= length);
                return Some(x);
            }
        }
    }
    None
}

/// `‖T x - lambda x‖_inf` on the block.
fn residual(t: &Tridiagonal, block: Block, lambda: f64, x: &[f64]) -> f64 {
    let d = &t.diagonal[block.start..block.end];
    let e = &t.off[block.start..block.end - 1];
    (0..x.len())
        .map(|i| {
            let mut r = (d[i] - lambda) * x[i];
            if i > 0 {
                r += e[i - 1] * x[i - 1];
            }
            if i + 1 < x.len() {
                r += e[i] * x[i + 1];
            }
            r.abs()
        })
        .fold(0.0, f64::max)
}

/// `x' y` in four independent partial sums (one chain of additions would
/// cost its latency per entry).
fn dot(x: &[f64], y: &[f64]) -> f64 {
    let mut sums = [0.0; 4];
    let (xs, ys) = (x.chunks_exact(4), y.chunks_exact(4));
    let tail: f64 = xs
        .remainder()
        .iter()
        .zip(ys.remainder())
        .map(|(a, b)| a * b)
        .sum();
    for (a, b) in xs.zip(ys) {
        for lane in 0..4 {
            sums[lane] += a[lane] * b[lane];
        }
    }
    (sums[0] + sums[1]) + (sums[2] + sums[3]) + tail
}

fn amax(x: &[f64]) -> f64 {
    x.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

/// `T - lambda I = P L U` by Gaussian elimination with partial pivoting on
/// scaled rows (LAPACK's `dlagtf`): `U` has the diagonal `u0` and two
/// superdiagonals `u1`, `u2`; `L` the multipliers `l`; `swapped[k]` says
/// whether rows `k` and `k + 1` were interchanged.
struct ShiftedLu {
    u1: Vec<f64>,
    u2: Vec<f64>,
    l: Vec<f64>,
    swapped: Vec<bool>,
    /// The last pivot, unperturbed.
    last: f64,
    /// `1 / u0[k]`, pivots smaller than `eps max |U|` perturbed to that size.
    inverse: Vec<f64>,
}

impl ShiftedLu {
    fn new(d: &[f64], e: &[f64], lambda: f64) -> Self {
        let n = d.len();
        let mut u0: Vec<f64> = d.iter().map(|&v| v - lambda).collect();
        let mut u1 = e.to_vec();
        let mut u2 = vec![0.0; n.saturating_sub(2)];
        let mut l = e.to_vec();
        let mut swapped = vec![false; n.saturating_sub(1)];
        let mut scale1 = u0[0].abs() + u1.first().map_or(0.0, |v| v.abs());
        for k in 0..n - 1 {
            let mut scale2 = l[k].abs() + u0[k + 1].abs();
            if k + 1 < n - 1 {
                scale2 += u1[k + 1].abs();
            }
            let pivot1 = if u0[k] == 0.0 {
                0.0
            } else {
                u0[k].abs() / scale1
            };
            if l[k] == 0.0 {
                scale1 = scale2;
                continue;
            }
            let pivot2 = l[k].abs() / scale2;
            if pivot2 <= pivot1 {
                scale1 = scale2;
                l[k] /= u0[k];
                u0[k + 1] -= l[k] * u1[k];
            } else {
                swapped[k] = true;
                let mult = u0[k] / l[k];
                u0[k] = l[k];
                let below = u0[k + 1];
                u0[k + 1] = u1[k] - mult * below;
                if k + 1 < n - 1 {
                    u2[k] = u1[k + 1];
                    u1[k + 1] = -mult * u2[k];
                }
                u1[k] = below;
                l[k] = mult;
            }
        }
        let mut tiny = 0.0_f64;
        for k in 0..n {
            tiny = tiny.max(u0[k].abs());
            if k >= 1 {
                tiny = tiny.max(u1[k - 1].abs());
            }
            if k >= 2 {
                tiny = tiny.max(u2[k - 2].abs());
            }
        }
        tiny *= f64::EPSILON;
        if tiny == 0.0 {
            tiny = f64::EPSILON;
        }
        // pivots below `tiny` pushed away from zero once (`dlagts` does it in
        // every solve), then inverted: the solves multiply
        let last = u0[n - 1];
        let inverse = u0
            .iter()
            .map(|&p| 1.0 / if p.abs() < tiny { tiny.copysign(p) } else { p })
            .collect();
        Self {
            last,
            inverse,
            u1,
            u2,
            l,
            swapped,
        }
    }

    fn last_pivot(&self) -> f64 {
        self.last
    }

    /// Overwrites `y` with `(T - lambda I)^-1 y`, tiny pivots pushed away
    /// from zero (`dlagts`, job -1).
    fn solve(&self, y: &mut [f64]) {
        let n = y.len();
        for k in 1..n {
            if self.swapped[k - 1] {
                let above = y[k - 1];
                y[k - 1] = y[k];
                y[k] = above - self.l[k - 1] * y[k];
            } else {
                y[k] -= self.l[k - 1] * y[k - 1];
            }
        }
        for k in (0..n).rev() {
            let mut rhs = y[k];
            if k + 1 < n {
                rhs -= self.u1[k] * y[k + 1];
            }
            if k + 2 < n {
                rhs -= self.u2[k] * y[k + 2];
            }
            // an overflow here makes the iterate non-finite, which
            // `inverse_iteration` refuses
            y[k] = rhs * self.inverse[k];
        }
    }
}

/// Uniform numbers in `[-1, 1)` from a fixed-seed linear congruential
/// generator: reproducible start vectors.
fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        2.0 * ((state >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    }
}
