//! Frequency response of a [`StateSpace`] on the imaginary axis or the unit
//! circle, and the [`FrequencyResponse`] type shared with second-order models.

use nalgebra::{Complex, DMatrix, Hessenberg};

use super::names::position;
use crate::linalg::complex_lu::ComplexLu;
use crate::linalg::{balance, power_of_two_near};
use crate::{Error, Result, StateSpace};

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

/// Fails with [`Error::InvalidArgument`] (`"omega"`) at the first frequency
/// that is negative or not finite.
pub(crate) fn check_frequencies(omega: &[f64]) -> Result<()> {
    match omega.iter().position(|w| !(w.is_finite() && *w >= 0.0)) {
        None => Ok(()),
        Some(k) => Err(Error::InvalidArgument {
            name: "omega",
            reason: format!(
                "omega[{k}] = {}: frequencies must be finite and non-negative (rad/s)",
                omega[k]
            ),
        }),
    }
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
    /// Far above the modes the relative accuracy is that of `sI - A`
    /// perturbed at `eps |s|`: a transfer that falls off faster than the
    /// elimination's terms loses about `eps (omega / omega_n)^2` (the force on
    /// the second of two masses to the displacement of the first, `1 /
    /// omega^4`: `1e-10` at `1e4 omega_n`, `1.5e-8` at `1e6 omega_n`). The
    /// second-order path (`frequency_response` of a
    /// [`SecondOrderModel`](crate::SecondOrderModel)) solves `K - w^2 M + j w C`
    /// itself and keeps its digits there.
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
        check_frequencies(omega)?;
        let form = HessenbergForm::new(self);
        let mut work = form.workspace();
        let values = responses_at(omega, "sI - A", |w| {
            let s = match self.ts {
                Some(ts) => z_minus_one(w * ts),
                None => Complex::new(0.0, w),
            };
            form.transfer(s, &mut work)
        })?;
        Ok(FrequencyResponse::new(
            omega.to_vec(),
            values,
            self.output_names().to_vec(),
            self.input_names().to_vec(),
        ))
    }
}

/// Whether `A` (continuous) or `I - A` (discrete), square and finite, is
/// singular to working precision: a pivot of its LU factors (partial
/// pivoting, on the matrix as given: no orthogonal reduction to round an
/// exact cancellation away) not above `1000 n eps` of its own row's terms,
/// the test of the second-order frequency response. A pole at `s = 0`
/// (`z = 1`) that the rounding of the eigenvalues may have moved off it.
///
/// A pole at `0` of a stiff `A` (a floating body on a 1e9 N/m part) comes
/// out of the QR iteration at `-6.5e-9` or `+1.6e-8` beside poles of
/// modulus `3e4`, either side of the axis by the sign of the rounding; the
/// stability tests ask this one as well.
pub(crate) fn singular_at_rest(a: &DMatrix<f64>, discrete: bool) -> bool {
    let n = a.nrows();
    let mut lu = ComplexLu::new(n);
    let shift = if discrete { 1.0 } else { 0.0 };
    lu.set_dynamic_stiffness(0.0, |i, j| {
        let v = if i == j { a[(i, j)] - shift } else { a[(i, j)] };
        (v, 0.0, 0.0)
    });
    !lu.factor()
}

/// `exp(j theta) - 1 = 2j sin(theta / 2) exp(j theta / 2)
/// = -2 sin^2(theta / 2) + j sin(theta)`, without the cancellation of
/// `cos(theta) - 1` (which keeps no digit of `-theta^2 / 2` below
/// `theta = 1e-8`).
pub(crate) fn z_minus_one(theta: f64) -> Complex<f64> {
    let half = (0.5 * theta).sin();
    Complex::new(-2.0 * half * half, theta.sin())
}

