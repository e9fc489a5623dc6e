//! The discrete algebraic Riccati equation (DARE); the equation, its
//! stabilizing solution and the references are stated once, on [`Dare`].
//!
//! Algorithm:
//! 1. when `R` is not safely positive definite, the shift `X = X0 + Y`,
//!    `X0 = alpha I`, turns the equation into one in `Y` with
//!    `R~ = R + B'X0B`, `Q~ = Q + A'X0A - X0`, `S~ = S + A'X0B` and `R~`
//!    invertible (the stabilizing solution is unique, so nothing is lost);
//! 2. the cross term is eliminated (`A - B R~^-1 S~'`, `Q~ - S~ R~^-1 S~'`) and
//!    the equation solved by structure-preserving doubling (see `sda.rs`);
//! 3. Newton (Hewer) steps on the *original* data refine `X`: each solves the
//!    Stein equation `N = Ac' N Ac + F(X)` by doubling, with `Ac = A - B K`,
//!    and is kept only if the residual `F(X)` decreases;
//! 4. the closed loop is checked for stability (by `X` as a Lyapunov matrix
//!    when `X - Ac' X Ac` is safely definite, else by its eigenvalues) and
//!    the relative residual is returned;
//! 5. when no shift gives a stabilizing solution (doubling from `H0 = Q`
//!    stays at a non-stabilizing solution when `Q` leaves an unstable mode
//!    unweighted: with `Q = 0` the iterates stay at `H = 0`), the problem
//!    with `Q + 1e-6 s I` (`s` a scale of `X`), whose unstable modes are all
//!    weighted, is solved as above and its stabilizing solution starts
//!    Newton's method on the original equation; Newton from a stabilizing
//!    start converges to the stabilizing solution whatever `Q` weights
//!    (Hewer 1971). A start that needs the whole step budget or ends with a
//!    residual above `1e-12` is not trusted: a pole then tends to the unit
//!    circle, and the equation has no stabilizing solution.
//!
//! References: P. Benner, A. J. Laub, V. Mehrmann, "A collection of benchmark
//! examples for the numerical solution of algebraic Riccati equations II:
//! discrete-time case", TU Chemnitz SPC 95_23, 1995 (the DAREX collection used
//! in the tests); E.K.-W. Chu, H.-Y. Fan, W.-W. Lin, C.-S. Wang,
//! "Structure-preserving algorithms for periodic discrete-time algebraic
//! Riccati equations", Int. J. Control 77, 2004; G. A. Hewer, "An iterative
//! technique for the computation of the steady state gains for the discrete
//! optimal regulator", IEEE TAC 16, 1971.

use nalgebra::{DMatrix, SymmetricEigen};

use super::controllability::staircase;
use super::fmt_complex;
use super::lyapunov_certificate::proves_stable;
use super::sda::doubling;
use super::solution::{Poles, RiccatiSolution};
use super::stein::stein;
use crate::linalg::{Order, eigenvalues, frobenius, solve, spectral_radius, sym};
use crate::{Error, Result, check};

/// Closed-loop poles closer than this to the unit circle count as on it.
const STABILITY_MARGIN: f64 = 1e3 * f64::EPSILON;

