//! Undamped modes of `M q'' + K q = 0`.

use nalgebra::{Cholesky, DMatrix, DVector, DVectorView, Dyn};

use super::stiffness::StiffnessFactor;
use crate::linalg::compression::orthogonalize_columns;
use crate::linalg::symmetric_eigen::{self as eigen, Backend};
use crate::linalg::symmetrize;

use crate::second_order::checked::{self, cholesky_spd};
use crate::units::hz_of_omega;
use crate::{Error, Result, SecondOrderModel, check};

/// How far below zero a pivot of `K` may lie, relative to the largest
/// diagonal entry of `K`, and still count as the rounding of a singular `K`.
///
/// Rigid-body modes are decided on `K` alone, not by comparing frequencies:
/// a mode is rigid when the elimination of `K` (see [`undamped`]) leaves no
/// stiffness on a coordinate, i.e. its shape lies in the null space of `K`.
/// A grounded model (positive definite `K`) therefore never reports a rigid
/// mode, however soft its mount is against its stiffest part. This constant
/// only separates a singular `K` whose assembly left a rounding-size
/// negative pivot (a rigid mode) from an indefinite `K` (an unstable
/// equilibrium, an error): a pivot below
/// `-max(RIGID_BODY_TOLERANCE, 8 n eps) * max |K_ii|` is refused.
///
/// # Examples
///
/// ```
/// use lumped_model::modal::{self, RIGID_BODY_TOLERANCE};
/// use nalgebra::DMatrix;
///
/// // a soft mode at 1e-7 of the stiff one is resolved: K is positive definite
/// let k = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1e-14]);
/// let modes = modal::undamped(&DMatrix::identity(2, 2), &k)?;
/// assert!((modes.angular_frequencies()[0] - 1e-7).abs() < 1e-22);
/// assert!(!modes.is_rigid(0));
///
/// // a rounding-size negative stiffness is a rigid mode ...
/// let k = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1e-3 * RIGID_BODY_TOLERANCE]);
/// assert!(modal::undamped(&DMatrix::identity(2, 2), &k)?.is_rigid(0));
/// // ... and a clearly negative one an error
/// let k = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1e-6]);
/// assert!(modal::undamped(&DMatrix::identity(2, 2), &k).is_err());
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub const RIGID_BODY_TOLERANCE: f64 = 1e-12;

/// Undamped natural frequencies and mode shapes of `M q'' + K q = 0`.
///
/// With `M = L L'` (Cholesky) and `L^-1 K L^-T = Z diag(omega^2) Z'`, the
/// shapes are `phi = L^-T Z`, so that `phi' M phi = I` and
/// `phi' K phi = diag(omega^2)`. Modes are sorted by ascending frequency.
///
/// **Energy shares.** The kinetic energy of mode `j` is
/// `T_j = omega_j^2 phi_j' M phi_j / 2`; coordinate `i` takes the share
/// `e_ij = phi_ij (M phi_j)_i`, and `sum_i e_ij = phi_j' M phi_j = 1`. For a
/// diagonal `M` this is `m_i phi_ij^2 >= 0`; a non-diagonal `M` (a point mass
/// on a lever arm) can give slightly negative shares to coordinates coupled
/// only through inertia, and the column sum stays 1.
///
/// # Examples
///
/// ```
/// use lumped_model::modal;
/// use nalgebra::DMatrix;
///
/// // two equal masses, wall - k - m - k - m (fixed-free chain)
/// let m = DMatrix::identity(2, 2);
/// let k = DMatrix::from_row_slice(2, 2, &[2.0, -1.0, -1.0, 1.0]);
/// let modes = modal::undamped(&m, &k)?;
/// let w = modes.angular_frequencies();
/// assert!((w[0] - (1.5 - 1.25_f64.sqrt()).sqrt()).abs() < 1e-12);
/// assert_eq!(modes.dominant(1), Some(0)); // the higher mode lives in the first mass
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct UndampedModes {
    omega: DVector<f64>,
    shapes: DMatrix<f64>,
    shares: DMatrix<f64>,
    rigid: Vec<RigidMode>,
    names: Option<Vec<String>>,
}