/// A system with `A` in upper Hessenberg form, scaled by a power of two
/// `scale` when its entries are far from one: `G(s) = C~ (s/scale I - H)^-1
/// B~/scale + D`.
///
/// For a discrete system the form is that of `A - I` (formed exactly from
/// `A`), and the variable is `z - 1`: `zI - A = (z - 1) I - (A - I)`, so that
/// near `z = 1` (a fast sampling, `A = I + O(ts)`) neither `z` nor `A`
/// rounds away the digits the difference carries.
pub(crate) struct HessenbergForm {
    n: usize,
    /// `H` row-major, so that row operations run over contiguous memory.
    h: Vec<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
    scale: f64,
    /// `sum_j |H_ij|` of each row: with `|s|` the size of the terms of row
    /// `i` of `sI - H`, against which its pivot is judged.
    row_sums: Vec<f64>,
}

/// Scratch space of one solve, reused across frequencies. Real and
/// imaginary parts are kept apart, so that the row operations vectorize.
pub(crate) struct Workspace {
    /// Rows of `U` (row-major `n x n`, upper triangle); only the
    /// column-by-column solve stores them.
    u_re: Vec<f64>,
    u_im: Vec<f64>,
    /// The row being eliminated (it carries the fill of earlier steps).
    a_re: Vec<f64>,
    a_im: Vec<f64>,
    /// Right-hand side rows, then the solution (row-major `n x m`).
    x_re: Vec<f64>,
    x_im: Vec<f64>,
    /// The size of the terms of each row of `U` (the column solve), and of
    /// the row being eliminated (the last entry, both solves).
    u_scale: Vec<f64>,
    /// The right-hand side of the row being eliminated.
    r_re: Vec<f64>,
    r_im: Vec<f64>,
    /// Partial sums of the forward substitution `U^T w_i = c_i`, one row
    /// of length `n` per output (row-major `p x n`).
    acc_re: Vec<f64>,
    acc_im: Vec<f64>,
    /// `C~ (sI - H)^-1 B~` of the row-by-row solve (row-major `p x m`).
    y_re: Vec<f64>,
    y_im: Vec<f64>,
}

impl Workspace {
    /// For `n` states, `m` inputs and `p` outputs, solved by rows
    /// ([`HessenbergForm::solve_rows`]) or by columns.
    fn new(n: usize, m: usize, p: usize, rows: bool) -> Self {
        let (u, x, acc) = if rows {
            (0, 0, p * n)
        } else {
            (n * n, n * m, 0)
        };
        Self {
            u_re: vec![0.0; u],
            u_im: vec![0.0; u],
            a_re: vec![0.0; n],
            a_im: vec![0.0; n],
            x_re: vec![0.0; x],
            x_im: vec![0.0; x],
            u_scale: vec![0.0; n + 1],
            r_re: vec![0.0; m],
            r_im: vec![0.0; m],
            acc_re: vec![0.0; acc],
            acc_im: vec![0.0; acc],
            y_re: vec![0.0; p * m],
            y_im: vec![0.0; p * m],
        }
    }
}

impl HessenbergForm {
    /// Balances and reduces a checked system.
    pub(crate) fn new(sys: &StateSpace) -> Self {
        let n = sys.n_states();
        let shifted;
        let a = if sys.is_discrete() {
            shifted = &sys.a - DMatrix::<f64>::identity(n, n);
            &shifted
        } else {
            &sys.a
        };
        let amax = a.amax();
        // scaled only far from one, so that ordinary systems keep every bit
        let scale = if (2f64.powi(-500)..=2f64.powi(500)).contains(&amax) {
            1.0
        } else {
            power_of_two_near(amax)
        };
        let (mut a, mut b, mut c) = (a / scale, &sys.b / scale, sys.c.clone());
        balance(&mut a, &mut b, &mut c);
        let (h, b, c) = if n == 0 {
            (a, b, c)
        } else {
            let (q, h) = Hessenberg::new(a).unpack();
            (h, q.transpose() * b, c * q)
        };
        let mut row_major = vec![0.0; n * n];
        for i in 0..n {
            // below the subdiagonal H is zero (Householder leaves rounding-free zeros)
            for j in i.saturating_sub(1)..n {
                row_major[i * n + j] = h[(i, j)];
            }
        }
        let row_sums = (0..n)
            .map(|i| {
                row_major[i * n..(i + 1) * n]
                    .iter()
                    .map(|v| v.abs())
                    .sum::<f64>()
            })
            .collect();
        Self {
            n,
            row_sums,
            h: row_major,
            b,
            c,
            d: sys.d.clone(),
            scale,
        }
    }

