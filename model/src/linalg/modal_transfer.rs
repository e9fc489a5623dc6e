//! `C (sI - A)^-1 B + D` in modal coordinates, `O(n)` per frequency and
//! input-output pair, for a diagonalizable `A` with well-conditioned
//! eigenvalues; the Hessenberg form ([`super::hessenberg_transfer`]) is
//! `O(n^2)`.
//!
//! `A` (balanced) is brought to real Schur form `Q T Q'`, each 2x2 block
//! is triangularized by a unitary rotation (as MATLAB's `rsf2csf`), and
//! the eigenvectors `X` of the triangular factor come by back substitution
//! (as LAPACK's `ztrevc`). Then `C (sI - A)^-1 B = sum_k r_k / (s - l_k)`
//! with `r_k = (C Q X e_k)(e_k' X^-1 Q^H B)`. A real `A` has conjugate
//! pairs of poles with conjugate residues, summed as one real quadratic,
//! `(a s + b) / ((s - l)(s - conj l))`, one reciprocal a pair.
//!
//! Each evaluation carries its own error bound: term `k` is computed from
//! factors of size `|c_i| |x_k|` and `|y_k| |b_j|` (`y_k` row `k` of `X^-1`),
//! so its rounding is below `eps |c_i| |b_j| s_k / |s - l_k|` a flop, `s_k =
//! |x_k| |y_k|` the condition number of pole `k`. A frequency at which the
//! sum of these bounds is not below [`TOLERANCE`] of an entry is refused
//! (`None`), and the caller solves it on the Hessenberg form: a response
//! that cancels (far above the modes, or an output that hardly sees an
//! input) keeps the digits of the backward-stable path.

use nalgebra::{Complex, DMatrix};

use super::hessenberg_transfer::Scaled;
use super::real_schur;

type C64 = Complex<f64>;

/// The relative accuracy an evaluation must be proven to have, against
/// each entry of the response.
const TOLERANCE: f64 = 1e-10;

/// The largest pole condition number `s_k` kept (beyond it no frequency
/// could pass the bound); also the separation test of the back
/// substitution.
const MAX_CONDITION: f64 = 1e8;

/// A modal form of a checked system.
pub(crate) struct ModalForm {
    n: usize,
    m: usize,
    p: usize,
    /// Real poles: the pole, its condition number, then `p x m` residues
    /// (row-major), `2 + p m` numbers a pole.
    real: Vec<f64>,
    /// Conjugate pairs: `Re l`, `Im l > 0`, the condition number, then `p
    /// x m` numerators `a` and `p x m` numerators `b` of `(a s + b) / ((s -
    /// l)(s - conj l))`.
    pairs: Vec<f64>,
    /// `|c_i| |b_j|` (Euclidean norms of the rows of `C` and the columns of
    /// `B`, after balancing), row-major `p x m`.
    sizes: Vec<f64>,
    /// `D`, row-major.
    d: Vec<f64>,
    scale: f64,
}

