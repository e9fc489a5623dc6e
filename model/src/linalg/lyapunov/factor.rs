//! Hammarling's method: the triangular factor of the solution of a stable
//! Lyapunov equation whose constant term is given as `B B'`.
//!
//! ```text
//! continuous:  A X + X A' + B B' = 0        discrete:  A X A' - X + B B' = 0
//! ```
//!
//! With the balancing `A = S A~ S^-1` and the real Schur form `A~ = Z T Z'`
//! of [`Lyapunov`], `Y = Z' S^-1 X S^-1 Z` solves the same equation for `T`
//! and the factor `G` of `G G' = (Z' S^-1 B)(Z' S^-1 B)'`, made square and
//! upper triangular by Givens rotations. `Y = R R'` with `R` upper
//! triangular is found from the last diagonal block of `T` (order `b` of 1
//! or 2) up, never forming `Y`: with
//!
//! ```text
//! T = [T1 T12]   R = [R1 R12]   G = [G1 G12]
//!     [0  T22]       [0  R22]       [0  G22]
//! ```
//!
//! `R22` is the factor of the `b x b` equation of `T22` and `G22`; `R12`
//! solves a Sylvester (continuous) or Stein-Sylvester (discrete) equation
//! with `T1` on the left and a `b x b` matrix similar to `T22` on the right
//! (solved block by block as in Bartels-Stewart); and the rest is the same
//! problem of order `n - b` for `T1` and a factor `G1~` with
//! `G1~ G1~' = G1 G1' + W W'`, `W` of `b` columns, re-triangularized by Givens
//! rotations. In exact arithmetic:
//!
//! ```text
//! continuous:  K = R22^-1 G22,  M = R22^-1 T22 R22,
//!              T1 R12 + R12 M' = -T12 R22 - G12 K',   W = G12 - R12 K
//! discrete:    [M, K] = R22^-1 [T22 R22, G22] has orthonormal rows, [P, L] completes them,
//!              T1 R12 M' - R12 = -T12 R22 M' - G12 K',
//!              W = (T1 R12 + T12 R22) P' + G12 L'
//! ```
//!
//! Finally `X = (S Z R)(S Z R)'` and `S Z R` is re-triangularized by Givens
//! rotations into `U`. Only the `2 x 2` equation of a complex pair is solved
//! for its `Y22` (then factored): its condition is that of the block, not of
//! `X`. Everything is real; no complex arithmetic.
//!
//! S. J. Hammarling, "Numerical solution of the stable, non-negative
//! definite Lyapunov equation", IMA J. Numer. Anal. 2, 1982, 303-323 (and
//! its real 2x2-block form in SLICOT's SB03OD / SB03OT).

use nalgebra::{Complex, DMatrix};

use super::{
    Kind, Lyapunov, load, require_regular_at_rest, require_stable_pole, small_sylvester, store,
};
use crate::check::all_finite;
use crate::{Error, Result, check};

impl Lyapunov {
    /// The upper triangular `U` with `U U' = X` for the constant term `B B'`.
    fn factor(&self, b: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        let n = self.t.nrows();
        self.require_stable()?;
        let scaled = DMatrix::from_fn(n, b.ncols(), |i, j| b[(i, j)] / self.s[i]);
        let mut g = DMatrix::zeros(n, n);
        absorb(&mut g, n, &(self.u.transpose() * scaled));
        let r = self.schur_factor(g)?;
        let zr = &self.u * r;
        let szr = DMatrix::from_fn(n, n, |i, j| zr[(i, j)] * self.s[i]);
        let mut u = DMatrix::zeros(n, n);
        absorb(&mut u, n, &szr);
        if all_finite(&u) {
            Ok(u)
        } else {
            Err(Error::Unsupported {
                reason: "the Lyapunov factor overflows f64".to_owned(),
            })
        }
    }