    /// Scratch space for [`transfer`](Self::transfer) on this system.
    pub(crate) fn workspace(&self) -> Workspace {
        let (m, p) = (self.b.ncols(), self.c.nrows());
        Workspace::new(self.n, m, p, p <= m)
    }

    /// `C~ (s/scale I - H)^-1 B~ + D`, or `None` when `sI - A` is singular to
    /// working precision; for a discrete system `s` is `z - 1` (see
    /// [`z_minus_one`]).
    ///
    /// With no more outputs than inputs the rows of `C~ (sI - H)^-1` are
    /// found in the same pass as the elimination ([`solve_rows`](Self::solve_rows),
    /// `U` never stored); otherwise the columns of `(sI - H)^-1 B~`
    /// ([`solve_columns`](Self::solve_columns)). Either costs `O(n^2)` per
    /// output or input, whichever are fewer.
    pub(crate) fn transfer(
        &self,
        s: Complex<f64>,
        work: &mut Workspace,
    ) -> Option<DMatrix<Complex<f64>>> {
        let (m, p) = (self.b.ncols(), self.c.nrows());
        if p <= m {
            self.solve_rows(s / self.scale, work)?;
        } else {
            self.solve_columns(s / self.scale, work)?;
            self.output_of_columns(work);
        }
        let (y_re, y_im) = (&work.y_re, &work.y_im);
        Some(DMatrix::from_fn(p, m, |i, j| {
            Complex::new(self.d[(i, j)] + y_re[i * m + j], y_im[i * m + j])
        }))
    }

    /// `Y = C~ X` from the columns `X` of [`solve_columns`](Self::solve_columns).
    fn output_of_columns(&self, work: &mut Workspace) {
        let (n, m, p) = (self.n, self.b.ncols(), self.c.nrows());
        for i in 0..p {
            for j in 0..m {
                let (mut re, mut im) = (0.0, 0.0);
                for k in 0..n {
                    let c = self.c[(i, k)];
                    re += c * work.x_re[k * m + j];
                    im += c * work.x_im[k * m + j];
                }
                (work.y_re[i * m + j], work.y_im[i * m + j]) = (re, im);
            }
        }
    }

    /// The row being eliminated starts as row 0 of `sI - H`, its right-hand
    /// side as row 0 of `B~` (`n > 0`).
    fn start_elimination(&self, s: Complex<f64>, w: &mut Workspace) {
        for (a, &v) in w.a_re.iter_mut().zip(&self.h[..self.n]) {
            *a = -v;
        }
        w.a_im.fill(0.0);
        w.a_re[0] += s.re;
        w.a_im[0] += s.im;
        for r in 0..self.b.ncols() {
            w.r_re[r] = self.b[(0, r)];
            w.r_im[r] = 0.0;
        }
    }