/// The discrete algebraic Riccati equation (DARE) and the settings of its
/// solver; [`Dare::default`] suits almost every problem.
///
/// With `A` `n x n`, `B` `n x m`, `Q` and `R` symmetric and `S` `n x m`:
///
/// ```text
/// X = A'XA - (A'XB + S)(R + B'XB)^-1 (B'XA + S') + Q
/// ```
///
/// The *stabilizing* solution makes every eigenvalue of `A - B K`,
/// `K = (R + B'XB)^-1 (B'XA + S')`, lie strictly inside the unit circle. `Q`
/// may be indefinite and `R` singular as long as `R + B'XB` is invertible.
/// [`dare`] and [`dare_cross`] solve it with the default settings.
///
/// Method: when `R` is not safely definite the equation is shifted by
/// `X0 = alpha I` (which leaves the stabilizing solution unchanged); the
/// cross term is eliminated and the equation solved by structure-preserving
/// doubling (E. K.-W. Chu, H.-Y. Fan, W.-W. Lin, C.-S. Wang, Int. J. Control
/// 77, 2004); Newton (Hewer) steps on the original data refine `X` while the
/// residual falls (G. A. Hewer, IEEE TAC 16, 1971); the closed loop is
/// checked and the relative residual returned. When `Q` leaves an unstable
/// but controllable mode unweighted (doubling from `Q = 0` stays at
/// `X = 0`), Newton's method starts from the stabilizing solution for
/// `Q + 1e-6 s I` (`s` a scale of `X`) and converges to the stabilizing
/// solution of the original equation. The tests replay the DAREX benchmark
/// collection (Benner, Laub, Mehrmann, TU Chemnitz SPC 95_23, 1995).
///
/// # Examples
///
/// ```
/// use lumped_model::control::Dare;
/// use nalgebra::DMatrix;
///
/// // x[k+1] = x[k] + u[k], cost x^2 + u^2: X = (1 + sqrt 5) / 2
/// let one = DMatrix::from_element(1, 1, 1.0);
/// let sol = Dare::default().with_max_iterations(50).solve(&one, &one, &one, &one)?;
/// assert!((sol.x()[(0, 0)] - (1.0 + 5f64.sqrt()) / 2.0).abs() < 1e-14);
/// assert!(sol.residual() < 1e-15);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dare {
    tolerance: f64,
    max_iterations: usize,
    refinement_steps: usize,
}

impl Default for Dare {
    /// Tolerance `1e-13` on the relative change of the doubling iterates,
    /// at most 100 doublings and 4 Newton refinement steps.
    fn default() -> Self {
        Self {
            tolerance: 1e-13,
            max_iterations: 100,
            refinement_steps: 4,
        }
    }
}

impl Dare {
    /// Relative change of the doubling iterates at which they count as converged.
    ///
    /// It must be positive, finite and below one; [`Dare::solve_cross`]
    /// refuses any other value with [`Error::InvalidArgument`] (a NaN would
    /// turn the convergence test off).
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::Dare; use nalgebra::DMatrix;
    /// let s = Dare::default().with_tolerance(1e-12);
    /// assert!((s.tolerance() - 1e-12).abs() < 1e-30);
    /// let one = DMatrix::from_element(1, 1, 1.0);
    /// assert!(s.solve(&one, &one, &one, &one)?.residual() < 1e-15);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }

