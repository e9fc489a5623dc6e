//! Eigenvalues of real square matrices: the Francis QR iteration on the
//! Hessenberg form without Schur vectors, and the real Schur form (kept for
//! the callers that need its vectors and as the fallback).

use nalgebra::linalg::{Hessenberg, Schur};
use nalgebra::{Complex, DMatrix, DVector};

use super::{balance_matrix, power_of_two_near};
use crate::{Error, Result, check};

/// How [`eigenvalues`] orders its result.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Order {
    /// Ascending real part, then ascending imaginary part (poles, zeros).
    AscendingReal,
    /// Decreasing modulus, then real part, then imaginary part (discrete
    /// closed loops, whose stability is the largest modulus).
    DecreasingModulus,
}

/// Eigenvalues of a real square matrix in the given order; complex pairs are
/// exact conjugates (each comes from one 2x2 block of the real Schur form).
///
/// The matrix is scaled by a power of two when its entries are far from one
/// (exact, and the eigenvalues scale with it), balanced (see [`balance`]),
/// and reduced to real Schur form by Francis double-shift QR. That
/// iteration, without exceptional shifts, can cycle (on a cyclic permutation,
/// for instance); an orthogonal similarity breaks the symmetry and it is
/// retried once.
///
/// Fails with [`Error::Shape`] or [`Error::NonFinite`] (`what: "A"`) on bad
/// input, [`Error::NoConvergence`] when the retry fails too (the reported
/// residual is NaN because nalgebra does not expose it), and
/// [`Error::Unsupported`] when an eigenvalue's modulus overflows `f64`.
pub(crate) fn eigenvalues(a: &DMatrix<f64>, order: Order) -> Result<Vec<Complex<f64>>> {
    let n = check::square("A", a)?;
    check::finite("A", a)?;
    if n == 0 {
        return Ok(Vec::new());
    }
    let amax = a.amax();
    // Scaled only far from one, so that ordinary matrices keep every bit.
    let ordinary = (2f64.powi(-500)..=2f64.powi(500)).contains(&amax);
    let scale = if ordinary {
        1.0
    } else {
        power_of_two_near(amax)
    };
    let mut balanced = if ordinary { a.clone() } else { a / scale };
    balance_matrix(&mut balanced);
    // eigenvalues only, from the Hessenberg form; the Schur form (with its
    // retry) when that iteration does not converge
    let raw = match hessenberg_eigenvalues(hessenberg_form_of(&balanced)) {
        Some(values) => values,
        None => quasi_triangular_eigenvalues(&real_schur_form(balanced)?),
    };
    let mut values: Vec<Complex<f64>> = raw.into_iter().map(|z| z * scale).collect();
    match order {
        Order::AscendingReal => {
            values.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        }
        Order::DecreasingModulus => {
            // each modulus (a hypot) once, not at every comparison
            let mut keyed: Vec<(f64, Complex<f64>)> =
                values.iter().map(|z| (z.norm(), *z)).collect();
            keyed.sort_by(|(nx, x), (ny, y)| {
                ny.total_cmp(nx)
                    .then(x.re.total_cmp(&y.re))
                    .then(x.im.total_cmp(&y.im))
            });
            values = keyed.into_iter().map(|(_, z)| z).collect();
        }
    }
    // Finite entries near f64::MAX can have eigenvalues (or moduli) beyond
    // it; below MAX / 2 in both parts the modulus is finite without a hypot.
    let overflows = |z: &Complex<f64>| {
        !(z.re.is_finite() && z.im.is_finite())
            || (z.re.abs().max(z.im.abs()) > f64::MAX / 2.0 && !z.norm().is_finite())
    };
    if values.iter().any(overflows) {
        return Err(Error::Unsupported {
            reason: "an eigenvalue's modulus overflows f64".to_owned(),
        });
    }
    Ok(values)
}

