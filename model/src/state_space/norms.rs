//! Output covariance under white noise and the H2 norm, from Lyapunov
//! equations.
//!
//! For a stable system driven by white noise of intensity `W` (continuous:
//! `E[u(t) u(s)'] = W delta(t - s)`; discrete: `E[u[k] u[l]'] = W delta_kl`)
//! the state covariance `P` solves
//!
//! ```text
//! continuous:  A P + P A' + B W B' = 0       Y = C P C'           (finite only if D W D' = 0)
//! discrete:    A P A' - P + B W B' = 0       Y = C P C' + D W D'
//! ```
//!
//! and the H2 norm is `sqrt(trace Y)` for `W = I`: the root-mean-square
//! output under unit white noise on every input, or the energy of the
//! impulse responses. Both are MATLAB's `covar` and `norm(sys, 2)`.

use nalgebra::DMatrix;

use crate::linalg::lyapunov::{Kind, Lyapunov, require_regular_at_rest, require_stable_pole};
use crate::linalg::{Order, eigenvalues, sym};
use crate::{Error, Result, StateSpace, check, scale};

impl StateSpace {
    /// Steady-state output covariance under white noise of intensity `w`
    /// (`m x m`, symmetric positive semidefinite): `C P C'` with
    /// `A P + P A' + B W B' = 0` (continuous), `C P C' + D W D'` with
    /// `A P A' - P + B W B' = 0` (discrete). MATLAB's `covar`.
    ///
    /// `P` comes from [`lyap`](crate::control::lyap) /
    /// [`dlyap`](crate::control::dlyap) (Bartels-Stewart).
    ///
    /// # Errors
    ///
    /// [`Error::Shape`], [`Error::NonFinite`], [`Error::NotSymmetric`] for a
    /// bad `w`; [`Error::Unstable`] naming the pole on or beyond the stability
    /// boundary (a real part not below `-1000 eps` times the pole's modulus,
    /// so that the slow poles of a stiff system count as stable and a pole at
    /// `0` or on the imaginary axis does not; the pole `0` (`1`, discrete) when
    /// `A` (`I - A`) is singular to working precision, each pivot against its
    /// own row, whatever the rounding of the eigenvalues made of it);
    /// [`Error::Infinite`] for a continuous system whose feedthrough sees the
    /// noise (`D W D' != 0`: white noise passed straight
    /// to the output has infinite variance); [`Error::Unsupported`] when an
    /// entry of the covariance lies beyond the range of `f64`; the errors of
    /// [`StateSpace::new`] for an invalid system.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{Error, StateSpace};
    /// use nalgebra::DMatrix;
    ///
    /// // x' = -a x + u: var x = W / (2 a)
    /// let a = 4.0;
    /// let sys = StateSpace::new(
    ///     DMatrix::from_element(1, 1, -a),
    ///     DMatrix::from_element(1, 1, 1.0),
    ///     DMatrix::from_element(1, 1, 1.0),
    ///     DMatrix::zeros(1, 1),
    /// )?;
    /// let y = sys.covariance(&DMatrix::from_element(1, 1, 3.0))?;
    /// assert!((y[(0, 0)] - 3.0 / (2.0 * a)).abs() < 1e-15);
    ///
    /// let mut feedthrough = sys.clone();
    /// feedthrough.d[(0, 0)] = 1.0;
    /// let err = feedthrough.covariance(&DMatrix::identity(1, 1)).unwrap_err();
    /// assert!(matches!(err, Error::Infinite { .. }));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn covariance(&self, w: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        self.checked()?;
        let m = self.n_inputs();
        check::shape("W", w, m, m)?;
        check::finite("W", w)?;
        check::symmetric("W", w)?;
        let dwd = sym(&(&self.d * w * self.d.transpose()));
        if !self.is_discrete() && dwd.amax() > 0.0 {
            return Err(Error::Infinite {
                quantity: "covariance",
                reason:
                    "the continuous system passes white noise straight to the output (D W D' != 0)"
                        .to_owned(),
            });
        }
        // The covariance is linear in W: solve for W scaled by a power of two
        // (exact) so that a W near f64::MAX or below 1e-300 neither overflows
        // nor underflows in B W B', and scale the result back.
        let e = scale::exponent(w.amax());
        let w = w.map(|v| scale::ldexp(v, -e));
        let p = self.state_covariance(&(&self.b * &w * self.b.transpose()))?;
        let mut y = sym(&(&self.c * p * self.c.transpose()));
        if self.is_discrete() {
            y += sym(&(&self.d * &w * self.d.transpose()));
        }
        let y = y.map(|v| scale::ldexp(v, e));
        if y.iter().any(|v| !v.is_finite()) {
            return Err(Error::Unsupported {
                reason: "the output covariance is beyond the range of f64".to_owned(),
            });
        }
        Ok(y)
    }

    /// The H2 norm: `sqrt(trace(C P C'))` with `A P + P A' + B B' = 0`
    /// (continuous), `sqrt(trace(C P C' + D D'))` with `A P A' - P + B B' = 0`
    /// (discrete). The root-mean-square output under unit-intensity white
    /// noise on every input.
    ///
    /// # Errors
    ///
    /// [`Error::Unstable`] naming the pole on or beyond the stability
    /// boundary (a real part not below `-1000 eps` times the pole's modulus,
    /// so that the slow poles of a stiff system count as stable and a pole at
    /// `0` or on the imaginary axis does not; the pole `0` (`1`, discrete) when
    /// `A` (`I - A`) is singular to working precision, each pivot against its
    /// own row, whatever the rounding of the eigenvalues made of it);
    /// [`Error::Infinite`] for a continuous system with `D != 0`;
    /// [`Error::Unsupported`] when the norm lies beyond the range of `f64`;
    /// the errors of [`StateSpace::new`] for an invalid system.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::StateSpace;
    /// use nalgebra::DMatrix;
    ///
    /// // m x'' + c x' + k x = u, output x: H2^2 = 1 / (2 c k)
    /// let (m, c, k) = (2.0, 0.5, 300.0);
    /// let sys = StateSpace::new(
    ///     DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -k / m, -c / m]),
    ///     DMatrix::from_row_slice(2, 1, &[0.0, 1.0 / m]),
    ///     DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
    ///     DMatrix::zeros(1, 1),
    /// )?;
    /// assert!((sys.h2_norm()? - (1.0 / (2.0 * c * k)).sqrt()).abs() < 1e-15);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn h2_norm(&self) -> Result<f64> {
        self.checked()?;
        if !self.is_discrete() && self.d.amax() > 0.0 {
            return Err(Error::Infinite {
                quantity: "H2 norm",
                reason: "a continuous system with feedthrough D != 0 has an impulse in its impulse response".to_owned(),
            });
        }
        // The norm is linear in (B, D) together: solve with both scaled by a
        // power of two (exact) so that B B' neither overflows nor underflows.
        let e = scale::exponent(self.b.amax().max(self.d.amax()));
        let (b, d) = (
            self.b.map(|v| scale::ldexp(v, -e)),
            self.d.map(|v| scale::ldexp(v, -e)),
        );
        let p = self.state_covariance(&(&b * b.transpose()))?;
        let mut energy = (&self.c * p * self.c.transpose()).trace();
        if self.is_discrete() {
            energy += d.norm_squared();
        }
        // P is positive semidefinite; rounding may leave a zero energy at -0 or -tiny
        let norm = scale::ldexp(energy.max(0.0).sqrt(), e);
        if !norm.is_finite() {
            return Err(Error::Unsupported {
                reason: "the H2 norm is beyond the range of f64".to_owned(),
            });
        }
        Ok(norm)
    }

    /// The state covariance `P` for the noise input `B W B'` = `q`, after
    /// checking stability.
    fn state_covariance(&self, q: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        self.require_stable()?;
        let kind = if self.is_discrete() {
            Kind::Discrete
        } else {
            Kind::Continuous
        };
        Lyapunov::new(kind, &self.a)?.solve(&sym(q))
    }

    /// Fails with [`Error::Unstable`] on the least stable pole that is on or
    /// beyond the boundary, each pole judged on its own scale (see
    /// [`require_stable_pole`]: a relative margin of `1000 eps`).
    pub(crate) fn require_stable(&self) -> Result<()> {
        let (kind, order) = if self.is_discrete() {
            (Kind::Discrete, Order::DecreasingModulus)
        } else {
            (Kind::Continuous, Order::AscendingReal)
        };
        let mut poles = eigenvalues(&self.a, order)?;
        if !self.is_discrete() {
            poles.reverse(); // the rightmost first
        }
        poles
            .into_iter()
            .try_for_each(|pole| require_stable_pole(kind, pole))?;
        require_regular_at_rest(&self.a, kind)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Complex;

    #[test]
    fn unstable_and_marginal_systems_name_the_pole() {
        let one = DMatrix::from_element(1, 1, 1.0);
        let sys = StateSpace::new(
            DMatrix::from_element(1, 1, 0.5),
            one.clone(),
            one.clone(),
            DMatrix::zeros(1, 1),
        )
        .expect("valid");
        let err = sys.h2_norm().unwrap_err();
        assert_eq!(
            err,
            Error::Unstable {
                pole: Complex::new(0.5, 0.0),
                region: "in the open left half-plane"
            }
        );
        assert!(err.to_string().contains("0.5"));
        // an undamped oscillator: poles on the axis
        let osc = StateSpace::new(
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, 0.0]),
            DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
            DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
            DMatrix::zeros(1, 1),
        )
        .expect("valid");
        assert!(matches!(osc.covariance(&one), Err(Error::Unstable { .. })));
        let integrator = StateSpace::new_discrete(
            one.clone(),
            one.clone(),
            one.clone(),
            DMatrix::zeros(1, 1),
            0.1,
        )
        .expect("valid");
        assert!(matches!(
            integrator.h2_norm(),
            Err(Error::Unstable {
                region: "inside the unit circle",
                ..
            })
        ));
        // a bad intensity
        let stable = StateSpace::new(-one.clone(), one.clone(), one.clone(), DMatrix::zeros(1, 1))
            .expect("valid");
        assert!(matches!(
            stable.covariance(&DMatrix::zeros(2, 2)),
            Err(Error::Shape { what: "W", .. })
        ));
        assert!(matches!(
            stable.covariance(&DMatrix::from_element(1, 1, f64::NAN)),
            Err(Error::NonFinite { what: "W", .. })
        ));
    }

    #[test]
    fn discrete_first_order_h2_is_the_geometric_sum() -> Result<()> {
        // y = x + d u, x[k+1] = a x + u: h = d, 1, a, a^2, ...  H2^2 = d^2 + 1 / (1 - a^2)
        let (a, d) = (0.8, 0.5);
        let one = DMatrix::from_element(1, 1, 1.0);
        let sys = StateSpace::new_discrete(
            DMatrix::from_element(1, 1, a),
            one.clone(),
            one,
            DMatrix::from_element(1, 1, d),
            0.01,
        )?;
        assert!((sys.h2_norm()? - (d * d + 1.0 / (1.0 - a * a)).sqrt()).abs() < 1e-14);
        Ok(())
    }
}
