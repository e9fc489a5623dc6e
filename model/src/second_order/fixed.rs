//! Fixed-size second-order models and state-space realizations, computable
//! in `const` context.
//!
//! `lumped::model!` builds a [`FixedSecondOrder`] from its symbolic matrices
//! and derives both realizations from it with the `const fn`s here, so a
//! model's state-space matrices can be `const` items. `M^-1` is applied by
//! Gaussian elimination with partial pivoting written with `while` loops
//! (usable in `const fn`); a diagonal `M` is recognized and each row is
//! simply divided by its mass.

use nalgebra::SMatrix;

use crate::StateSpace;
use crate::linalg::const_solve::{Cols, dynamic, mat, mul, solve};

/// A continuous-time system `x' = A x + B u, y = C x + D u` with sizes known
/// at compile time: `N` states, `M` inputs, `P` outputs.
///
/// # Examples
///
/// ```
/// use lumped_model::FixedStateSpace;
/// use nalgebra::SMatrix;
///
/// // x' = -x + u, y = 2 x
/// const SYS: FixedStateSpace<1, 1, 1> = FixedStateSpace {
///     a: SMatrix::<f64, 1, 1>::new(-1.0),
///     b: SMatrix::<f64, 1, 1>::new(1.0),
///     c: SMatrix::<f64, 1, 1>::new(2.0),
///     d: SMatrix::<f64, 1, 1>::new(0.0),
/// };
/// let dynamic = SYS.to_dynamic();
/// assert_eq!(dynamic.n_states(), 1);
/// assert!(dynamic.ts.is_none());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedStateSpace<const N: usize, const M: usize, const P: usize> {
    /// State matrix, `N x N`.
    pub a: SMatrix<f64, N, N>,
    /// Input matrix, `N x M`.
    pub b: SMatrix<f64, N, M>,
    /// Output matrix, `P x N`.
    pub c: SMatrix<f64, P, N>,
    /// Feedthrough matrix, `P x M`.
    pub d: SMatrix<f64, P, M>,
}

impl<const N: usize, const M: usize, const P: usize> FixedStateSpace<N, M, P> {
    /// The same system as a dynamically sized, continuous-time [`StateSpace`].
    ///
    /// No check is repeated: the matrices are copied as they are (a system
    /// built from a model with NaN parameters carries the NaNs along; use
    /// [`StateSpace::new`] on the parts to have them checked).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::FixedStateSpace;
    /// use nalgebra::SMatrix;
    ///
    /// let sys = FixedStateSpace::<2, 1, 1> {
    ///     a: SMatrix::<f64, 2, 2>::new(0.0, 1.0, -4.0, -0.4),
    ///     b: SMatrix::<f64, 2, 1>::new(0.0, 1.0),
    ///     c: SMatrix::<f64, 1, 2>::new(1.0, 0.0),
    ///     d: SMatrix::<f64, 1, 1>::zeros(),
    /// };
    /// let dynamic = sys.to_dynamic();
    /// assert_eq!(dynamic.a[(1, 0)], -4.0);
    /// assert_eq!((dynamic.n_states(), dynamic.n_inputs(), dynamic.n_outputs()), (2, 1, 1));
    /// ```
    pub fn to_dynamic(&self) -> StateSpace {
        StateSpace::unchecked(
            dynamic(&self.a),
            dynamic(&self.b),
            dynamic(&self.c),
            dynamic(&self.d),
        )
    }

    /// The zero-order-hold discretization at the sampling time `ts`, in
    /// `const` context: [`lumped_fixed::zoh`] of the four matrices
    /// (`Ad = e^(A ts)`, `Bd = ∫₀^ts e^(A s) ds B`, `C`, `D` unchanged), as
    /// accurate as [`StateSpace::discretize`] with
    /// [`Discretization::Zoh`](crate::Discretization::Zoh).
    ///
    /// # Panics
    ///
    /// When `ts` is not positive and finite, a matrix holds a value that is
    /// not finite, or the exponential overflows (a compile error in a
    /// `const` item).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::FixedStateSpace;
    /// use lumped_fixed::FixedDiscrete;
    /// use nalgebra::SMatrix;
    ///
    /// const SYS: FixedStateSpace<1, 1, 1> = FixedStateSpace {
    ///     a: SMatrix::<f64, 1, 1>::new(-2.0),
    ///     b: SMatrix::<f64, 1, 1>::new(2.0),
    ///     c: SMatrix::<f64, 1, 1>::new(1.0),
    ///     d: SMatrix::<f64, 1, 1>::new(0.0),
    /// };
    /// const D: FixedDiscrete<1, 1, 1> = SYS.zoh(0.5);
    /// assert!((D.a[(0, 0)] - (-1.0f64).exp()).abs() < 1e-16);
    /// assert!((D.b[(0, 0)] - (1.0 - (-1.0f64).exp())).abs() < 1e-16);
    /// ```
    pub const fn zoh(&self, ts: f64) -> lumped_fixed::FixedDiscrete<N, M, P> {
        lumped_fixed::zoh(&self.a, &self.b, &self.c, &self.d, ts)
    }