impl ModalForm {
    /// The modal form of a system scaled and balanced by
    /// [`scaled_and_balanced`](super::hessenberg_transfer::scaled_and_balanced) (of `A - I` for a discrete one), or `None`
    /// when `A` has poles too close to each other or too ill-conditioned
    /// for the residue form to be accurate anywhere.
    pub(crate) fn from_scaled(scaled: &Scaled, d: &DMatrix<f64>) -> Option<Self> {
        let Scaled { a, b, c, scale } = scaled;
        let (n, m, p, scale) = (a.nrows(), b.ncols(), c.nrows(), *scale);
        if n == 0 {
            return None;
        }
        let (q, t) = real_schur(a.clone()).ok()?;
        let (q, t) = complex_schur(q, t);
        let x = triangular_eigenvectors(&t)?;
        let y = unit_upper_inverse(&x)?;
        let bq = q.adjoint() * b.map(|v| C64::new(v, 0.0));
        let cq = c.map(|v| C64::new(v, 0.0)) * &q;
        let left = &y * bq; // n x m
        let right = cq * &x; // p x n
        let mut real = Vec::new();
        let mut pairs = Vec::new();
        let mut k = 0;
        while k < n {
            let l = t[(k, k)];
            let cond = x.column(k).norm() * y.row(k).norm();
            if !(cond.is_finite() && cond <= MAX_CONDITION) {
                return None;
            }
            let residue = |i: usize, j: usize| right[(i, k)] * left[(k, j)];
            let paired = k + 1 < n && t[(k + 1, k + 1)] == l.conj() && l.im > 0.0;
            if paired {
                let cond2 = x.column(k + 1).norm() * y.row(k + 1).norm();
                if !(cond2.is_finite() && cond2 <= MAX_CONDITION) {
                    return None;
                }
                pairs.extend([l.re, l.im, cond.max(cond2)]);
                for i in 0..p {
                    for j in 0..m {
                        pairs.push(2.0 * residue(i, j).re);
                    }
                }
                for i in 0..p {
                    for j in 0..m {
                        pairs.push(-2.0 * (residue(i, j) * l.conj()).re);
                    }
                }
                k += 2;
            } else {
                if l.im != 0.0 {
                    return None; // an unpaired complex pole: not a real system's form
                }
                real.extend([l.re, cond]);
                for i in 0..p {
                    for j in 0..m {
                        real.push(residue(i, j).re);
                    }
                }
                k += 1;
            }
        }
        let sizes = (0..p)
            .flat_map(|i| {
                let ci = c.row(i).norm();
                (0..m).map(move |j| (ci, j))
            })
            .map(|(ci, j)| ci * b.column(j).norm())
            .collect();
        let all_finite = real.iter().chain(&pairs).all(|v| v.is_finite());
        all_finite.then(|| Self {
            n,
            m,
            p,
            real,
            pairs,
            sizes,
            d: d.transpose().as_slice().to_vec(),
            scale,
        })
    }

    /// `C (sI - A)^-1 B + D` into `out` (row-major `p x m`), or `false` when
    /// its error bound is not below [`TOLERANCE`] of every entry (or `s` is
    /// at a pole): then the value is left to the Hessenberg form. For a
    /// discrete system `s` is `z - 1`.
    pub(crate) fn transfer(&self, s: C64, out: &mut [C64]) -> bool {
        match self.transfer_with_bound(s, out) {
            Some(floor) => self.within_tolerance(out, floor),
            None => false,
        }
    }

    /// Whether the bound `floor |c_i| |b_j|` of every entry of `out` is
    /// below [`TOLERANCE`] of it.
    pub(crate) fn within_tolerance(&self, out: &[C64], floor: f64) -> bool {
        out.iter().zip(&self.sizes).all(|(o, &size)| {
            let error = floor * size;
            error == 0.0 || error <= TOLERANCE * o.re.abs().max(o.im.abs())
        })
    }

