//! The H-infinity norm by the level-set method of Boyd-Balakrishnan and
//! Bruinsma-Steinbuch.
//!
//! For a stable continuous system and a level `gamma > sigma_max(D)`,
//! `gamma` is a singular value of `G(j w)` exactly when `j w` is an
//! eigenvalue of the Hamiltonian matrix (with `R = gamma^2 I - D'D`)
//!
//! ```text
//! H(gamma) = [ A + B R^-1 D'C            B R^-1 B'              ]
//!            [ -C'(I + D R^-1 D')C       -(A + B R^-1 D'C)'     ]
//! ```
//!
//! The iteration keeps a lower bound `gamma_lb`, a gain actually reached at a
//! known frequency (from `0`, `infinity` and the natural frequency and
//! imaginary part of every pole, so that a lightly damped mode is hit at the
//! start); at `gamma = (1 + 2 tol) gamma_lb` it takes the imaginary
//! eigenvalues `j w_1 < ... < j w_k` of `H`, evaluates `sigma_max(G)` at the
//! midpoints `(w_i + w_{i+1}) / 2` (and of the outer intervals towards `0`
//! and infinity) and raises `gamma_lb` to the best; with no
//! imaginary eigenvalue left, `gamma` is an upper bound and the norm is known
//! to `2 tol`. The convergence is quadratic (Boyd and Balakrishnan). Gains
//! are evaluated by the Hessenberg frequency response, so the returned peak
//! is a gain the system reaches, accurate to rounding.
//!
//! A discrete system is mapped to a continuous one with the same
//! H-infinity norm by the bilinear map `z = (1 + s) / (1 - s)`; the level
//! set is found there and every gain is evaluated on the original system at
//! `z = exp(j theta)`, `theta = 2 atan(w)`.
//!
//! References: S. Boyd, V. Balakrishnan, "A regularity result for the
//! singular values of a transfer matrix and a quadratically convergent
//! algorithm for computing its L-infinity norm", Systems & Control Letters
//! 15, 1990; N. A. Bruinsma, M. Steinbuch, "A fast algorithm to compute the
//! H-infinity norm of a transfer function matrix", Systems & Control Letters
//! 14, 1990.

use nalgebra::{Complex, DMatrix};

use super::frequency_response::z_minus_one;
use crate::linalg::hessenberg_transfer::{HessenbergForm, Workspace};
use crate::linalg::{Order, balance, eigenvalues, solve};
use crate::{Error, Result, StateSpace};

/// Relative accuracy of the norm: the iteration stops when no gain above
/// `(1 + 2 TOLERANCE) gamma_lb` exists.
const TOLERANCE: f64 = 1e-12;

/// An eigenvalue of the Hamiltonian counts as imaginary when its real part
/// is below this fraction of its modulus, or below `1000 eps ||H||`. A false
/// positive only costs one more gain evaluation; a missed crossing could
/// stall the iteration.
const IMAGINARY: f64 = 1e-7;

/// Iteration cap; the convergence is quadratic, so a handful suffice.
const MAX_ITERATIONS: usize = 60;

impl StateSpace {
    /// The H-infinity norm `sup_w sigma_max(G(j w))` (continuous) or
    /// `sup_theta sigma_max(G(exp(j theta)))` (discrete) of a stable system,
    /// with the frequency (rad/s) where the peak is reached: `(peak, omega)`.
    ///
    /// Computed by the level-set method (see the module source: Hamiltonian
    /// eigenvalues on the imaginary axis, Bruinsma-Steinbuch iteration) to
    /// a relative accuracy of `2e-12`, not on a grid: a mode with damping
    /// ratio `1e-4` is found exactly. The frequency is `f64::INFINITY` when
    /// the supremum is the high-frequency gain `sigma_max(D)` of a continuous
    /// system, and lies in `[0, pi / ts]` for a discrete one.
    ///
    /// # Errors
    ///
    /// [`Error::Unstable`] naming a pole on or beyond the stability boundary
    /// (the norm is infinite; the margin is relative to each pole's modulus,
    /// as for [`StateSpace::h2_norm`]), [`Error::NoConvergence`] when the iteration or
    /// an eigenvalue computation fails, the errors of [`StateSpace::new`] for
    /// an invalid system.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::StateSpace;
    /// use nalgebra::DMatrix;
    ///
    /// // m x'' + c x' + k x = u with damping ratio 1e-4:
    /// // peak 1 / (2 zeta sqrt(1 - zeta^2) k) at w_n sqrt(1 - 2 zeta^2)
    /// let (m, k, zeta) = (1.0_f64, 1.0e4_f64, 1e-4_f64);
    /// let c = 2.0 * zeta * (k * m).sqrt();
    /// let sys = StateSpace::new(
    ///     DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -k / m, -c / m]),
    ///     DMatrix::from_row_slice(2, 1, &[0.0, 1.0 / m]),
    ///     DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
    ///     DMatrix::zeros(1, 1),
    /// )?;
    /// let (peak, omega) = sys.hinf_norm()?;
    /// let want = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt() * k);
    /// assert!((peak / want - 1.0).abs() < 1e-10);
    /// assert!((omega / (100.0 * (1.0 - 2.0 * zeta * zeta).sqrt()) - 1.0).abs() < 1e-6);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn hinf_norm(&self) -> Result<(f64, f64)> {
        self.checked()?;
        self.require_stable()?;
        let level_set = LevelSet::new(self)?;
        let (peak, w) = level_set.peak()?;
        let omega = match self.ts {
            // theta = 2 atan(w) in [0, pi], omega = theta / ts
            Some(ts) => 2.0 * w.atan() / ts,
            None => w,
        };
        Ok((peak, omega))
    }
}