/// The quasi-triangular factor `T` of the real Schur form `A = Q T Q'` of a
/// finite, non-empty square matrix (see [`real_schur`]).
fn real_schur_form(a: DMatrix<f64>) -> Result<DMatrix<f64>> {
    real_schur(a).map(|(_, t)| t)
}

/// The real Schur form `A = Q T Q'` (`Q` orthogonal, `T` upper
/// quasi-triangular with 1x1 and 2x2 diagonal blocks) of a finite, non-empty
/// square matrix, as `(Q, T)`; retried once after an orthogonal similarity
/// when the Francis iteration does not converge.
pub(crate) fn real_schur(a: DMatrix<f64>) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let n = a.nrows();
    let max_iterations = 30 * n.max(10);
    if let Some(schur) = Schur::try_new(a.clone(), f64::EPSILON, max_iterations) {
        return Ok(schur.unpack());
    }
    // H A H = Q T Q' with H symmetric orthogonal, so A = (H Q) T (H Q)'.
    let h = householder(n);
    Schur::try_new(&h * a * &h, f64::EPSILON, max_iterations)
        .map(|schur| {
            let (q, t) = schur.unpack();
            (h * q, t)
        })
        .ok_or(Error::NoConvergence {
            algorithm: "real Schur form (Francis double-shift QR)",
            iterations: max_iterations,
            residual: f64::NAN,
        })
}

/// Largest modulus of the eigenvalues (spectral radius); 0 for an empty list.
pub(crate) fn spectral_radius(eig: &[Complex<f64>]) -> f64 {
    eig.iter().fold(0.0, |acc, z| acc.max(z.norm()))
}

/// The symmetric orthogonal reflector `I - 2 v v' / v'v` with `v = (1, 2, ..., n)`.
fn householder(n: usize) -> DMatrix<f64> {
    let v = DVector::from_iterator(n, (1..=n).map(|k| k as f64));
    DMatrix::<f64>::identity(n, n) - (&v * v.transpose()) * (2.0 / v.norm_squared())
}