    /// The response at `s` into `out` without judging it, and the factor
    /// `f` of its error bound: entry `(i, j)` is within `f |c_i| |b_j|`
    /// ([`entry_bound`](Self::entry_bound)); `None` at a pole or when a
    /// value is not finite.
    pub(crate) fn transfer_with_bound(&self, s: C64, out: &mut [C64]) -> Option<f64> {
        let (n, pm) = (self.n, self.p * self.m);
        let s = s / self.scale;
        out.fill(C64::new(0.0, 0.0));
        // sum_k s_k / |s - l_k|, each |.| bounded below by max(|re|, |im|)
        let mut bound = 0.0;
        for pole in self.real.chunks_exact(2 + pm) {
            let (l, cond) = (pole[0], pole[1]);
            let e = C64::new(s.re - l, s.im);
            let size = e.re.abs().max(e.im.abs());
            if size == 0.0 {
                return None;
            }
            let inverse = e.inv();
            bound += cond / size;
            for (o, &r) in out.iter_mut().zip(&pole[2..]) {
                *o += inverse * r;
            }
        }
        for pair in self.pairs.chunks_exact(3 + 2 * pm) {
            let (l, cond) = (C64::new(pair[0], pair[1]), pair[2]);
            let (e1, e2) = (s - l, s - l.conj());
            let (m1, m2) = (e1.re.abs().max(e1.im.abs()), e2.re.abs().max(e2.im.abs()));
            if m1 == 0.0 || m2 == 0.0 {
                return None;
            }
            bound += cond * (m1 + m2) / (m1 * m2);
            let inverse = (e1 * e2).inv();
            let (a, b) = pair[3..].split_at(pm);
            for ((o, &a), &b) in out.iter_mut().zip(a).zip(b) {
                *o += (s * a + b) * inverse;
            }
        }
        // a term's rounding is a few eps of its factors' sizes, and the
        // errors of n terms add like a random walk: measured on a graded
        // 30-mass chain, the driving point's modal values are within 3e-11
        // of the Hessenberg form's where this estimate allows 1e-10
        let floor = 2.0 * (n as f64).sqrt() * f64::EPSILON * bound;
        for (o, &d) in out.iter_mut().zip(&self.d) {
            *o += d;
            if !(o.re.is_finite() && o.im.is_finite()) {
                return None;
            }
        }
        Some(floor)
    }
}

impl ModalForm {
    /// The error bound of entry `(i, j)` for the factor `floor` of
    /// [`transfer_with_bound`](Self::transfer_with_bound).
    pub(crate) fn entry_bound(&self, floor: f64, i: usize, j: usize) -> f64 {
        floor * self.sizes[i * self.m + j]
    }
}

/// The complex Schur form `(Q U Q^H)` from the real one `(Q, T)`: each 2x2
/// block of `T` is rotated to triangular form: a complex pair with its
/// eigenvalue of positive imaginary part first and its conjugate second
/// (exactly), two real eigenvalues the larger first.
fn complex_schur(q: DMatrix<f64>, t: DMatrix<f64>) -> (DMatrix<C64>, DMatrix<C64>) {
    let n = t.nrows();
    let mut q = q.map(|v| C64::new(v, 0.0));
    let mut u = t.map(|v| C64::new(v, 0.0));
    let mut k = 0;
    while k + 1 < n {
        if t[(k + 1, k)] == 0.0 {
            k += 1;
            continue;
        }
        let (a, b, c, d) = (t[(k, k)], t[(k, k + 1)], t[(k + 1, k)], t[(k + 1, k + 1)]);
        let (half, mean) = ((a - d) / 2.0, (a + d) / 2.0);
        let disc = half * half + b * c;
        // the eigenvalue of the block rotated first, and the other one
        let (l, other) = if disc < 0.0 {
            let l = C64::new(mean, (-disc).sqrt());
            (l, l.conj())
        } else {
            // two real eigenvalues (a block the iteration did not split):
            // the larger in modulus first, the other from the determinant
            let big = mean + mean.signum() * disc.sqrt();
            let small = if big == 0.0 {
                0.0
            } else {
                (a * d - b * c) / big
            };
            (C64::new(big, 0.0), C64::new(small, 0.0))
        };
        // the block's eigenvector for l, [l - d; c], normalized
        let (v1, v2) = (l - d, C64::new(c, 0.0));
        let norm = (v1.norm_sqr() + v2.norm_sqr()).sqrt();
        let (v1, v2) = (v1 / norm, v2 / norm);
        // G = [v, w], w = [-conj v2; conj v1]: unitary, G^H B G triangular
        let (w1, w2) = (-v2.conj(), v1.conj());
        for j in k..n {
            let (x1, x2) = (u[(k, j)], u[(k + 1, j)]);
            u[(k, j)] = v1.conj() * x1 + v2.conj() * x2;
            u[(k + 1, j)] = w1.conj() * x1 + w2.conj() * x2;
        }
        for i in 0..=k + 1 {
            let (x1, x2) = (u[(i, k)], u[(i, k + 1)]);
            u[(i, k)] = x1 * v1 + x2 * v2;
            u[(i, k + 1)] = x1 * w1 + x2 * w2;
        }
        for i in 0..n {
            let (x1, x2) = (q[(i, k)], q[(i, k + 1)]);
            q[(i, k)] = x1 * v1 + x2 * v2;
            q[(i, k + 1)] = x1 * w1 + x2 * w2;
        }
        // the eigenvalues on the diagonal, zero below it
        u[(k, k)] = l;
        u[(k + 1, k + 1)] = other;
        u[(k + 1, k)] = C64::new(0.0, 0.0);
        k += 2;
    }
    (q, u)
}