/// A rigid-body mode and why it is one: the elimination of `K` left no
/// stiffness on `coordinate` once the coordinates eliminated before it were
/// held (a set of coordinates that no spring ties to the ground).
///
/// # Examples
///
/// ```
/// use lumped_model::modal;
/// use nalgebra::DMatrix;
///
/// // two masses joined by a spring, nothing to the ground: one rigid mode
/// let k = DMatrix::from_row_slice(2, 2, &[1.0, -1.0, -1.0, 1.0]);
/// let modes = modal::undamped(&DMatrix::identity(2, 2), &k)?;
/// let rigid = &modes.rigid_modes()[0];
/// assert_eq!(rigid.mode(), 0);
/// assert!(rigid.coordinate() < 2);
/// assert_eq!(rigid.pivot(), 0.0); // exactly: the row sums of K are zero
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidMode {
    mode: usize,
    coordinate: usize,
    pivot: f64,
}

impl RigidMode {
    /// Index of the mode (rigid modes come first, at 0 rad/s).
    pub fn mode(&self) -> usize {
        self.mode
    }

    /// The coordinate whose pivot in the elimination of `K` vanished.
    pub fn coordinate(&self) -> usize {
        self.coordinate
    }

    /// The pivot left on that coordinate (N/m or the model's unit): zero, or
    /// within the rounding of its diagonal entry of `K`, where it was set to zero.
    pub fn pivot(&self) -> f64 {
        self.pivot
    }
}

/// Undamped modes of the mass matrix `m` and stiffness matrix `k`.
///
/// `K` may be singular (rigid-body modes, reported as exactly 0 Hz and listed
/// by [`UndampedModes::rigid_modes`]) but not indefinite; rigidity is decided
/// on `K` (see [`RIGID_BODY_TOLERANCE`]).
///
/// # Errors
///
/// [`Error::Shape`] with `"M"` or `"K"`, [`Error::NonFinite`],
/// [`Error::NotSymmetric`], [`Error::NotPositiveDefinite`] with `what: "M"`
/// for a singular or indefinite mass matrix and with `what: "K"` when a
/// pivot of `K` is clearly negative (see [`RIGID_BODY_TOLERANCE`]),
/// [`Error::NonFinite`] with
/// `what: "M^-1 K"` when the reduced stiffness overflows (a mass tiny against
/// its springs), [`Error::NoConvergence`] if the eigensolver stalls.
///
/// # Algorithm
///
/// Cholesky factorization of `M` (skipped for a diagonal `M`, whose root is
/// its square root) and a factor `K = F F'` that reveals the rank of `K`:
/// for a diagonally dominant `K` (springs between coordinates and to the
/// ground) by Ye's elimination on the off-diagonal entries and the diagonal
/// excesses, which keeps the small relative errors of the data (Ye, Math.
/// Comp. 77, 2008); otherwise by symmetric elimination with diagonal
/// pivoting; its zero pivots are the rigid-body modes. The symmetric
/// eigenproblem of `L^-1 K L^-T` is solved by Householder tridiagonalization
/// and implicit QR (nalgebra's `SymmetricEigen`, or with the cargo feature
/// `large-modal` faer's divide-and-conquer solver from 128 coordinates on,
/// about 3x faster there), whose error is about `eps max(omega^2)` on each
/// eigenvalue. When `L^-1 K L^-T` is tridiagonal (a diagonal `M` and a `K`
/// with no entry beyond its first off-diagonals: a chain of masses
/// numbered along its springs), it skips the reduction: implicit QL for the
/// frequencies and inverse iteration for the shapes, `O(n^2)` (a chain of
/// 1000 masses: 27x faster than the dense path), with the same accuracy;
/// it falls back to the dense path when many frequencies lie within
/// `1e-3 max(omega^2)` of each other (the re-orthogonalization would cost
/// `O(n^3)`) or an iteration does not converge. For a graded model (up to 100 coordinates: pivots of `K` over
/// the masses of their coordinates spread over more than three decades; at
/// any size: a spectrum over more than ten decades), the frequencies are
/// instead the singular
/// values of `L^-1 F` by one-sided Jacobi rotations, each with a small
/// relative error (Demmel and Veselić, SIAM J. Matrix Anal. Appl. 13,
/// 1992), and the shapes `L^-T` times its left singular vectors
/// (Golub and Van Loan, *Matrix Computations*, 4th ed., sections 8.4, 8.6.3
/// and 8.7.2).
///
/// # Examples
///
/// ```
/// use lumped_model::{Error, modal};
/// use nalgebra::DMatrix;
///
/// // a free-free pair: one rigid-body mode at 0 Hz
/// let m = DMatrix::identity(2, 2);
/// let k = DMatrix::from_row_slice(2, 2, &[1.0, -1.0, -1.0, 1.0]);
/// let modes = modal::undamped(&m, &k)?;
/// assert_eq!(modes.frequencies_hz()[0], 0.0);
/// assert!((modes.angular_frequencies()[1] - 2.0_f64.sqrt()).abs() < 1e-12);
///
/// let err = modal::undamped(&m, &-k).unwrap_err();
/// assert_eq!(err, Error::NotPositiveDefinite { what: "K" });
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn undamped(m: &DMatrix<f64>, k: &DMatrix<f64>) -> Result<UndampedModes> {
    let n = checked::mass_order(m)?;
    checked::matrix("K", k, n, n)?;
    check::symmetric("K", k)?;
    let root = MassRoot::new(m, cholesky_spd("M", m)?);
    modes(m, k, &root)
}

