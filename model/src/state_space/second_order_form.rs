//! The frequency response of a state-space system that is a second-order
//! model in disguise, solved on the model's own coordinates.
//!
//! Every physical or proper realization of a second-order model (and a
//! chain written out by hand) has `x = [q; v]` and
//!
//! ```text
//! A = [ 0    I  ]    B = [ B1 ]    C = [ C1  C2 ]
//!     [ -Kt  -Ct ]        [ B2 ]
//! ```
//!
//! with `n` coordinates and `2n` states. From `s q = v + B1 u` and
//! `s v = -Kt q - Ct v + B2 u`, eliminating `v` or `q`:
//!
//! ```text
//! Z(s) q = (s B1 + Ct B1 + B2) u,   Z(s) v = (s B2 - Kt B1) u,   Z(s) = s^2 I + s Ct + Kt,
//! y = C1 q + C2 v + D u.
//! ```
//!
//! `Kt` and `Ct` of a chain (or of any model whose coordinates couple only
//! their neighbours) are banded, and so is `Z`: its banded LU costs
//! `O(n b^2)` a frequency where the Hessenberg path costs `O(n^3)` once and
//! `O(n^2)` a frequency. The velocity `v` is solved for, never formed as
//! `s q - B1 u`, which cancels above the modes.
//!
//! A frequency this path cannot vouch for (a pivot not clearly above the
//! rounding residual of its row, a result that is not finite, or `omega^2`
//! near the limits of the exponent range) is handed back to the caller,
//! which evaluates it on the Hessenberg form: a singular frequency is
//! judged there, exactly as for any other system.

use nalgebra::{Complex, DMatrix};

use crate::StateSpace;
use crate::linalg::balance_matrix;
use crate::linalg::banded_lu::{self, BandedLu};

/// Entries of `Kt` and `Ct` this path takes: zero, or far from the limits
/// of the exponent range (the Hessenberg path scales the others).
const ENTRY_RANGE: std::ops::RangeInclusive<f64> = 1e-150..=1e150;

/// Frequencies this path takes besides zero: `omega^2` stays a normal
/// number with room for the sums of `Z`.
const OMEGA_RANGE: std::ops::RangeInclusive<f64> = 1e-140..=1e140;

/// One term `Y += O(s) Z(s)^-1 R(s)` of the output, with `O(s) = O0 + s O1`
/// (`p x n`) and `R(s) = R0 + s R1` (`n x m`).
struct Term {
    out: [DMatrix<f64>; 2],
    rhs: [DMatrix<f64>; 2],
}

/// A continuous system found to have the second-order structure, ready for
/// repeated evaluations of its transfer on the imaginary axis.
pub(crate) struct SecondOrderForm {
    /// `Kt`, `I` and `Ct` gathered in the layout of the banded factors.
    kt: Vec<f64>,
    identity: Vec<f64>,
    ct: Vec<f64>,
    d: DMatrix<f64>,
    terms: Vec<Term>,
    lu: BandedLu,
    /// Scratch vector of length `n`.
    x: Vec<Complex<f64>>,
}

