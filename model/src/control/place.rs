//! Pole placement for single-input systems by orthogonal deflation.
//!
//! Finds `K` (`1 x n`, `u = -K x`) with `eig(A - B K)` equal to the requested
//! poles. Neither the controllability matrix nor the characteristic polynomial
//! is formed (both lose every digit when a plant is sampled at 0.5 ms and
//! faster); instead:
//!
//! 1. the staircase reduction brings `(A, b)` to controller-Hessenberg form
//!    `(H, beta e1)` with orthogonal transformations;
//! 2. for each requested pole `l` in turn, the rows `2..` of `H - l I`, which a
//!    feedback cannot change, are reduced from the bottom by plane rotations
//!    (an RQ factorization); the first column `x` of the accumulated rotation
//!    `Z` spans the only eigenvector direction a closed loop with eigenvalue
//!    `l` can have, and the condition `(H - l I) x = b K x` fixes the
//!    feedback along `x`. The similarity `Z^H H Z` then splits off `l` in the
//!    leading position and leaves a smaller problem of the same
//!    controller-Hessenberg form (the recursive deflation of Miminis and
//!    Paige, 1982, and Petkov, Christov and Konstantinov, 1984);
//! 3. the deflation runs in complex arithmetic, so a conjugate pair needs no
//!    special case; the gain of a real plant with a conjugate-closed pole set
//!    is real and unique, and its real part is returned;
//! 4. the result is verified: every requested pole must be an eigenvalue of
//!    a matrix within a small relative distance of `A - B K`, and the computed
//!    eigenvalues of `A - B K` must match the requested ones.
//!
//! All of this runs on `A - sigma I` with `sigma` the mean real part of the
//! poles (the gain does not change): a plant sampled at 5 us is
//! `I + ts Ac + ...`, and removing the identity first keeps the digits of
//! `ts Ac`; the achieved poles are computed the same way, as
//! `sigma + eig(A - sigma I - B K)`.
//!
//! Every step is an orthogonal (unitary) transformation, so the computed gain
//! is exact for a plant within rounding of the given one.

use nalgebra::{Complex, DMatrix};

use super::controllability::{Staircase, staircase};
use super::fmt_complex;
use crate::linalg::{Order, eigenvalues, svd_failure};
use crate::{Error, Result, check};

type C64 = Complex<f64>;

/// Settings of the pole placement: the acceptance tolerances of the final check.
///
/// [`Place::solve`] finds the gain `K` (`1 x n`, feedback `u = -K x`) that
/// gives `A - B K` the requested eigenvalues, for a single-input pair. Neither
/// the controllability matrix nor the characteristic polynomial is formed
/// (both lose every digit when a plant is sampled at 0.5 ms and faster, so
/// no Ackermann formula): the staircase reduction brings `(A, b)` to
/// controller-Hessenberg form and the poles are assigned one at a time by
/// unitary deflation (G. S. Miminis and C. C. Paige, "An algorithm for pole
/// assignment of time invariant linear systems", Int. J. Control 35, 1982;
/// P. Hr. Petkov, N. D. Christov, M. M. Konstantinov, "A computational
/// algorithm for pole assignment of linear single-input systems", IEEE TAC
/// 29, 1984), in complex arithmetic so that conjugate pairs need no special
/// case. Everything runs on `A - sigma I`, `sigma` the mean real part of the
/// poles, which keeps the digits of `ts Ac` in `A = I + ts Ac + ...`. The
/// result is verified against both tolerances below.
///
/// # Examples
///
/// ```
/// use lumped_model::control::Place;
/// use nalgebra::{Complex, DMatrix};
///
/// let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0]);
/// let b = DMatrix::from_row_slice(2, 1, &[0.005, 0.1]);
/// let poles = [Complex::new(0.8, 0.1), Complex::new(0.8, -0.1)];
/// let placed = Place::default().solve(&a, &b, &poles)?;
/// assert!(placed.max_error() < 1e-12);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Place {
    backward_tolerance: f64,
    forward_tolerance: f64,
}

impl Default for Place {
    /// Backward tolerance `1e-10`, forward tolerance `1e-4` (relative).
    fn default() -> Self {
        Self {
            backward_tolerance: 1e-10,
            forward_tolerance: 1e-4,
        }
    }
}