/// The modes of checked `M`, `K` with the factor `root` of `M`: the
/// symmetric eigenproblem of `L^-1 K L^-T` and the shapes `L^-T Z`.
///
/// This is the only `O(n^3)` work besides the factorization of `M` (done
/// once, by the caller): one eigendecomposition, and for a non-diagonal `M`
/// two triangular solves for the reduction, one for the shapes and one
/// product for the energy shares.
fn modes(m: &DMatrix<f64>, k: &DMatrix<f64>, root: &MassRoot) -> Result<UndampedModes> {
    modes_with(m, k, root, Backend::for_order(k.nrows()))
}

/// A model is graded when the pivots of `K`, each over the mass of its
/// coordinate (`d_s / M_pp`, the squared frequency each coordinate brings),
/// spread wider than this: a soft mount under a stiff part, stiffnesses or
/// masses over many decades. Its modes come from the one-sided Jacobi path;
/// the symmetric QR path, whose error is about `eps max(omega^2)` on every
/// eigenvalue, would lose the low modes' digits. A uniform chain spreads by
/// a factor of about 2 and stays on QR.
const GRADED_SPREAD: f64 = 1e3;

/// Graded models up to this order take the Jacobi path (a few times the
/// cost of QR at this order; beyond it the cost outweighs the accuracy).
const JACOBI_MAX_ORDER: usize = 100;

/// At any order, a QR spectrum wider than this ratio of eigenvalues
/// (`omega^2`) is redone on the Jacobi path: QR's error would exceed a
/// millionth of the lowest eigenvalue.
const GRADED_RATIO: f64 = 1e-10;

/// Spread of the pivots of `K` over the masses of their coordinates (see
/// [`GRADED_SPREAD`]); 1 without positive pivots.
fn pivot_spread(m: &DMatrix<f64>, stiffness: &StiffnessFactor) -> f64 {
    let (low, high) = stiffness
        .pivots
        .iter()
        .map(|&(p, d)| d / m[(p, p)])
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
    if high > 0.0 { high / low } else { 1.0 }
}

/// [`modes`] with the eigensolver `backend` (for the QR path).
fn modes_with(
    m: &DMatrix<f64>,
    k: &DMatrix<f64>,
    root: &MassRoot,
    backend: Backend,
) -> Result<UndampedModes> {
    let stiffness = StiffnessFactor::new(k)?;
    let graded = pivot_spread(m, &stiffness) > GRADED_SPREAD;
    let qr = if graded && k.nrows() <= JACOBI_MAX_ORDER {
        None
    } else {
        qr_modes(k, root, &stiffness, backend)?
    };
    let (omega, mut shapes) = match qr {
        Some(modes) => modes,
        None => jacobi_modes(root, &stiffness)?,
    };
    root.to_shapes(&mut shapes)?;
    normalize_sign(&mut shapes);
    let shares = root.energy_shares(m, &shapes);
    let rigid = stiffness
        .null_pivots
        .iter()
        .enumerate()
        .map(|(mode, &(coordinate, pivot))| RigidMode {
            mode,
            coordinate,
            pivot,
        })
        .collect();
    Ok(UndampedModes {
        omega,
        shapes,
        shares,
        rigid,
        names: None,
    })
}