    /// Fails with [`Error::Unstable`] on the first diagonal block of `T`
    /// whose least stable eigenvalue is not strictly stable.
    fn require_stable(&self) -> Result<()> {
        for &(j, size) in &self.blocks {
            let t = &self.t;
            let pole = if size == 1 {
                Complex::new(t[(j, j)], 0.0)
            } else {
                least_stable(
                    self.kind,
                    [t[(j, j)], t[(j, j + 1)], t[(j + 1, j)], t[(j + 1, j + 1)]],
                )
            };
            require_stable_pole(self.kind, pole)?;
        }
        require_regular_at_rest(&self.a, self.kind)
    }

    /// `R` upper triangular with `R R' = Y` for `T` and the upper triangular
    /// factor `g` of the constant term, from the last block up.
    fn schur_factor(&self, mut g: DMatrix<f64>) -> Result<DMatrix<f64>> {
        let n = self.t.nrows();
        let t = &self.t;
        let mut r = DMatrix::zeros(n, n);
        for &(j, size) in self.blocks.iter().rev() {
            let g12 = g.view((0, j), (j, size)).clone_owned();
            let g22 = g.view((j, j), (size, size)).clone_owned();
            let scale = g22.amax();
            if scale == 0.0 {
                // Y22 = 0: these Schur coordinates are not reached, R22 = R12 = 0
                // and the columns G12 pass to the leading problem unchanged.
                absorb(&mut g, j, &g12);
                continue;
            }
            let t22 = t.view((j, j), (size, size)).clone_owned();
            // R22, K and M are computed for G22 / scale (K and M do not depend on it)
            let g22 = g22 / scale;
            let r22 = self.block_factor(&t22, &g22)?;
            let inverse = upper_inverse(&r22);
            let k = &inverse * &g22;
            let m = &inverse * &t22 * &r22;
            let r22 = r22 * scale;
            let t12 = t.view((0, j), (j, size));
            let rhs = match self.kind {
                Kind::Continuous => -(t12 * &r22) - &g12 * k.transpose(),
                Kind::Discrete => -(t12 * &r22 * m.transpose()) - &g12 * k.transpose(),
            };
            let r12 = self.leading_sylvester(j, &m, rhs)?;
            let w = match self.kind {
                Kind::Continuous => &g12 - &r12 * &k,
                Kind::Discrete => {
                    let (p, l) = complement(&m, &k);
                    (t.view((0, 0), (j, j)) * &r12 + t12 * &r22) * p.transpose()
                        + &g12 * l.transpose()
                }
            };
            r.view_mut((j, j), (size, size)).copy_from(&r22);
            r.view_mut((0, j), (j, size)).copy_from(&r12);
            absorb(&mut g, j, &w);
        }
        Ok(r)
    }

    /// The upper triangular factor of the `b x b` solution of
    /// `T22 Y + Y T22' + G22 G22' = 0` (or `T22 Y T22' - Y + G22 G22' = 0`).
    fn block_factor(&self, t22: &DMatrix<f64>, g22: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        let size = t22.nrows();
        let gg = g22 * g22.transpose();
        let mut rhs = [0.0; 4];
        for b in 0..size {
            for a in 0..size {
                rhs[a + size * b] = -gg[(a, b)];
            }
        }
        let block = |a: usize, a2: usize| t22[(a, a2)];
        let y = small_sylvester(self.kind, (size, block), (size, block), rhs).ok_or(
            Error::Singular {
                what: "Lyapunov operator of a diagonal block of the Schur form",
            },
        )?;
        // U U' of [[p, q], [0, s]] is [[p^2 + q^2, q s], [q s, s^2]]
        let lost = || Error::Unsupported {
            reason: "the Lyapunov factor of a 2x2 block of the Schur form of A is \
                     singular or too ill-conditioned for f64 (a block far from normal)"
                .to_owned(),
        };
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if size == 1 {
            return if positive(y[0]) {
                Ok(DMatrix::from_element(1, 1, y[0].sqrt()))
            } else {
                Err(lost())
            };
        }
        let (y00, y01, y11) = (y[0], 0.5 * (y[1] + y[2]), y[3]);
        if !positive(y11) {
            return Err(lost());
        }
        let s = y11.sqrt();
        let q = y01 / s;
        let p2 = y00 - q * q;
        if !positive(p2) {
            return Err(lost());
        }
        Ok(DMatrix::from_row_slice(2, 2, &[p2.sqrt(), q, 0.0, s]))
    }

