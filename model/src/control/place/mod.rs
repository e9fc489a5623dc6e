//! Pole placement: `K` with `u = -K x` and `eig(A - B K)` the requested poles.
//!
//! One input: the unique gain by recursive unitary deflation of the
//! controller-Hessenberg form ([`deflation`]), accurate at fast sampling.
//! Several inputs: a robust assignment that also chooses the closed-loop
//! eigenvectors to keep them well conditioned (KNV0 or Tits–Yang, as SciPy's
//! `place_poles`, in [`robust`]). Both run on `A - sigma I`, `sigma` the mean
//! real part of the poles, and the result is verified: every requested pole
//! must be an eigenvalue of a matrix within a small relative distance of
//! `A - B K`, and the computed eigenvalues of `A - B K` must match the
//! requested ones.

mod deflation;
mod robust;

use nalgebra::{Complex, DMatrix};

use super::controllability::{Staircase, staircase};
use super::fmt_complex;
use crate::linalg::svd::{column_rank, condition_number, leading_right_singular_vectors};
use crate::linalg::{Order, eigenvalues, svd_failure};
use crate::{Error, Result, check};

type C64 = Complex<f64>;

/// How [`Place`] chooses the closed-loop eigenvectors when there are several
/// inputs (a single input leaves no choice).
///
/// # Examples
///
/// ```
/// use lumped_model::control::{Place, PlaceMethod};
/// assert_eq!(Place::default().method(), PlaceMethod::TitsYang);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PlaceMethod {
    /// Tits and Yang's update of two eigenvectors at a time, complex poles
    /// included (SciPy's default `"YT"`).
    #[default]
    TitsYang,
    /// Method 0 of Kautsky, Nichols and Van Dooren, one eigenvector at a
    /// time; real poles only (SciPy's `"KNV0"`).
    Knv0,
}

/// Settings of the pole placement: the acceptance tolerances of the final
/// check and, for several inputs, the eigenvector update.
///
/// [`Place::solve`] finds the gain `K` (`m x n`, feedback `u = -K x`) that
/// gives `A - B K` the requested eigenvalues. Neither the controllability
/// matrix nor the characteristic polynomial is formed (both lose every digit
/// when a plant is sampled at 0.5 ms and faster, so no Ackermann formula).
///
/// * One input: the gain is unique; it is found by unitary deflation of the
///   controller-Hessenberg form (G. S. Miminis and C. C. Paige, "An algorithm
///   for pole assignment of time invariant linear systems", Int. J. Control
///   35, 1982; P. Hr. Petkov, N. D. Christov, M. M. Konstantinov, "A
///   computational algorithm for pole assignment of linear single-input
///   systems", IEEE TAC 29, 1984).
/// * Several inputs: the gain is not unique; the one chosen makes the
///   eigenvector matrix `X` of `A - B K` well conditioned, which makes the
///   placed poles insensitive ([`PlaceMethod`]; J. Kautsky, N. K. Nichols,
///   P. Van Dooren, Int. J. Control 41, 1985; A. L. Tits, Y. Yang, IEEE TAC
///   41, 1996), as `scipy.signal.place_poles`. A pole may be repeated up to
///   `rank B` times. Dependent inputs are allowed (unlike SciPy): the
///   poles are placed with `r = rank B` independent combinations of them.
///
/// Every setting is validated by [`Place::solve`]: an invalid one is an
/// [`Error::InvalidArgument`] naming it.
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
    method: PlaceMethod,
    max_iterations: usize,
    convergence_tolerance: f64,
}

impl Default for Place {
    /// Backward tolerance `1e-10`, forward tolerance `1e-4` (relative),
    /// Tits–Yang with at most 30 sweeps and a convergence tolerance of
    /// `1e-3` (SciPy's defaults).
    fn default() -> Self {
        Self {
            backward_tolerance: 1e-10,
            forward_tolerance: 1e-4,
            method: PlaceMethod::TitsYang,
            max_iterations: 30,
            convergence_tolerance: 1e-3,
        }
    }
}