    /// Largest number of doubling steps (each squares the convergence factor).
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::{Error, control::Dare}; use nalgebra::DMatrix;
    /// assert_eq!(Dare::default().with_max_iterations(60).max_iterations(), 60);
    /// // One doubling is not enough for x = x / (1 + x) + 1 to 1e-13.
    /// let one = DMatrix::from_element(1, 1, 1.0);
    /// let few = Dare::default().with_max_iterations(1).solve(&one, &one, &one, &one);
    /// assert!(matches!(few, Err(Error::NoConvergence { iterations: 1, .. })));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_max_iterations(mut self, max_iterations: usize) -> Self {
        self.max_iterations = max_iterations.max(1);
        self
    }

    /// Largest number of Newton refinement steps after the doubling (0 turns
    /// refinement off).
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::Dare; use nalgebra::DMatrix;
    /// let unrefined = Dare::default().with_refinement_steps(0);
    /// assert_eq!(unrefined.refinement_steps(), 0);
    /// let one = DMatrix::from_element(1, 1, 1.0);
    /// assert_eq!(unrefined.solve(&one, &one, &one, &one)?.refinements(), 0);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_refinement_steps(mut self, steps: usize) -> Self {
        self.refinement_steps = steps;
        self
    }

    /// The convergence tolerance of the doubling iteration.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The largest number of doubling steps.
    pub fn max_iterations(&self) -> usize {
        self.max_iterations
    }

    /// The largest number of Newton refinement steps.
    pub fn refinement_steps(&self) -> usize {
        self.refinement_steps
    }

    /// Solves the DARE without cross term (`S = 0`).
    ///
    /// # Errors
    ///
    /// As [`Dare::solve_cross`].
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::control::Dare;
    /// use nalgebra::DMatrix;
    ///
    /// let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0]);
    /// let b = DMatrix::from_row_slice(2, 1, &[0.005, 0.1]);
    /// let sol = Dare::default().solve(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1))?;
    /// assert!(sol.closed_loop_poles().iter().all(|p| p.norm() < 1.0));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn solve(
        &self,
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
    ) -> Result<RiccatiSolution> {
        let s = DMatrix::zeros(a.nrows(), b.ncols());
        self.solve_cross(a, b, q, r, &s)
    }

    /// Solves the DARE with cross term `S`; returns the stabilizing solution
    /// with its gain, closed-loop poles and residual.
    ///
    /// # Errors
    ///
    /// * [`Error::Shape`] when `A` is not square, `B` has no column or a wrong
    ///   number of rows, or `Q`, `R`, `S` do not match;
    /// * [`Error::NonFinite`] on NaN or infinity;
    /// * [`Error::NotSymmetric`] when `Q` or `R` is not symmetric;
    /// * [`Error::Singular`] (`"R + B'XB"`) when `R + B'XB` is singular;
    /// * [`Error::NoStabilizingSolution`] when `(A, B)` is not stabilizable,
    ///   the symplectic pencil has eigenvalues on the unit circle, or a weight
    ///   (`Q`, `R`, or the joint `[Q S; S' R]`) is indefinite and no
    ///   stabilizing solution is found; the last makes a cross-term problem
    ///   and its form without cross term (`Q - S R^-1 S'`, `A - B R^-1 S'`)
    ///   fail alike;
    /// * [`Error::NoConvergence`] when the doubling does not converge (with
    ///   weights that are not indefinite);
    /// * [`Error::InvalidArgument`] (`"tolerance"`) for a tolerance that is
    ///   not positive, finite and below one.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::control::Dare;
    /// use nalgebra::DMatrix;
    ///
    /// let a = DMatrix::from_row_slice(2, 2, &[0.9, 0.2, 0.0, 1.1]);
    /// let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    /// let q = DMatrix::identity(2, 2);
    /// let r = DMatrix::from_element(1, 1, 0.5);
    /// let s = DMatrix::from_row_slice(2, 1, &[0.1, 0.05]);
    /// let sol = Dare::default().solve_cross(&a, &b, &q, &r, &s)?;
    /// assert!(sol.residual() < 1e-14);
    /// assert_eq!(sol.gain().shape(), (1, 2));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn solve_cross(
        &self,
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
        s: &DMatrix<f64>,
    ) -> Result<RiccatiSolution> {
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(Error::InvalidArgument {
                name: "tolerance",
                reason: format!(
                    "must be positive, finite and below one, got {}",
                    self.tolerance
                ),
            });
        }
        let data = Data::checked(a, b, q, r, s)?;
        let mut last_err = None;
        for alpha in data.shifts()? {
            match self.solve_shifted(&data, alpha) {
                Ok(sol) => return Ok(sol),
                Err(err) => last_err = Some(err),
            }
        }
        // Doubling from `H0 = Q` ends at a solution that is not stabilizing
        // when `Q` leaves an unstable mode unweighted (with `Q = 0` the
        // iterates stay at `H = 0`), or breaks down. Newton's method from a
        // stabilizing start converges to the stabilizing solution whatever
        // `Q` weights; the start is the solution for `Q + eps I`, whose
        // unstable modes are all weighted.
        if let Some(sol) = self.solve_from_regularized(&data) {
            return Ok(sol);
        }
        Err(data.explain_failure(last_err))
    }

    /// Newton's method on the original equation from the stabilizing
    /// solution of the problem with `Q + eps I`; `None` when either fails.
    fn solve_from_regularized(&self, data: &Data<'_>) -> Option<RiccatiSolution> {
        let n = data.a.nrows();
        let eps = REGULARIZATION * data.scale();
        let q_reg = data.q + DMatrix::identity(n, n) * eps;
        let regularized = Data { q: &q_reg, ..*data };
        let start = regularized
            .shifts()
            .ok()?
            .into_iter()
            .find_map(|alpha| self.solve_shifted(&regularized, alpha).ok())?;
        let newton = Self {
            refinement_steps: NEWTON_STEPS,
            ..*self
        };
        let (x, residual, steps) = newton.refine(data, start.x).ok()?;
        // Quadratic convergence takes a handful of steps; creeping to the
        // step limit means a closed-loop pole tends to the unit circle.
        if steps >= NEWTON_STEPS || residual > NEWTON_RESIDUAL {
            return None;
        }
        data.finish(x, residual, start.iterations, steps).ok()
    }

    /// Doubling on the problem shifted by `X0 = alpha I`, then refinement.
    fn solve_shifted(&self, data: &Data<'_>, alpha: f64) -> Result<RiccatiSolution> {
        let (a, b, n) = (data.a, data.b, data.a.nrows());
        let x0 = DMatrix::identity(n, n) * alpha;
        // without a shift the products with `X0 = 0` are exact zeros
        let (r_t, q_t, s_t) = if alpha == 0.0 {
            (sym(data.r), sym(data.q), data.s.clone())
        } else {
            (
                sym(&(data.r + b.transpose() * &x0 * b)),
                sym(&(data.q + a.transpose() * &x0 * a - &x0)),
                data.s + a.transpose() * &x0 * b,
            )
        };
        let rinv_bt = solve("R + B'XB", &r_t, &b.transpose())?;
        // without a cross term `A - B R^-1 S'` is `A` and `Q - S R^-1 S'` is `Q`
        let (a_s, q_s) = if s_t.iter().all(|&v| v == 0.0) {
            (a.clone(), q_t)
        } else {
            let rinv_st = solve("R + B'XB", &r_t, &s_t.transpose())?;
            (a - b * &rinv_st, sym(&(q_t - &s_t * &rinv_st)))
        };
        let g = sym(&(b * rinv_bt));
        let dbl = doubling(&a_s, &g, &q_s, self.tolerance, self.max_iterations)?;
        let x = if alpha == 0.0 {
            dbl.x
        } else {
            sym(&(x0 + dbl.x))
        };
        let (x, residual, refinements) = self.refine(data, x)?;
        data.finish(x, residual, dbl.iterations, refinements)
    }

    /// Newton (Hewer) steps on the original equation, kept while the
    /// residual falls; returns `X`, its relative residual and the steps kept.
    fn refine(&self, data: &Data<'_>, mut x: DMatrix<f64>) -> Result<(DMatrix<f64>, f64, usize)> {
        let mut current = data.residual(&x)?;
        let mut steps = 0;
        while steps < self.refinement_steps && current.relative > 4.0 * f64::EPSILON {
            let k = data.gain(&x)?;
            let ac = data.a - data.b * &k;
            let Some(n) = stein(&ac, &current.matrix, 64) else {
                break;
            };
            let candidate = sym(&(&x + n));
            let Ok(next) = data.residual(&candidate) else {
                break;
            };
            if next.relative >= current.relative {
                break;
            }
            x = candidate;
            current = next;
            steps += 1;
        }
        Ok((x, current.relative, steps))
    }
}