    /// `R12` (`j x b`) from `T1 R12 + R12 M' = rhs` (continuous) or
    /// `T1 R12 M' - R12 = rhs` (discrete), `T1` the leading `j x j` of `T`,
    /// one diagonal block of `T1` at a time from the last.
    fn leading_sylvester(
        &self,
        j: usize,
        m: &DMatrix<f64>,
        mut rhs: DMatrix<f64>,
    ) -> Result<DMatrix<f64>> {
        let t = &self.t;
        let bj = m.nrows();
        let mut x = DMatrix::zeros(j, bj);
        let kind = self.kind;
        for &(ri, bi) in self.blocks.iter().rev().filter(|(ri, _)| *ri < j) {
            let r = load(&rhs, ri, bi, bj);
            let block = small_sylvester(
                kind,
                (bi, |a: usize, a2: usize| t[(ri + a, ri + a2)]),
                (bj, |b: usize, b2: usize| m[(b, b2)]),
                r,
            )
            .ok_or(Error::Singular {
                what: "Sylvester operator of Hammarling's recursion",
            })?;
            store(&mut x, ri, 0, bi, bj, &block);
            if ri > 0 {
                let above = t.view((0, ri), (ri, bi)) * x.view((ri, 0), (bi, bj));
                let above = match kind {
                    Kind::Continuous => above,
                    Kind::Discrete => above * m.transpose(),
                };
                let mut top = rhs.view_mut((0, 0), (ri, bj));
                top -= above;
            }
        }
        Ok(x)
    }
}

/// The least stable eigenvalue of the 2x2 block `[[a, b], [c, d]]`: largest
/// real part (continuous) or modulus (discrete).
fn least_stable(kind: Kind, [a, b, c, d]: [f64; 4]) -> Complex<f64> {
    let half_trace = 0.5 * (a + d);
    let half_diff = 0.5 * (a - d);
    let discriminant = half_diff * half_diff + b * c;
    if discriminant < 0.0 {
        return Complex::new(half_trace, (-discriminant).sqrt());
    }
    let root = discriminant.sqrt();
    match kind {
        Kind::Continuous => Complex::new(half_trace + root, 0.0),
        Kind::Discrete => Complex::new(half_trace + root.copysign(half_trace), 0.0),
    }
}

/// The inverse of an upper triangular 1x1 or 2x2 matrix with nonzero diagonal.
fn upper_inverse(r: &DMatrix<f64>) -> DMatrix<f64> {
    if r.nrows() == 1 {
        return DMatrix::from_element(1, 1, 1.0 / r[(0, 0)]);
    }
    let (p, q, s) = (r[(0, 0)], r[(0, 1)], r[(1, 1)]);
    DMatrix::from_row_slice(2, 2, &[1.0 / p, -q / (p * s), 0.0, 1.0 / s])
}

/// `[P, L]` (`b x 2b`) whose rows complete the orthonormal rows of `[M, K]`
/// to an orthogonal matrix: the last `b` columns of the full QR factor of
/// `[M, K]'`.
fn complement(m: &DMatrix<f64>, k: &DMatrix<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
    let b = m.nrows();
    let mut padded = DMatrix::zeros(2 * b, 2 * b);
    padded.view_mut((0, 0), (b, b)).copy_from(&m.transpose());
    padded.view_mut((b, 0), (b, b)).copy_from(&k.transpose());
    let q = padded.qr().q();
    let rest = q.columns(b, b).transpose();
    (
        rest.columns(0, b).clone_owned(),
        rest.columns(b, b).clone_owned(),
    )
}