impl Place {
    /// Largest accepted `sigma_min(A - BK - p I) / (||A|| + ||B|| ||K|| + |p|)`
    /// for each requested pole `p` (Frobenius norms): how far `A - B K` may be
    /// from a matrix that has `p` as an exact eigenvalue, relative to the data.
    ///
    /// Values that are not positive and finite are ignored.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::Place; use nalgebra::{Complex, DMatrix};
    /// let strict = Place::default().with_backward_tolerance(1e-12);
    /// assert!((strict.backward_tolerance() - 1e-12).abs() < 1e-30);
    /// let one = DMatrix::from_element(1, 1, 1.0);
    /// let placed = strict.solve(&one, &one, &[Complex::new(0.5, 0.0)])?;
    /// assert!((placed.gain()[(0, 0)] - 0.5).abs() < 1e-15);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_backward_tolerance(mut self, tolerance: f64) -> Self {
        if tolerance.is_finite() && tolerance > 0.0 {
            self.backward_tolerance = tolerance;
        }
        self
    }

    /// Largest accepted `|achieved - requested| / max(1, |requested|)` between the
    /// computed eigenvalues of `A - B K` and the requested poles. Multiple poles
    /// are sensitive (a triple pole moves by about `eps^(1/3)`), hence the
    /// loose default.
    ///
    /// Values that are not positive and finite are ignored.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::Place; use nalgebra::{Complex, DMatrix};
    /// let strict = Place::default().with_forward_tolerance(1e-8);
    /// assert!((strict.forward_tolerance() - 1e-8).abs() < 1e-24);
    /// let one = DMatrix::from_element(1, 1, 1.0);
    /// assert!(strict.solve(&one, &one, &[Complex::new(0.5, 0.0)])?.max_error() < 1e-8);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_forward_tolerance(mut self, tolerance: f64) -> Self {
        if tolerance.is_finite() && tolerance > 0.0 {
            self.forward_tolerance = tolerance;
        }
        self
    }

    /// The backward tolerance.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::Place;
    /// assert!(Place::default().backward_tolerance() > 0.0);
    /// ```
    pub fn backward_tolerance(&self) -> f64 {
        self.backward_tolerance
    }

    /// The forward tolerance.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::Place;
    /// assert!(Place::default().forward_tolerance() > 0.0);
    /// ```
    pub fn forward_tolerance(&self) -> f64 {
        self.forward_tolerance
    }

    /// Places the poles of `A - B K` for a single-input pair `(A, B)`.
    ///
    /// # Errors
    ///
    /// * [`Error::Shape`] when `A` is not square or `B` has a wrong number of rows;
    /// * [`Error::NonFinite`] on NaN or infinity in `A` or `B`;
    /// * [`Error::Unsupported`] when `B` has more than one column;
    /// * [`Error::InvalidArgument`] when the number of poles is not `n`, a pole is
    ///   not finite, or a complex pole comes without its conjugate;
    /// * [`Error::Uncontrollable`] when a mode cannot be moved (naming it), or
    ///   when the check of the result fails (a nearly uncontrollable pair).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::control::Place;
    /// use nalgebra::{Complex, DMatrix};
    ///
    /// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -0.5, 1.2]);
    /// let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    /// let poles = [Complex::new(0.2, 0.0), Complex::new(-0.1, 0.0)];
    /// let placed = Place::default().solve(&a, &b, &poles)?;
    /// // companion form, open loop z^2 + a1 z + a0 = z^2 - 1.2 z + 0.5, closed loop
    /// // z^2 + c1 z + c0 = (z - 0.2)(z + 0.1): K = [c0 - a0, c1 - a1]
    /// let k = placed.gain();
    /// assert!((k[(0, 0)] - (-0.02 - 0.5)).abs() < 1e-14);
    /// assert!((k[(0, 1)] - (1.2 - 0.1)).abs() < 1e-14);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn solve(
        &self,
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        poles: &[Complex<f64>],
    ) -> Result<Placement> {
        let n = checked_single_input(a, b)?;
        let poles = checked_poles(poles, n)?;
        if n == 0 {
            return Ok(Placement {
                gain: DMatrix::zeros(1, 0),
                poles: Vec::new(),
                max_error: 0.0,
            });
        }
        // Work on A - sigma I with sigma the centroid of the poles: a plant sampled
        // fast has A = I + ts Ac + ..., and subtracting the identity part first
        // (exactly, by Sterbenz' lemma, for entries near sigma) keeps the digits of
        // ts Ac that the deflation and the final check depend on.
        let sigma = poles.iter().map(|p| p.re).sum::<f64>() / n as f64;
        let a_shift = a - DMatrix::identity(n, n) * sigma;
        let shifted: Vec<C64> = poles.iter().map(|p| C64::new(p.re - sigma, p.im)).collect();
        let st = staircase(&a_shift, b)?;
        if st.controllable_dim() < n {
            return Err(uncontrollable_modes(&st, sigma)?);
        }
        // B is n x 1 with n > 0: the staircase keeps its one entry beta at (0, 0).
        let k_st = deflate(st.a(), st.b()[(0, 0)], &shifted)?;
        let gain = k_st * st.transformation().transpose();
        let mut placed = self.verify(&a_shift, b, gain, &shifted)?;
        for p in &mut placed.poles {
            p.re += sigma;
        }
        Ok(placed)
    }

    /// Checks the closed loop of the shifted pair, returning the placement (with
    /// shifted poles) or a clear error.
    fn verify(
        &self,
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        gain: DMatrix<f64>,
        poles: &[C64],
    ) -> Result<Placement> {
        let closed = a - b * &gain;
        if !closed.iter().all(|v| v.is_finite()) {
            return Err(inaccurate("the gain overflowed".to_owned()));
        }
        let scale = a.norm() + b.norm() * gain.norm();
        let cl = closed.map(|v| C64::new(v, 0.0));
        for p in poles {
            let shifted = &cl - DMatrix::<C64>::identity(cl.nrows(), cl.nrows()) * *p;
            let max_iterations = 100 * cl.nrows() + 1000;
            // Unordered: only the smallest value is needed, and nalgebra's
            // sorting would panic on a NaN.
            let sv = shifted
                .try_svd_unordered(false, false, f64::EPSILON, max_iterations)
                .ok_or_else(|| svd_failure(max_iterations))?
                .singular_values;
            let backward = sv.min() / (scale + p.norm());
            if backward.is_nan() || backward > self.backward_tolerance {
                return Err(inaccurate(format!(
                    "requested pole {} is not an eigenvalue of A - BK (relative backward error {backward:e})",
                    fmt_complex(*p)
                )));
            }
        }
        let achieved = match_poles(&eigenvalues(&closed, Order::AscendingReal)?, poles);
        let max_error = achieved.iter().zip(poles).fold(0.0_f64, |acc, (z, p)| {
            acc.max((z - p).norm() / p.norm().max(1.0))
        });
        if max_error.is_nan() || max_error > self.forward_tolerance {
            return Err(inaccurate(format!(
                "achieved poles differ from the requested ones by {max_error:e} (relative)"
            )));
        }
        Ok(Placement {
            gain,
            poles: achieved,
            max_error,
        })
    }
}