/// Angular frequencies (ascending, rigid modes exactly 0) and the
/// eigenvectors `Z` of `L^-1 K L^-T`, from the singular values and left
/// singular vectors of `G = L^-1 F`: one-sided Jacobi on the columns of `G'`.
fn jacobi_modes(
    root: &MassRoot,
    stiffness: &StiffnessFactor,
) -> Result<(DVector<f64>, DMatrix<f64>)> {
    let g = root.solve_lower(&stiffness.factor)?;
    let n = g.nrows();
    let rigid = n - stiffness.rank();
    let (z, sigma) = if stiffness.rank() == 0 {
        (DMatrix::identity(n, n), vec![0.0; n])
    } else {
        orthogonalize_columns(&g.transpose())?
    };
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| sigma[a].total_cmp(&sigma[b]));
    let omega = DVector::from_fn(n, |j, _| if j < rigid { 0.0 } else { sigma[order[j]] });
    squares_finite(&omega)?;
    Ok((omega, z.select_columns(&order)))
}

/// The symmetric eigenproblem of `L^-1 K L^-T` by `backend`, the rigid
/// modes (as many as `K`'s rank says) set to 0; `None` when the spectrum
/// is graded beyond [`GRADED_RATIO`].
fn qr_modes(
    k: &DMatrix<f64>,
    root: &MassRoot,
    stiffness: &StiffnessFactor,
    backend: Backend,
) -> Result<Option<(DVector<f64>, DMatrix<f64>)>> {
    let eigen = eigen::decompose(root.reduce(k)?, backend)?;
    let order = ascending(&eigen.values);
    let n = order.len();
    let rigid = n - stiffness.rank();
    let top = eigen.values.amax();
    if order[rigid..]
        .iter()
        .any(|&j| eigen.values[j] <= GRADED_RATIO * top)
    {
        return Ok(None);
    }
    let omega = DVector::from_fn(n, |j, _| {
        if j < rigid {
            0.0
        } else {
            eigen.values[order[j]].sqrt()
        }
    });
    Ok(Some((omega, eigen.vectors.select_columns(&order))))
}

/// Indices of `values` in ascending order.
fn ascending(values: &DVector<f64>) -> Vec<usize> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    order
}

/// Fails with [`Error::NonFinite`] (`what: "M^-1 K"`) when some `omega^2`
/// overflows (a tiny mass on a stiff spring).
fn squares_finite(omega: &DVector<f64>) -> Result<()> {
    match omega.iter().position(|w| !(w * w).is_finite()) {
        None => Ok(()),
        Some(j) => Err(Error::NonFinite {
            what: "M^-1 K",
            row: j,
            col: j,
        }),
    }
}

/// The factor `L` of `M = L L'`, kept diagonal when `M` is (the common
/// case of point masses on their own coordinates), so that a model with a
/// thousand coordinates pays only for the eigensolver.
enum MassRoot {
    /// `L = diag(sqrt(m_i))`.
    Diagonal(DVector<f64>),
    /// Lower-triangular Cholesky factor.
    Full(DMatrix<f64>),
}

impl MassRoot {
    /// The root of `m` from its (checked) Cholesky factorization, taken over
    /// without a copy.
    fn new(m: &DMatrix<f64>, chol: Cholesky<f64, Dyn>) -> Self {
        if checked::is_diagonal(m) {
            Self::Diagonal(chol.l_dirty().diagonal())
        } else {
            Self::Full(chol.unpack())
        }
    }

    /// `L^-1 F`.
    fn solve_lower(&self, f: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        let g = match self {
            Self::Diagonal(sqrt) => {
                DMatrix::from_fn(f.nrows(), f.ncols(), |i, j| f[(i, j)] / sqrt[i])
            }
            Self::Full(l) => l
                .solve_lower_triangular(f)
                .ok_or(Error::NotPositiveDefinite { what: "M" })?,
        };
        check::finite("M^-1 K", &g)?;
        Ok(g)
    }

