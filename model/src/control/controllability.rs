//! Controllability by orthogonal staircase reduction ([`Staircase`]), never
//! through the rank of the controllability matrix.

use nalgebra::{Complex, DMatrix};

use crate::check::all_finite;
use crate::linalg::{Order, eigenvalues, frobenius, left_compression};
use crate::{Error, Result, check};

/// The staircase form of a pair `(A, B)`: an orthogonal `U` with
///
/// ```text
/// U'AU = [ Ac  *  ]    U'B = [ Bc ]
///        [ 0   Au ]          [ 0  ]
/// ```
///
/// where `(Ac, Bc)` is controllable and in staircase form (`Bc` of full row
/// rank `r1` in its first `r1` rows, each sub-diagonal block `A(i+1, i)` of
/// full row rank, every rank decided by a singular value decomposition) and
/// the eigenvalues of `Au` are the uncontrollable modes. For one input this is the controller-Hessenberg
/// form: `U'AU` upper Hessenberg and `U'B = beta e1`. The reduction is that
/// of P. Van Dooren, "The generalized eigenstructure problem in linear system
/// theory", IEEE TAC 26 (1981), and C. C. Paige, "Properties of numerical
/// algorithms related to computing controllability", IEEE TAC 26 (1981);
/// it never forms the controllability matrix `[B AB ... A^(n-1)B]`, whose
/// columns become numerically dependent as soon as the sampling time is short.
///
/// # Examples
///
/// ```
/// use lumped_model::control::staircase;
/// use nalgebra::DMatrix;
///
/// // the second state is neither driven nor coupled: uncontrollable mode at 0.5
/// let a = DMatrix::from_row_slice(2, 2, &[0.9, 0.0, 0.0, 0.5]);
/// let b = DMatrix::from_row_slice(2, 1, &[1.0, 0.0]);
/// let st = staircase(&a, &b)?;
/// assert_eq!(st.controllable_dim(), 1);
/// let modes = st.uncontrollable_poles()?;
/// assert!((modes[0].re - 0.5).abs() < 1e-15);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Staircase {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    u: DMatrix<f64>,
    blocks: Vec<usize>,
}

impl Staircase {
    /// The transformed state matrix `U'AU`.
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }

    /// The transformed input matrix `U'B` (zero below the first block).
    pub fn b(&self) -> &DMatrix<f64> {
        &self.b
    }

    /// The orthogonal transformation `U` (new state `U' x`).
    pub fn transformation(&self) -> &DMatrix<f64> {
        &self.u
    }

    /// Sizes (ranks) of the staircase blocks; they add up to [`Staircase::controllable_dim`].
    pub fn block_sizes(&self) -> &[usize] {
        &self.blocks
    }

    /// Dimension of the controllable subspace.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::staircase; use nalgebra::DMatrix;
    /// let st = staircase(&DMatrix::identity(3, 3), &DMatrix::from_row_slice(3, 1, &[1.0, 0.0, 0.0]))?;
    /// assert_eq!(st.controllable_dim(), 1);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn controllable_dim(&self) -> usize {
        self.blocks.iter().sum()
    }

    /// Eigenvalues of the uncontrollable block `Au`, by decreasing modulus.
    ///
    /// # Errors
    ///
    /// [`Error::NoConvergence`](crate::Error::NoConvergence) if the Schur iteration fails.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::staircase; use nalgebra::DMatrix;
    /// let st = staircase(&DMatrix::identity(2, 2), &DMatrix::from_row_slice(2, 1, &[1.0, 0.0]))?;
    /// assert_eq!(st.uncontrollable_poles()?.len(), 1);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn uncontrollable_poles(&self) -> Result<Vec<Complex<f64>>> {
        let r = self.controllable_dim();
        let n = self.a.nrows();
        eigenvalues(
            &self.a.view((r, r), (n - r, n - r)).into_owned(),
            Order::DecreasingModulus,
        )
    }
}