impl SecondOrderForm {
    /// The form of a checked system whose `A` is exactly `[0 I; -Kt -Ct]`
    /// (continuous, an even number of states, the upper left block exactly
    /// zero and the upper right exactly the identity), or `None`.
    pub(crate) fn detect(sys: &StateSpace) -> Option<Self> {
        let states = sys.a.nrows();
        if sys.is_discrete() || states == 0 || !states.is_multiple_of(2) {
            return None;
        }
        let n = states / 2;
        let a = &sys.a;
        // exactly zero and one, not within a tolerance: nothing is rounded
        #[allow(clippy::float_cmp)]
        let top = (0..states).all(|j| {
            (0..n).all(|i| {
                let want = if j == i + n { 1.0 } else { 0.0 };
                a[(i, j)] == want
            })
        });
        if !top {
            return None;
        }
        let (kt, ct) = (a.view((n, 0), (n, n)), a.view((n, n), (n, n)));
        // q = S q' by the powers of two that balance Kt and Ct together
        // (exact): Kt = M^-1 K of a graded model has rows that differ as
        // its masses, S^-1 Kt S is close to M^-1/2 K M^-1/2
        let scale = balance_matrix(&mut (kt.abs() + ct.abs()));
        let similar = |m: DMatrix<f64>| m.map_with_location(|i, j, v| -v * scale[j] / scale[i]);
        let (kt, ct) = (similar(kt.into_owned()), similar(ct.into_owned()));
        let in_range = |v: &f64| *v == 0.0 || ENTRY_RANGE.contains(&v.abs());
        if !kt.iter().chain(ct.iter()).all(in_range) {
            return None;
        }
        let (lower, upper) = banded_lu::bandwidths(&[&kt, &ct]);
        let rows = |m: DMatrix<f64>| m.map_with_location(|i, _, v| v / scale[i]);
        let columns = |m: DMatrix<f64>| m.map_with_location(|_, j, v| v * scale[j]);
        let (b1, b2) = (
            rows(sys.b.rows(0, n).into_owned()),
            rows(sys.b.rows(n, n).into_owned()),
        );
        let (c1, c2) = (
            columns(sys.c.columns(0, n).into_owned()),
            columns(sys.c.columns(n, n).into_owned()),
        );
        let zero = |m: &DMatrix<f64>| m.iter().all(|v| *v == 0.0);
        let terms = if zero(&b1) {
            // v = s q: y = (C1 + s C2) Z^-1 B2
            vec![Term {
                out: [c1, c2],
                rhs: [b2, DMatrix::zeros(n, sys.b.ncols())],
            }]
        } else {
            let mut terms = vec![Term {
                out: [c1, DMatrix::zeros(sys.c.nrows(), n)],
                rhs: [&ct * &b1 + &b2, b1.clone()],
            }];
            if !zero(&c2) {
                terms.push(Term {
                    out: [c2, DMatrix::zeros(sys.c.nrows(), n)],
                    rhs: [-(&kt * &b1), b2],
                });
            }
            terms
        };
        let lu = BandedLu::new(n, lower, upper);
        Some(Self {
            kt: lu.gather(&kt),
            identity: lu.gather(&DMatrix::identity(n, n)),
            ct: lu.gather(&ct),
            lu,
            x: vec![Complex::new(0.0, 0.0); n],
            d: sys.d.clone(),
            terms,
        })
    }

    /// Whether `frequencies` evaluations here cost fewer operations than
    /// on the state space: the balancing and Hessenberg reduction of the
    /// `2n` states and as many Hessenberg evaluations, or, when
    /// `linalg::transfer` would build it, the modal form's further `12
    /// (2n)^3` and its `O(n)` evaluations (as that module estimates them).
    /// The loops are counted as they run (the reduction `14/3 (2n)^3` with
    /// the accumulated reflections; a step of the Hessenberg elimination
    /// takes a modulus, a division and a branch besides its row operations,
    /// about 100 operations' time, as measured on the 9-DoF and 100-mass
    /// models of the benchmarks).
    pub(crate) fn cheaper_than_state_space(&self, frequencies: usize) -> bool {
        let (p, m) = self.d.shape();
        let n = self.lu.order() as f64;
        let states = 2.0 * n;
        let (pf, mf) = (p as f64, m as f64);
        let f = frequencies as f64;
        let reduction = 14.0 / 3.0 * states.powi(3) + 2.0 * states * states * (pf + mf + 5.0);
        let steps = 100.0 * states;
        let hessenberg = steps
            + if p <= m {
                2.0 * states * states * (1.0 + pf) + 8.0 * pf * mf
            } else {
                4.0 * states * states * (1.0 + mf) + 2.0 * pf * mf * states
            };
        let mut state_space = reduction + f * hessenberg;
        // linalg::transfer's own test for building the modal form
        let modal = states * (10.0 + 6.0 * mf * pf);
        let listed = 4.0 * (mf.min(pf) + 1.0) * states * states + 8.0 * states * mf * pf;
        let extra = 12.0 * states.powi(3);
        if f * (listed - modal) > 2.0 * extra {
            state_space = state_space.min(reduction + extra + f * modal);
        }
        let (lower, upper) = self.lu.bandwidths();
        let (factor, solve) = banded_lu::flops(self.lu.order(), lower, upper);
        let terms = self.terms.len() as f64;
        let banded =
            factor + terms * (pf.min(mf) * solve + (pf + mf) * n * 4.0 + pf * mf * n * 8.0);
        f * banded < state_space
    }