    /// `L^-1 K L^-T`, symmetrized.
    ///
    /// Fails with [`Error::NonFinite`] (`what: "M^-1 K"`) when the reduction
    /// overflows (a tiny mass on a stiff spring): the eigensolver would not
    /// end on it.
    fn reduce(&self, k: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        let mut reduced = match self {
            Self::Diagonal(sqrt) => {
                DMatrix::from_fn(k.nrows(), k.ncols(), |i, j| k[(i, j)] / (sqrt[i] * sqrt[j]))
            }
            Self::Full(l) => {
                // L^-1 K L^-T = L^-1 (L^-1 K)' because K is symmetric; both
                // solves run in place on one copy of K.
                let mut x = k.clone();
                if !l.solve_lower_triangular_mut(&mut x) {
                    return Err(Error::NotPositiveDefinite { what: "M" });
                }
                x.transpose_mut();
                if !l.solve_lower_triangular_mut(&mut x) {
                    return Err(Error::NotPositiveDefinite { what: "M" });
                }
                x
            }
        };
        check::finite("M^-1 K", &reduced)?;
        symmetrize(&mut reduced);
        Ok(reduced)
    }

    /// Turns the eigenvectors `Z` into the mode shapes `L^-T Z`, in place.
    fn to_shapes(&self, z: &mut DMatrix<f64>) -> Result<()> {
        match self {
            Self::Diagonal(sqrt) => {
                for mut column in z.column_iter_mut() {
                    column.component_div_assign(sqrt);
                }
                Ok(())
            }
            Self::Full(l) => {
                if l.tr_solve_lower_triangular_mut(z) {
                    Ok(())
                } else {
                    Err(Error::NotPositiveDefinite { what: "M" })
                }
            }
        }
    }

    /// Energy shares `e_ij = phi_ij (M phi_j)_i`.
    fn energy_shares(&self, m: &DMatrix<f64>, shapes: &DMatrix<f64>) -> DMatrix<f64> {
        match self {
            Self::Diagonal(_) => DMatrix::from_fn(shapes.nrows(), shapes.ncols(), |i, j| {
                m[(i, i)] * shapes[(i, j)].powi(2)
            }),
            Self::Full(_) => shapes.component_mul(&(m * shapes)),
        }
    }
}

/// Makes the largest-magnitude entry of each shape positive, so that shapes
/// are reproducible across platforms and comparable with other tools.
fn normalize_sign(shapes: &mut DMatrix<f64>) {
    for mut col in shapes.column_iter_mut() {
        let pivot = col
            .iter()
            .copied()
            .fold(0.0_f64, |acc, x| if x.abs() > acc.abs() { x } else { acc });
        if pivot < 0.0 {
            col.neg_mut();
        }
    }
}

/// Undamped modes of a second-order model, with its coordinate names attached.
///
/// # Errors
///
/// The model checks of [`SecondOrderModel::physical`](crate::SecondOrderModel::physical)
/// (shapes, finiteness, symmetry, positive definite `M`, names), then as [`undamped`].
///
/// # Examples
///
/// ```
/// use lumped_model::{SecondOrderSystem, modal};
/// use nalgebra::DMatrix;
///
/// let sys = SecondOrderSystem::new(
///     DMatrix::from_row_slice(2, 2, &[100.0, 0.0, 0.0, 10.0]),
///     DMatrix::zeros(2, 2),
///     DMatrix::from_row_slice(2, 2, &[1e4, -1e4, -1e4, 1e5]),
/// )?
/// .with_coordinate_names(["body", "wheel"])?;
/// let modes = modal::undamped_of(&sys)?;
/// assert_eq!(modes.mode_for_name("body")?, 0);  // body bounce is the low mode
/// assert_eq!(modes.dominant_name(1), Some("wheel"));
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn undamped_of<S: SecondOrderModel + ?Sized>(model: &S) -> Result<UndampedModes> {
    // The model checks factor M once; the modes reuse that factor.
    let checked::CheckedModel {
        m,
        k,
        chol,
        coordinate_names,
        ..
    } = checked::CheckedModel::new(model)?;
    let root = MassRoot::new(&m, chol);
    let mut modes = modes(&m, &k, &root)?;
    modes.names = Some(coordinate_names);
    Ok(modes)
}