/// The continuous system on which the level sets are found (the system
/// itself, or the bilinear image of a discrete one, balanced), and the
/// evaluation of gains on the original system.
struct LevelSet {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
    form: HessenbergForm,
    /// Sampling time of the original system.
    ts: Option<f64>,
    poles: Vec<Complex<f64>>,
}

impl LevelSet {
    fn new(sys: &StateSpace) -> Result<Self> {
        let (mut a, mut b, mut c, d) = match sys.ts {
            None => (sys.a.clone(), sys.b.clone(), sys.c.clone(), sys.d.clone()),
            Some(_) => bilinear(sys)?,
        };
        balance(&mut a, &mut b, &mut c);
        let poles = eigenvalues(&a, Order::AscendingReal)?;
        Ok(Self {
            a,
            b,
            c,
            d,
            form: sys.hessenberg_form(),
            ts: sys.ts,
            poles,
        })
    }

    /// `sigma_max(G)` at the frequency `w` of the level-set system.
    fn gain(&self, w: f64, work: &mut Workspace) -> Result<f64> {
        let s = match self.ts {
            // z - 1 at z = -1 and z = exp(j theta) (the form is of A - I)
            Some(_) if w.is_infinite() => Complex::new(-2.0, 0.0),
            Some(_) => z_minus_one(2.0 * w.atan()),
            None if w.is_infinite() => return Ok(sigma_max_real(&self.d)),
            None => Complex::new(0.0, w),
        };
        let g = self.form.transfer(s, work).ok_or(Error::NoConvergence {
            algorithm: "H-infinity norm (gain at a pole on the axis)",
            iterations: 0,
            residual: f64::NAN,
        })?;
        Ok(sigma_max(&g))
    }

    /// The Bruinsma-Steinbuch iteration: `(peak, w)`.
    fn peak(&self) -> Result<(f64, f64)> {
        let mut work = self.form.workspace();
        let mut best = (self.gain(0.0, &mut work)?, 0.0);
        let candidates = self
            .poles
            .iter()
            .flat_map(|p| [p.im.abs(), p.norm()])
            .chain([f64::INFINITY]);
        for w in candidates {
            let g = self.gain(w, &mut work)?;
            if g > best.0 {
                best = (g, w);
            }
        }
        if best.0 == 0.0 {
            return Ok(best); // G vanishes at 2n + 2 frequencies: G = 0
        }
        for iteration in 0..MAX_ITERATIONS {
            let gamma = (1.0 + 2.0 * TOLERANCE) * best.0;
            let crossings = self.crossings(gamma)?;
            if crossings.is_empty() {
                return Ok(best);
            }
            let mut improved = false;
            // midpoints of consecutive crossings, and of the outer intervals
            // [0, w_1] and [w_k, infinity] (the latter halfway in 2 atan(w)):
            // a crossing whose partner is lost near infinity (a flat peak at
            // the Nyquist frequency of a discrete system) still brackets the peak
            let first = crossings[0];
            let last = crossings[crossings.len() - 1];
            let midpoints: Vec<f64> = crossings
                .windows(2)
                .map(|w| 0.5 * (w[0] + w[1]))
                .chain([
                    0.5 * first,
                    (0.5 * (last.atan() + std::f64::consts::FRAC_PI_2)).tan(),
                ])
                .collect();
            for w in midpoints {
                let g = self.gain(w, &mut work)?;
                if g > best.0 {
                    improved |= g > best.0 * (1.0 + TOLERANCE);
                    best = (g, w);
                }
            }
            // imaginary eigenvalues but no gain higher by the tolerance:
            // gamma_lb is the peak to that tolerance (a near-double crossing
            // at the peak, located only to sqrt(eps), or a false positive of
            // the imaginary-axis test)
            if !improved {
                return Ok(best);
            }
            if iteration + 1 == MAX_ITERATIONS {
                break;
            }
        }
        Err(Error::NoConvergence {
            algorithm: "H-infinity norm (Bruinsma-Steinbuch level sets)",
            iterations: MAX_ITERATIONS,
            residual: f64::NAN,
        })
    }