/// Eigenvalues of an upper Hessenberg matrix by the Francis double-shift QR
/// iteration without accumulating the Schur vectors (EISPACK's `hqr`;
/// Martin, Peters and Wilkinson, "The QR algorithm for real Hessenberg
/// matrices", Numer. Math. 14, 1970; as in Press et al., Numerical Recipes,
/// 2nd ed., Section 11.6), with exceptional shifts after 10 and 20
/// iterations on one eigenvalue. The sweeps update only the active window,
/// about a third of the work of a Schur form with its vectors. `None` after
/// 30 iterations on one eigenvalue (the caller then falls back to the Schur
/// form with its retry).
///
/// The divisions of each reflector are two reciprocals (of `s` and of
/// `p + s`) and its normalization by `|p| + |q| + |r|` is skipped where the
/// squares cannot overflow or underflow: the reflector chain is the
/// latency of a sweep.
fn hessenberg_eigenvalues(h: RowMajor1) -> Option<Vec<Complex<f64>>> {
    let RowMajor1 { n, data: mut a } = h;
    // 1-based indices as in the published algorithm, row-major
    let w = n + 1;
    let at = |i: usize, j: usize| i * w + j;
    let mut wr = vec![0.0; w];
    let mut wi = vec![0.0; w];
    let mut anorm = 0.0;
    for i in 1..=n {
        for j in i.saturating_sub(1).max(1)..=n {
            anorm += a[at(i, j)].abs();
        }
    }
    let mut nn = n;
    let mut t = 0.0;
    while nn >= 1 {
        let mut its = 0;
        loop {
            let mut l = nn;
            while l >= 2 {
                let mut s = a[at(l - 1, l - 1)].abs() + a[at(l, l)].abs();
                if s == 0.0 {
                    s = anorm;
                }
                // negligible subdiagonal entry: deflate
                if a[at(l, l - 1)].abs() <= f64::EPSILON * s {
                    a[at(l, l - 1)] = 0.0;
                    break;
                }
                l -= 1;
            }
            let mut x = a[at(nn, nn)];
            if l == nn {
                wr[nn] = x + t;
                wi[nn] = 0.0;
                nn -= 1;
                break;
            }
            let mut y = a[at(nn - 1, nn - 1)];
            let mut ww = a[at(nn, nn - 1)] * a[at(nn - 1, nn)];
            if l == nn - 1 {
                let p = 0.5 * (y - x);
                let q = p * p + ww;
                let mut z = q.abs().sqrt();
                x += t;
                if q >= 0.0 {
                    z = p + if p >= 0.0 { z } else { -z };
                    wr[nn - 1] = x + z;
                    wr[nn] = x + z;
                    if z != 0.0 {
                        wr[nn] = x - ww / z;
                    }
                    wi[nn - 1] = 0.0;
                    wi[nn] = 0.0;
                } else {
                    wr[nn - 1] = x + p;
                    wr[nn] = x + p;
                    wi[nn - 1] = -z;
                    wi[nn] = z;
                }
                nn -= 2;
                break;
            }
            if its == 30 {
                return None;
            }
            if its == 10 || its == 20 {
                t += x;
                for i in 1..=nn {
                    a[at(i, i)] -= x;
                }
                let s = a[at(nn, nn - 1)].abs() + a[at(nn - 1, nn - 2)].abs();
                x = 0.75 * s;
                y = x;
                ww = -0.4375 * s * s;
            }
            its += 1;
            let (mut p, mut q, mut r): (f64, f64, f64);
            let mut m = nn - 2;
            loop {
                let z = a[at(m, m)];
                let r0 = x - z;
                let s0 = y - z;
                p = (r0 * s0 - ww) / a[at(m + 1, m)] + a[at(m, m + 1)];
                q = a[at(m + 1, m + 1)] - z - r0 - s0;
                r = a[at(m + 2, m + 1)];
                let s = p.abs() + q.abs() + r.abs();
                let inv = 1.0 / s;
                p *= inv;
                q *= inv;
                r *= inv;
                if m == l {
                    break;
                }
                let u = a[at(m, m - 1)].abs() * (q.abs() + r.abs());
                let v = p.abs() * (a[at(m - 1, m - 1)].abs() + z.abs() + a[at(m + 1, m + 1)].abs());
                // two consecutive small subdiagonals: start the sweep at m
                if u <= f64::EPSILON * v {
                    break;
                }
                m -= 1;
            }
            for i in (m + 2)..=nn {
                a[at(i, i - 2)] = 0.0;
                if i != m + 2 {
                    a[at(i, i - 3)] = 0.0;
                }
            }
            for k in m..nn {
                if k != m {
                    p = a[at(k, k - 1)];
                    q = a[at(k + 1, k - 1)];
                    r = if k != nn - 1 {
                        a[at(k + 2, k - 1)]
                    } else {
                        0.0
                    };
                    x = p.abs() + q.abs() + r.abs();
                    // normalized only where the squares below could
                    // overflow or underflow
                    if x != 0.0 && !(SAFE_LOW..=SAFE_HIGH).contains(&x) {
                        let inv = 1.0 / x;
                        p *= inv;
                        q *= inv;
                        r *= inv;
                    } else {
                        x = 1.0;
                    }
                }
                let norm = (p * p + q * q + r * r).sqrt();
                let s = if p >= 0.0 { norm } else { -norm };
                if s != 0.0 {
                    if k == m {
                        if l != m {
                            a[at(k, k - 1)] = -a[at(k, k - 1)];
                        }
                    } else {
                        a[at(k, k - 1)] = -s * x;
                    }
                    p += s;
                    let inv_s = 1.0 / s;
                    x = p * inv_s;
                    y = q * inv_s;
                    let z = r * inv_s;
                    let inv_p = 1.0 / p;
                    q *= inv_p;
                    r *= inv_p;
                    // rows k, k+1 (and k+2) over columns k..=nn, as slices
                    let (head, tail) = a.split_at_mut((k + 1) * w);
                    let row0 = &mut head[k * w + k..k * w + nn + 1];
                    let (row1, rest) = tail.split_at_mut(w);
                    let row1 = &mut row1[k..=nn];
                    if k != nn - 1 {
                        let row2 = &mut rest[k..=nn];
                        for ((v0, v1), v2) in row0.iter_mut().zip(row1.iter_mut()).zip(row2) {
                            let pj = *v0 + q * *v1 + r * *v2;
                            *v2 -= pj * z;
                            *v1 -= pj * y;
                            *v0 -= pj * x;
                        }
                    } else {
                        for (v0, v1) in row0.iter_mut().zip(row1.iter_mut()) {
                            let pj = *v0 + q * *v1;
                            *v1 -= pj * y;
                            *v0 -= pj * x;
                        }
                    }
                    let mmin = nn.min(k + 3);
                    let width = if k != nn - 1 { 3 } else { 2 };
                    for i in l..=mmin {
                        let c = &mut a[at(i, k)..at(i, k) + width];
                        let mut pi = x * c[0] + y * c[1];
                        if width == 3 {
                            pi += z * c[2];
                            c[2] -= pi * r;
                        }
                        c[1] -= pi * q;
                        c[0] -= pi;
                    }
                }
            }
            if l >= nn - 1 {
                break;
            }
        }
    }
    let values: Vec<Complex<f64>> = (1..=n).map(|i| Complex::new(wr[i], wi[i])).collect();
    values
        .iter()
        .all(|z| z.re.is_finite() && z.im.is_finite())
        .then_some(values)
}