    /// Solves for `Y = C~ (s I - H)^-1 B~` into `work.y_re`, `work.y_im`
    /// (row-major `p x m`) in one pass of the elimination of
    /// [`solve_columns`](Self::solve_columns), `L^-1 (sI - H) = U`.
    ///
    /// `Y = W^T Z` with `Z = L^-1 B~` and `U^T W = C~^T`. Row `k` of `U` and
    /// of `Z` are final at step `k` of the elimination, and so is the `k`-th
    /// entry of each `w_i` in the forward substitution `U^T w_i = c_i`; the
    /// substitution's partial sums are updated with row `k` while it is in
    /// cache, and `U` is never stored or read back. The same pivots and the
    /// same singularity test as the column solve.
    fn solve_rows(&self, s: Complex<f64>, work: &mut Workspace) -> Option<()> {
        let (n, m, p) = (self.n, self.b.ncols(), self.c.nrows());
        let w = work;
        w.y_re.fill(0.0);
        w.y_im.fill(0.0);
        if n == 0 {
            return Some(());
        }
        let h = &self.h;
        let (floor, size_s) = (n as f64 * f64::EPSILON, s.re.abs() + s.im.abs());
        let row = |i: usize| self.row_sums[i] + size_s;
        // the size of the terms of the row being eliminated
        let mut scale = row(0);
        self.start_elimination(s, w);
        w.acc_re.fill(0.0);
        w.acc_im.fill(0.0);
        for k in 0..n {
            let (ak_re, ak_im) = (w.a_re[k], w.a_im[k]);
            let next = if k + 1 < n {
                Some(&h[(k + 1) * n..(k + 2) * n])
            } else {
                None
            };
            let sub = next.map_or(0.0, |next| -next[k]);
            if let Some(next) = next.filter(|_| sub.abs() > ak_re.abs() + ak_im.abs()) {
                // the next row of sI - H is row k of U: -H[k + 1, j], plus s
                // at j = k + 1; its right-hand side is B~[k + 1, :]
                if sub.abs() <= floor * row(k + 1) || sub.is_nan() {
                    return None;
                }
                for i in 0..p {
                    let acc_re = &mut w.acc_re[i * n..(i + 1) * n];
                    let acc_im = &mut w.acc_im[i * n..(i + 1) * n];
                    let (wk_re, wk_im) = ((self.c[(i, k)] - acc_re[k]) / sub, -acc_im[k] / sub);
                    for ((ar, ai), &v) in acc_re[k + 1..]
                        .iter_mut()
                        .zip(&mut acc_im[k + 1..])
                        .zip(&next[k + 1..])
                    {
                        *ar -= v * wk_re;
                        *ai -= v * wk_im;
                    }
                    acc_re[k + 1] += s.re * wk_re - s.im * wk_im;
                    acc_im[k + 1] += s.re * wk_im + s.im * wk_re;
                    for r in 0..m {
                        let z = self.b[(k + 1, r)];
                        w.y_re[i * m + r] += wk_re * z;
                        w.y_im[i * m + r] += wk_im * z;
                    }
                }
                // the row being eliminated loses l = a_k / sub of it
                let (l_re, l_im) = (ak_re / sub, ak_im / sub);
                scale = scale.max((l_re.abs() + l_im.abs()) * row(k + 1));
                for ((ar, ai), &v) in w.a_re[k + 1..]
                    .iter_mut()
                    .zip(&mut w.a_im[k + 1..])
                    .zip(&next[k + 1..])
                {
                    *ar += l_re * v;
                    *ai += l_im * v;
                }
                w.a_re[k + 1] -= l_re * s.re - l_im * s.im;
                w.a_im[k + 1] -= l_re * s.im + l_im * s.re;
                for r in 0..m {
                    let z = self.b[(k + 1, r)];
                    w.r_re[r] -= l_re * z;
                    w.r_im[r] -= l_im * z;
                }
            } else {
                // the row being eliminated is row k of U, its right-hand side
                // is r; the next row, less l = sub / a_k of it, is eliminated next
                let size = ak_re.abs() + ak_im.abs();
                if size <= floor * scale || size.is_nan() {
                    return None;
                }
                for i in 0..p {
                    let acc_re = &mut w.acc_re[i * n..(i + 1) * n];
                    let acc_im = &mut w.acc_im[i * n..(i + 1) * n];
                    let (wk_re, wk_im) =
                        divide(self.c[(i, k)] - acc_re[k], -acc_im[k], ak_re, ak_im);
                    for (((cr, ci), &ur), &ui) in acc_re[k + 1..]
                        .iter_mut()
                        .zip(&mut acc_im[k + 1..])
                        .zip(&w.a_re[k + 1..])
                        .zip(&w.a_im[k + 1..])
                    {
                        *cr += ur * wk_re - ui * wk_im;
                        *ci += ur * wk_im + ui * wk_re;
                    }
                    for r in 0..m {
                        let (zr, zi) = (w.r_re[r], w.r_im[r]);
                        w.y_re[i * m + r] += wk_re * zr - wk_im * zi;
                        w.y_im[i * m + r] += wk_re * zi + wk_im * zr;
                    }
                }
                let Some(next) = next else { break };
                let (l_re, l_im) = divide(sub, 0.0, ak_re, ak_im);
                scale = row(k + 1).max((l_re.abs() + l_im.abs()) * scale);
                for ((ar, ai), &v) in w.a_re[k + 1..]
                    .iter_mut()
                    .zip(&mut w.a_im[k + 1..])
                    .zip(&next[k + 1..])
                {
                    let (ur, ui) = (*ar, *ai);
                    *ar = -v - (l_re * ur - l_im * ui);
                    *ai = -(l_re * ui + l_im * ur);
                }
                w.a_re[k + 1] += s.re;
                w.a_im[k + 1] += s.im;
                for r in 0..m {
                    let (zr, zi) = (w.r_re[r], w.r_im[r]);
                    w.r_re[r] = self.b[(k + 1, r)] - (l_re * zr - l_im * zi);
                    w.r_im[r] = -(l_re * zi + l_im * zr);
                }
            }
        }
        let finite = w.y_re.iter().chain(&w.y_im).all(|v| v.is_finite());
        finite.then_some(())
    }