    /// The non-negative frequencies `w` at which `gamma` is a singular value
    /// of `G(j w)`, ascending: imaginary eigenvalues of `H(gamma)`.
    fn crossings(&self, gamma: f64) -> Result<Vec<f64>> {
        let h = self.hamiltonian(gamma)?;
        let scale = h.amax();
        let mut w: Vec<f64> = eigenvalues(&h, Order::AscendingReal)?
            .into_iter()
            .filter(|z| {
                // relative to |z|, or to the rounding error eps ||H|| of the
                // eigenvalues themselves (large when gamma is near sigma_max(D))
                z.im >= 0.0 && z.re.abs() <= IMAGINARY * z.norm() + 1e3 * f64::EPSILON * scale
            })
            .map(|z| z.im)
            .collect();
        w.sort_by(f64::total_cmp);
        Ok(w)
    }

    /// `H(gamma)` for the system scaled to level one (`C / gamma`, `D / gamma`).
    fn hamiltonian(&self, gamma: f64) -> Result<DMatrix<f64>> {
        let (n, m, p) = (self.a.nrows(), self.b.ncols(), self.c.nrows());
        let c = &self.c / gamma;
        let d = &self.d / gamma;
        let r = DMatrix::<f64>::identity(m, m) - d.transpose() * &d;
        // R^-1 [D'C, B']
        let mut rhs = DMatrix::zeros(m, 2 * n);
        rhs.columns_mut(0, n).copy_from(&(d.transpose() * &c));
        rhs.columns_mut(n, n).copy_from(&self.b.transpose());
        let sol = solve("I - D'D / gamma^2", &r, &rhs)?;
        let f = &self.a + &self.b * sol.columns(0, n);
        let g = &self.b * sol.columns(n, n);
        let dr = &d * solve("I - D'D / gamma^2", &r, &d.transpose())?;
        let q = -(c.transpose() * (DMatrix::<f64>::identity(p, p) + dr) * &c);
        let mut h = DMatrix::zeros(2 * n, 2 * n);
        h.view_mut((0, 0), (n, n)).copy_from(&f);
        h.view_mut((0, n), (n, n)).copy_from(&g);
        h.view_mut((n, 0), (n, n)).copy_from(&q);
        h.view_mut((n, n), (n, n)).copy_from(&(-f.transpose()));
        Ok(h)
    }
}

/// The continuous system `(Ac, Bc, Cc, Dc)` with `Gc(s) = Gd((1 + s)/(1 - s))`:
/// `Ac = (I + A)^-1 (A - I)`, `Bc = sqrt 2 (I + A)^-1 B`, `Cc = sqrt 2 C (I + A)^-1`,
/// `Dc = D - C (I + A)^-1 B`. Stable discrete poles (`z != -1`) keep `I + A` regular.
#[allow(clippy::type_complexity)]
fn bilinear(sys: &StateSpace) -> Result<(DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>)> {
    let n = sys.n_states();
    let eye = DMatrix::<f64>::identity(n, n);
    let plus = &eye + &sys.a;
    let mut rhs = DMatrix::zeros(n, 2 * n + sys.n_inputs());
    rhs.columns_mut(0, n).copy_from(&(&sys.a - &eye));
    rhs.columns_mut(n, n).copy_from(&eye);
    rhs.columns_mut(2 * n, sys.n_inputs()).copy_from(&sys.b);
    let sol = solve("I + A", &plus, &rhs)?;
    let (ac, inv, ib) = (
        sol.columns(0, n),
        sol.columns(n, n),
        sol.columns(2 * n, sys.n_inputs()),
    );
    let root2 = std::f64::consts::SQRT_2;
    Ok((
        ac.clone_owned(),
        ib * root2,
        &sys.c * inv * root2,
        &sys.d - &sys.c * ib,
    ))
}