/// Sums `|p| + |q| + |r|` inside this range need no normalization before
/// the squares of the reflector are summed.
const SAFE_LOW: f64 = 1e-140;
const SAFE_HIGH: f64 = 1e140;

/// An upper Hessenberg matrix of order `n`, row-major with 1-based indices
/// as in the published iteration: entry `(i, j)`, `1 <= i, j <= n`, at
/// `i * (n + 1) + j`; row and column 0 are padding.
struct RowMajor1 {
    n: usize,
    data: Vec<f64>,
}

/// The Hessenberg form of the square, non-empty `a` in the layout of
/// [`hessenberg_eigenvalues`].
fn hessenberg_form_of(a: &DMatrix<f64>) -> RowMajor1 {
    let h = Hessenberg::new(a.clone()).h();
    let n = h.nrows();
    let w = n + 1;
    let mut data = vec![0.0; w * w];
    for i in 1..=n {
        for j in i.saturating_sub(1).max(1)..=n {
            data[i * w + j] = h[(i - 1, j - 1)];
        }
    }
    RowMajor1 { n, data }
}

/// Eigenvalues of an upper quasi-triangular matrix (1x1 and 2x2 diagonal blocks).
fn quasi_triangular_eigenvalues(t: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let n = t.nrows();
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        let has_block = i + 1 < n && t[(i + 1, i)] != 0.0;
        if has_block {
            out.extend(block_eigenvalues(
                t[(i, i)],
                t[(i, i + 1)],
                t[(i + 1, i)],
                t[(i + 1, i + 1)],
            ));
            i += 2;
        } else {
            out.push(Complex::new(t[(i, i)], 0.0));
            i += 1;
        }
    }
    out
}