/// Folds the columns `w` (`k x c`) into the upper triangular leading `k x k`
/// part of `g`, so that `G G'` becomes `G G' + W W'`, by Givens rotations
/// from the right (`G` stays upper triangular with a nonnegative diagonal).
fn absorb(g: &mut DMatrix<f64>, k: usize, w: &DMatrix<f64>) {
    for c in 0..w.ncols() {
        let mut v: Vec<f64> = w.column(c).iter().copied().collect();
        for i in (0..k).rev() {
            if v[i] == 0.0 {
                continue;
            }
            let d = g[(i, i)];
            let h = d.hypot(v[i]);
            let (cos, sin) = (d / h, v[i] / h);
            for row in 0..i {
                let (x, y) = (g[(row, i)], v[row]);
                g[(row, i)] = cos * x + sin * y;
                v[row] = cos * y - sin * x;
            }
            g[(i, i)] = h;
            v[i] = 0.0;
        }
    }
}

/// Checks `A` (square, finite) and `B` (as many rows, finite).
fn checked(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<()> {
    let n = check::square("A", a)?;
    check::shape("B", b, n, b.ncols())?;
    check::finite("A", a)?;
    check::finite("B", b)
}

/// The upper triangular factor `U`, `X = U U'`, of the solution of the
/// continuous Lyapunov equation `A X + X A' + B B' = 0` for a stable `A`
/// (`n x n`) and `B` (`n x m`), computed without forming `X` (Hammarling's
/// method; see the `linalg::lyapunov::factor` source).
///
/// `X` is the controllability Gramian of `(A, B)`, or the state covariance
/// under unit white noise on the inputs. `U` has a nonnegative diagonal and
/// is the unique such factor when `X` is positive definite.
///
/// Convention: `X = U U'` with `U` upper triangular, the form of SLICOT's
/// SB03OD for this equation, because `U` then stands where `B` stands
/// (`U U'` replaces `B B'`, so `U` is a square "input matrix" with the same
/// Gramian, and `U' v` gives `v' X v` as a norm). MATLAB's `lyapchol(A, B)`
/// returns `R` upper triangular with `X = R' R` instead: `R` is the
/// triangular factor of the QR factorization `U' = Q R`.
///
/// Use it over [`lyap`](super::lyap) when `X` is needed as a factor (balanced
/// truncation, Hankel singular values, square-root filters) or is nearly
/// singular: the small eigenvalues of `X` keep their relative accuracy far
/// better than through a Cholesky factorization of the computed `X`, which
/// may not even be positive definite.
///
/// # Errors
///
/// [`Error::Shape`] unless `A` is square and `B` has as many rows,
/// [`Error::NonFinite`], [`Error::Unstable`] naming an eigenvalue of `A`
/// that is not in the open left half-plane (to a margin of `1000 eps` of
/// its modulus: the method needs strict stability), or the pole `0` when `A`
/// is singular to working precision, [`Error::NoConvergence`]
/// if the Schur iteration fails, [`Error::Unsupported`] when a 2x2 block of
/// the Schur form is too far from normal or the factor overflows.
///
/// # Examples
///
/// ```
/// use lumped_model::control::{lyap, lyap_factor};
/// use nalgebra::DMatrix;
///
/// // x'' + 0.4 x' + 4 x = u: the variances are 1 / (2 c k) and 1 / (2 c)
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, -0.4]);
/// let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
/// let u = lyap_factor(&a, &b)?;
/// assert_eq!(u[(1, 0)], 0.0);
/// let x = &u * u.transpose();
/// assert!((x[(0, 0)] - 1.0 / (2.0 * 0.4 * 4.0)).abs() < 1e-15);
/// assert!((x[(1, 1)] - 1.0 / (2.0 * 0.4)).abs() < 1e-14);
/// assert!((&x - lyap(&a, &(&b * b.transpose()))?).amax() < 1e-14);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn lyap_factor(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    checked(a, b)?;
    balanced_or_not(Kind::Continuous, a, b)
}