    /// [`to_dynamic`](Self::to_dynamic) with the signal names a fixed
    /// system does not carry: for a generated model's
    /// `proper_state_space()`, the model's
    /// [`proper_input_names`](crate::SecondOrderModel::proper_input_names)
    /// and its `PROPER_OUTPUTS` (the outputs the const realization keeps; the
    /// trait's [`proper`](crate::SecondOrderModel::proper) names everything
    /// too, and refuses outputs that need `w'`).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`](crate::Error::InvalidArgument) for a list
    /// of the wrong length or with a repeated name, as
    /// [`StateSpace::with_names`].
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::FixedStateSpace;
    /// use nalgebra::SMatrix;
    ///
    /// let sys = FixedStateSpace::<1, 1, 1> {
    ///     a: SMatrix::<f64, 1, 1>::new(-1.0),
    ///     b: SMatrix::<f64, 1, 1>::new(1.0),
    ///     c: SMatrix::<f64, 1, 1>::new(2.0),
    ///     d: SMatrix::<f64, 1, 1>::new(0.0),
    /// };
    /// let named = sys.to_dynamic_named(["x"], ["w"], ["y"])?;
    /// assert_eq!((named.input_names(), named.output_names()), (&["w".to_owned()][..], &["y".to_owned()][..]));
    /// assert!(sys.to_dynamic_named(["x"], ["w", "u"], ["y"]).is_err());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn to_dynamic_named<S, I, O>(
        &self,
        states: S,
        inputs: I,
        outputs: O,
    ) -> crate::Result<StateSpace>
    where
        S: IntoIterator,
        S::Item: Into<String>,
        I: IntoIterator,
        I::Item: Into<String>,
        O: IntoIterator,
        O::Item: Into<String>,
    {
        self.to_dynamic().with_names(states, inputs, outputs)
    }
}

/// A second-order model `M q'' + C q' + K q = -Kw w - Cw w' + Fu u` with
/// outputs `y = Cq q + Cv q' + Ca q'' + Dw w + Dwd w' + Du u`, all sizes known
/// at compile time: `N` coordinates, `NW` displacement inputs, `NU` force
/// inputs, `P` outputs.
///
/// # Examples
///
/// ```
/// use lumped_model::{FixedSecondOrder, FixedStateSpace};
/// use nalgebra::{ArrayStorage, SMatrix};
///
/// // no force inputs: a 1x0 matrix, built in const context from its (empty) storage
/// const NONE: SMatrix<f64, 1, 0> = SMatrix::from_array_storage(ArrayStorage([]));
///
/// // m x'' + k x = k w  (a mass on a spring to a moving base), y = x
/// const MODEL: FixedSecondOrder<1, 1, 0, 1> = FixedSecondOrder {
///     m: SMatrix::<f64, 1, 1>::new(2.0),
///     c: SMatrix::<f64, 1, 1>::new(0.0),
///     k: SMatrix::<f64, 1, 1>::new(8.0),
///     kw: SMatrix::<f64, 1, 1>::new(-8.0),
///     cw: SMatrix::<f64, 1, 1>::new(0.0),
///     fu: NONE,
///     out_q: SMatrix::<f64, 1, 1>::new(1.0),
///     out_v: SMatrix::<f64, 1, 1>::new(0.0),
///     out_a: SMatrix::<f64, 1, 1>::new(0.0),
///     out_w: SMatrix::<f64, 1, 1>::new(0.0),
///     out_wd: SMatrix::<f64, 1, 1>::new(0.0),
///     out_u: NONE,
/// };
/// const SYS: Option<FixedStateSpace<2, 2, 1>> = MODEL.physical::<2, 2>();
/// let sys = SYS.ok_or(lumped_model::Error::Singular { what: "M" })?;
/// assert_eq!(sys.a[(1, 0)], -4.0); // -k / m
/// assert_eq!(sys.b[(1, 0)], 4.0); // -kw / m
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedSecondOrder<const N: usize, const NW: usize, const NU: usize, const P: usize> {
    /// Mass matrix `M`.
    pub m: SMatrix<f64, N, N>,
    /// Damping matrix `C`.
    pub c: SMatrix<f64, N, N>,
    /// Stiffness matrix `K`.
    pub k: SMatrix<f64, N, N>,
    /// Stiffness coupling to displacement inputs `Kw`.
    pub kw: SMatrix<f64, N, NW>,
    /// Damping coupling to displacement inputs `Cw`.
    pub cw: SMatrix<f64, N, NW>,
    /// Force input distribution `Fu`.
    pub fu: SMatrix<f64, N, NU>,
    /// Output coefficients of `q`.
    pub out_q: SMatrix<f64, P, N>,
    /// Output coefficients of `q'`.
    pub out_v: SMatrix<f64, P, N>,
    /// Output coefficients of `q''`.
    pub out_a: SMatrix<f64, P, N>,
    /// Output coefficients of `w`.
    pub out_w: SMatrix<f64, P, NW>,
    /// Output coefficients of `w'`.
    pub out_wd: SMatrix<f64, P, NW>,
    /// Output coefficients of `u`.
    pub out_u: SMatrix<f64, P, NU>,
}