/// Solves the [DARE](Dare) without cross term (`S = 0`) with the default
/// settings: the stabilizing `X`, its gain, closed-loop poles and residual.
///
/// # Errors
///
/// As [`Dare::solve_cross`].
///
/// # Examples
///
/// ```
/// use lumped_model::control::dare;
/// use nalgebra::DMatrix;
///
/// // DAREX example 1 (van Dooren 1981): X = (1 + sqrt 5)/2 * Q
/// let a = DMatrix::from_row_slice(2, 2, &[4.0, 3.0, -4.5, -3.5]);
/// let b = DMatrix::from_row_slice(2, 1, &[1.0, -1.0]);
/// let q = DMatrix::from_row_slice(2, 2, &[9.0, 6.0, 6.0, 4.0]);
/// let r = DMatrix::from_element(1, 1, 1.0);
/// let sol = dare(&a, &b, &q, &r)?;
/// let expected = &q * ((1.0 + 5f64.sqrt()) / 2.0);
/// assert!((sol.x() - expected).amax() < 1e-12);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn dare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<RiccatiSolution> {
    Dare::default().solve(a, b, q, r)
}

/// Solves the [DARE](Dare) with cross term `S` with the default settings.
///
/// # Errors
///
/// As [`Dare::solve_cross`].
///
/// # Examples
///
/// ```
/// use lumped_model::control::dare_cross;
/// use nalgebra::DMatrix;
///
/// // scalar: x = a^2 x - (a x b + s)^2 / (r + b^2 x) + q
/// let m = |v: f64| DMatrix::from_element(1, 1, v);
/// let x = dare_cross(&m(1.0), &m(1.0), &m(1.0), &m(1.0), &m(0.5))?.x()[(0, 0)];
/// let res = x - (x - (x + 0.5).powi(2) / (1.0 + x) + 1.0);
/// assert!(res.abs() < 1e-14);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn dare_cross(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: &DMatrix<f64>,
) -> Result<RiccatiSolution> {
    Dare::default().solve_cross(a, b, q, r, s)
}