/// Eigenvalues of the 2x2 block `[[a, b], [c, d]]`; a complex pair as
/// `re - i im, re + i im`.
fn block_eigenvalues(a: f64, b: f64, c: f64, d: f64) -> [Complex<f64>; 2] {
    let half_trace = 0.5 * (a + d);
    let half_diff = 0.5 * (a - d);
    let discriminant = half_diff * half_diff + b * c;
    if discriminant < 0.0 {
        let im = (-discriminant).sqrt();
        return [Complex::new(half_trace, -im), Complex::new(half_trace, im)];
    }
    // Real pair left in a block: larger root without cancellation, smaller
    // one from the determinant.
    let root = discriminant.sqrt();
    let big = half_trace + root.copysign(half_trace);
    let det = a * d - b * c;
    let small = if big == 0.0 { 0.0 } else { det / big };
    [Complex::new(big, 0.0), Complex::new(small, 0.0)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvalue_orders_and_exact_conjugates() -> Result<()> {
        // Blocks: 0.5, and 0.1 ± 0.9i (modulus above 0.5).
        let a = DMatrix::from_row_slice(3, 3, &[0.5, 0.0, 0.0, 0.0, 0.1, 0.9, 0.0, -0.9, 0.1]);
        let ascending = eigenvalues(&a, Order::AscendingReal)?;
        assert!((ascending[0].im + 0.9).abs() < 1e-15 && (ascending[2].re - 0.5).abs() < 1e-15);
        assert_eq!(ascending[1], ascending[0].conj());
        let decreasing = eigenvalues(&a, Order::DecreasingModulus)?;
        assert!((decreasing[2].re - 0.5).abs() < 1e-15);
        Ok(())
    }

    /// Eigenvalues by the Schur form (the path used before the
    /// eigenvalue-only iteration), sorted as `eigenvalues` sorts them.
    fn by_schur(a: &DMatrix<f64>) -> Vec<Complex<f64>> {
        let mut balanced = a.clone();
        balance_matrix(&mut balanced);
        let mut v = quasi_triangular_eigenvalues(&real_schur_form(balanced).expect("schur"));
        v.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        v
    }

    fn max_distance(x: &[Complex<f64>], y: &[Complex<f64>]) -> f64 {
        x.iter()
            .zip(y)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max)
    }

    #[test]
    fn eigenvalue_only_iteration_agrees_with_the_schur_form() -> Result<()> {
        let mut next = crate::linalg::test_uniform(20_261_216);
        for n in [1, 2, 3, 4, 5, 8, 11, 20, 37, 64] {
            for scale in [1e-6, 1.0, 1e6] {
                let a = DMatrix::from_fn(n, n, |_, _| next() * scale);
                // the iteration itself converges (no fallback to the Schur form)
                assert!(hessenberg_eigenvalues(hessenberg_form_of(&a)).is_some());
                let got = eigenvalues(&a, Order::AscendingReal)?;
                let want = by_schur(&a);
                let d = max_distance(&got, &want);
                assert!(
                    d <= 1e-11 * scale * n as f64,
                    "n = {n}, scale {scale}: {d:e}"
                );
            }
        }
        Ok(())
    }

    /// Entries far from one reach the iteration unscaled (only beyond
    /// `2^500` is the matrix scaled): the reflectors whose `|p| + |q| + |r|`
    /// leaves the safe range are normalized, and the result is the Schur
    /// form's to rounding.
    #[test]
    fn eigenvalue_only_iteration_at_extreme_scales() -> Result<()> {
        let mut next = crate::linalg::test_uniform(20_261_222);
        for n in [3, 8, 18] {
            for scale in [2f64.powi(-490), 1e-150, 1e-60, 1e60, 1e150, 2f64.powi(490)] {
                let a = DMatrix::from_fn(n, n, |_, _| next() * scale);
                let mut balanced = a.clone();
                balance_matrix(&mut balanced);
                assert!(hessenberg_eigenvalues(hessenberg_form_of(&balanced)).is_some());
                let got = eigenvalues(&a, Order::AscendingReal)?;
                let want = by_schur(&a);
                let d = max_distance(&got, &want);
                assert!(
                    d <= 1e-11 * scale * n as f64,
                    "n = {n}, scale {scale:e}: {d:e}"
                );
            }
        }
        Ok(())
    }

    /// The vehicle-crew state matrix's kind of spectrum (graded, from
    /// 0.05 to 600 rad/s): a damped chain of masses from 5 kg to 2 t, whose
    /// eigenvalues from the iteration match the Schur form's digit for
    /// digit but the last few.
    #[test]
    fn eigenvalue_only_iteration_on_a_graded_damped_chain() -> Result<()> {
        let masses = [5.0, 28.0, 8.6, 12.0, 50.0, 6000.0, 2000.0, 2000.0, 2000.0];
        let n = masses.len();
        let springs = [3e5, 5e5, 2e5, 1e5, 4e4, 2e5, 5e4, 1.5e7, 1.5e7];
        let mut k = DMatrix::zeros(n, n);
        for (i, &ks) in springs.iter().enumerate() {
            k[(i, i)] += ks;
            if i + 1 < n {
                k[(i + 1, i + 1)] += ks;
                k[(i, i + 1)] -= ks;
                k[(i + 1, i)] -= ks;
            }
        }
        let c = &k * 2e-3 + DMatrix::from_diagonal_element(n, n, 10.0);
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n)).fill_with_identity();
        for i in 0..n {
            for j in 0..n {
                a[(n + i, j)] = -k[(i, j)] / masses[i];
                a[(n + i, n + j)] = -c[(i, j)] / masses[i];
            }
        }
        let got = eigenvalues(&a, Order::AscendingReal)?;
        let want = by_schur(&a);
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).norm() <= 1e-12 * w.norm().max(1.0), "{g} vs {w}");
        }
        Ok(())
    }

    #[test]
    fn eigenvalue_only_iteration_on_structured_matrices() -> Result<()> {
        let close = |got: &[Complex<f64>], want: &[(f64, f64)], tol: f64| {
            assert_eq!(got.len(), want.len());
            for (g, &(re, im)) in got.iter().zip(want) {
                assert!(
                    (g - Complex::new(re, im)).norm() <= tol,
                    "{g} vs {re} + {im}i"
                );
            }
        };
        // cyclic permutation of order 4: the fourth roots of unity
        let p = DMatrix::from_fn(4, 4, |i, j| f64::from(u8::from((i + 1) % 4 == j)));
        let got = eigenvalues(&p, Order::AscendingReal)?;
        close(
            &got,
            &[(-1.0, 0.0), (0.0, -1.0), (0.0, 1.0), (1.0, 0.0)],
            1e-14,
        );
        // companion matrix of (z - 1)(z - 2)(z - 3)(z + 4) = z^4 - 2z^3 - 13z^2 + 38z - 24
        let c = DMatrix::from_row_slice(
            4,
            4,
            &[
                2.0, 13.0, -38.0, 24.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0,
            ],
        );
        let got = eigenvalues(&c, Order::AscendingReal)?;
        close(
            &got,
            &[(-4.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0)],
            1e-12,
        );
        // a Jordan block of 0.5 (defective: eigenvalues perturbed by eps^(1/3))
        let j = DMatrix::from_row_slice(3, 3, &[0.5, 1.0, 0.0, 0.0, 0.5, 1.0, 0.0, 0.0, 0.5]);
        let got = eigenvalues(&j, Order::AscendingReal)?;
        close(&got, &[(0.5, 0.0), (0.5, 0.0), (0.5, 0.0)], 1e-5);
        // zero, and a block diagonal matrix whose Hessenberg form splits
        let zero = eigenvalues(&DMatrix::zeros(3, 3), Order::AscendingReal)?;
        close(&zero, &[(0.0, 0.0), (0.0, 0.0), (0.0, 0.0)], 0.0);
        let split = DMatrix::from_row_slice(
            4,
            4,
            &[
                0.0, 2.0, 0.0, 0.0, -2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0, -1.0,
            ],
        );
        let got = eigenvalues(&split, Order::AscendingReal)?;
        close(
            &got,
            &[(-1.0, 0.0), (0.0, -2.0), (0.0, 2.0), (3.0, 0.0)],
            1e-14,
        );
        Ok(())
    }
}