/// The eigenvectors of an upper triangular `U`, unit diagonal (`X[k, k] =
/// 1`), by back substitution; `None` when two eigenvalues are closer than
/// `|U| / MAX_CONDITION` (the vectors would be ill-conditioned) or a
/// vector overflows.
fn triangular_eigenvectors(u: &DMatrix<C64>) -> Option<DMatrix<C64>> {
    let n = u.nrows();
    let size = u.iter().fold(0.0_f64, |m, z| m.max(z.norm()));
    let separation = size / MAX_CONDITION;
    let mut x = DMatrix::from_element(n, n, C64::new(0.0, 0.0));
    for k in 0..n {
        let l = u[(k, k)];
        x[(k, k)] = C64::new(1.0, 0.0);
        for j in (0..k).rev() {
            let mut sum = C64::new(0.0, 0.0);
            for i in j + 1..=k {
                sum += u[(j, i)] * x[(i, k)];
            }
            let gap = u[(j, j)] - l;
            if gap.norm() <= separation {
                return None;
            }
            x[(j, k)] = -sum / gap;
        }
    }
    x.iter()
        .all(|z| z.re.is_finite() && z.im.is_finite())
        .then_some(x)
}

/// `X^-1` of a unit upper triangular `X`, by back substitution.
fn unit_upper_inverse(x: &DMatrix<C64>) -> Option<DMatrix<C64>> {
    let n = x.nrows();
    let mut y = DMatrix::from_element(n, n, C64::new(0.0, 0.0));
    for k in 0..n {
        y[(k, k)] = C64::new(1.0, 0.0);
        for j in (0..k).rev() {
            let mut sum = C64::new(0.0, 0.0);
            for i in j + 1..=k {
                sum += x[(j, i)] * y[(i, k)];
            }
            y[(j, k)] = -sum;
        }
    }
    y.iter()
        .all(|z| z.re.is_finite() && z.im.is_finite())
        .then_some(y)
}

#[cfg(test)]
mod tests {
    use super::super::hessenberg_transfer::{HessenbergForm, scaled_and_balanced};
    use super::*;

    fn random_stable(n: usize, m: usize, p: usize, seed: u64) -> [DMatrix<f64>; 4] {
        let mut next = crate::linalg::test_uniform(seed);
        let mut a = DMatrix::from_fn(n, n, |_, _| next());
        for i in 0..n {
            a[(i, i)] -= 2.0;
        }
        [
            a,
            DMatrix::from_fn(n, m, |_, _| next()),
            DMatrix::from_fn(p, n, |_, _| next()),
            DMatrix::from_fn(p, m, |_, _| next()),
        ]
    }

    fn agree(sys: &[DMatrix<f64>; 4], discrete: bool, omega: &[f64]) -> usize {
        let [a, b, c, d] = sys;
        let modal = ModalForm::from_scaled(&scaled_and_balanced(a, b, c, discrete), d)
            .expect("a modal form");
        let hess = HessenbergForm::new(a, b, c, d, discrete);
        let mut work = hess.workspace();
        let mut out = vec![C64::new(0.0, 0.0); b.ncols() * c.nrows()];
        let mut accepted = 0;
        for &w in omega {
            let s = if discrete {
                crate::state_space::frequency_response::z_minus_one(w)
            } else {
                C64::new(0.0, w)
            };
            let want = hess.transfer(s, &mut work).expect("regular");
            if modal.transfer(s, &mut out) {
                accepted += 1;
                for i in 0..c.nrows() {
                    for j in 0..b.ncols() {
                        let (got, want) = (out[i * b.ncols() + j], want[(i, j)]);
                        assert!(
                            (got - want).norm() <= 1e-10 * want.norm(),
                            "w = {w}: {got} against {want}"
                        );
                    }
                }
            }
        }
        accepted
    }