/// Orthogonal staircase reduction of `(A, B)` (see [`Staircase`]).
///
/// Ranks are decided by singular values above `n^2 eps max(||A||_F, ||B||_F)`.
///
/// # Errors
///
/// [`Error::Shape`](crate::Error::Shape) when `A` is not square or `B` has another number of rows,
/// [`Error::NonFinite`](crate::Error::NonFinite) on NaN or infinity, [`Error::NoConvergence`](crate::Error::NoConvergence) if the
/// singular values of a block do not converge, [`Error::Unsupported`] when
/// the rotated matrices overflow `f64` (entries near `f64::MAX`).
///
/// # Examples
///
/// ```
/// use lumped_model::control::staircase;
/// use nalgebra::DMatrix;
///
/// // a chain of three integrators driven at its end
/// let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
/// let b = DMatrix::from_row_slice(3, 1, &[0.0, 0.0, 1.0]);
/// let st = staircase(&a, &b)?;
/// assert_eq!(st.controllable_dim(), 3);
/// // controller-Hessenberg form: zero below the sub-diagonal
/// assert!(st.a()[(2, 0)].abs() < 1e-15);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn staircase(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<Staircase> {
    let n = check::square("A", a)?;
    check::shape("B", b, n, b.ncols())?;
    check::finite("A", a)?;
    check::finite("B", b)?;
    let tol = (n * n).max(1) as f64 * f64::EPSILON * frobenius(a).max(frobenius(b));
    let mut at = a.clone();
    let mut bt = b.clone();
    let mut u = DMatrix::identity(n, n);
    let mut blocks = Vec::new();
    // `done` states are reduced; the next block to compress is
    // rows done.., columns prev..done of A (or all of B at the start).
    let (mut done, mut prev) = (0, 0);
    while done < n {
        let block = if blocks.is_empty() {
            bt.clone()
        } else {
            at.view((done, prev), (n - done, done - prev)).into_owned()
        };
        let (w, rank) = left_compression(&block, tol)?;
        rotate_trailing_states(&mut at, &mut bt, &mut u, &w, done);
        // what lies below the rank is rounding: make the structure exact
        if blocks.is_empty() {
            bt.rows_mut(done + rank, n - done - rank).fill(0.0);
        } else {
            at.view_mut((done + rank, prev), (n - done - rank, done - prev))
                .fill(0.0);
        }
        if rank == 0 {
            break;
        }
        blocks.push(rank);
        prev = done;
        done += rank;
    }
    if !(all_finite(&at) && all_finite(&bt)) {
        // Finite entries near f64::MAX can overflow in the rotations.
        return Err(Error::Unsupported {
            reason: "the staircase form overflows f64".to_owned(),
        });
    }
    Ok(Staircase {
        a: at,
        b: bt,
        u,
        blocks,
    })
}

/// The similarity `W` (orthogonal, `(n - done)` square) on the states
/// `done..n`: `A <- diag(I, W)' A diag(I, W)`, `B <- diag(I, W)' B`,
/// `U <- U diag(I, W)`.
fn rotate_trailing_states(
    a: &mut DMatrix<f64>,
    b: &mut DMatrix<f64>,
    u: &mut DMatrix<f64>,
    w: &DMatrix<f64>,
    done: usize,
) {
    let rest = a.nrows() - done;
    let rows = a.rows(done, rest).into_owned();
    a.rows_mut(done, rest).copy_from(&(w.transpose() * rows));
    let cols = a.columns(done, rest).into_owned();
    a.columns_mut(done, rest).copy_from(&(cols * w));
    let b_rows = b.rows(done, rest).into_owned();
    b.rows_mut(done, rest).copy_from(&(w.transpose() * b_rows));
    let u_cols = u.columns(done, rest).into_owned();
    u.columns_mut(done, rest).copy_from(&(u_cols * w));
}

/// Whether `(A, B)` is controllable (staircase reduction reaches every state).
///
/// # Errors
///
/// As [`staircase`].
///
/// # Examples
///
/// ```
/// use lumped_model::control::is_controllable;
/// use nalgebra::DMatrix;
///
/// let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0]);
/// assert!(is_controllable(&a, &DMatrix::from_row_slice(2, 1, &[0.0, 0.1]))?);
/// assert!(!is_controllable(&a, &DMatrix::from_row_slice(2, 1, &[0.1, 0.0]))?);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn is_controllable(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<bool> {
    Ok(staircase(a, b)?.controllable_dim() == a.nrows())
}

/// Whether the discrete pair `(A, B)` is stabilizable: every uncontrollable
/// mode lies strictly inside the unit circle.
///
/// # Errors
///
/// As [`staircase`].
///
/// # Examples
///
/// ```
/// use lumped_model::control::is_stabilizable;
/// use nalgebra::DMatrix;
///
/// let b = DMatrix::from_row_slice(2, 1, &[1.0, 0.0]);
/// let stable_rest = DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, 0.5]);
/// let unstable_rest = DMatrix::from_row_slice(2, 2, &[0.5, 0.0, 0.0, 1.5]);
/// assert!(is_stabilizable(&stable_rest, &b)?);
/// assert!(!is_stabilizable(&unstable_rest, &b)?);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn is_stabilizable(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<bool> {
    Ok(staircase(a, b)?
        .uncontrollable_poles()?
        .iter()
        .all(|z| z.norm() < 1.0))
}
