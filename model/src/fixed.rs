//! The bridge between run-time systems and the fixed-size, `no_std` side
//! (`lumped_fixed`): a discrete [`StateSpace`] controller converted to a
//! [`Controller`], and fixed-size discrete systems made dynamic.

use lumped_fixed::{Controller, FixedDiscrete, Scalar};
use nalgebra::{DMatrix, SMatrix};

use crate::linalg::const_solve::dynamic;
use crate::{Error, Result, StateSpace};

impl StateSpace {
    /// This discrete controller (input `y`, `P` of them; output `u`, `M`
    /// of them) as a fixed-size, `no_std` [`Controller`] in the shift form,
    /// its matrices rounded to `T`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] (`name: "self"`) when the system is
    /// continuous; [`Error::Shape`] when its sizes are not `N` states, `P`
    /// inputs and `M` outputs; the errors of [`StateSpace::new`] if its
    /// public fields were edited into an invalid system.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::StateSpace;
    /// use nalgebra::DMatrix;
    ///
    /// let pi = StateSpace::new_discrete(
    ///     DMatrix::from_element(1, 1, 1.0),
    ///     DMatrix::from_element(1, 1, 0.5),
    ///     DMatrix::from_element(1, 1, 1.0),
    ///     DMatrix::from_element(1, 1, 2.0),
    ///     0.01,
    /// )?;
    /// let mut c = pi.to_controller::<1, 1, 1, f32>()?;
    /// assert_eq!(c.step(&[1.0]), [2.0]);
    /// assert!(pi.to_controller::<2, 1, 1, f64>().is_err());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn to_controller<const N: usize, const P: usize, const M: usize, T: Scalar>(
        &self,
    ) -> Result<Controller<N, P, M, T>> {
        if self.ts.is_none() {
            return Err(Error::InvalidArgument {
                name: "self",
                reason: "a controller must be discrete (discretize it first)".to_owned(),
            });
        }
        self.checked()?;
        let (a, b, c, d) = (
            columns::<N, N>("A", &self.a)?,
            columns::<N, P>("B", &self.b)?,
            columns::<M, N>("C", &self.c)?,
            columns::<M, P>("D", &self.d)?,
        );
        Ok(Controller::from_columns(&a, &b, &c, &d))
    }

    /// A fixed-size discrete system as a dynamically sized, discrete
    /// [`StateSpace`] (for simulation and analysis at run time).
    ///
    /// # Errors
    ///
    /// The errors of [`StateSpace::new_discrete`] (a value that is not
    /// finite, a sampling time that is not positive).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::StateSpace;
    /// use lumped_fixed::zoh;
    /// use nalgebra::SMatrix;
    ///
    /// let d = zoh(
    ///     &SMatrix::<f64, 1, 1>::new(-1.0),
    ///     &SMatrix::<f64, 1, 1>::new(1.0),
    ///     &SMatrix::<f64, 1, 1>::new(1.0),
    ///     &SMatrix::<f64, 1, 1>::new(0.0),
    ///     0.1,
    /// );
    /// let sys = StateSpace::from_fixed_discrete(&d)?;
    /// assert_eq!(sys.ts, Some(0.1));
    /// assert_eq!(sys.a[(0, 0)], d.a[(0, 0)]);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn from_fixed_discrete<const N: usize, const M: usize, const P: usize>(
        sys: &FixedDiscrete<N, M, P>,
    ) -> Result<StateSpace> {
        StateSpace::new_discrete(
            dynamic(&sys.a),
            dynamic(&sys.b),
            dynamic(&sys.c),
            dynamic(&sys.d),
            sys.ts,
        )
    }
}

/// The column-major array of an `R x C` matrix, or [`Error::Shape`].
fn columns<const R: usize, const C: usize>(
    what: &'static str,
    m: &DMatrix<f64>,
) -> Result<[[f64; R]; C]> {
    if m.shape() != (R, C) {
        return Err(Error::Shape {
            what,
            expected: format!("{R}x{C}"),
            rows: m.nrows(),
            cols: m.ncols(),
        });
    }
    Ok(SMatrix::<f64, R, C>::from_column_slice(m.as_slice()).data.0)
}