    #[test]
    fn random_systems_agree_with_the_hessenberg_form() {
        let omega: Vec<f64> = (0..200).map(|k| 1e-2 * 1.05f64.powi(k)).collect();
        let mut accepted = 0;
        for seed in 0..20 {
            let sys = random_stable(12, 3, 2, seed);
            accepted += agree(&sys, false, &omega);
            let theta: Vec<f64> = (1..100).map(|k| 0.03 * k as f64).collect();
            let mut discrete = sys.clone();
            discrete[0] /= 8.0;
            agree(&discrete, true, &theta);
        }
        // random matrices have ill-conditioned poles now and then, but the
        // fast path must carry most evaluations
        assert!(accepted > 3000, "{accepted} of 4000");
    }

    #[test]
    fn a_lightly_damped_chain_agrees_near_its_resonances() {
        // 30 masses from 1 kg to 1 t, stiffness from 1e2 to 1e7 N/m, 0.1 % damping
        let n = 30;
        let mass: Vec<f64> = (0..n)
            .map(|i| 10f64.powf(3.0 * i as f64 / (n - 1) as f64))
            .collect();
        let spring: Vec<f64> = (0..n)
            .map(|i| 10f64.powf(2.0 + 5.0 * i as f64 / (n - 1) as f64))
            .collect();
        let mut k = DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            k[(i, i)] += spring[i];
            if i + 1 < n {
                k[(i, i)] += spring[i + 1];
                k[(i, i + 1)] -= spring[i + 1];
                k[(i + 1, i)] -= spring[i + 1];
            }
        }
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -k[(i, j)] / mass[i];
                a[(n + i, n + j)] = -1e-3 * k[(i, j)] / mass[i] / 100.0;
            }
        }
        let mut b = DMatrix::zeros(2 * n, 1);
        b[(2 * n - 1, 0)] = 1.0 / mass[n - 1];
        let mut c = DMatrix::zeros(2, 2 * n);
        c[(0, 0)] = 1.0;
        c[(1, n - 1)] = 1.0;
        let d = DMatrix::zeros(2, 1);
        let omega: Vec<f64> = (0..400).map(|k| 1.0 * 1.02f64.powi(k)).collect();
        let accepted = agree(&[a, b, c, d], false, &omega);
        assert!(accepted > 100, "{accepted} of 400");
    }

    #[test]
    fn a_defective_matrix_has_no_modal_form() {
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 1.0, 0.0, -1.0]);
        let (b, c, d) = (
            DMatrix::identity(2, 1),
            DMatrix::identity(1, 2),
            DMatrix::zeros(1, 1),
        );
        assert!(ModalForm::from_scaled(&scaled_and_balanced(&a, &b, &c, false), &d).is_none());
    }

    #[test]
    fn a_cancelling_response_is_left_to_the_hessenberg_form() {
        // force on mass 2 to the displacement of mass 1: 1/w^4 far above the modes
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                0., 0., 1., 0., 0., 0., 0., 1., -2., 1., -0.01, 0., 1., -2., 0., -0.01,
            ],
        );
        let (mut b, mut c) = (DMatrix::zeros(4, 1), DMatrix::zeros(1, 4));
        b[(3, 0)] = 1.0;
        c[(0, 0)] = 1.0;
        let modal = ModalForm::from_scaled(
            &scaled_and_balanced(&a, &b, &c, false),
            &DMatrix::zeros(1, 1),
        )
        .unwrap();
        let mut out = [C64::new(0.0, 0.0)];
        assert!(modal.transfer(C64::new(0.0, 1.0), &mut out));
        assert!(!modal.transfer(C64::new(0.0, 1e6), &mut out));
    }
}