impl UndampedModes {
    /// Number of modes (the number of coordinates).
    pub fn len(&self) -> usize {
        self.omega.len()
    }

    /// Whether there are no modes (never, for a checked model; for completeness).
    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }

    /// Natural frequencies `omega_j` in rad/s, ascending.
    pub fn angular_frequencies(&self) -> &DVector<f64> {
        &self.omega
    }

    /// Natural frequencies `omega_j / (2 pi)` in Hz, ascending.
    ///
    /// ```
    /// # use lumped_model::modal; use nalgebra::DMatrix;
    /// let k = DMatrix::from_element(1, 1, (2.0 * std::f64::consts::PI * 5.0).powi(2));
    /// let modes = modal::undamped(&DMatrix::identity(1, 1), &k)?;
    /// assert!((modes.frequencies_hz()[0] - 5.0).abs() < 1e-12);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn frequencies_hz(&self) -> DVector<f64> {
        self.omega.map(hz_of_omega)
    }

    /// Mass-normalized mode shapes, one column per mode (`phi' M phi = I`);
    /// the largest-magnitude entry of each column is positive.
    pub fn shapes(&self) -> &DMatrix<f64> {
        &self.shapes
    }

    /// Shape of mode `mode`, or `None` past the last mode.
    ///
    /// ```
    /// # use lumped_model::modal; use nalgebra::DMatrix;
    /// let modes = modal::undamped(&DMatrix::identity(2, 2), &DMatrix::identity(2, 2))?;
    /// assert_eq!(modes.shape(1).map(|s| s.len()), Some(2));
    /// assert!(modes.shape(2).is_none());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn shape(&self, mode: usize) -> Option<DVectorView<'_, f64>> {
        (mode < self.len()).then(|| self.shapes.column(mode))
    }

    /// Kinetic-energy shares, `coordinates x modes`: `e_ij = phi_ij (M phi_j)_i`,
    /// each column summing to 1 (see the type documentation).
    pub fn energy_shares(&self) -> &DMatrix<f64> {
        &self.shares
    }

    /// Share of coordinate `coordinate` in the kinetic energy of mode `mode`.
    ///
    /// ```
    /// # use lumped_model::modal; use nalgebra::DMatrix;
    /// let modes = modal::undamped(&DMatrix::identity(2, 2), &DMatrix::from_diagonal_element(2, 2, 1.0))?;
    /// assert!(modes.energy_share(5, 0).is_none());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn energy_share(&self, coordinate: usize, mode: usize) -> Option<f64> {
        self.shares.get((coordinate, mode)).copied()
    }

    /// The coordinate with the largest energy share in mode `mode`.
    ///
    /// ```
    /// # use lumped_model::modal; use nalgebra::DMatrix;
    /// let k = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![4.0, 1.0]));
    /// let modes = modal::undamped(&DMatrix::identity(2, 2), &k)?;
    /// assert_eq!(modes.dominant(0), Some(1)); // the soft coordinate has the low mode
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn dominant(&self, mode: usize) -> Option<usize> {
        (mode < self.len()).then(|| self.shares.column(mode).imax())
    }

    /// Name of [`dominant`](Self::dominant) coordinate, when the modes came from a model.
    ///
    /// ```
    /// # use lumped_model::modal; use nalgebra::DMatrix;
    /// let modes = modal::undamped(&DMatrix::identity(1, 1), &DMatrix::identity(1, 1))?;
    /// assert_eq!(modes.dominant_name(0), None); // no names from bare matrices
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn dominant_name(&self, mode: usize) -> Option<&str> {
        let names = self.names.as_ref()?;
        names.get(self.dominant(mode)?).map(String::as_str)
    }

    /// The mode in which coordinate `coordinate` takes its largest energy
    /// share: how to find "the chassis bounce mode". Ties go to the lower mode.
    ///
    /// ```
    /// # use lumped_model::modal; use nalgebra::DMatrix;
    /// let k = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![4.0, 1.0]));
    /// let modes = modal::undamped(&DMatrix::identity(2, 2), &k)?;
    /// assert_eq!(modes.mode_for(0), Some(1));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn mode_for(&self, coordinate: usize) -> Option<usize> {
        (coordinate < self.shares.nrows()).then(|| self.shares.row(coordinate).transpose().imax())
    }

    /// [`mode_for`](Self::mode_for) by coordinate name.
    ///
    /// # Errors
    ///
    /// [`Error::UnknownName`] with `kind: "coordinate"` when no coordinate has
    /// that name (always, for modes computed from bare matrices).
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::{SecondOrderSystem, modal}; use nalgebra::DMatrix;
    /// let sys = SecondOrderSystem::new(DMatrix::identity(1, 1), DMatrix::zeros(1, 1), DMatrix::identity(1, 1))?
    ///     .with_coordinate_names(["y"])?;
    /// let modes = modal::undamped_of(&sys)?;
    /// assert_eq!(modes.mode_for_name("y")?, 0);
    /// assert!(modes.mode_for_name("theta").is_err());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn mode_for_name(&self, coordinate: &str) -> Result<usize> {
        self.coordinate_index(coordinate)
            .and_then(|i| self.mode_for(i))
            .ok_or_else(|| Error::UnknownName {
                kind: "coordinate",
                name: coordinate.to_owned(),
                known: self
                    .coordinate_names()
                    .map(<[String]>::to_vec)
                    .unwrap_or_default(),
            })
    }

    /// Coordinate names, when the modes came from a model.
    pub fn coordinate_names(&self) -> Option<&[String]> {
        self.names.as_deref()
    }

    /// Whether mode `mode` is a rigid-body mode (0 rad/s because `K` is
    /// singular); false past the last mode.
    ///
    /// ```
    /// # use lumped_model::modal; use nalgebra::DMatrix;
    /// let k = DMatrix::from_row_slice(2, 2, &[1.0, -1.0, -1.0, 1.0]);
    /// let modes = modal::undamped(&DMatrix::identity(2, 2), &k)?;
    /// assert!(modes.is_rigid(0) && !modes.is_rigid(1));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn is_rigid(&self, mode: usize) -> bool {
        mode < self.rigid.len()
    }

    /// The rigid-body modes, each with the reason (see [`RigidMode`]);
    /// empty for a grounded model.
    pub fn rigid_modes(&self) -> &[RigidMode] {
        &self.rigid
    }

    fn coordinate_index(&self, name: &str) -> Option<usize> {
        self.names.as_ref()?.iter().position(|n| n == name)
    }
}

