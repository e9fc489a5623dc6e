//! Frequency response of a [`StateSpace`] on the imaginary axis or the unit
//! circle, and the [`FrequencyResponse`] type shared with second-order models.

use nalgebra::{Complex, DMatrix};

use super::names::position;
use super::second_order_form::SecondOrderForm;
use crate::linalg::hessenberg_transfer::HessenbergForm;
use crate::linalg::transfer::TransferForm;
use crate::{Error, Result, StateSpace, check};

/// The frequency response of a system with `p` outputs and `m` inputs at a
/// list of angular frequencies: one complex `p x m` matrix per frequency,
/// with the names of the outputs and inputs.
///
/// Built by [`StateSpace::frequency_response`] and by the
/// `frequency_response` of a second-order model. Magnitudes are absolute
/// (units of output per unit of input) or in dB (`20 log10 |G|`); phases in
/// degrees, unwrapped along the frequency list (consecutive values differ by
/// less than 180 degrees), starting in `(-180, 180]`.
///
/// # Examples
///
/// ```
/// use lumped_model::StateSpace;
/// use nalgebra::DMatrix;
///
/// // x' = -x + u, y = x: G(j omega) = 1 / (1 + j omega)
/// let sys = StateSpace::new(
///     DMatrix::from_element(1, 1, -1.0),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::zeros(1, 1),
/// )?;
/// let fr = sys.frequency_response(&[0.0, 1.0, 100.0])?;
/// assert_eq!(fr.omega(), [0.0, 1.0, 100.0]);
/// assert_eq!((fr.n_outputs(), fr.n_inputs()), (1, 1));
/// assert_eq!(fr.output_names(), ["y0"]);
/// assert_eq!(fr.input_names(), ["u0"]);
/// let corner = fr.at(1)[(0, 0)];
/// assert!((corner.re - 0.5).abs() < 1e-15 && (corner.im + 0.5).abs() < 1e-15);
/// assert!((fr.magnitude(0, 0)[1] - 0.5f64.sqrt()).abs() < 1e-15);
/// assert!((fr.magnitude_db(0, 0)[1] + 3.0103).abs() < 1e-4);
/// assert!((fr.phase_deg(0, 0)[1] + 45.0).abs() < 1e-12);
/// assert_eq!(fr.response(fr.output_index("y0")?, fr.input_index("u0")?)[1], corner);
/// assert!(fr.output_index("y1").is_err());
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyResponse {
    omega: Vec<f64>,
    values: Vec<DMatrix<Complex<f64>>>,
    output_names: Vec<String>,
    input_names: Vec<String>,
}

impl FrequencyResponse {
    /// Assembles a response; `values[k]` is the `p x m` matrix at `omega[k]`.
    pub(crate) fn new(
        omega: Vec<f64>,
        values: Vec<DMatrix<Complex<f64>>>,
        output_names: Vec<String>,
        input_names: Vec<String>,
    ) -> Self {
        debug_assert_eq!(omega.len(), values.len());
        Self {
            omega,
            values,
            output_names,
            input_names,
        }
    }

    /// The angular frequencies (rad/s), as given.
    pub fn omega(&self) -> &[f64] {
        &self.omega
    }

    /// Number of outputs `p`.
    pub fn n_outputs(&self) -> usize {
        self.output_names.len()
    }

    /// Number of inputs `m`.
    pub fn n_inputs(&self) -> usize {
        self.input_names.len()
    }

    /// Names of the outputs, in row order.
    pub fn output_names(&self) -> &[String] {
        &self.output_names
    }

    /// Names of the inputs, in column order.
    pub fn input_names(&self) -> &[String] {
        &self.input_names
    }

    /// The complex response of output `output` to input `input`, one value per frequency.
    ///
    /// # Panics
    ///
    /// When `output >= n_outputs()` or `input >= n_inputs()` (as indexing
    /// does); look indices up by name with
    /// [`output_index`](Self::output_index) and [`input_index`](Self::input_index).
    pub fn response(&self, output: usize, input: usize) -> Vec<Complex<f64>> {
        self.values.iter().map(|g| g[(output, input)]).collect()
    }