    /// Solves `(s I - H) X = B~` into `work.x_re`, `work.x_im` (row-major
    /// `n x m`): Gaussian elimination with partial pivoting between the row
    /// being eliminated and the next row of `sI - H` (only those two have an
    /// entry in the pivot column), then back substitution.
    fn solve_columns(&self, s: Complex<f64>, work: &mut Workspace) -> Option<()> {
        let (n, m) = (self.n, self.b.ncols());
        if n == 0 {
            return Some(());
        }
        let h = &self.h;
        let w = work;
        let size_s = s.re.abs() + s.im.abs();
        let row_size = |i: usize| self.row_sums[i] + size_s;
        // the size of the terms of the row being eliminated
        let mut scale = row_size(0);
        self.start_elimination(s, w);
        for k in 0..n - 1 {
            // row k + 1 of sI - H: real, but for s on its diagonal; its entry
            // in column k is the subdiagonal of H
            let next = &h[(k + 1) * n..(k + 2) * n];
            let sub = -next[k];
            let (ak_re, ak_im) = (w.a_re[k], w.a_im[k]);
            let row = k * n;
            if sub.abs() > ak_re.abs() + ak_im.abs() {
                // pivot on the next row: it becomes row k of U, and the row
                // being eliminated loses l = a_k / sub of it
                let (l_re, l_im) = (ak_re / sub, ak_im / sub);
                w.u_scale[k] = row_size(k + 1);
                scale = scale.max((l_re.abs() + l_im.abs()) * row_size(k + 1));
                for (u, &v) in w.u_re[row + k..row + n].iter_mut().zip(&next[k..]) {
                    *u = -v;
                }
                w.u_im[row + k..row + n].fill(0.0);
                w.u_re[row + k + 1] += s.re;
                w.u_im[row + k + 1] += s.im;
                let (u_re, u_im) = (&w.u_re[row..row + n], &w.u_im[row..row + n]);
                for j in (k + 1)..n {
                    let (ur, ui) = (u_re[j], u_im[j]);
                    w.a_re[j] -= l_re * ur - l_im * ui;
                    w.a_im[j] -= l_re * ui + l_im * ur;
                }
                for r in 0..m {
                    let (br, bi) = (self.b[(k + 1, r)], 0.0);
                    w.x_re[k * m + r] = br;
                    w.x_im[k * m + r] = bi;
                    w.r_re[r] -= l_re * br;
                    w.r_im[r] -= l_im * br;
                }
            } else {
                // pivot on the row being eliminated: it becomes row k of U,
                // and the next row, less l = sub / a_k of it, is eliminated next
                let (l_re, l_im) = if ak_re != 0.0 || ak_im != 0.0 {
                    divide(sub, 0.0, ak_re, ak_im)
                } else {
                    (0.0, 0.0) // both zero: singular, reported below
                };
                w.u_scale[k] = scale;
                scale = row_size(k + 1).max((l_re.abs() + l_im.abs()) * scale);
                w.u_re[row + k..row + n].copy_from_slice(&w.a_re[k..n]);
                w.u_im[row + k..row + n].copy_from_slice(&w.a_im[k..n]);
                let (u_re, u_im) = (&w.u_re[row..row + n], &w.u_im[row..row + n]);
                for j in (k + 1)..n {
                    let (ur, ui) = (u_re[j], u_im[j]);
                    w.a_re[j] = -next[j] - (l_re * ur - l_im * ui);
                    w.a_im[j] = -(l_re * ui + l_im * ur);
                }
                w.a_re[k + 1] += s.re;
                w.a_im[k + 1] += s.im;
                for r in 0..m {
                    let (pr, pi) = (w.r_re[r], w.r_im[r]);
                    w.x_re[k * m + r] = pr;
                    w.x_im[k * m + r] = pi;
                    w.r_re[r] = self.b[(k + 1, r)] - (l_re * pr - l_im * pi);
                    w.r_im[r] = -(l_re * pi + l_im * pr);
                }
            }
        }
        let last = (n - 1) * n;
        w.u_scale[n - 1] = scale;
        w.u_re[last + n - 1] = w.a_re[n - 1];
        w.u_im[last + n - 1] = w.a_im[n - 1];
        for r in 0..m {
            w.x_re[(n - 1) * m + r] = w.r_re[r];
            w.x_im[(n - 1) * m + r] = w.r_im[r];
        }
        // A pivot not above n eps times the size of its row's terms means
        // singular to working precision.
        let floor = n as f64 * f64::EPSILON;
        for i in (0..n).rev() {
            let (p_re, p_im) = (w.u_re[i * n + i], w.u_im[i * n + i]);
            let size = p_re.abs() + p_im.abs();
            if size.is_nan() || size <= floor * w.u_scale[i] {
                return None;
            }
            let (u_re, u_im) = (
                &w.u_re[i * n + i + 1..(i + 1) * n],
                &w.u_im[i * n + i + 1..(i + 1) * n],
            );
            for r in 0..m {
                let (dot_re, dot_im) = if m == 1 {
                    dot(u_re, u_im, &w.x_re[i + 1..n], &w.x_im[i + 1..n])
                } else {
                    (i + 1..n).fold((0.0, 0.0), |(re, im), j| {
                        let (ur, ui, xr, xi) = (
                            u_re[j - i - 1],
                            u_im[j - i - 1],
                            w.x_re[j * m + r],
                            w.x_im[j * m + r],
                        );
                        (re + ur * xr - ui * xi, im + ur * xi + ui * xr)
                    })
                };
                let (acc_re, acc_im) = (w.x_re[i * m + r] - dot_re, w.x_im[i * m + r] - dot_im);
                (w.x_re[i * m + r], w.x_im[i * m + r]) = divide(acc_re, acc_im, p_re, p_im);
            }
        }
        let finite = w.x_re.iter().chain(&w.x_im).all(|v| v.is_finite());
        finite.then_some(())
    }
}