/// The upper triangular factor `U`, `X = U U'`, of the solution of the
/// discrete Lyapunov equation `A X A' - X + B B' = 0` for `A` (`n x n`) with
/// every eigenvalue inside the unit circle and `B` (`n x m`), computed
/// without forming `X` (Hammarling's method, as [`lyap_factor`], whose
/// convention and uses it shares; MATLAB's `dlyapchol` returns `R` with
/// `X = R' R`).
///
/// # Errors
///
/// As [`lyap_factor`]; [`Error::Unstable`] names an eigenvalue of `A` that
/// is not inside the unit circle (to a relative margin of `1000 eps`), or
/// the pole `1` when `I - A` is singular to working precision.
///
/// # Examples
///
/// ```
/// use lumped_model::control::dlyap_factor;
/// use nalgebra::DMatrix;
///
/// // x[k+1] = 0.9 x[k] + e[k] with unit variance e: var x = 1 / (1 - 0.81)
/// let u = dlyap_factor(&DMatrix::from_element(1, 1, 0.9), &DMatrix::from_element(1, 1, 1.0))?;
/// assert!((u[(0, 0)] - (1.0 / 0.19_f64).sqrt()).abs() < 1e-14);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn dlyap_factor(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    checked(a, b)?;
    balanced_or_not(Kind::Discrete, a, b)
}