    /// The `p x m` response matrix at `omega[k]`.
    ///
    /// # Panics
    ///
    /// When `k >= omega().len()`.
    pub fn at(&self, k: usize) -> &DMatrix<Complex<f64>> {
        &self.values[k]
    }

    /// `|G|` of one output/input pair, one value per frequency.
    ///
    /// # Panics
    ///
    /// As [`response`](Self::response).
    pub fn magnitude(&self, output: usize, input: usize) -> Vec<f64> {
        self.values
            .iter()
            .map(|g| g[(output, input)].norm())
            .collect()
    }

    /// `20 log10 |G|` of one output/input pair (`-inf` where the response vanishes).
    ///
    /// # Panics
    ///
    /// As [`response`](Self::response).
    pub fn magnitude_db(&self, output: usize, input: usize) -> Vec<f64> {
        self.values
            .iter()
            .map(|g| 20.0 * g[(output, input)].norm().log10())
            .collect()
    }

    /// Phase of one output/input pair in degrees, unwrapped: the first value
    /// lies in `(-180, 180]`, each next one within 180 degrees of its
    /// predecessor (a multiple of 360 added), as MATLAB's `unwrap`.
    ///
    /// # Panics
    ///
    /// As [`response`](Self::response).
    pub fn phase_deg(&self, output: usize, input: usize) -> Vec<f64> {
        unwrapped_degrees(&self.response(output, input))
    }

    /// Row of the output called `name`.
    ///
    /// # Errors
    ///
    /// [`Error::UnknownName`] with `kind: "output"`, listing the outputs.
    pub fn output_index(&self, name: &str) -> Result<usize> {
        position("output", &self.output_names, name)
    }

    /// Column of the input called `name`.
    ///
    /// # Errors
    ///
    /// [`Error::UnknownName`] with `kind: "input"`, listing the inputs.
    pub fn input_index(&self, name: &str) -> Result<usize> {
        position("input", &self.input_names, name)
    }
}

/// A summary: the sizes, the names, the frequency range (rad/s and Hz) and,
/// for each output/input pair, the peak gain `|G|` and the frequency where
/// it occurs (the first sixteen pairs, then their count).
///
/// # Examples
///
/// ```
/// use lumped_model::StateSpace;
/// use nalgebra::DMatrix;
///
/// // m x'' + c x' + k x = u with wn = 20 rad/s, zeta = 0.01
/// let sys = StateSpace::new(
///     DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -400.0, -0.4]),
///     DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
///     DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
///     DMatrix::zeros(1, 1),
/// )?
/// .with_names(["x", "v"], ["force"], ["travel"])?;
/// let text = sys.frequency_response(&[1.0, 20.0, 100.0])?.to_string();
/// let lines: Vec<&str> = text.lines().collect();
/// assert_eq!(lines[0], "frequency response: 1 output, 1 input, 3 frequencies from 1.000 to 100.0 rad/s (0.1592 to 15.92 Hz)");
/// assert_eq!(lines[1], "  outputs: travel");
/// assert_eq!(lines[2], "  inputs:  force");
/// // at resonance |G| = 1 / (c wn) = 0.125
/// assert_eq!(lines[4], "  travel <- force: 0.1250 at 20.00 rad/s (3.183 Hz)");
/// # Ok::<(), lumped_model::Error>(())
/// ```
impl std::fmt::Display for FrequencyResponse {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::display::{count, names, sig4};
        use crate::units::hz_of_omega;
        const SHOWN: usize = 16;
        write!(
            f,
            "frequency response: {}, {}, {}",
            count(self.n_outputs(), "output", "outputs"),
            count(self.n_inputs(), "input", "inputs"),
            count(self.omega.len(), "frequency", "frequencies"),
        )?;
        let low = self.omega.iter().copied().fold(f64::INFINITY, f64::min);
        let high = self.omega.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if self.omega.is_empty() {
            writeln!(f)?;
        } else {
            writeln!(
                f,
                " from {} to {} rad/s ({} to {} Hz)",
                sig4(low),
                sig4(high),
                sig4(hz_of_omega(low)),
                sig4(hz_of_omega(high)),
            )?;
        }
        writeln!(f, "  outputs: {}", names(&self.output_names))?;
        writeln!(f, "  inputs:  {}", names(&self.input_names))?;
        let pairs = self.n_outputs() * self.n_inputs();
        if self.omega.is_empty() || pairs == 0 {
            return Ok(());
        }
        writeln!(f, "  peak |G| (output <- input):")?;
        for (shown, (i, j)) in (0..self.n_outputs())
            .flat_map(|i| (0..self.n_inputs()).map(move |j| (i, j)))
            .enumerate()
        {
            if shown == SHOWN {
                return writeln!(f, "  … ({pairs} pairs in all)");
            }
            // the first largest |G|; NaN never wins
            let (k, peak) = self
                .values
                .iter()
                .map(|g| g[(i, j)].norm())
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |best, (k, v)| {
                    if v > best.1 { (k, v) } else { best }
                });
            let w = self.omega[k];
            writeln!(
                f,
                "  {} <- {}: {} at {} rad/s ({} Hz)",
                self.output_names[i],
                self.input_names[j],
                sig4(peak),
                sig4(w),
                sig4(hz_of_omega(w)),
            )?;
        }
        Ok(())
    }
}