/// `(a_re + j a_im) / (b_re + j b_im)` by Smith's algorithm, which does not
/// square `b` (no overflow or underflow for entries beyond `1e154`).
fn divide(a_re: f64, a_im: f64, b_re: f64, b_im: f64) -> (f64, f64) {
    if b_re.abs() >= b_im.abs() {
        let r = b_im / b_re;
        let d = b_re + b_im * r;
        ((a_re + a_im * r) / d, (a_im - a_re * r) / d)
    } else {
        let r = b_re / b_im;
        let d = b_re * r + b_im;
        ((a_re * r + a_im) / d, (a_im * r - a_re) / d)
    }
}

/// `sum_j u_j x_j` of complex vectors held as real and imaginary parts, in
/// four independent lanes so that it vectorizes.
fn dot(u_re: &[f64], u_im: &[f64], x_re: &[f64], x_im: &[f64]) -> (f64, f64) {
    let mut re = [0.0; 4];
    let mut im = [0.0; 4];
    let chunks = u_re.len() / 4 * 4;
    for c in (0..chunks).step_by(4) {
        for l in 0..4 {
            let (ur, ui, xr, xi) = (u_re[c + l], u_im[c + l], x_re[c + l], x_im[c + l]);
            re[l] += ur * xr - ui * xi;
            im[l] += ur * xi + ui * xr;
        }
    }
    let mut total = (re.iter().sum::<f64>(), im.iter().sum::<f64>());
    for j in chunks..u_re.len() {
        total.0 += u_re[j] * x_re[j] - u_im[j] * x_im[j];
        total.1 += u_re[j] * x_im[j] + u_im[j] * x_re[j];
    }
    total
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

    type Solution = Option<DMatrix<Complex<f64>>>;

    /// `C~ (sI - H)^-1 B~` by rows and by columns, or `None` for either.
    fn both_ways(form: &HessenbergForm, s: Complex<f64>) -> (Solution, Solution) {
        let (n, m, p) = (form.n, form.b.ncols(), form.c.nrows());
        let y = |w: &Workspace| {
            DMatrix::from_fn(p, m, |i, j| {
                Complex::new(w.y_re[i * m + j], w.y_im[i * m + j])
            })
        };
        let mut rows = Workspace::new(n, m, p, true);
        let by_rows = form.solve_rows(s, &mut rows).map(|()| y(&rows));
        let mut columns = Workspace::new(n, m, p, false);
        let by_columns = form.solve_columns(s, &mut columns).map(|()| {
            form.output_of_columns(&mut columns);
            y(&columns)
        });
        (by_rows, by_columns)
    }

    proptest::proptest! {
        #![proptest_config(proptest::test_runner::Config {
            cases: 256,
            rng_seed: proptest::test_runner::RngSeed::Fixed(0xf2e9),
            failure_persistence: None,
            ..proptest::test_runner::Config::default()
        })]

        /// The one-pass row solve equals the column solve on random systems
        /// (reduced to Hessenberg form), at shifts a relative distance
        /// `10^-9 .. 10^-1` from an eigenvalue: the agreement degrades only as
        /// the distance to the pole, `|Y| / delta`, allows.
        #[test]
        fn rows_equal_columns_near_the_poles(
            (n, m, p) in (1usize..=8, 1usize..=3, 1usize..=3),
            entries in proptest::collection::vec(-1.0..1.0f64, 8 * 8 + 2 * 8 * 3),
            (pick, exponent, angle) in (0usize..8, -9.0..-1.0f64, 0.0..std::f64::consts::TAU),
        ) {
            let a = DMatrix::from_fn(n, n, |i, j| entries[i * 8 + j] * 3.0);
            let b = DMatrix::from_fn(n, m, |i, j| entries[64 + i * 3 + j]);
            let c = DMatrix::from_fn(p, n, |i, j| entries[88 + j * 3 + i]);
            let sys = StateSpace::new(a, b, c, DMatrix::zeros(p, m))?;
            let form = HessenbergForm::new(&sys);
            let poles = crate::linalg::eigenvalues(&sys.a, crate::linalg::Order::AscendingReal)?;
            let pole = poles[pick % n];
            let delta = 10f64.powf(exponent) * (1.0 + pole.norm());
            let s = pole + Complex::from_polar(delta, angle);
            let (by_rows, by_columns) = both_ways(&form, s);
            let (Some(by_rows), Some(by_columns)) = (by_rows, by_columns) else {
                proptest::prop_assert!(false, "singular at a relative distance {delta}");
                unreachable!()
            };
            let size = by_columns.iter().fold(0.0f64, |big, z| big.max(z.norm()));
            let gap = (&by_rows - &by_columns).iter().fold(0.0f64, |big, z| big.max(z.norm()));
            proptest::prop_assert!(gap <= 1e-14 * size * (1.0 + pole.norm()) / delta, "{gap:e} of {size:e}");
        }
    }

    #[test]
    fn rows_and_columns_both_refuse_an_exact_pole() {
        // H = [[0, 1], [0, -1]] is singular at s = 0; the shift s = -1 is the other pole
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, -1.0]);
        for (m, p) in [(1, 1), (1, 2), (2, 1)] {
            let sys = StateSpace::new(
                a.clone(),
                DMatrix::from_element(2, m, 1.0),
                DMatrix::from_element(p, 2, 1.0),
                DMatrix::zeros(p, m),
            )
            .expect("valid");
            let form = HessenbergForm::new(&sys);
            for s in [Complex::new(0.0, 0.0), Complex::new(-1.0, 0.0)] {
                let (by_rows, by_columns) = both_ways(&form, s);
                assert!(by_rows.is_none() && by_columns.is_none(), "{s}");
            }
            assert!(sys.frequency_response(&[0.0]).is_err());
        }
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
