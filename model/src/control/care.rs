//! The continuous algebraic Riccati equation (CARE).
//!
//! The equation and its stabilizing solution are stated on [`care`].
//!
//! Method: the Cayley transform `s -> (gamma + s) / (gamma - s)` maps the
//! left half-plane onto the unit disc and the CARE onto a DARE with the
//! same stabilizing solution. With `E = (gamma I - A)^-1`:
//!
//! ```text
//! Ad = 2 gamma E - I          Bd = sqrt(2 gamma) E B
//! Qd = 2 gamma E'QE           Sd = sqrt(2 gamma) E'QEB      Rd = R + B'E'QEB
//! ```
//!
//! That DARE is solved by the structure-preserving doubling of
//! [`Dare`](super::Dare) (E. K.-W. Chu, H.-Y. Fan, W.-W. Lin, "A
//! structure-preserving doubling algorithm for continuous-time algebraic
//! Riccati equations", Linear Algebra Appl. 396, 2005, use the same map), then
//! Newton-Kleinman steps on the continuous equation (each a Lyapunov
//! equation in the closed loop, solved by Bartels-Stewart) refine `X` while
//! the residual falls (D. L. Kleinman, "On an iterative technique for Riccati
//! equation computations", IEEE TAC 13, 1968). `gamma` starts at the root
//! mean square size of the entries of `A` scaled to its order (balanced
//! against `sqrt(||B R^-1 B'|| ||Q||)` for a nearly zero `A`); other values
//! are tried when `gamma I - A` is ill-conditioned or the doubling fails.
//! When the doubling breaks down for every `gamma`, the matrix sign function
//! of the Hamiltonian gives `X` instead (see `sign.rs`), refined the same way.
//! The tests replay the CAREX collection (Benner, Laub, Mehrmann, TU Chemnitz
//! SPC 95_22, 1995) as SciPy's test-suite states it.

use nalgebra::{Cholesky, DMatrix};

use super::controllability::staircase;
use super::fmt_complex;
use super::riccati::Dare;
use super::sda::doubling;
use super::sign::sign_function_solution;
use super::solution::{Poles, RiccatiSolution};
use crate::linalg::lyapunov::{Kind, Lyapunov};
use crate::linalg::{Order, eigenvalues, solve, sym};
use crate::{Error, Result, check};

/// Closed-loop poles with a real part above `-STABILITY_MARGIN * ||A - BK||`
/// count as on the imaginary axis (as the DARE's margin: a pole closer than
/// that is not resolved by the solution, see CAREX 14 in the tests).
const STABILITY_MARGIN: f64 = 1e3 * f64::EPSILON;

/// Largest number of Newton-Kleinman refinement steps.
const REFINEMENT_STEPS: usize = 4;

/// Largest relative residual of a solution returned: `sqrt(eps) = 2^-26`.
/// The CAREX collection ends below `1e-10` (at most `3.1e-11`, CAREX 7); a
/// residual above this after refinement means `X` is not determined in
/// double precision (a random `100 x 3` pair: `||X|| = 6e13`, residual
/// `3.6e-2`, SciPy's `1.3e-3`, neither closed loop stable).
const RESIDUAL_LIMIT: f64 = 1.490_116_119_384_765_6e-8;

/// The [`Error::NoConvergence`] algorithm of a residual above [`RESIDUAL_LIMIT`].
const REFINEMENT: &str =
    "Newton-Kleinman refinement of the CARE to relative residual 1.49e-8 (sqrt eps)";