    /// `C (j omega I - A)^-1 B + D`, or `None` when this path cannot vouch
    /// for the value (see the module notes): the caller then asks the
    /// Hessenberg form.
    pub(crate) fn transfer(&mut self, omega: f64) -> Option<DMatrix<Complex<f64>>> {
        if omega != 0.0 && !OMEGA_RANGE.contains(&omega) {
            return None;
        }
        // Z(j w) = Kt - w^2 I + j w Ct
        self.lu
            .set_dynamic_stiffness(omega, &self.kt, &self.identity, &self.ct);
        if !self.lu.factor() {
            return None;
        }
        let (p, m) = self.d.shape();
        let n = self.lu.order();
        let mut y = self.d.map(|v| Complex::new(v, 0.0));
        let x = &mut self.x;
        let s = Complex::new(0.0, omega);
        for term in &self.terms {
            let [o0, o1] = &term.out;
            let [r0, r1] = &term.rhs;
            if p < m {
                // rows: w = Z^-T O(s)^T, y_ij += w . R(s)_j
                for i in 0..p {
                    for (k, v) in x.iter_mut().enumerate() {
                        *v = Complex::new(o0[(i, k)], omega * o1[(i, k)]);
                    }
                    self.lu.solve_transpose(x);
                    for j in 0..m {
                        let (rj0, rj1) = (r0.column(j), r1.column(j));
                        y[(i, j)] += (0..n)
                            .map(|k| x[k] * (Complex::new(rj0[k], 0.0) + s * rj1[k]))
                            .sum::<Complex<f64>>();
                    }
                }
            } else {
                // columns: x = Z^-1 R(s)_j, y_ij += O(s)_i . x
                for j in 0..m {
                    let (rj0, rj1) = (r0.column(j), r1.column(j));
                    for (k, v) in x.iter_mut().enumerate() {
                        *v = Complex::new(rj0[k], omega * rj1[k]);
                    }
                    self.lu.solve(x);
                    for i in 0..p {
                        y[(i, j)] += (0..n)
                            .map(|k| x[k] * Complex::new(o0[(i, k)], omega * o1[(i, k)]))
                            .sum::<Complex<f64>>();
                    }
                }
            }
        }
        y.iter()
            .all(|v| v.re.is_finite() && v.im.is_finite())
            .then_some(y)
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::DMatrix;

    use super::*;
    use crate::Error;
    use crate::linalg::hessenberg_transfer::HessenbergForm;
    use crate::state_space::frequency_response::responses_at;

    /// `[0 I; -M^-1 K, -M^-1 C]` of a diagonal `M`, with `B2 = M^-1 F` and
    /// the given `B1`, `C`.
    fn realization(
        masses: &[f64],
        k: &DMatrix<f64>,
        c: &DMatrix<f64>,
        b1: &DMatrix<f64>,
        force: &DMatrix<f64>,
        out: &DMatrix<f64>,
    ) -> StateSpace {
        let n = masses.len();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n)).fill_with_identity();
        for i in 0..n {
            for j in 0..n {
                a[(n + i, j)] = -k[(i, j)] / masses[i];
                a[(n + i, n + j)] = -c[(i, j)] / masses[i];
            }
        }
        let mut b = DMatrix::zeros(2 * n, force.ncols());
        b.view_mut((0, 0), (n, force.ncols())).copy_from(b1);
        for i in 0..n {
            for j in 0..force.ncols() {
                b[(n + i, j)] = force[(i, j)] / masses[i];
            }
        }
        let d = DMatrix::from_fn(out.nrows(), force.ncols(), |i, j| 0.25 * (i + j) as f64);
        StateSpace::new(a, b, out.clone(), d).expect("valid")
    }

    /// Springs `springs[l]` between coordinates `i` and `i + 1 + l / n`
    /// (`l % n = i`), the first coordinate grounded by `ground`.
    fn coupling(n: usize, reach: usize, values: &[f64], ground: f64) -> DMatrix<f64> {
        let mut k = DMatrix::zeros(n, n);
        k[(0, 0)] = ground;
        for d in 1..=reach {
            for i in 0..n - d {
                let v = values[(d - 1) * n + i];
                k[(i, i)] += v;
                k[(i + d, i + d)] += v;
                k[(i, i + d)] -= v;
                k[(i + d, i)] -= v;
            }
        }
        k
    }

    /// `C (jw I - A)^-1 B + D` by a dense complex LU of the second-order
    /// dynamic stiffness `Kt - w^2 I + jw Ct` (nalgebra), from the formulas
    /// of the module notes.
    fn dense_second_order(sys: &StateSpace, w: f64) -> DMatrix<Complex<f64>> {
        let n = sys.a.nrows() / 2;
        let s = Complex::new(0.0, w);
        let real = |m: DMatrix<f64>| m.map(|v| Complex::new(v, 0.0));
        let kt = real(-sys.a.view((n, 0), (n, n)).into_owned());
        let ct = real(-sys.a.view((n, n), (n, n)).into_owned());
        let z = DMatrix::<Complex<f64>>::identity(n, n) * (s * s) + &ct * s + &kt;
        let (b1, b2) = (
            real(sys.b.rows(0, n).into_owned()),
            real(sys.b.rows(n, n).into_owned()),
        );
        let lu = z.lu();
        let q = lu.solve(&(&b1 * s + &ct * &b1 + &b2)).expect("regular");
        let v = lu.solve(&(&b2 * s - &kt * &b1)).expect("regular");
        let c1 = real(sys.c.columns(0, n).into_owned());
        let c2 = real(sys.c.columns(n, n).into_owned());
        c1 * q + c2 * v + real(sys.d.clone())
    }

    /// `sum a_k b_k` as accurate as if summed in twice the working
    /// precision (Ogita, Rump & Oishi's Dot2: error-free products and sums).
    fn dot2(terms: impl Iterator<Item = (f64, f64)>) -> f64 {
        let (mut hi, mut lo) = (0.0_f64, 0.0_f64);
        for (a, b) in terms {
            let p = a * b;
            let e = a.mul_add(b, -p);
            let s = hi + p;
            let v = s - hi;
            lo += (hi - (s - v)) + (p - v) + e;
            hi = s;
        }
        hi + lo
    }

    /// The reference `C (jw I - A)^-1 B + D`: a dense complex LU solve of the
    /// state equations, refined four times on residuals summed by [`dot2`],
    /// so that each state (and output) is exact to a few ulps wherever the
    /// refinement converges (`cond(jw I - A) eps < 1`).
    fn reference(sys: &StateSpace, w: f64) -> DMatrix<Complex<f64>> {
        let (n, m, p) = (sys.a.nrows(), sys.b.ncols(), sys.c.nrows());
        let z = DMatrix::from_fn(n, n, |i, j| {
            Complex::new(-sys.a[(i, j)], if i == j { w } else { 0.0 })
        });
        let lu = z.lu();
        DMatrix::from_fn(p, m, |_, _| Complex::new(0.0, 0.0)).map_with_location(|i, j, _| {
            let rhs = sys.b.column(j).map(|v| Complex::new(v, 0.0));
            let mut x = lu.solve(&rhs).expect("regular");
            for _ in 0..4 {
                let residual = nalgebra::DVector::from_fn(n, |r, _| {
                    let a = |k: usize| sys.a[(r, k)];
                    let re = dot2(
                        (0..n)
                            .map(|k| (a(k), x[k].re))
                            .chain([(sys.b[(r, j)], 1.0), (w, x[r].im)]),
                    );
                    let im = dot2((0..n).map(|k| (a(k), x[k].im)).chain([(-w, x[r].re)]));
                    Complex::new(re, im)
                });
                x += lu.solve(&residual).expect("regular");
            }
            let re = dot2(
                (0..n)
                    .map(|k| (sys.c[(i, k)], x[k].re))
                    .chain([(sys.d[(i, j)], 1.0)]),
            );
            let im = dot2((0..n).map(|k| (sys.c[(i, k)], x[k].im)));
            Complex::new(re, im)
        })
    }

    /// The Hessenberg path's transfer at `j w`.
    fn hessenberg(form: &HessenbergForm, w: f64) -> DMatrix<Complex<f64>> {
        let mut work = form.workspace();
        form.transfer(Complex::new(0.0, w), &mut work)
            .expect("regular")
    }

    fn relative(got: &DMatrix<Complex<f64>>, want: &DMatrix<Complex<f64>>) -> f64 {
        let size = want.iter().fold(0.0_f64, |big, z| big.max(z.norm()));
        let gap = (got - want)
            .iter()
            .fold(0.0_f64, |big, z| big.max(z.norm()));
        gap / size
    }

    fn chain(n: usize, damped: bool) -> StateSpace {
        let k = coupling(n, 1, &vec![1.0e4; n], 1.0e4);
        let c = if damped {
            DMatrix::identity(n, n) * 0.1 + &k * 1e-4
        } else {
            DMatrix::zeros(n, n)
        };
        let mut force = DMatrix::zeros(n, 1);
        force[(n - 1, 0)] = 1.0;
        let mut out = DMatrix::zeros(1, 2 * n);
        out[(0, 0)] = 1.0;
        realization(&vec![1.0; n], &k, &c, &DMatrix::zeros(n, 1), &force, &out)
    }

    #[test]
    fn the_structure_and_its_bandwidth_are_detected_exactly() {
        let sys = chain(6, true);
        let form = SecondOrderForm::detect(&sys).expect("second order");
        assert_eq!((form.lu.order(), form.lu.bandwidths()), (6, (1, 1)));
        // one rounding-sized entry in the upper blocks and it is not second order
        for (i, j, v) in [(0, 0, 1e-300), (2, 7, 1e-300), (3, 9, 1.0 + f64::EPSILON)] {
            let mut other = sys.clone();
            other.a[(i, j)] = v;
            assert!(SecondOrderForm::detect(&other).is_none(), "({i}, {j})");
        }
        let odd = StateSpace::new(
            DMatrix::from_element(1, 1, -1.0),
            DMatrix::from_element(1, 1, 1.0),
            DMatrix::from_element(1, 1, 1.0),
            DMatrix::zeros(1, 1),
        )
        .expect("valid");
        assert!(SecondOrderForm::detect(&odd).is_none());
        let discrete = StateSpace::new_discrete(
            sys.a.clone(),
            sys.b.clone(),
            sys.c.clone(),
            sys.d.clone(),
            0.01,
        )
        .expect("valid");
        assert!(SecondOrderForm::detect(&discrete).is_none());
        // a long chain is cheaper banded at any number of frequencies
        let long = SecondOrderForm::detect(&chain(100, true)).expect("second order");
        assert!(long.cheaper_than_state_space(1) && long.cheaper_than_state_space(1000));
    }

    /// The benchmark's chain of 100 masses at every 37th of its 1000
    /// frequencies. Through the pass band the banded solve is within 2e-12
    /// of the refined reference at the stiff low frequencies, within 1e-12
    /// above 2 rad/s (the Hessenberg path: up to 1.5e-11). Beyond the
    /// cut-off the transfer falls off as `omega^-200` (the reference's
    /// refinement does not reach it and the Hessenberg path loses it, see
    /// `StateSpace::frequency_response`); there the banded solve equals the
    /// dense solve of the same equations.
    #[test]
    fn the_damped_chain_matches_the_reference_and_the_dense_solve() {
        let sys = chain(100, true);
        let mut form = SecondOrderForm::detect(&sys).expect("second order");
        let h = sys.hessenberg_form();
        for i in (0..1000).step_by(37) {
            let w = 10f64.powf(-1.0 + 4.0 * f64::from(i) / 999.0);
            let got = form.transfer(w).expect("regular");
            if w < 200.0 {
                let want = reference(&sys, w);
                let (err, on_hessenberg) =
                    (relative(&got, &want), relative(&hessenberg(&h, w), &want));
                let bound = if w < 2.0 { 2e-12 } else { 1e-12 };
                assert!(err < bound, "{w}: {err:e} (Hessenberg {on_hessenberg:e})");
            } else {
                let err = relative(&got, &dense_second_order(&sys, w));
                assert!(err < 1e-12, "{w}: {err:e} from the dense solve");
            }
        }
    }

    /// An undamped chain at a natural frequency (the double nearest
    /// `2 sin((2j - 1) pi / (4n + 2))`, unit masses and springs): the banded
    /// solve does not vouch for it, and the response reports the same
    /// singular frequencies as the Hessenberg path.
    #[test]
    fn a_natural_frequency_of_an_undamped_chain_is_reported_as_on_the_hessenberg_path() {
        let n = 12;
        let k = coupling(n, 1, &vec![1.0; n], 1.0);
        let mut force = DMatrix::zeros(n, 1);
        force[(n - 1, 0)] = 1.0;
        let mut out = DMatrix::zeros(1, 2 * n);
        out[(0, 0)] = 1.0;
        let sys = realization(
            &vec![1.0; n],
            &k,
            &DMatrix::zeros(n, n),
            &DMatrix::zeros(n, 1),
            &force,
            &out,
        );
        let natural: Vec<f64> = (1..=3)
            .map(|j| {
                2.0 * (f64::from(2 * j - 1) * std::f64::consts::PI / f64::from(4 * n as u32 + 2))
                    .sin()
            })
            .collect();
        let omega = [0.05, natural[0], 0.2, natural[1], natural[2], 1.1];
        let mut form = SecondOrderForm::detect(&sys).expect("second order");
        assert!(form.cheaper_than_state_space(omega.len()));
        for &w in &natural {
            assert!(form.transfer(w).is_none(), "{w}");
        }
        let h = sys.hessenberg_form();
        let mut work = h.workspace();
        let on_hessenberg = responses_at(&omega, "sI - A", |w| {
            h.transfer(Complex::new(0.0, w), &mut work)
        });
        let Err(Error::SingularFrequencies { indices, .. }) = on_hessenberg else {
            panic!("regular on the Hessenberg path: {on_hessenberg:?}");
        };
        // the Hessenberg elimination of the 24 states refuses the lowest
        // mode; at the others its pivots stay above the rounding residual
        assert_eq!(indices, [1]);
        match sys.frequency_response(&omega) {
            Err(Error::SingularFrequencies {
                indices, regular, ..
            }) => assert_eq!((indices, regular), (vec![1], 5)),
            other => panic!("{other:?}"),
        }
        // and the regular frequencies alone agree with the dense solve
        let regular = [0.05, 0.2, 1.1];
        let fr = sys.frequency_response(&regular).expect("regular");
        for (i, &w) in regular.iter().enumerate() {
            let err = relative(fr.at(i), &dense_second_order(&sys, w));
            assert!(err < 1e-12, "{w}: {err:e}");
        }
    }

    /// A graded chain: masses log-uniform from 1 kg to 1 t, springs over six
    /// decades, reaching `reach` coordinates along (bandwidth 1 to 3), with
    /// proportional or arbitrary (non-proportional) damping, `B1` zero or
    /// not, two inputs and one or three outputs (rows or columns).
    fn graded(
        n: usize,
        reach: usize,
        draws: &[f64],
        proportional: bool,
        with_b1: bool,
        outputs: usize,
    ) -> StateSpace {
        let masses: Vec<f64> = (0..n).map(|i| 10f64.powf(3.0 * draws[i])).collect();
        let springs: Vec<f64> = (0..3 * n)
            .map(|i| 10f64.powf(2.0 + 6.0 * draws[n + i]))
            .collect();
        let k = coupling(n, reach, &springs, springs[0]);
        let c = if proportional {
            DMatrix::from_diagonal(&nalgebra::DVector::from_vec(masses.clone())) * 0.3 + &k * 2e-4
        } else {
            let dampers: Vec<f64> = (0..3 * n)
                .map(|i| 10f64.powf(1.0 + 3.0 * draws[4 * n + i]))
                .collect();
            coupling(n, reach, &dampers, dampers[0] * 0.1)
        };
        let mut force = DMatrix::zeros(n, 2);
        force[(n - 1, 0)] = 1.0;
        force[(n / 2, 1)] = -2.0;
        let b1 = if with_b1 {
            DMatrix::from_fn(n, 2, |i, j| {
                if (i + j) % 3 == 0 {
                    draws[7 * n + i]
                } else {
                    0.0
                }
            })
        } else {
            DMatrix::zeros(n, 2)
        };
        let out = DMatrix::from_fn(outputs, 2 * n, |i, j| match (i, j) {
            (0, 0) => 1.0,
            (1, j) if j == n + n / 3 => 1.0,
            (2, j) if j == 1 || j == 2 * n - 1 => 0.5,
            _ => 0.0,
        });
        realization(&masses, &k, &c, &b1, &force, &out)
    }

    /// Uniform draws in `[0, 1)` from a fixed linear congruential sequence.
    fn draws(seed: u64, count: usize) -> Vec<f64> {
        let mut state = seed;
        (0..count)
            .map(|_| {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                (state >> 11) as f64 / (1u64 << 53) as f64
            })
            .collect()
    }

    /// Graded chains (bandwidth 1 to 3, proportional or not, `B1` zero or
    /// not, one or three outputs) at frequencies through their modes,
    /// against the refined reference: within 1e-12 wherever the Hessenberg
    /// path is within 1e-13, never more than four times farther than the
    /// Hessenberg path (plus 1e-12) near a sharp resonance, and closer in
    /// total.
    #[test]
    fn graded_chains_match_the_reference_as_closely_as_the_hessenberg_path() {
        let (mut conditioned, mut totals) = (0, (0.0, 0.0));
        for case in 0..240_u64 {
            let d = draws(case, 8 * 24 + 4);
            let n = 3 + (d[192] * 22.0) as usize;
            let reach = 1 + (d[193] * 3.0) as usize;
            let (proportional, with_b1) = (case % 2 == 0, case % 3 == 0);
            let outputs = if case % 5 < 2 { 3 } else { 1 };
            let sys = graded(n, reach, &d, proportional, with_b1, outputs);
            let mut form = SecondOrderForm::detect(&sys).expect("second order");
            assert_eq!(form.lu.bandwidths(), (reach.min(n - 1), reach.min(n - 1)));
            // from below the lowest mode to above the highest
            let w = 10f64.powf(-1.0 + 4.5 * d[194]);
            let want = reference(&sys, w);
            let got = relative(&form.transfer(w).expect("regular"), &want);
            let on_hessenberg = relative(&hessenberg(&sys.hessenberg_form(), w), &want);
            let context = format!("case {case}: n {n}, reach {reach}, w {w}");
            if on_hessenberg < 1e-13 {
                conditioned += 1;
                assert!(got < 1e-12, "{context}: {got:e}");
            }
            assert!(
                got <= 1e-12 + 4.0 * on_hessenberg,
                "{context}: {got:e} against {on_hessenberg:e}"
            );
            totals = (totals.0 + got, totals.1 + on_hessenberg);
        }
        assert!(totals.0 <= totals.1, "{totals:?}");
        assert!(conditioned >= 120, "{conditioned} well-conditioned cases");
    }
}