/// Phases in degrees with jumps of more than 180 degrees removed.
fn unwrapped_degrees(values: &[Complex<f64>]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::with_capacity(values.len());
    for z in values {
        let raw = z.im.atan2(z.re).to_degrees();
        let value = match out.last() {
            Some(&previous) => raw + 360.0 * ((previous - raw) / 360.0).round(),
            None => raw,
        };
        out.push(value);
    }
    out
}

/// The responses `at(omega[k])` at every frequency, or the error naming
/// every frequency at which `what` is singular (`at` returned `None`: the
/// system has a pole there, to working precision), all of them evaluated
/// first, so that one error lists every frequency to drop.
pub(crate) fn responses_at(
    omega: &[f64],
    what: &'static str,
    mut at: impl FnMut(f64) -> Option<DMatrix<Complex<f64>>>,
) -> Result<Vec<DMatrix<Complex<f64>>>> {
    let mut values = Vec::with_capacity(omega.len());
    let mut singular = Vec::new();
    for (k, &w) in omega.iter().enumerate() {
        match at(w) {
            Some(g) => values.push(g),
            None => singular.push(k),
        }
    }
    if singular.is_empty() {
        return Ok(values);
    }
    Err(Error::SingularFrequencies {
        what,
        omega: singular.iter().map(|&k| omega[k]).collect(),
        regular: omega.len() - singular.len(),
        indices: singular,
    })
}