/// Relative size of the identity added to `Q` for a stabilizing start.
const REGULARIZATION: f64 = 1e-6;

/// Newton steps allowed from the regularized start (quadratic convergence
/// needs a handful; a mode near the unit circle converges linearly).
const NEWTON_STEPS: usize = 30;

/// Largest relative residual accepted from the regularized start.
const NEWTON_RESIDUAL: f64 = 1e-12;

/// The checked data of one DARE.
#[derive(Clone, Copy)]
struct Data<'a> {
    a: &'a DMatrix<f64>,
    b: &'a DMatrix<f64>,
    q: &'a DMatrix<f64>,
    r: &'a DMatrix<f64>,
    s: &'a DMatrix<f64>,
}

/// The residual matrix `F(X)` and its relative size.
struct Residual {
    matrix: DMatrix<f64>,
    relative: f64,
}

impl<'a> Data<'a> {
    fn checked(
        a: &'a DMatrix<f64>,
        b: &'a DMatrix<f64>,
        q: &'a DMatrix<f64>,
        r: &'a DMatrix<f64>,
        s: &'a DMatrix<f64>,
    ) -> Result<Self> {
        let (n, m) = check::lq_problem(a, b, q, r)?;
        check::shape("S", s, n, m)?;
        check::finite("S", s)?;
        Ok(Self { a, b, q, r, s })
    }

    /// Shifts `alpha` of `X0 = alpha I` to try, in order: none when `R` is
    /// safely positive definite, else a scale of `Q` (or of `R / B'B`) and two
    /// larger ones in case the first makes the doubling break down.
    fn shifts(&self) -> Result<Vec<f64>> {
        let r = sym(self.r);
        let eig = SymmetricEigen::try_new(r, f64::EPSILON, 1000)
            .ok_or(Error::NoConvergence {
                algorithm: "symmetric eigenvalues of R",
                iterations: 1000,
                residual: f64::NAN,
            })?
            .eigenvalues;
        let big = eig.amax();
        let small = eig.min();
        if small > 1e-10 * big {
            return Ok(vec![0.0]);
        }
        let qn = self.q.norm();
        let bn = self.b.norm_squared();
        if bn == 0.0 {
            return Err(Error::Singular { what: "R + B'XB" });
        }
        let alpha = if qn > 0.0 {
            qn
        } else if big > 0.0 {
            big / bn
        } else {
            1.0
        };
        Ok(vec![alpha, 10.0 * alpha, 100.0 * alpha])
    }