/// The factor from the balanced `A`; when `U U'` leaves a residual above
/// rounding, also from `A` itself, and the one of smaller residual.
///
/// Balancing keeps the 2x2 blocks of a badly scaled oscillator near normal
/// (their `Y22` well conditioned), but for a nearly defective `A` its
/// scaling `S` is far from one and the factor, accurate for the balanced
/// equation, loses digits when scaled back (`1e-10` relative for
/// `[[-1, 1], [1e-14, -1]]`, against rounding from the Schur form of `A`).
fn balanced_or_not(kind: Kind, a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let balanced = Lyapunov::new(kind, a)?;
    let u = balanced.factor(b)?;
    let q = b * b.transpose();
    let x = &u * u.transpose();
    let residual = balanced.residual(&x, &q);
    if !balanced.above_rounding(&residual, &x, &q) {
        return Ok(u);
    }
    let plain = Lyapunov::reduce(kind, a, false)?;
    match plain.factor(b) {
        Ok(v) if plain.residual(&(&v * v.transpose()), &q).amax() < residual.amax() => Ok(v),
        _ => Ok(u),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn residual(kind: Kind, a: &DMatrix<f64>, b: &DMatrix<f64>, u: &DMatrix<f64>) -> f64 {
        let x = u * u.transpose();
        let r = match kind {
            Kind::Continuous => a * &x + &x * a.transpose() + b * b.transpose(),
            Kind::Discrete => a * &x * a.transpose() - &x + b * b.transpose(),
        };
        r.amax() / (x.amax() * a.amax().max(1.0) + b.amax().powi(2))
    }

    #[test]
    fn unreached_coordinates_give_zero_rows() -> Result<()> {
        // the real mode is not reached, then the complex pair is not
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(3, 3, &[
            -1.0, 2.0, 0.0,
            -2.0, -1.0, 0.0,
            0.0, 0.0, -3.0,
        ]);
        for (b, zero) in [
            (DMatrix::from_row_slice(3, 1, &[1.0, 0.0, 0.0]), 2),
            (DMatrix::from_row_slice(3, 1, &[0.0, 0.0, 1.0]), 0),
        ] {
            for kind in [Kind::Continuous, Kind::Discrete] {
                let a = if kind == Kind::Discrete {
                    &a * 0.2
                } else {
                    a.clone()
                };
                let u = Lyapunov::new(kind, &a)?.factor(&b)?;
                assert!(residual(kind, &a, &b, &u) < 1e-15, "{kind:?} {u}");
                assert!(u.row(zero).amax() < 1e-15, "{kind:?} {u}");
            }
        }
        Ok(())
    }

    #[test]
    fn lightly_damped_and_non_normal_blocks() -> Result<()> {
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        // x'' + 1e-8 x' + x = u: X = diag(1, 1) / 2e-8
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, -1e-8]);
        let u = lyap_factor(&a, &b)?;
        assert!((u[(0, 0)] * u[(0, 0)] * 2e-8 - 1.0).abs() < 1e-7, "{u}");
        assert!((u[(1, 1)] * u[(1, 1)] * 2e-8 - 1.0).abs() < 1e-7, "{u}");
        // eigenvalues -1 +- i, far from normal
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 1e4, -1e-4, -1.0]);
        let u = lyap_factor(&a, &b)?;
        assert!(residual(Kind::Continuous, &a, &b, &u) < 1e-14, "{u}");
        let u = dlyap_factor(&(&a * 0.5), &b)?;
        assert!(residual(Kind::Discrete, &(&a * 0.5), &b, &u) < 1e-14, "{u}");
        Ok(())
    }

    #[test]
    fn nearly_defective_a_keeps_its_digits() -> Result<()> {
        // eigenvalues -1 +- 1e-7: balancing scales by about 1e7
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        for c in [1e-14, 1e-12, 1e-10] {
            let a = DMatrix::from_row_slice(2, 2, &[-1.0, 1.0, c, -1.0]);
            let x = super::super::lyap(&a, &(&b * b.transpose()))?;
            let u = lyap_factor(&a, &b)?;
            assert!((&u * u.transpose() - &x).amax() < 1e-14, "{c}: {u}");
            let u = dlyap_factor(&(&a * 0.5), &b)?;
            assert!(
                residual(Kind::Discrete, &(&a * 0.5), &b, &u) < 1e-14,
                "{c}: {u}"
            );
        }
        Ok(())
    }

    #[test]
    fn jordan_blocks_and_slow_poles() -> Result<()> {
        let b = DMatrix::from_row_slice(3, 2, &[0.0, 1.0, 0.0, 0.0, 1.0, -1.0]);
        // a 3x3 Jordan block at -1, and at 0.999 (discrete, X of order 1e9)
        let jordan =
            |l: f64| DMatrix::from_row_slice(3, 3, &[l, 1.0, 0.0, 0.0, l, 1.0, 0.0, 0.0, l]);
        for (kind, a) in [
            (Kind::Continuous, jordan(-1.0)),
            (Kind::Discrete, jordan(0.999)),
        ] {
            let u = Lyapunov::new(kind, &a)?.factor(&b)?;
            let x = Lyapunov::new(kind, &a)?.solve(&(&b * b.transpose()))?;
            let err = (&u * u.transpose() - &x).amax() / x.amax();
            assert!(err < 1e-12, "{kind:?}: {err:e}");
            assert!(residual(kind, &a, &b, &u) < 1e-13, "{kind:?}");
        }
        Ok(())
    }

    #[test]
    fn givens_folding_keeps_the_gramian() {
        let w = DMatrix::from_row_slice(3, 2, &[1.0, -2.0, 0.5, 3.0, -1.0, 0.25]);
        let mut g = DMatrix::zeros(3, 3);
        absorb(&mut g, 3, &w);
        assert!((&g * g.transpose() - &w * w.transpose()).amax() < 1e-14);
        assert!(g[(1, 0)] == 0.0 && g[(2, 0)] == 0.0 && g[(2, 1)] == 0.0);
        assert!(g[(2, 2)] >= 0.0 && g[(1, 1)] >= 0.0 && g[(0, 0)] >= 0.0);
    }
}