/// The stabilizing solution of the continuous algebraic Riccati equation
/// (SciPy's `solve_continuous_are`, MATLAB's `icare`), with gain
/// `K = R^-1 B'X`, closed-loop poles and residual:
///
/// ```text
/// A'X + XA - X B R^-1 B' X + Q = 0
/// ```
///
/// `A` is `n x n`, `B` `n x m`, `Q` symmetric (it may be indefinite), `R`
/// symmetric positive definite. The *stabilizing* solution makes every
/// eigenvalue of `A - B K` lie in the open left half-plane; it exists when
/// `(A, B)` is stabilizable and the Hamiltonian
/// `[[A, -B R^-1 B'], [-Q, -A']]` has no eigenvalue on the imaginary axis
/// (for `Q = C'C`: no mode on the axis that `C` does not see). Method: a
/// Cayley transform to a DARE solved by doubling, then Newton-Kleinman
/// refinement (the matrix sign function when the doubling breaks down);
/// the tests replay the CAREX collection.
///
/// # Errors
///
/// * [`Error::Shape`] when `A` is not square, `B` has no column or a wrong
///   number of rows, or `Q`, `R` do not match;
/// * [`Error::NonFinite`]; [`Error::NotSymmetric`] for `Q` or `R`;
/// * [`Error::NotPositiveDefinite`] (`"R"`) unless `R` is positive definite;
/// * [`Error::NoStabilizingSolution`] when `(A, B)` is not stabilizable (the
///   uncontrollable mode is named) or the Hamiltonian has eigenvalues on the
///   imaginary axis (a mode on the axis that `Q` does not see);
/// * [`Error::NoConvergence`] when the doubling does not converge, or when
///   no attempt (every Cayley parameter, then the matrix sign function)
///   brings the relative residual (see [`RiccatiSolution::residual`]) down to
///   `sqrt(eps) = 1.49e-8` after its Newton-Kleinman steps: the algorithm
///   names that threshold and `residual` is the smallest one reached (`X`
///   is then not determined in double precision, as for a random `100 x 3`
///   pair with `||X||` near `1e14`).
///
/// # Examples
///
/// ```
/// use lumped_model::{Error, control::care};
/// use nalgebra::DMatrix;
///
/// // double integrator, Q = I, R = 1: X = [[sqrt 3, 1], [1, sqrt 3]]
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
/// let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
/// let sol = care(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1))?;
/// let s3 = 3f64.sqrt();
/// let want = DMatrix::from_row_slice(2, 2, &[s3, 1.0, 1.0, s3]);
/// assert!((sol.x() - want).amax() < 1e-14);
///
/// // an unstable mode the input cannot reach
/// let b = DMatrix::from_row_slice(2, 1, &[1.0, 0.0]);
/// let a = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, 2.0]);
/// let err = care(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).unwrap_err();
/// assert!(matches!(err, Error::NoStabilizingSolution { .. }));
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<RiccatiSolution> {
    let data = Data::checked(a, b, q, r)?;
    let mut last = None;
    // the smallest residual above the limit, should no attempt reach it
    let mut inaccurate: Option<f64> = None;
    let mut keep = |sol: RiccatiSolution| -> Option<RiccatiSolution> {
        if sol.residual <= RESIDUAL_LIMIT {
            return Some(sol);
        }
        inaccurate = Some(inaccurate.map_or(sol.residual, |r| r.min(sol.residual)));
        None
    };
    for gamma in data.gammas() {
        match data.solve(gamma) {
            Ok(sol) => {
                if let Some(sol) = keep(sol) {
                    return Ok(sol);
                }
            }
            Err(err @ Error::NoStabilizingSolution { .. })
            | Err(err @ Error::NoConvergence { .. })
            | Err(err @ Error::Singular { .. }) => {
                last = Some(err);
            }
            Err(err) => return Err(err),
        }
    }
    // the doubling broke down for every gamma (a huge, ill-conditioned X, as
    // CAREX 17), or left a large residual: the matrix sign function of the
    // Hamiltonian, refined
    if let Some(x) = sign_function_solution(data.a, &data.g, &data.q)
        && let Ok((x, refinements)) = data.refine(x)
        && let Ok(sol) = data.finish(x, 0, refinements)
        && let Some(sol) = keep(sol)
    {
        return Ok(sol);
    }
    if let Some(residual) = inaccurate {
        return Err(Error::NoConvergence {
            algorithm: REFINEMENT,
            iterations: REFINEMENT_STEPS,
            residual,
        });
    }
    Err(data.explain_failure(last))
}