/// Largest singular value of a complex matrix.
fn sigma_max(g: &DMatrix<Complex<f64>>) -> f64 {
    if g.len() == 1 {
        return g[(0, 0)].norm();
    }
    if g.is_empty() {
        return 0.0;
    }
    g.singular_values().max()
}

/// Largest singular value of a real matrix.
fn sigma_max_real(d: &DMatrix<f64>) -> f64 {
    if d.is_empty() {
        0.0
    } else {
        d.singular_values().max()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_order_peaks_at_zero_and_high_pass_at_infinity() -> Result<()> {
        let one = DMatrix::from_element(1, 1, 1.0);
        // 2 / (s + 1): peak 2 at 0
        let low = StateSpace::new(
            -one.clone(),
            one.clone(),
            one.clone() * 2.0,
            DMatrix::zeros(1, 1),
        )?;
        let (peak, omega) = low.hinf_norm()?;
        assert!((peak - 2.0).abs() < 1e-14 && omega == 0.0);
        // s / (s + 1) = 1 - 1 / (s + 1): supremum 1 at infinity
        let high = StateSpace::new(-one.clone(), one.clone(), -one.clone(), one.clone())?;
        let (peak, omega) = high.hinf_norm()?;
        assert!((peak - 1.0).abs() < 1e-14 && omega.is_infinite());
        // the zero system
        let zero = StateSpace::new(
            -one.clone(),
            DMatrix::zeros(1, 1),
            one.clone(),
            DMatrix::zeros(1, 1),
        )?;
        assert_eq!(zero.hinf_norm()?, (0.0, 0.0));
        // unstable
        let unstable =
            StateSpace::new(one.clone(), one.clone(), one.clone(), DMatrix::zeros(1, 1))?;
        assert!(matches!(unstable.hinf_norm(), Err(Error::Unstable { .. })));
        Ok(())
    }

    #[test]
    fn peak_close_to_the_feedthrough_gain_is_not_missed() -> Result<()> {
        // sigma_max(G) at the Nyquist frequency is 0.13 % below the peak at
        // 264 rad/s: the first level is close to the feedthrough of the
        // bilinear image, where the Hamiltonian is badly scaled
        let sys = StateSpace::new_discrete(
            DMatrix::from_column_slice(2, 2, &[0.0948581761318662, 0.0, 0.0, 0.0]),
            DMatrix::from_column_slice(2, 1, &[0.6861648391933404, -0.40857314766605374]),
            DMatrix::from_column_slice(1, 2, &[0.6820940591727361, 0.7856899770187115]),
            DMatrix::from_element(1, 1, -0.3324478115611421),
            0.01,
        )?;
        let (peak, omega) = sys.hinf_norm()?;
        let grid: Vec<f64> = (0..=4000)
            .map(|i| std::f64::consts::PI / 0.01 * f64::from(i) / 4000.0)
            .collect();
        let sampled = sys
            .frequency_response(&grid)?
            .magnitude(0, 0)
            .into_iter()
            .fold(0.0, f64::max);
        assert!(
            peak >= sampled && peak <= sampled * (1.0 + 1e-6),
            "{peak} vs {sampled}"
        );
        assert!((omega - 264.4987).abs() < 1e-3, "{omega}");
        Ok(())
    }

    #[test]
    fn discrete_first_order_peaks_at_zero_or_nyquist() -> Result<()> {
        let one = DMatrix::from_element(1, 1, 1.0);
        // 1 / (z - a): peak 1 / (1 - |a|) at theta = 0 (a > 0) or pi (a < 0)
        for (a, theta) in [(0.6, 0.0), (-0.6, std::f64::consts::PI)] {
            let sys = StateSpace::new_discrete(
                DMatrix::from_element(1, 1, a),
                one.clone(),
                one.clone(),
                DMatrix::zeros(1, 1),
                0.5,
            )?;
            let (peak, omega) = sys.hinf_norm()?;
            assert!((peak - 1.0 / 0.4).abs() < 1e-13, "{peak}");
            assert!((omega - theta / 0.5).abs() < 1e-12, "{omega}");
        }
        Ok(())
    }
}