    /// The weight with a negative eigenvalue (beyond rounding): `"Q"` or
    /// `"R"`, else the joint weight `[Q S; S' R]` of the cost. The joint
    /// weight is congruent to `diag(Q - S R^-1 S', R)` when `R` is invertible,
    /// so the cross-term problem and its equivalent without cross term
    /// (`Q - S R^-1 S'`, `A - B R^-1 S'`) are recognized alike.
    fn indefinite_weight(&self) -> Option<&'static str> {
        let indefinite = |m: &DMatrix<f64>| {
            SymmetricEigen::try_new(sym(m), f64::EPSILON, 1000).is_some_and(|e| {
                let floor = 1e3 * f64::EPSILON * e.eigenvalues.amax();
                e.eigenvalues.min() < -floor
            })
        };
        if let Some(what) = [("Q", self.q), ("R", self.r)]
            .into_iter()
            .find_map(|(what, m)| indefinite(m).then_some(what))
        {
            return Some(what);
        }
        let (n, m) = (self.q.nrows(), self.r.nrows());
        if self.s.iter().all(|v| *v == 0.0) {
            return None;
        }
        let mut joint = DMatrix::zeros(n + m, n + m);
        joint.view_mut((0, 0), (n, n)).copy_from(self.q);
        joint.view_mut((0, n), (n, m)).copy_from(self.s);
        joint
            .view_mut((n, 0), (m, n))
            .copy_from(&self.s.transpose());
        joint.view_mut((n, n), (m, m)).copy_from(self.r);
        indefinite(&joint).then_some("the cost weight [Q S; S' R]")
    }

    /// A scale of `X`: `|Q| + |R| / |B|^2` (Frobenius norms), 1 when both vanish.
    fn scale(&self) -> f64 {
        let bn = self.b.norm_squared();
        let scale = self.q.norm() + if bn > 0.0 { self.r.norm() / bn } else { 0.0 };
        if scale > 0.0 && scale.is_finite() {
            scale
        } else {
            1.0
        }
    }

    /// `K = (R + B'XB)^-1 (B'XA + S')`.
    fn gain(&self, x: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        let (a, b) = (self.a, self.b);
        let m = sym(&(self.r + b.transpose() * x * b));
        solve(
            "R + B'XB",
            &m,
            &(b.transpose() * x * a + self.s.transpose()),
        )
    }

    fn residual(&self, x: &DMatrix<f64>) -> Result<Residual> {
        let (a, b) = (self.a, self.b);
        let axa = a.transpose() * x * a;
        let l = a.transpose() * x * b + self.s;
        let m = sym(&(self.r + b.transpose() * x * b));
        let mid = sym(&(&l * solve("R + B'XB", &m, &l.transpose())?));
        let matrix = sym(&(&axa - x - &mid + self.q));
        // norms that do not overflow for entries beyond 1e154 (X may be huge)
        let scale = frobenius(&axa) + frobenius(x) + frobenius(&mid) + frobenius(self.q);
        let relative = if scale > 0.0 {
            frobenius(&matrix) / scale
        } else {
            0.0
        };
        Ok(Residual { matrix, relative })
    }

    /// Gain, poles and residual of a refined `X`; fails unless the loop is
    /// stable. `X` proves it by itself when `X - Ac' X Ac` is safely
    /// positive definite (see `lyapunov_certificate.rs`), and the poles are
    /// then computed only on request; otherwise they are computed here and
    /// their largest modulus decides.
    fn finish(
        &self,
        x: DMatrix<f64>,
        residual: f64,
        iterations: usize,
        refinements: usize,
    ) -> Result<RiccatiSolution> {
        let gain = self.gain(&x)?;
        let closed = self.a - self.b * &gain;
        // `X` itself is a Lyapunov matrix of the closed loop when the
        // weight is definite; the eigenvalues decide otherwise
        let poles = if proves_stable(&closed, &x, STABILITY_MARGIN) {
            Poles::on_request(closed, Order::DecreasingModulus)
        } else {
            let poles = eigenvalues(&closed, Order::DecreasingModulus)?;
            let radius = spectral_radius(&poles);
            if radius.is_nan() || radius >= 1.0 - STABILITY_MARGIN {
                return Err(Error::NoStabilizingSolution {
                    reason: format!("closed-loop spectral radius {radius} is not below one"),
                });
            }
            Poles::known(poles)
        };
        Ok(RiccatiSolution {
            x,
            gain,
            poles,
            residual,
            iterations,
            refinements,
        })
    }

    /// The most telling error once every shift failed: an unstabilizable mode
    /// if there is one, else the solver's own error.
    fn explain_failure(&self, last: Option<Error>) -> Error {
        if let Ok(st) = staircase(self.a, self.b)
            && let Ok(modes) = st.uncontrollable_poles()
            && let Some(z) = modes.iter().find(|z| z.norm() >= 1.0 - STABILITY_MARGIN)
        {
            return Error::NoStabilizingSolution {
                reason: format!(
                    "(A, B) is not stabilizable: the uncontrollable mode at z = {} has |z| = {} >= 1",
                    fmt_complex(*z),
                    z.norm()
                ),
            };
        }
        if let Some(which) = self.indefinite_weight() {
            let why = last.map_or_else(|| "no shift left to try".to_owned(), |e| e.to_string());
            return Error::NoStabilizingSolution {
                reason: format!(
                    "{which} is indefinite and the solver found no stabilizing solution ({why}); \
                     with indefinite weights the equation need not have a real stabilizing solution"
                ),
            };
        }
        match last {
            Some(Error::NoStabilizingSolution { reason }) => Error::NoStabilizingSolution {
                reason: format!(
                    "{reason}; the symplectic pencil has eigenvalues on (or numerically near) the unit circle, e.g. a mode on the unit circle that Q does not see"
                ),
            },
            Some(err) => err,
            None => Error::NoStabilizingSolution {
                reason: "no shift left to try".to_owned(),
            },
        }
    }
}