impl StateSpace {
    /// The frequency response `G = C (sI - A)^-1 B + D` at the angular
    /// frequencies `omega` (rad/s): at `s = j omega` for a continuous system,
    /// at `z = exp(j omega ts)` for a discrete one.
    ///
    /// `A` is balanced (powers of two, exact) and reduced once to upper
    /// Hessenberg form `H = Q' A Q` by Householder reflections, with `B~ = Q' B`
    /// and `C~ = C Q`. At each frequency `(sI - H) X = B~` is solved by Gaussian
    /// elimination with partial pivoting between adjacent rows, which keeps the
    /// Hessenberg structure: `O(n^2)` operations per input instead of the
    /// `O(n^3)` of a dense solve. This is the method of SLICOT's TB05AD (A. J.
    /// Laub, "Efficient multivariable frequency response computations", IEEE
    /// TAC 26, 1981); it is backward stable, so a lightly damped resonance is
    /// resolved to the accuracy its conditioning allows. With no more outputs
    /// than inputs the rows `C~ (sI - H)^-1` are formed instead, by a forward
    /// substitution that runs alongside the elimination (`O(n^2)` per output,
    /// one pass over `H`, the triangular factor never stored). Outputs and
    /// inputs carry the system's names.
    ///
    /// For many frequencies (when it saves more than twice its `O(n^3)`
    /// setup) the response is also put in modal coordinates: the real Schur
    /// form is rotated to triangular, its eigenvectors found by back
    /// substitution, and the response summed over the poles, `O(n)` per
    /// frequency and pair, conjugate pairs as one real quadratic. Each such
    /// value carries a bound from the poles' condition numbers, and a
    /// frequency whose bound is not below `1e-10` of every entry (a response
    /// that cancels, far above the modes or between weakly coupled points)
    /// is solved on the Hessenberg form instead; a defective or nearly
    /// defective `A` keeps the Hessenberg form throughout.
    ///
    /// A discrete system is evaluated as `((z - 1) I - (A - I))^-1`, with
    /// `A - I` formed exactly before the reduction and `z - 1 = 2j sin(omega
    /// ts / 2) exp(j omega ts / 2)`: at `ts = 1e-9` near a 1 Hz mode, `z =
    /// exp(j omega ts)` alone would round away `-omega^2 ts^2 / 2` and lose
    /// `2e-7` of the response.
    ///
    /// A pivot of the elimination is judged against the size of the terms of
    /// its own row of `sI - H` (as they grow in the elimination), not against
    /// `||A||`: at `omega = 0` a system with poles at `-1e-8` and `-1e8` has the
    /// regular `G(0) = C A^-1 B`, and a Bode sweep may start there. The result
    /// never holds an infinity or a NaN.
    ///
    /// A continuous system whose `A` is exactly `[0 I; -Kt -Ct]` (states
    /// `[q; v]`: every physical or proper realization of a second-order
    /// model, a chain written out by hand), for any `B`, `C`, `D`, is
    /// solved on its coordinates instead when that costs fewer operations:
    /// `(s^2 I + s Ct + Kt) q = (s B1 + Ct B1 + B2) u`, the same matrix
    /// for `v` with `(s B2 - Kt B1) u`, and `y = C1 q + C2 v + D u`. The
    /// matrix is banded when the coordinates couple only to their
    /// neighbours (three diagonals for a chain): balanced by powers of two
    /// and factored by a banded LU with partial pivoting, `O(n b^2)` a
    /// frequency, with no `O(n^3)` reduction. Its pivots are judged against
    /// their rows' terms as in the second-order path below; a frequency
    /// where one is not clearly regular, or where `omega^2` nears the limits
    /// of the exponent range, is evaluated on the Hessenberg form as above,
    /// so singular frequencies are reported as they are for any system.
    ///
    /// Far above the modes the relative accuracy of the Hessenberg
    /// evaluation is that of `sI - A` perturbed at `eps |s|`: a transfer that
    /// falls off faster than the elimination's terms loses about `eps (omega
    /// / omega_n)^2` (the force on the second of two masses to the
    /// displacement of the first, `1 / omega^4`: `1e-10` at `1e4 omega_n`,
    /// `1.5e-8` at `1e6 omega_n`). The second-order path (`frequency_response`
    /// of a [`SecondOrderModel`](crate::SecondOrderModel)) solves `K - w^2 M +
    /// j w C` itself and keeps its digits there, and so does the evaluation
    /// on the coordinates of a system of the form above.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] (`"omega"`) for a negative or non-finite
    /// frequency; [`Error::SingularFrequencies`] when `sI - A` is singular to
    /// working precision at some frequencies (`s` at a pole on the imaginary
    /// axis, or on the unit circle): every frequency is evaluated first, and
    /// the error lists the singular ones (indices and values) and only those,
    /// so that the sweep without them succeeds; the shape and finiteness
    /// errors of [`StateSpace::new`] for an invalid system.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::StateSpace;
    /// use nalgebra::DMatrix;
    ///
    /// // m x'' + c x' + k x = u: receptance 1 / (k - m w^2 + j c w)
    /// let (m, c, k) = (2.0, 0.4, 800.0);
    /// let sys = StateSpace::new(
    ///     DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -k / m, -c / m]),
    ///     DMatrix::from_row_slice(2, 1, &[0.0, 1.0 / m]),
    ///     DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
    ///     DMatrix::zeros(1, 1),
    /// )?;
    /// let wn = (k / m).sqrt();
    /// let fr = sys.frequency_response(&[wn])?;
    /// // at resonance the receptance is 1 / (j c wn), phase -90 degrees
    /// assert!((fr.magnitude(0, 0)[0] * c * wn - 1.0).abs() < 1e-12);
    /// assert!((fr.phase_deg(0, 0)[0] + 90.0).abs() < 1e-9);
    /// assert!(sys.frequency_response(&[-1.0]).is_err());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn frequency_response(&self, omega: &[f64]) -> Result<FrequencyResponse> {
        self.checked()?;
        check::frequencies(omega)?;
        let second_order =
            SecondOrderForm::detect(self).filter(|form| form.cheaper_than_state_space(omega.len()));
        let values = match second_order {
            Some(mut form) => {
                // the Hessenberg form only for the frequencies the banded
                // solve does not vouch for (singular ones among them)
                let mut fallback = None;
                responses_at(omega, "sI - A", |w| {
                    form.transfer(w).or_else(|| {
                        let (hessenberg, work) = fallback.get_or_insert_with(|| {
                            let hessenberg = self.hessenberg_form();
                            let work = hessenberg.workspace();
                            (hessenberg, work)
                        });
                        hessenberg.transfer(Complex::new(0.0, w), work)
                    })
                })?
            }
            None => {
                let form = self.transfer_form(omega.len());
                let mut work = form.workspace();
                responses_at(omega, "sI - A", |w| {
                    let s = match self.ts {
                        Some(ts) => z_minus_one(w * ts),
                        None => Complex::new(0.0, w),
                    };
                    form.transfer(s, &mut work)
                })?
            }
        };
        Ok(FrequencyResponse::new(
            omega.to_vec(),
            values,
            self.output_names().to_vec(),
            self.input_names().to_vec(),
        ))
    }
}