/// Solves the DARE of the Cayley transform by doubling after eliminating
/// the cross term (`A = Ad - Bd Rd^-1 Sd'`, `G = Bd Rd^-1 Bd'`,
/// `H = Qd - Sd Rd^-1 Sd'`), when `Rd` is safely positive definite; `None`
/// otherwise or on a breakdown. The closed loop is checked on the continuous
/// equation afterwards.
fn doubling_without_cross_term(
    ad: &DMatrix<f64>,
    bd: &DMatrix<f64>,
    qd: &DMatrix<f64>,
    rd: &DMatrix<f64>,
    sd: &DMatrix<f64>,
) -> Option<(DMatrix<f64>, usize)> {
    let chol = Cholesky::new(rd.clone())?;
    let m = rd.nrows();
    let pivots = chol.l_dirty().diagonal();
    if pivots.iter().any(|d| d * d <= 1e-10 * rd.amax() * m as f64) {
        return None;
    }
    let r_sdt = chol.solve(&sd.transpose());
    let a = ad - bd * &r_sdt;
    let g = sym(&(bd * chol.solve(&bd.transpose())));
    let h = sym(&(qd - sd * &r_sdt));
    let defaults = Dare::default();
    doubling(&a, &g, &h, defaults.tolerance(), defaults.max_iterations())
        .ok()
        .map(|d| (d.x, d.iterations))
}

/// The checked data of one CARE, with `G = B R^-1 B'`.
struct Data<'a> {
    a: &'a DMatrix<f64>,
    b: &'a DMatrix<f64>,
    q: DMatrix<f64>,
    r: &'a DMatrix<f64>,
    chol_r: Cholesky<f64, nalgebra::Dyn>,
    g: DMatrix<f64>,
}

impl<'a> Data<'a> {
    fn checked(
        a: &'a DMatrix<f64>,
        b: &'a DMatrix<f64>,
        q: &'a DMatrix<f64>,
        r: &'a DMatrix<f64>,
    ) -> Result<Self> {
        let (_, m) = check::lq_problem(a, b, q, r)?;
        let chol_r = Cholesky::new(sym(r)).ok_or(Error::NotPositiveDefinite { what: "R" })?;
        let diag = chol_r.l_dirty().diagonal();
        if diag
            .iter()
            .any(|d| d * d <= m as f64 * f64::EPSILON * r.amax())
        {
            return Err(Error::NotPositiveDefinite { what: "R" });
        }
        let g = sym(&(b * chol_r.solve(&b.transpose())));
        Ok(Self {
            a,
            b,
            q: sym(q),
            r,
            chol_r,
            g,
        })
    }

    /// Cayley parameters to try, the preferred one first.
    fn gammas(&self) -> Vec<f64> {
        let n = self.a.nrows().max(1) as f64;
        let size = self.a.norm() / n.sqrt();
        let coupling = (self.g.norm() * self.q.norm()).sqrt().sqrt();
        let base = if size > 0.0 {
            size.max(1e-3 * coupling)
        } else {
            coupling
        };
        let base = if base > 0.0 && base.is_finite() {
            base
        } else {
            1.0
        };
        [1.0, 3.7, 0.27, 13.3, 0.061]
            .iter()
            .map(|f| f * base)
            .collect()
    }

    /// One attempt with the Cayley parameter `gamma`.
    fn solve(&self, gamma: f64) -> Result<RiccatiSolution> {
        let n = self.a.nrows();
        let (a, b) = (self.a, self.b);
        let shifted = DMatrix::<f64>::identity(n, n) * gamma - a;
        let mut rhs = DMatrix::zeros(n, n + b.ncols());
        rhs.columns_mut(0, n).fill_with_identity();
        rhs.columns_mut(n, b.ncols()).copy_from(b);
        let sol = solve("gamma I - A", &shifted, &rhs)?;
        let e = sol.columns(0, n).clone_owned();
        let eb = sol.columns(n, b.ncols()).clone_owned();
        let root = (2.0 * gamma).sqrt();
        let qe = &self.q * &e;
        let qeb = &self.q * &eb;
        let ad = &e * (2.0 * gamma) - DMatrix::<f64>::identity(n, n);
        let bd = &eb * root;
        let qd = sym(&(e.transpose() * &qe * (2.0 * gamma)));
        let sd = e.transpose() * &qeb * root;
        let rd = sym(&(self.r + eb.transpose() * &qeb));
        let (x, iterations) = match doubling_without_cross_term(&ad, &bd, &qd, &rd, &sd) {
            Some(found) => found,
            // R_d not safely definite (an indefinite Q), or a breakdown: the
            // DARE solver shifts the equation and checks its closed loop
            None => {
                let sol = Dare::default().solve_cross(&ad, &bd, &qd, &rd, &sd)?;
                (sol.x, sol.iterations)
            }
        };
        let (x, refinements) = self.refine(sym(&x))?;
        self.finish(x, iterations, refinements)
    }