/// A table, one line per mode: its index, its frequency in Hz (rigid-body
/// modes marked), and its dominant coordinates by kinetic-energy share (the
/// largest, and any other above a quarter, at most three), named when the
/// modes came from a model (`q0`, `q1`, ... otherwise).
///
/// # Examples
///
/// ```
/// use lumped_model::{SecondOrderSystem, modal};
/// use nalgebra::DMatrix;
///
/// // a free-free pair: a rigid mode, then both masses against each other
/// let k = DMatrix::from_row_slice(2, 2, &[1.0, -1.0, -1.0, 1.0]);
/// let sys = SecondOrderSystem::new(DMatrix::identity(2, 2), DMatrix::zeros(2, 2), k)?
///     .with_coordinate_names(["body", "wheel"])?;
/// let table = modal::undamped_of(&sys)?.to_string();
/// let lines: Vec<&str> = table.lines().collect();
/// assert!(lines[0].starts_with("mode"));
/// assert!(lines[1].contains("rigid"));
/// assert!(lines[2].contains("0.2251")); // sqrt(2) / 2 pi Hz
/// assert!(lines[2].contains("body 50.0%") && lines[2].contains("wheel 50.0%"));
/// # Ok::<(), lumped_model::Error>(())
/// ```
impl std::fmt::Display for UndampedModes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        const MAX_SHOWN: usize = 3;
        const SHOWN_SHARE: f64 = 0.25;
        writeln!(
            f,
            "{:>4}  {:>12}  {:<6}  dominant coordinates (kinetic-energy share)",
            "mode", "f [Hz]", ""
        )?;
        let hz = self.frequencies_hz();
        for j in 0..self.len() {
            let column = self.shares.column(j);
            let mut order: Vec<usize> = (0..column.len()).collect();
            order.sort_by(|&a, &b| column[b].total_cmp(&column[a]));
            let dominant = order
                .iter()
                .enumerate()
                .take_while(|&(rank, &i)| rank == 0 || column[i] >= SHOWN_SHARE)
                .take(MAX_SHOWN)
                .map(|(_, &i)| {
                    let name = self
                        .names
                        .as_ref()
                        .and_then(|names| names.get(i))
                        .cloned()
                        .unwrap_or_else(|| format!("q{i}"));
                    format!("{name} {:.1}%", 100.0 * column[i])
                })
                .collect::<Vec<_>>()
                .join(", ");
            let rigid = if self.is_rigid(j) { "rigid" } else { "" };
            writeln!(
                f,
                "{j:>4}  {:>12}  {rigid:<6}  {dominant}",
                crate::display::sig4(hz[j])
            )?;
        }
        Ok(())
    }
}