/// `exp(j theta) - 1 = 2j sin(theta / 2) exp(j theta / 2)
/// = -2 sin^2(theta / 2) + j sin(theta)`, without the cancellation of
/// `cos(theta) - 1` (which keeps no digit of `-theta^2 / 2` below
/// `theta = 1e-8`).
pub(crate) fn z_minus_one(theta: f64) -> Complex<f64> {
    let half = (0.5 * theta).sin();
    Complex::new(-2.0 * half * half, theta.sin())
}

impl StateSpace {
    /// `A` balanced and reduced to Hessenberg form for repeated transfer
    /// evaluations (of `A - I` for a discrete system, see [`z_minus_one`]).
    pub(crate) fn hessenberg_form(&self) -> HessenbergForm {
        HessenbergForm::new(&self.a, &self.b, &self.c, &self.d, self.is_discrete())
    }

    /// The transfer forms for about `frequencies` evaluations: modal
    /// coordinates where they pay and are accurate, the Hessenberg form
    /// otherwise.
    pub(crate) fn transfer_form(&self, frequencies: usize) -> TransferForm {
        TransferForm::new(
            &self.a,
            &self.b,
            &self.c,
            &self.d,
            self.is_discrete(),
            frequencies,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn single_dof(m: f64, c: f64, k: f64) -> StateSpace {
        StateSpace::new(
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -k / m, -c / m]),
            DMatrix::from_row_slice(2, 1, &[0.0, 1.0 / m]),
            DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1.0]),
            DMatrix::zeros(2, 1),
        )
        .expect("valid")
    }

    #[test]
    fn single_dof_receptance_and_mobility_match_closed_form() -> Result<()> {
        let (m, c, k) = (3.0, 0.02, 1.2e4);
        let sys = single_dof(m, c, k);
        let omega: Vec<f64> = (0..200).map(|i| 0.5 * f64::from(i)).collect();
        let fr = sys.frequency_response(&omega)?;
        // the receptance alone (one output, one input) is solved by rows
        let receptance = sys.select(&[0], &[0])?.frequency_response(&omega)?;
        for (i, &w) in omega.iter().enumerate() {
            let want = Complex::new(1.0, 0.0) / Complex::new(k - m * w * w, c * w);
            let got = fr.at(i);
            assert!((got[(0, 0)] - want).norm() <= 1e-13 * want.norm(), "{w}");
            assert!(
                (receptance.at(i)[(0, 0)] - want).norm() <= 1e-13 * want.norm(),
                "{w}"
            );
            let mobility = want * Complex::new(0.0, w);
            assert!((got[(1, 0)] - mobility).norm() <= 1e-13 * mobility.norm().max(1e-300));
        }
        // through the resonance (zeta = 8e-6) the phase falls by 180 degrees without a jump
        let phase = fr.phase_deg(0, 0);
        assert!(phase[0].abs() < 1e-12 && (phase[199] + 180.0).abs() < 0.01);
        assert!(phase.windows(2).all(|p| p[1] <= p[0] + 1e-9));
        Ok(())
    }

    #[test]
    fn discrete_first_order_matches_closed_form() -> Result<()> {
        // x[k+1] = 0.5 x[k] + u[k], y = x + 2u: G(z) = 1 / (z - 0.5) + 2
        let one = DMatrix::from_element(1, 1, 1.0);
        let sys = StateSpace::new_discrete(
            DMatrix::from_element(1, 1, 0.5),
            one.clone(),
            one,
            DMatrix::from_element(1, 1, 2.0),
            0.1,
        )?;
        let omega = [0.0, 3.0, 10.0 * std::f64::consts::PI];
        let fr = sys.frequency_response(&omega)?;
        for (i, w) in omega.iter().enumerate() {
            let z = Complex::from_polar(1.0, w * 0.1);
            let want = Complex::new(1.0, 0.0) / (z - 0.5) + 2.0;
            assert!((fr.at(i)[(0, 0)] - want).norm() < 1e-15);
        }
        Ok(())
    }

    #[test]
    fn bad_frequencies_and_poles_on_the_axis_are_errors() {
        let undamped = single_dof(1.0, 0.0, 4.0);
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                undamped.frequency_response(&[1.0, bad]),
                Err(Error::InvalidArgument { name: "omega", .. })
            ));
        }
        // an undamped mode at 2 rad/s
        assert!(matches!(
            undamped.frequency_response(&[2.0]),
            Err(Error::SingularFrequencies { regular: 0, .. })
        ));
        assert!(undamped.frequency_response(&[2.0 + 1e-6]).is_ok());
    }

    #[test]
    fn extreme_frequencies_keep_their_digits() -> Result<()> {
        // far above every pole: G ~ b / (m (j w)^2) = -b / w^2; at 1e170
        // the pivots squared would overflow
        let mut sys = single_dof(1.0, 0.3, 5.0);
        sys.b *= 1e150;
        // two outputs and one input are solved by columns, the displacement
        // alone by rows
        let displacement = sys.select(&[0], &[0])?;
        for sys in [sys, displacement] {
            let fr = sys.frequency_response(&[1e100, 1e170])?;
            for (k, w) in [1e100_f64, 1e170].iter().enumerate() {
                let g = fr.at(k)[(0, 0)];
                assert!((g.re * w / 1e150 * w + 1.0).abs() < 1e-12, "{g}");
            }
        }
        Ok(())
    }

    #[test]
    fn phase_unwrapping_removes_full_turns() {
        let turns: Vec<Complex<f64>> = (0..40)
            .map(|i| Complex::from_polar(1.0, -0.3 * f64::from(i)))
            .collect();
        let phase = unwrapped_degrees(&turns);
        for (i, p) in phase.iter().enumerate() {
            assert!((p + 0.3 * i as f64 * 180.0 / std::f64::consts::PI).abs() < 1e-9);
        }
    }

    #[test]
    fn systems_without_states_and_with_huge_entries() -> Result<()> {
        let static_gain = StateSpace::new(
            DMatrix::zeros(0, 0),
            DMatrix::zeros(0, 1),
            DMatrix::zeros(1, 0),
            DMatrix::from_element(1, 1, 3.0),
        )?;
        let fr = static_gain.frequency_response(&[0.0, 5.0])?;
        assert_eq!(fr.at(1)[(0, 0)], Complex::new(3.0, 0.0));
        // time scaled by 2^600: G_scaled(j w) = G(j w / 2^600)
        let k = 2f64.powi(600);
        let base = single_dof(1.0, 0.5, 4.0);
        let scaled = StateSpace::new(&base.a * k, &base.b * k, base.c.clone(), base.d.clone())?;
        let got = scaled.frequency_response(&[1.5 * k])?;
        let want = base.frequency_response(&[1.5])?;
        assert!((got.at(0)[(0, 0)] - want.at(0)[(0, 0)]).norm() < 1e-14);
        // and by rows (one output)
        let got = scaled.select(&[0], &[0])?.frequency_response(&[1.5 * k])?;
        assert!((got.at(0)[(0, 0)] - want.at(0)[(0, 0)]).norm() < 1e-14);
        Ok(())
    }
}