    /// `F(X) = A'X + XA - XGX + Q` and its relative size.
    fn residual(&self, x: &DMatrix<f64>) -> (DMatrix<f64>, f64) {
        let xa = x * self.a;
        let xgx = x * &self.g * x;
        let f = sym(&(xa.transpose() + &xa - &xgx + &self.q));
        let scale = 2.0 * xa.norm() + xgx.norm() + self.q.norm();
        let relative = if scale > 0.0 { f.norm() / scale } else { 0.0 };
        (f, relative)
    }

    /// Newton-Kleinman steps `(A - GX)' N + N (A - GX) + F(X) = 0`, `X += N`,
    /// kept while the residual falls.
    fn refine(&self, mut x: DMatrix<f64>) -> Result<(DMatrix<f64>, usize)> {
        let (mut f, mut relative) = self.residual(&x);
        let mut kept = 0;
        for _ in 0..REFINEMENT_STEPS {
            if relative <= f64::EPSILON {
                break;
            }
            let closed = self.a - &self.g * &x;
            let Ok(lyapunov) = Lyapunov::new(Kind::Continuous, &closed.transpose()) else {
                break;
            };
            let Ok(step) = lyapunov.solve(&f) else { break };
            let candidate = sym(&(&x + step));
            let (f_next, relative_next) = self.residual(&candidate);
            if relative_next.is_nan() || relative_next >= relative {
                break;
            }
            (x, f, relative) = (candidate, f_next, relative_next);
            kept += 1;
        }
        Ok((x, kept))
    }

    /// Gain, poles and residual; fails unless the closed loop is stable.
    fn finish(
        &self,
        x: DMatrix<f64>,
        iterations: usize,
        refinements: usize,
    ) -> Result<RiccatiSolution> {
        let gain = self.chol_r.solve(&(self.b.transpose() * &x));
        let closed = self.a - self.b * &gain;
        let poles = eigenvalues(&closed, Order::AscendingReal)?;
        let abscissa = poles.last().map_or(f64::NEG_INFINITY, |p| p.re);
        let margin = STABILITY_MARGIN * closed.amax();
        if abscissa.is_nan() || abscissa >= -margin {
            return Err(Error::NoStabilizingSolution {
                reason: format!(
                    "closed-loop spectral abscissa {abscissa:e} is not below -{margin:e} (1000 eps ||A - BK||)"
                ),
            });
        }
        let residual = self.residual(&x).1;
        Ok(RiccatiSolution {
            x,
            gain,
            poles: Poles::known(poles),
            residual,
            iterations,
            refinements,
        })
    }

    /// The most telling error once every Cayley parameter failed.
    fn explain_failure(&self, last: Option<Error>) -> Error {
        if let Ok(st) = staircase(self.a, self.b)
            && let Ok(modes) = st.uncontrollable_poles()
            && let Some(s) = modes
                .iter()
                .find(|s| s.re >= -STABILITY_MARGIN * self.a.amax().max(1.0))
        {
            return Error::NoStabilizingSolution {
                reason: format!(
                    "(A, B) is not stabilizable: the uncontrollable mode at s = {} has Re s = {} >= 0",
                    fmt_complex(*s),
                    s.re
                ),
            };
        }
        match last {
            Some(Error::NoStabilizingSolution { reason }) => Error::NoStabilizingSolution {
                reason: format!(
                    "{reason}; the Hamiltonian has eigenvalues on (or numerically near) the imaginary axis, e.g. a mode on the axis that Q does not see (not detectable)"
                ),
            },
            Some(err) => err,
            None => Error::NoStabilizingSolution {
                reason: "no Cayley parameter left to try".to_owned(),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{REFINEMENT, RESIDUAL_LIMIT};

    #[test]
    fn the_residual_limit_is_sqrt_eps_as_the_message_says() {
        assert_eq!(RESIDUAL_LIMIT.to_bits(), f64::EPSILON.sqrt().to_bits());
        assert!(REFINEMENT.contains(&format!("{RESIDUAL_LIMIT:.2e}")));
    }
}