// The unit tests compare the two eigensolver backends.
#[cfg(all(test, feature = "large-modal"))]
mod tests {
    use approx::assert_relative_eq;
    use nalgebra::DMatrix;

    use super::*;

    /// A deterministic SPD matrix: the diagonal `diagonal(i)` plus small
    /// pseudo-random couplings `G G' / n` (eigenvalues below about 0.35).
    fn spd(n: usize, seed: u64, diagonal: impl Fn(usize) -> f64) -> DMatrix<f64> {
        let mut state = seed;
        let mut next = move || {
            // 64-bit LCG (Knuth's MMIX constants), top 53 bits to [-0.5, 0.5)
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let g = DMatrix::from_fn(n, n, |_, _| next());
        let mut a = &g * g.transpose() / n as f64;
        for i in 0..n {
            a[(i, i)] += diagonal(i);
        }
        symmetrize(&mut a);
        a
    }

    fn assert_backends_agree(m: &DMatrix<f64>, k: &DMatrix<f64>) {
        let n = k.nrows();
        assert!(n >= eigen::FAER_MIN_ORDER);
        let root = MassRoot::new(m, cholesky_spd("M", m).unwrap());
        let small = modes_with(m, k, &root, Backend::Nalgebra).unwrap();
        let large = modes_with(m, k, &root, Backend::Faer).unwrap();
        // the default choice at this order is faer
        assert_eq!(modes(m, k, &root).unwrap(), large);
        assert_relative_eq!(
            small.angular_frequencies().clone(),
            large.angular_frequencies().clone(),
            max_relative = 1e-10
        );
        let scale = large.shapes().amax();
        for j in 0..n {
            let (a, b) = (small.shapes().column(j), large.shapes().column(j));
            let sign = a.dot(&b).signum();
            let gap = (a - b * sign).amax();
            assert!(gap < 1e-10 * scale, "mode {j}: shapes differ by {gap:e}");
        }
    }

    #[test]
    fn faer_and_nalgebra_agree_with_a_coupled_mass_matrix() {
        // K's diagonal grows by 10 per coordinate against M's constant one:
        // well separated eigenvalues, so the shapes are defined up to sign
        let n = eigen::FAER_MIN_ORDER + 8;
        let m = spd(n, 7, |_| 1.0);
        let k = spd(n, 11, |i| 10.0 * (1.0 + i as f64));
        assert_backends_agree(&m, &k);
    }

    #[test]
    fn faer_and_nalgebra_agree_with_a_diagonal_mass_matrix() {
        let n = eigen::FAER_MIN_ORDER;
        let m = DMatrix::from_fn(
            n,
            n,
            |i, j| if i == j { 1.0 + 1e-3 * i as f64 } else { 0.0 },
        );
        assert_backends_agree(&m, &spd(n, 3, |i| 4.0 * (1.0 + i as f64)));
    }

    #[test]
    fn nalgebra_stays_below_the_threshold() {
        assert_eq!(
            Backend::for_order(eigen::FAER_MIN_ORDER - 1),
            Backend::Nalgebra
        );
        assert_eq!(Backend::for_order(eigen::FAER_MIN_ORDER), Backend::Faer);
    }
}