/// The result of a pole placement.
///
/// # Examples
///
/// ```
/// use lumped_model::control::Place;
/// use nalgebra::{Complex, DMatrix};
///
/// let a = DMatrix::from_element(1, 1, 1.5);
/// let b = DMatrix::from_element(1, 1, 2.0);
/// let placed = Place::default().solve(&a, &b, &[Complex::new(0.5, 0.0)])?;
/// assert!((placed.gain()[(0, 0)] - 0.5).abs() < 1e-15); // 1.5 - 2 k = 0.5
/// assert!((placed.achieved_poles()[0].re - 0.5).abs() < 1e-15);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    gain: DMatrix<f64>,
    poles: Vec<C64>,
    max_error: f64,
}

impl Placement {
    /// The gain `K` (`1 x n`) of the feedback `u = -K x`.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::Place; use nalgebra::{Complex, DMatrix};
    /// let one = DMatrix::from_element(1, 1, 1.0);
    /// let placed = Place::default().solve(&one, &one, &[Complex::new(0.0, 0.0)])?;
    /// assert!((placed.gain()[(0, 0)] - 1.0).abs() < 1e-15);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn gain(&self) -> &DMatrix<f64> {
        &self.gain
    }

    /// The computed eigenvalues of `A - B K`, in the order of the requested poles
    /// (each matched to the nearest requested one).
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::Place; use nalgebra::{Complex, DMatrix};
    /// let one = DMatrix::from_element(1, 1, 1.0);
    /// let placed = Place::default().solve(&one, &one, &[Complex::new(0.25, 0.0)])?;
    /// assert!((placed.achieved_poles()[0].re - 0.25).abs() < 1e-15);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn achieved_poles(&self) -> &[Complex<f64>] {
        &self.poles
    }

    /// Largest `|achieved - requested| / max(1, |requested|)`.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::Place; use nalgebra::{Complex, DMatrix};
    /// let one = DMatrix::from_element(1, 1, 1.0);
    /// let placed = Place::default().solve(&one, &one, &[Complex::new(0.25, 0.0)])?;
    /// assert!(placed.max_error() < 1e-15);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn max_error(&self) -> f64 {
        self.max_error
    }
}