/// The products of `M^-1` a realization needs.
struct Solved<const N: usize, const NW: usize, const NU: usize> {
    k: Cols<N, N>,
    c: Cols<N, N>,
    kw: Cols<N, NW>,
    cw: Cols<N, NW>,
    fu: Cols<N, NU>,
}

/// The state matrix `[0 I; -M^-1 K  -M^-1 C]`.
const fn state_matrix<const N: usize, const S: usize>(
    mk: &Cols<N, N>,
    mc: &Cols<N, N>,
) -> Cols<S, S> {
    let mut a = [[0.0; S]; S];
    let mut j = 0;
    while j < N {
        a[N + j][j] = 1.0;
        let mut i = 0;
        while i < N {
            a[j][N + i] = -mk[j][i];
            a[N + j][N + i] = -mc[j][i];
            i += 1;
        }
        j += 1;
    }
    a
}

impl<const N: usize, const NW: usize, const NU: usize, const P: usize>
    FixedSecondOrder<N, NW, NU, P>
{
    const fn solved(&self) -> Option<Solved<N, NW, NU>> {
        let m = &self.m.data.0;
        let (Some(k), Some(c), Some(kw), Some(cw), Some(fu)) = (
            solve(m, &self.k.data.0),
            solve(m, &self.c.data.0),
            solve(m, &self.kw.data.0),
            solve(m, &self.cw.data.0),
            solve(m, &self.fu.data.0),
        ) else {
            return None;
        };
        Some(Solved { k, c, kw, cw, fu })
    }

    /// The realization with physical states `x = [q; q']` and inputs `[w; w'; u]`:
    ///
    /// ```text
    /// A = [0 I; -M^-1 K  -M^-1 C],   B = [0 0 0; -M^-1 Kw  -M^-1 Cw  M^-1 Fu],
    /// C = [Cq - Ca M^-1 K   Cv - Ca M^-1 C],
    /// D = [Dw - Ca M^-1 Kw   Dwd - Ca M^-1 Cw   Du + Ca M^-1 Fu]
    /// ```
    ///
    /// `S` must be `2 N` and `MI` must be `2 NW + NU`.
    ///
    /// # Errors
    ///
    /// `None` when `M` is singular or `S`, `MI` are not the sizes above.
    ///
    /// # Examples
    ///
    /// See [`FixedSecondOrder`].
    pub const fn physical<const S: usize, const MI: usize>(
        &self,
    ) -> Option<FixedStateSpace<S, MI, P>> {
        if S != 2 * N || MI != 2 * NW + NU {
            return None;
        }
        let Some(s) = self.solved() else { return None };
        let a = state_matrix::<N, S>(&s.k, &s.c);
        let mut b = [[0.0; S]; MI];
        let mut i = 0;
        while i < N {
            let mut j = 0;
            while j < NW {
                b[j][N + i] = -s.kw[j][i];
                b[NW + j][N + i] = -s.cw[j][i];
                j += 1;
            }
            j = 0;
            while j < NU {
                b[2 * NW + j][N + i] = s.fu[j][i];
                j += 1;
            }
            i += 1;
        }
        let ca = &self.out_a.data.0;
        let (ak, ac) = (mul(ca, &s.k), mul(ca, &s.c));
        let (akw, acw, afu) = (mul(ca, &s.kw), mul(ca, &s.cw), mul(ca, &s.fu));
        let mut c = [[0.0; P]; S];
        let mut d = [[0.0; P]; MI];
        let mut r = 0;
        while r < P {
            let mut j = 0;
            while j < N {
                c[j][r] = self.out_q.data.0[j][r] - ak[j][r];
                c[N + j][r] = self.out_v.data.0[j][r] - ac[j][r];
                j += 1;
            }
            j = 0;
            while j < NW {
                d[j][r] = self.out_w.data.0[j][r] - akw[j][r];
                d[NW + j][r] = self.out_wd.data.0[j][r] - acw[j][r];
                j += 1;
            }
            j = 0;
            while j < NU {
                d[2 * NW + j][r] = self.out_u.data.0[j][r] + afu[j][r];
                j += 1;
            }
            r += 1;
        }
        Some(FixedStateSpace {
            a: mat(a),
            b: mat(b),
            c: mat(c),
            d: mat(d),
        })
    }

    /// The realization with states `x = [q; v]`, `v = q' + M^-1 Cw w`, and
    /// inputs `[w; u]`, proper under damper-coupled base motion:
    ///
    /// ```text
    /// A  = [0 I; -M^-1 K  -M^-1 C],
    /// Bw = [-M^-1 Cw; M^-1 (C M^-1 Cw - Kw)],   Bu = [0; M^-1 Fu],
    /// C  = [Cq - Ca M^-1 K   Cv - Ca M^-1 C],
    /// Dw = Dw - Cv M^-1 Cw + Ca M^-1 (C M^-1 Cw - Kw),   Du = Du + Ca M^-1 Fu
    /// ```
    ///
    /// Only the outputs listed in `rows` are kept: an output whose
    /// coefficient of `w'`, `Dwd - Ca M^-1 Cw`, is not zero would need the
    /// rate of the base motion and has no place in this realization. `S` must
    /// be `2 N` and `MI` must be `NW + NU`.
    ///
    /// # Errors
    ///
    /// `None` when `M` is singular, a row is out of range or needs `w'`, or
    /// `S`, `MI` are not the sizes above.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::FixedSecondOrder;
    /// use nalgebra::SMatrix;
    ///
    /// // m x'' + c (x' - w') = 0, outputs x and x''
    /// let model = FixedSecondOrder::<1, 1, 0, 2> {
    ///     m: SMatrix::<f64, 1, 1>::new(1.0),
    ///     c: SMatrix::<f64, 1, 1>::new(2.0),
    ///     k: SMatrix::<f64, 1, 1>::new(0.0),
    ///     kw: SMatrix::<f64, 1, 1>::new(0.0),
    ///     cw: SMatrix::<f64, 1, 1>::new(-2.0),
    ///     fu: SMatrix::<f64, 1, 0>::zeros(),
    ///     out_q: SMatrix::<f64, 2, 1>::new(1.0, 0.0),
    ///     out_v: SMatrix::<f64, 2, 1>::zeros(),
    ///     out_a: SMatrix::<f64, 2, 1>::new(0.0, 1.0),
    ///     out_w: SMatrix::<f64, 2, 1>::zeros(),
    ///     out_wd: SMatrix::<f64, 2, 1>::zeros(),
    ///     out_u: SMatrix::<f64, 2, 0>::zeros(),
    /// };
    /// let sys = model.proper::<2, 1, 1>([0]).ok_or(lumped_model::Error::Singular { what: "M" })?;
    /// assert_eq!(sys.b[(0, 0)], 2.0); // -M^-1 Cw
    /// assert_eq!(sys.b[(1, 0)], -4.0); // M^-1 C M^-1 Cw
    /// // x'' = -2 x' + 2 w' needs w': not proper
    /// assert!(model.proper::<2, 1, 1>([1]).is_none());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub const fn proper<const S: usize, const MI: usize, const PP: usize>(
        &self,
        rows: [usize; PP],
    ) -> Option<FixedStateSpace<S, MI, PP>> {
        if S != 2 * N || MI != NW + NU {
            return None;
        }
        let Some(s) = self.solved() else { return None };
        let a = state_matrix::<N, S>(&s.k, &s.c);
        // M^-1 (C M^-1 Cw - Kw)
        let mut lower_w = mul(&s.c, &s.cw);
        let mut b = [[0.0; S]; MI];
        let mut i = 0;
        while i < N {
            let mut j = 0;
            while j < NW {
                lower_w[j][i] -= s.kw[j][i];
                b[j][i] = -s.cw[j][i];
                b[j][N + i] = lower_w[j][i];
                j += 1;
            }
            j = 0;
            while j < NU {
                b[NW + j][N + i] = s.fu[j][i];
                j += 1;
            }
            i += 1;
        }
        let ca = &self.out_a.data.0;
        let (ak, ac, afu) = (mul(ca, &s.k), mul(ca, &s.c), mul(ca, &s.fu));
        let (acw, alw, vcw) = (
            mul(ca, &s.cw),
            mul(ca, &lower_w),
            mul(&self.out_v.data.0, &s.cw),
        );
        let mut c = [[0.0; PP]; S];
        let mut d = [[0.0; PP]; MI];
        let mut k = 0;
        while k < PP {
            let r = rows[k];
            if r >= P {
                return None;
            }
            let mut j = 0;
            while j < N {
                c[j][k] = self.out_q.data.0[j][r] - ak[j][r];
                c[N + j][k] = self.out_v.data.0[j][r] - ac[j][r];
                j += 1;
            }
            j = 0;
            while j < NW {
                if (self.out_wd.data.0[j][r] - acw[j][r]).abs() > 0.0 {
                    return None;
                }
                d[j][k] = self.out_w.data.0[j][r] - vcw[j][r] + alw[j][r];
                j += 1;
            }
            j = 0;
            while j < NU {
                d[NW + j][k] = self.out_u.data.0[j][r] + afu[j][r];
                j += 1;
            }
            k += 1;
        }
        Some(FixedStateSpace {
            a: mat(a),
            b: mat(b),
            c: mat(c),
            d: mat(d),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn solve_matches_nalgebra_lu() {
        let m = [[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0]];
        let b = [[1.0, 2.0, 3.0], [-1.0, 0.0, 4.0]];
        let x = solve(&m, &b).map(mat);
        let expected = mat(m).lu().solve(&mat(b));
        assert!(x.is_some() && expected.is_some());
        if let (Some(x), Some(e)) = (x, expected) {
            assert_relative_eq!(x, e, epsilon = 1e-12);
        }
    }

    #[test]
    fn diagonal_mass_divides() {
        let m = [[2.0, 0.0], [0.0, 4.0]];
        assert_eq!(solve(&m, &[[1.0, 1.0]]), Some([[0.5, 0.25]]));
        assert!(solve(&[[2.0, 0.0], [0.0, 0.0]], &[[1.0, 1.0]]).is_none());
    }

    #[test]
    fn solve_pivots_and_detects_singularity() {
        // zero leading entry needs a row swap
        let m = [[0.0, 1.0], [1.0, 0.0]];
        let x = solve(&m, &[[2.0, 3.0]]);
        assert_eq!(x, Some([[3.0, 2.0]]));
        assert!(solve(&[[1.0, 2.0], [2.0, 4.0]], &[[1.0, 1.0]]).is_none());
    }

    #[test]
    fn wrong_sizes_give_none() {
        let model = FixedSecondOrder::<1, 0, 0, 0> {
            m: SMatrix::<f64, 1, 1>::new(1.0),
            c: SMatrix::<f64, 1, 1>::new(0.0),
            k: SMatrix::<f64, 1, 1>::new(1.0),
            kw: SMatrix::<f64, 1, 0>::zeros(),
            cw: SMatrix::<f64, 1, 0>::zeros(),
            fu: SMatrix::<f64, 1, 0>::zeros(),
            out_q: SMatrix::<f64, 0, 1>::zeros(),
            out_v: SMatrix::<f64, 0, 1>::zeros(),
            out_a: SMatrix::<f64, 0, 1>::zeros(),
            out_w: SMatrix::<f64, 0, 0>::zeros(),
            out_wd: SMatrix::<f64, 0, 0>::zeros(),
            out_u: SMatrix::<f64, 0, 0>::zeros(),
        };
        assert!(model.physical::<3, 0>().is_none());
        assert!(model.physical::<2, 0>().is_some());
        assert!(model.proper::<2, 0, 1>([0]).is_none());
    }
}