impl Place {
    /// Largest accepted `sigma_min(A - BK - p I) / (||A|| + ||B|| ||K|| + |p|)`
    /// for each requested pole `p` (Frobenius norms): how far `A - B K` may be
    /// from a matrix that has `p` as an exact eigenvalue, relative to the data.
    /// Must be positive and finite.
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
    /// // a NaN tolerance is refused when solving, not ignored
    /// let nan = Place::default().with_backward_tolerance(f64::NAN);
    /// assert!(nan.solve(&one, &one, &[Complex::new(0.5, 0.0)]).is_err());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_backward_tolerance(mut self, tolerance: f64) -> Self {
        self.backward_tolerance = tolerance;
        self
    }

    /// Largest accepted `|achieved - requested| / max(1, |requested|)` between the
    /// computed eigenvalues of `A - B K` and the requested poles. Multiple poles
    /// of a single-input system are sensitive (a triple pole moves by about
    /// `eps^(1/3)`), hence the loose default. Must be positive and finite.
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
        self.forward_tolerance = tolerance;
        self
    }

    /// The eigenvector update used with several inputs.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::{Place, PlaceMethod};
    /// assert_eq!(Place::default().with_method(PlaceMethod::Knv0).method(), PlaceMethod::Knv0);
    /// ```
    pub fn with_method(mut self, method: PlaceMethod) -> Self {
        self.method = method;
        self
    }

    /// Most sweeps of the eigenvector update (SciPy's `maxiter`); at least 1.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::Place;
    /// assert_eq!(Place::default().with_max_iterations(100).max_iterations(), 100);
    /// ```
    pub fn with_max_iterations(mut self, iterations: usize) -> Self {
        self.max_iterations = iterations;
        self
    }

    /// The update stops when a sweep changes `|det X|` by less than this
    /// fraction (SciPy's `rtol`); finite, in `[0, 1]` (0 runs every sweep).
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::Place;
    /// let p = Place::default().with_convergence_tolerance(1e-6);
    /// assert!((p.convergence_tolerance() - 1e-6).abs() < 1e-22);
    /// ```
    pub fn with_convergence_tolerance(mut self, tolerance: f64) -> Self {
        self.convergence_tolerance = tolerance;
        self
    }

    /// The backward tolerance.
    pub fn backward_tolerance(&self) -> f64 {
        self.backward_tolerance
    }

    /// The forward tolerance.
    pub fn forward_tolerance(&self) -> f64 {
        self.forward_tolerance
    }

    /// The eigenvector update method.
    pub fn method(&self) -> PlaceMethod {
        self.method
    }

    /// The most sweeps of the update.
    pub fn max_iterations(&self) -> usize {
        self.max_iterations
    }

    /// The convergence tolerance of the update.
    pub fn convergence_tolerance(&self) -> f64 {
        self.convergence_tolerance
    }

    /// Places the poles of `A - B K`.
    ///
    /// # Errors
    ///
    /// * [`Error::InvalidArgument`] naming the setting (`"backward_tolerance"`,
    ///   `"forward_tolerance"`, `"max_iterations"`, `"convergence_tolerance"`)
    ///   that is out of range, and when the number of poles is not `n`, a pole
    ///   is not finite, a complex pole comes without its conjugate, a pole is
    ///   repeated more than `rank B` times (naming it as given), or
    ///   [`PlaceMethod::Knv0`] gets complex poles;
    /// * [`Error::Shape`] when `A` is not square or `B` has a wrong number of rows;
    /// * [`Error::NonFinite`] on NaN or infinity in `A` or `B`;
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
    ///
    /// // two inputs: a double pole, with a well-conditioned eigenvector matrix
    /// let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 2.0, 3.0]);
    /// let b = DMatrix::from_row_slice(3, 2, &[0.0, 0.0, 1.0, 0.0, 0.0, 1.0]);
    /// let poles = [Complex::new(-1.0, 0.0), Complex::new(-1.0, 0.0), Complex::new(-2.0, 0.0)];
    /// let placed = Place::default().solve(&a, &b, &poles)?;
    /// assert_eq!(placed.gain().shape(), (2, 3));
    /// assert!(placed.max_error() < 1e-12);
    /// assert!(placed.eigenvector_condition().is_some_and(|c| c < 10.0));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn solve(
        &self,
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        poles: &[Complex<f64>],
    ) -> Result<Placement> {
        self.validate()?;
        let n = check::square("A", a)?;
        check::shape("B", b, n, b.ncols())?;
        check::finite("A", a)?;
        check::finite("B", b)?;
        let poles = checked_poles(poles, n)?;
        let m = b.ncols();
        if n == 0 {
            return Ok(Placement {
                gain: DMatrix::zeros(m, 0),
                poles: Vec::new(),
                max_error: 0.0,
                condition: None,
                iterations: 0,
            });
        }
        if m == 0 {
            return Err(Error::Uncontrollable {
                reason: "B has no columns: no pole can be moved".to_owned(),
            });
        }
        // Work on A - sigma I with sigma the centroid of the poles: a plant sampled
        // fast has A = I + ts Ac + ..., and subtracting the identity part first
        // (exactly, by Sterbenz' lemma, for entries near sigma) keeps the digits of
        // ts Ac that the assignment and the final check depend on.
        let sigma = poles.iter().map(|p| p.re).sum::<f64>() / n as f64;
        let a_shift = a - DMatrix::identity(n, n) * sigma;
        let shifted: Vec<C64> = poles.iter().map(|p| C64::new(p.re - sigma, p.im)).collect();
        let st = staircase(&a_shift, b)?;
        if st.controllable_dim() < n {
            return Err(uncontrollable_modes(&st, sigma)?);
        }
        // Dependent inputs: place with the independent combinations B V_r
        // (B = U S V', V_r the leading r columns of V), then K = V_r K_r,
        // since B V_r V_r' = B.
        let rank = if m == 1 { 1 } else { column_rank(b)? };
        let (b_eff, combinations) = if rank < m {
            let v = leading_right_singular_vectors(b, rank)?;
            (b * &v, Some(v))
        } else {
            (b.clone(), None)
        };
        let (gain, condition, iterations) = if rank == 1 {
            let st = if combinations.is_some() {
                staircase(&a_shift, &b_eff)?
            } else {
                st
            };
            // B is n x 1 with n > 0: the staircase keeps its one entry beta at (0, 0).
            let k_st = deflation::deflate(st.a(), st.b()[(0, 0)], &shifted)?;
            (k_st * st.transformation().transpose(), None, 0)
        } else {
            self.robust(&a_shift, &b_eff, &shifted, &poles)?
        };
        let gain = match combinations {
            Some(v) => v * gain,
            None => gain,
        };
        let mut placed = self.verify(&a_shift, b, gain, &shifted, &poles)?;
        placed.condition = condition;
        placed.iterations = iterations;
        for p in &mut placed.poles {
            p.re += sigma;
        }
        Ok(placed)
    }

    /// The multi-input assignment of the shifted pair; returns the gain and
    /// the condition number of the eigenvector matrix. `requested[j]` is the
    /// pole the caller asked for in place of `poles[j]`, named in errors.
    fn robust(
        &self,
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        poles: &[C64],
        requested: &[C64],
    ) -> Result<(DMatrix<f64>, Option<f64>, usize)> {
        let rank = b.ncols(); // full column rank here
        if let Some(j) =
            (0..poles.len()).find(|&j| poles.iter().filter(|q| **q == poles[j]).count() > rank)
        {
            let times = poles.iter().filter(|q| **q == poles[j]).count();
            return Err(Error::InvalidArgument {
                name: "poles",
                reason: format!(
                    "pole {} is requested {times} times, more than rank B = {rank}",
                    fmt_complex(requested[j])
                ),
            });
        }
        if self.method == PlaceMethod::Knv0 && poles.iter().any(|p| p.im != 0.0) {
            return Err(Error::InvalidArgument {
                name: "method",
                reason: "KNV0 places real poles only; use PlaceMethod::TitsYang".to_owned(),
            });
        }
        let ordered = robust::scipy_order(poles);
        let settings = robust::Loop {
            method: self.method,
            max_iterations: self.max_iterations,
            tolerance: self.convergence_tolerance,
        };
        let result = robust::place(a, b, &ordered, &settings)?;
        let condition = condition_number(&result.eigenvectors)?;
        Ok((result.gain, Some(condition), result.iterations))
    }

    /// Fails with [`Error::InvalidArgument`] naming the first setting out of range.
    fn validate(&self) -> Result<()> {
        check::positive("backward_tolerance", self.backward_tolerance)?;
        check::positive("forward_tolerance", self.forward_tolerance)?;
        if self.max_iterations == 0 {
            return Err(Error::InvalidArgument {
                name: "max_iterations",
                reason: "at least one sweep is needed".to_owned(),
            });
        }
        let t = self.convergence_tolerance;
        if !(0.0..=1.0).contains(&t) {
            return Err(Error::InvalidArgument {
                name: "convergence_tolerance",
                reason: format!("must lie in [0, 1], got {t}"),
            });
        }
        Ok(())
    }

    /// Checks the closed loop of the shifted pair, returning the placement (with
    /// shifted poles) or a clear error naming the pole as requested
    /// (`requested[j]` for `poles[j]`).
    fn verify(
        &self,
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        gain: DMatrix<f64>,
        poles: &[C64],
        requested: &[C64],
    ) -> Result<Placement> {
        let closed = a - b * &gain;
        if !closed.iter().all(|v| v.is_finite()) {
            return Err(inaccurate("the gain overflowed".to_owned()));
        }
        let scale = a.norm() + b.norm() * gain.norm();
        let cl = closed.map(|v| C64::new(v, 0.0));
        for (p, asked) in poles.iter().zip(requested) {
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
                    fmt_complex(*asked)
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
            condition: None,
            iterations: 0,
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
/// assert_eq!((placed.eigenvector_condition(), placed.iterations()), (None, 0)); // one input
///
/// // two inputs on three states: the eigenvectors are chosen, and reported
/// let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.5, 0.2, 0.1]);
/// let b = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
/// let poles = [Complex::new(0.1, 0.0), Complex::new(0.2, 0.3), Complex::new(0.2, -0.3)];
/// let placed = Place::default().solve(&a, &b, &poles)?;
/// assert!(placed.eigenvector_condition().is_some_and(|c| (1.0..100.0).contains(&c)));
/// assert!(placed.iterations() >= 1);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    gain: DMatrix<f64>,
    poles: Vec<C64>,
    max_error: f64,
    condition: Option<f64>,
    iterations: usize,
}

impl Placement {
    /// The gain `K` (`m x n`) of the feedback `u = -K x`.
    pub fn gain(&self) -> &DMatrix<f64> {
        &self.gain
    }

    /// The computed eigenvalues of `A - B K`, in the order of the requested poles
    /// (each matched to the nearest requested one).
    pub fn achieved_poles(&self) -> &[Complex<f64>] {
        &self.poles
    }

    /// Largest `|achieved - requested| / max(1, |requested|)`.
    pub fn max_error(&self) -> f64 {
        self.max_error
    }

    /// The 2-norm condition number of the unit-column eigenvector matrix `X`
    /// of `A - B K` chosen by a multi-input placement (SciPy's `X`), which
    /// bounds the sensitivity of the placed poles (Bauer–Fike); `None` for a
    /// single input, whose gain leaves no choice of eigenvectors.
    pub fn eigenvector_condition(&self) -> Option<f64> {
        self.condition
    }

    /// Sweeps of the eigenvector update of a multi-input placement (0 for a
    /// single input, or when `B` is square and no update is needed).
    pub fn iterations(&self) -> usize {
        self.iterations
    }
}

/// The gain `K` (`m x n`, `u = -K x`) that gives `A - B K` the requested poles.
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
pub(super) fn inaccurate(detail: String) -> Error {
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