/// The gain `K` (`1 x n`, `u = -K x`) that gives `A - B K` the requested poles.
///
/// Uses [`Place::default`]; see [`Place`] for the method and the checks.
///
/// # Errors
///
/// As [`Place::solve`].
///
/// # Examples
///
/// ```
/// use lumped_model::control::place;
/// use nalgebra::{Complex, DMatrix};
///
/// // mass on a spring, sampled: move both poles to 0.9 +- 0.1i
/// let a = DMatrix::from_row_slice(2, 2, &[0.995, 0.0998, -0.0998, 0.995]);
/// let b = DMatrix::from_row_slice(2, 1, &[0.005, 0.0998]);
/// let k = place(&a, &b, &[Complex::new(0.9, 0.1), Complex::new(0.9, -0.1)])?;
/// let cl = &a - &b * &k;
/// // trace and determinant of the closed loop match the requested pair
/// assert!((cl.trace() - 1.8).abs() < 1e-12);
/// assert!((cl.determinant() - 0.82).abs() < 1e-12);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn place(a: &DMatrix<f64>, b: &DMatrix<f64>, poles: &[Complex<f64>]) -> Result<DMatrix<f64>> {
    Ok(Place::default().solve(a, b, poles)?.gain)
}

/// Checks a single-input pair `(A, B)`; returns `n`.
fn checked_single_input(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<usize> {
    let n = check::square("A", a)?;
    check::shape("B", b, n, b.ncols())?;
    check::finite("A", a)?;
    check::finite("B", b)?;
    if b.ncols() != 1 {
        return Err(Error::Unsupported {
            reason: format!(
                "place assigns poles of single-input systems only (B has {} columns); \
                 for several inputs design with dlqr or place one input at a time",
                b.ncols()
            ),
        });
    }
    Ok(n)
}

/// The error naming the modes that the input of the staircase of
/// `(A - sigma I, B)` cannot move (in the coordinates of `A`).
fn uncontrollable_modes(st: &Staircase, sigma: f64) -> Result<Error> {
    let modes = st.uncontrollable_poles()?;
    let list: Vec<String> = modes.iter().map(|z| fmt_complex(z + sigma)).collect();
    Ok(Error::Uncontrollable {
        reason: format!(
            "the mode(s) at z = {} cannot be moved by the input (controllable subspace of dimension {} of {})",
            list.join(", "),
            st.controllable_dim(),
            st.a().nrows()
        ),
    })
}

/// The error of a placement that failed its final check.
fn inaccurate(detail: String) -> Error {
    Error::Uncontrollable {
        reason: format!(
            "pole placement failed its check: {detail}; the pair is nearly uncontrollable or the poles too sensitive"
        ),
    }
}

/// Validates the requested poles: `n` finite values, conjugate-closed; an
/// imaginary part at rounding level is set to zero.
fn checked_poles(poles: &[C64], n: usize) -> Result<Vec<C64>> {
    if poles.len() != n {
        return Err(Error::InvalidArgument {
            name: "poles",
            reason: format!(
                "{} poles requested for a system with {n} states",
                poles.len()
            ),
        });
    }
    if let Some(p) = poles
        .iter()
        .find(|p| !(p.re.is_finite() && p.im.is_finite()))
    {
        return Err(Error::InvalidArgument {
            name: "poles",
            reason: format!("pole {p} is not finite"),
        });
    }
    let snapped: Vec<C64> = poles.iter().map(snap_to_real).collect();
    match unpaired_pole(&snapped) {
        Some(p) => Err(Error::InvalidArgument {
            name: "poles",
            reason: format!("complex pole {} has no conjugate partner", fmt_complex(p)),
        }),
        None => Ok(snapped),
    }
}

/// `p` made real when its imaginary part is rounding (8 eps relative).
fn snap_to_real(p: &C64) -> C64 {
    if p.im.abs() <= 8.0 * f64::EPSILON * p.norm().max(1.0) {
        C64::new(p.re, 0.0)
    } else {
        *p
    }
}

/// The first complex pole left without a conjugate partner (to `1e-8`
/// relative) when each pole of positive imaginary part takes the first free
/// match among those of negative imaginary part.
fn unpaired_pole(poles: &[C64]) -> Option<C64> {
    let mut taken = vec![false; poles.len()];
    for p in poles.iter().filter(|p| p.im > 0.0) {
        let partner = (0..poles.len()).find(|&j| {
            !taken[j]
                && poles[j].im < 0.0
                && (poles[j] - p.conj()).norm() <= 1e-8 * p.norm().max(1.0)
        });
        match partner {
            Some(j) => taken[j] = true,
            None => return Some(*p),
        }
    }
    poles
        .iter()
        .zip(&taken)
        .find(|(p, taken)| p.im < 0.0 && !**taken)
        .map(|(p, _)| *p)
}

/// The recursive deflation on the controller-Hessenberg form `(h, beta e1)`;
/// returns the real gain row in the same coordinates.
fn deflate(h: &DMatrix<f64>, beta: f64, poles: &[C64]) -> Result<DMatrix<f64>> {
    let n = h.nrows();
    let mut h = h.map(|v| C64::new(v, 0.0));
    let mut b = DMatrix::<C64>::zeros(n, 1);
    b[(0, 0)] = C64::new(beta, 0.0);
    let mut z_acc = DMatrix::<C64>::identity(n, n);
    let mut f = DMatrix::<C64>::zeros(1, n);
    for (k, &lam) in poles.iter().enumerate() {
        let beta_k = b[(k, 0)];
        if beta_k.norm() == 0.0 {
            return Err(inaccurate(format!("the input lost its reach at step {k}")));
        }
        let size = n - k;
        let mut m = h.view((k, k), (size, size)).into_owned();
        for i in 0..size {
            m[(i, i)] -= lam;
        }
        // RQ from the bottom: zero m[j, j-1] rotating columns j-1, j
        let mut rotations = Vec::with_capacity(size.saturating_sub(1));
        for j in (1..size).rev() {
            let w = rotation(m[(j, j - 1)], m[(j, j)]);
            rotate_columns(&mut m, j - 1, w);
            rotations.push((k + j - 1, w));
        }
        f[(0, k)] = m[(0, 0)] / beta_k;
        for &(col, w) in &rotations {
            rotate_columns(&mut h, col, w);
            rotate_rows_adjoint(&mut h, col, w);
            rotate_rows_adjoint(&mut b, col, w);
            rotate_columns(&mut z_acc, col, w);
        }
    }
    let k = f * z_acc.adjoint();
    Ok(k.map(|v| v.re))
}

/// A unitary 2x2 `W` with `[p q] W = [0 r]`: `W = [q p*; -p q*] / r`.
fn rotation(p: C64, q: C64) -> [[C64; 2]; 2] {
    let r = (p.norm_sqr() + q.norm_sqr()).sqrt();
    if r == 0.0 {
        let one = C64::new(1.0, 0.0);
        let zero = C64::new(0.0, 0.0);
        return [[one, zero], [zero, one]];
    }
    [[q / r, p.conj() / r], [-p / r, q.conj() / r]]
}

/// `M[:, (c, c+1)] <- M[:, (c, c+1)] W`.
fn rotate_columns(m: &mut DMatrix<C64>, c: usize, w: [[C64; 2]; 2]) {
    for i in 0..m.nrows() {
        let (x, y) = (m[(i, c)], m[(i, c + 1)]);
        m[(i, c)] = x * w[0][0] + y * w[1][0];
        m[(i, c + 1)] = x * w[0][1] + y * w[1][1];
    }
}

/// `M[(c, c+1), :] <- W^H M[(c, c+1), :]`.
fn rotate_rows_adjoint(m: &mut DMatrix<C64>, c: usize, w: [[C64; 2]; 2]) {
    for j in 0..m.ncols() {
        let (x, y) = (m[(c, j)], m[(c + 1, j)]);
        m[(c, j)] = w[0][0].conj() * x + w[1][0].conj() * y;
        m[(c + 1, j)] = w[0][1].conj() * x + w[1][1].conj() * y;
    }
}

/// The computed eigenvalues reordered to follow the requested poles, pairing
/// the closest remaining pair first.
fn match_poles(achieved: &[C64], requested: &[C64]) -> Vec<C64> {
    let n = requested.len();
    let mut out = vec![C64::new(f64::NAN, f64::NAN); n];
    let mut free_a = vec![true; achieved.len()];
    let mut free_r = vec![true; n];
    for _ in 0..n.min(achieved.len()) {
        let mut best = (f64::INFINITY, 0, 0);
        for (i, z) in achieved.iter().enumerate().filter(|(i, _)| free_a[*i]) {
            for (j, p) in requested.iter().enumerate().filter(|(j, _)| free_r[*j]) {
                let d = (z - p).norm();
                if d < best.0 || best.0.is_infinite() {
                    best = (d, i, j);
                }
            }
        }
        let (_, i, j) = best;
        free_a[i] = false;
        free_r[j] = false;
        out[j] = achieved[i];
    }
    out
}
