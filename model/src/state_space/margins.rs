//! Gain, phase and stability margins of a SISO loop transfer `L`
//! (python-control's `stability_margins`, MATLAB's `allmargin`).
//!
//! With `L(jω)` (continuous) or `L(e^{jω ts})` (discrete) on `ω >= 0`
//! (up to the Nyquist frequency `π / ts` for a discrete loop):
//!
//! * a *phase crossing* is a frequency where `L` is real and negative (the
//!   phase crosses -180° modulo 360°); its gain margin is `1 / |L|`, the
//!   factor by which the loop gain may grow (or shrink, when below one)
//!   before the Nyquist plot passes through -1;
//! * a *gain crossing* is a frequency `ω > 0` where `|L| = 1`; its phase
//!   margin is `arg L - (-180°)`, reduced to `[-180°, 180°)` as
//!   `(arg L mod 360°) - 180°`;
//! * the *stability margin* is the smallest distance `min_ω |1 + L|` of the
//!   Nyquist plot from -1 (the reciprocal of the peak sensitivity).
//!
//! Method: `L` is evaluated by the Hessenberg solve of
//! [`StateSpace::frequency_response`] on a logarithmic grid of 200 points a
//! decade, from a hundredth of the smallest to a hundred times the largest
//! natural frequency of the poles and zeros (a discrete pole `z` counted as
//! `ln(z) / ts`, the grid ending at `π / ts`), widened until the low- and
//! high-frequency asymptotes `|L| ~ c ω^k` can no longer cross one, and
//! refined around each lightly damped pole or zero (points at
//! `ωn (1 + ζ t)`, `|t| <= 4`). Sign changes of `Im L / |L|` (the sine of
//! the phase) and of `ln |L|` between neighbouring points bracket the
//! crossings, which Brent's method then locates to about `1e-14` relative;
//! a bracket whose refined point is not a root (a pole on the axis, across
//! which the phase jumps) is dropped, and so is one whose ends are both
//! within rounding of zero (a loop that runs along the real axis, such as
//! `1 / s^2`, or an all-pass `|L| = 1`: python-control's polynomials vanish
//! identically there and it reports no crossing either). Each local minimum of `|1 + L|` on the
//! grid is refined by Brent's minimization on its two neighbouring
//! intervals.

use nalgebra::Complex;

use super::StateSpace;
use crate::linalg::hessenberg_transfer::{HessenbergForm, Workspace};
use crate::linalg::power_of_two_near;
use crate::{Error, Result};

/// Grid points per decade of frequency.
const PER_DECADE: f64 = 200.0;

/// Most points of the logarithmic grid (a range of 500 decades).
const MAX_POINTS: f64 = 100_000.0;

/// A bracket whose two ends are both within this of zero follows `L` along
/// the real axis (or the unit circle) rather than across it.
const FLAT: f64 = 1e-10;

/// A crossing whose refined `|Im L| / |L|` or `|ln |L||` exceeds this is not one.
const ROOT_CHECK: f64 = 1e-6;

/// The margins of a SISO loop transfer `L` (see
/// [`StateSpace::stability_margins`]): the smallest ones, as
/// python-control's `stability_margins` returns them, and every crossing
/// with its margin, as its `returnall=True` does.
///
/// # Examples
///
/// ```
/// use lumped_model::StateSpace;
/// use nalgebra::DMatrix;
///
/// // L(s) = 2 / (s + 1)^3: phase crossing at sqrt 3 rad/s, |L| = 2 / 8 there
/// let lag = StateSpace::new(
///     DMatrix::from_row_slice(3, 3, &[-1.0, 1.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0, -1.0]),
///     DMatrix::from_row_slice(3, 1, &[0.0, 0.0, 1.0]),
///     DMatrix::from_row_slice(1, 3, &[2.0, 0.0, 0.0]),
///     DMatrix::zeros(1, 1),
/// )?;
/// let m = lag.stability_margins()?;
/// assert!((m.phase_crossover().unwrap() - 3f64.sqrt()).abs() < 1e-12);
/// assert!((m.gain_margin() - 4.0).abs() < 1e-12);
/// // |L| = 1 at w = sqrt(2^(2/3) - 1), phase margin 180 - 3 atan(w) degrees
/// let wc = (2f64.powf(2.0 / 3.0) - 1.0).sqrt();
/// assert!((m.gain_crossover().unwrap() - wc).abs() < 1e-12);
/// assert!((m.phase_margin() - (180.0 - 3.0 * wc.atan().to_degrees())).abs() < 1e-10);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Margins {
    phase_crossings: Vec<f64>,
    gain_margins: Vec<f64>,
    gain_crossings: Vec<f64>,
    phase_margins: Vec<f64>,
    minima: Vec<(f64, f64)>,
    gain_margin: f64,
    phase_crossover: Option<f64>,
    phase_margin: f64,
    gain_crossover: Option<f64>,
    stability_margin: f64,
    stability_margin_frequency: f64,
}

impl Margins {
    /// The gain margin (a ratio, not dB): of the gain margins at the phase
    /// crossings, the one closest to one in ratio (smallest `|ln GM|`, as
    /// python-control picks it); `f64::INFINITY` without a phase crossing.
    /// Below one it is the factor by which a reduced gain destabilizes.
    pub fn gain_margin(&self) -> f64 {
        self.gain_margin
    }

    /// The phase margin in degrees: of the phase margins at the gain
    /// crossings, the one of smallest magnitude (signed, negative for an
    /// unstable crossing); `f64::INFINITY` without a gain crossing.
    pub fn phase_margin(&self) -> f64 {
        self.phase_margin
    }

    /// The stability margin `min |1 + L|` over `0 <= ω` (`<= π / ts`);
    /// for a continuous loop the limit `|1 + D|` at `ω -> ∞` counts.
    pub fn stability_margin(&self) -> f64 {
        self.stability_margin
    }

    /// The frequency (rad/s) of [`gain_margin`](Self::gain_margin); `None`
    /// without a phase crossing.
    pub fn phase_crossover(&self) -> Option<f64> {
        self.phase_crossover
    }

    /// The frequency (rad/s) of [`phase_margin`](Self::phase_margin); `None`
    /// without a gain crossing.
    pub fn gain_crossover(&self) -> Option<f64> {
        self.gain_crossover
    }

    /// The frequency (rad/s) of [`stability_margin`](Self::stability_margin);
    /// `f64::INFINITY` when the infimum is the limit at `ω -> ∞`.
    pub fn stability_margin_frequency(&self) -> f64 {
        self.stability_margin_frequency
    }

    /// Every phase crossing (rad/s, ascending): where `L` is real and
    /// negative, `ω = 0` and (discrete) `ω = π / ts` included.
    pub fn phase_crossings(&self) -> &[f64] {
        &self.phase_crossings
    }

    /// The gain margin `1 / |L|` at each of [`phase_crossings`](Self::phase_crossings).
    pub fn gain_margins(&self) -> &[f64] {
        &self.gain_margins
    }

    /// Every gain crossing `|L| = 1`, `ω > 0` (rad/s, ascending).
    pub fn gain_crossings(&self) -> &[f64] {
        &self.gain_crossings
    }

    /// The phase margin (degrees, `[-180, 180)`) at each of
    /// [`gain_crossings`](Self::gain_crossings).
    pub fn phase_margins(&self) -> &[f64] {
        &self.phase_margins
    }

    /// The local minima `(ω, |1 + L(ω)|)` of the distance to -1 at
    /// `0 < ω` (`< π / ts`), ascending in `ω` (python-control's
    /// `returnall` stability margins); the global
    /// [`stability_margin`](Self::stability_margin) may instead lie at an
    /// end of the range.
    pub fn stability_margin_minima(&self) -> &[(f64, f64)] {
        &self.minima
    }
}

/// Three lines: the gain margin as a ratio and in dB, the phase margin in
/// degrees and the stability margin `min |1 + L|`, each at its frequency in
/// rad/s, `∞` (no crossing: none) where a margin has no crossover.
///
/// # Examples
///
/// ```
/// use lumped_model::StateSpace;
/// use nalgebra::DMatrix;
///
/// // L(s) = 2 / (s + 1)^3: gain margin 4 at sqrt 3 rad/s
/// let lag = StateSpace::new(
///     DMatrix::from_row_slice(3, 3, &[-1.0, 1.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0, -1.0]),
///     DMatrix::from_row_slice(3, 1, &[0.0, 0.0, 1.0]),
///     DMatrix::from_row_slice(1, 3, &[2.0, 0.0, 0.0]),
///     DMatrix::zeros(1, 1),
/// )?;
/// let text = lag.stability_margins()?.to_string();
/// assert!(text.contains("gain margin:      4.000 (12.04 dB) at 1.732 rad/s"));
/// assert!(text.contains("phase margin:"));
/// assert!(text.contains("stability margin: 0.6000 at 1.225 rad/s"));
///
/// // L(s) = 0.5 / (s + 1) never reaches |L| = 1 nor a phase of -180 degrees
/// let low = StateSpace::new(
///     DMatrix::from_element(1, 1, -1.0),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::from_element(1, 1, 0.5),
///     DMatrix::zeros(1, 1),
/// )?;
/// let text = low.stability_margins()?.to_string();
/// assert!(text.contains("gain margin:      ∞ (∞ dB), no phase crossover"));
/// assert!(text.contains("phase margin:     ∞, no gain crossover"));
/// # Ok::<(), lumped_model::Error>(())
/// ```
impl std::fmt::Display for Margins {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::display::sig4;
        fn at(w: Option<f64>, missing: &str) -> String {
            match w {
                Some(w) => format!(" at {} rad/s", sig4(w)),
                None => format!(", no {missing} crossover"),
            }
        }
        writeln!(
            f,
            "gain margin:      {} ({} dB){}",
            sig4(self.gain_margin),
            sig4(20.0 * self.gain_margin.log10()),
            at(self.phase_crossover, "phase"),
        )?;
        let phase = if self.phase_margin.is_finite() {
            format!("{}°", sig4(self.phase_margin))
        } else {
            sig4(self.phase_margin)
        };
        writeln!(
            f,
            "phase margin:     {phase}{}",
            at(self.gain_crossover, "gain")
        )?;
        let frequency = if self.stability_margin_frequency.is_finite() {
            format!(" at {} rad/s", sig4(self.stability_margin_frequency))
        } else {
            " as ω -> ∞".to_owned()
        };
        writeln!(
            f,
            "stability margin: {}{frequency}",
            sig4(self.stability_margin)
        )
    }
}

impl StateSpace {
    /// The gain, phase and stability margins of this system taken as a SISO
    /// loop transfer `L` (negative feedback `u = -y` around it closes the
    /// loop), continuous or discrete: python-control's `stability_margins`
    /// (and its `returnall` lists). See [`Margins`] and the module notes of
    /// `state_space::margins` for the definitions and the method.
    ///
    /// Conventions that differ from python-control 0.10, which finds the
    /// crossings as roots of polynomials in `ω` (continuous) or `z`:
    ///
    /// * a discrete phase crossing at the Nyquist frequency `ω = π / ts`
    ///   (`L(-1) < 0`) is reported; python-control keeps only `ωts < π`;
    /// * the stability margin is the minimum over the whole range including
    ///   its ends (`ω = 0`, `π / ts`, or the limit `|1 + D|` at `ω -> ∞`);
    ///   python-control's continuous `stability_margins` reports only
    ///   interior stationary minima (infinity when `|1 + L|` is monotone);
    /// * for a discrete loop it judges ill-conditioned python-control falls
    ///   back to an interpolated frequency response, which starts above
    ///   `ω = 0` (a crossing there is missed) and is accurate to about
    ///   `1e-8`; the values here do not depend on such a switch.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] (`"sys"`) unless the system has one input
    /// and one output, naming its sizes; the shape and finiteness errors of
    /// [`StateSpace::new`] for an edited invalid system.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{Error, StateSpace};
    /// use nalgebra::DMatrix;
    ///
    /// // an integrator loop L(s) = k / s: |L| = 1 at w = k, phase margin 90 degrees
    /// let k = 5.0;
    /// let integrator = StateSpace::new(
    ///     DMatrix::zeros(1, 1),
    ///     DMatrix::from_element(1, 1, 1.0),
    ///     DMatrix::from_element(1, 1, k),
    ///     DMatrix::zeros(1, 1),
    /// )?;
    /// let m = integrator.stability_margins()?;
    /// assert!((m.gain_crossover().unwrap() - k).abs() < 1e-12 * k);
    /// assert!((m.phase_margin() - 90.0).abs() < 1e-10);
    /// assert_eq!(m.gain_margin(), f64::INFINITY);
    /// assert_eq!(m.phase_crossover(), None);
    /// // |1 + k / jw| > 1, approaching 1 as w -> infinity
    /// assert_eq!(m.stability_margin(), 1.0);
    /// assert_eq!(m.stability_margin_frequency(), f64::INFINITY);
    ///
    /// let two_outputs = StateSpace::new(DMatrix::zeros(1, 1), DMatrix::zeros(1, 1),
    ///                                   DMatrix::zeros(2, 1), DMatrix::zeros(2, 1))?;
    /// assert!(matches!(two_outputs.stability_margins(), Err(Error::InvalidArgument { name: "sys", .. })));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn stability_margins(&self) -> Result<Margins> {
        self.checked()?;
        let (m, p) = (self.n_inputs(), self.n_outputs());
        if (m, p) != (1, 1) {
            return Err(Error::InvalidArgument {
                name: "sys",
                reason: format!(
                    "stability margins need a SISO loop transfer, got {p} outputs and {m} inputs"
                ),
            });
        }
        let mut lp = Loop::new(self);
        let grid = lp.grid(self);
        // the interior grid, with L at each point (points on a pole dropped)
        let samples: Vec<(f64, Complex<f64>)> = grid
            .iter()
            .filter_map(|&w| lp.at(w).map(|l| (w, l)))
            .collect();

        // phase crossings: Im L / |L| changes sign, L < 0 there
        let mut phase = Vec::new();
        let ends = lp.ends();
        for &(w, l) in &ends {
            if l.re < 0.0 && l.im.abs() <= 1e-12 * l.norm() {
                phase.push((w, 1.0 / l.norm()));
            }
        }
        let sine = |l: Complex<f64>| {
            let r = l.norm();
            if r > 0.0 && r.is_finite() {
                Some(l.im / r)
            } else {
                None
            }
        };
        for root in lp.roots(&samples, sine) {
            if let Some(l) = lp.at(root)
                && l.re < 0.0
            {
                phase.push((root, 1.0 / l.norm()));
            }
        }
        phase.sort_by(|a, b| a.0.total_cmp(&b.0));
        phase.dedup_by(|a, b| (a.0 - b.0).abs() <= 1e-12 * b.0.abs().max(f64::MIN_POSITIVE));

        // gain crossings: ln |L| changes sign
        let log_mag = |l: Complex<f64>| {
            let r = l.norm();
            if r > 0.0 && r.is_finite() {
                Some(r.ln())
            } else {
                None
            }
        };
        let mut gain = Vec::new();
        for root in lp.roots(&samples, log_mag) {
            if let Some(l) = lp.at(root) {
                let pm = l.im.atan2(l.re).to_degrees().rem_euclid(360.0) - 180.0;
                gain.push((root, pm));
            }
        }
        gain.sort_by(|a, b| a.0.total_cmp(&b.0));
        gain.dedup_by(|a, b| (a.0 - b.0).abs() <= 1e-12 * b.0);

        // stability margin: local minima of |1 + L|, then the ends
        let minima = lp.minima(&samples);
        let mut best = (f64::INFINITY, f64::NAN);
        for &(w, d) in &minima {
            if d < best.0 {
                best = (d, w);
            }
        }
        for &(w, l) in &ends {
            let d = (l + 1.0).norm();
            if d < best.0 {
                best = (d, w);
            }
        }
        // where the plot passes through -1 the minimum is a kink, which the
        // crossings (located as roots) resolve better than a minimization
        for w in phase.iter().map(|c| c.0).chain(gain.iter().map(|c| c.0)) {
            if let Some(l) = lp.at(w) {
                let d = (l + 1.0).norm();
                if d < best.0 {
                    best = (d, w);
                }
            }
        }
        if self.ts.is_none() {
            let d = (self.d[(0, 0)] + 1.0).abs();
            if d < best.0 {
                best = (d, f64::INFINITY);
            }
        }

        let mut pick_gm = None::<(f64, f64)>;
        for &(w, gm) in &phase {
            if gm.is_finite() && pick_gm.is_none_or(|(_, g)| gm.ln().abs() < g.ln().abs()) {
                pick_gm = Some((w, gm));
            }
        }
        let mut pick_pm = None::<(f64, f64)>;
        for &(w, pm) in &gain {
            if pick_pm.is_none_or(|(_, q)| pm.abs() < q.abs()) {
                pick_pm = Some((w, pm));
            }
        }
        Ok(Margins {
            phase_crossings: phase.iter().map(|c| c.0).collect(),
            gain_margins: phase.iter().map(|c| c.1).collect(),
            gain_crossings: gain.iter().map(|c| c.0).collect(),
            phase_margins: gain.iter().map(|c| c.1).collect(),
            minima,
            gain_margin: pick_gm.map_or(f64::INFINITY, |c| c.1),
            phase_crossover: pick_gm.map(|c| c.0),
            phase_margin: pick_pm.map_or(f64::INFINITY, |c| c.1),
            gain_crossover: pick_pm.map(|c| c.0),
            stability_margin: best.0,
            stability_margin_frequency: best.1,
        })
    }
}

/// The loop transfer, evaluated at `s = jω` or `z = exp(jω ts)`.
struct Loop {
    form: HessenbergForm,
    work: Workspace,
    ts: Option<f64>,
    /// The time scale `α` of a continuous loop (1 for a discrete one).
    scale: f64,
}

impl Loop {
    /// A continuous loop is evaluated in the time scale `α` (a power of two
    /// near `max |A_ij|`, exact): `L(s) = L_α(s / α)` with
    /// `L_α = (A/α, B/α, C, D)`, so that its numbers stay near one whatever
    /// the units.
    fn new(sys: &StateSpace) -> Self {
        let scale = match sys.ts {
            None => power_of_two_near(sys.a.amax()),
            Some(_) => 1.0,
        };
        // dividing by a power of two is exact (by 1 for a discrete loop)
        let scaled =
            StateSpace::unchecked(&sys.a / scale, &sys.b / scale, sys.c.clone(), sys.d.clone());
        let form = scaled.hessenberg_form();
        let work = form.workspace();
        Self {
            form,
            work,
            ts: sys.ts,
            scale,
        }
    }

    /// `L` at `ω`, `None` on a pole (or a non-finite value).
    fn at(&mut self, w: f64) -> Option<Complex<f64>> {
        let s = match self.ts {
            Some(ts) => Complex::from_polar(1.0, w * ts),
            None => Complex::new(0.0, w / self.scale),
        };
        self.eval(s)
    }

    fn eval(&mut self, s: Complex<f64>) -> Option<Complex<f64>> {
        let l = self.form.transfer(s, &mut self.work)?[(0, 0)];
        (l.re.is_finite() && l.im.is_finite()).then_some(l)
    }

    /// `L` at the ends of the range where it is real: `ω = 0` and, for a
    /// discrete loop, `ω = π / ts` (`z = -1` exactly).
    fn ends(&mut self) -> Vec<(f64, Complex<f64>)> {
        let mut ends = Vec::new();
        let zero = match self.ts {
            Some(_) => Complex::new(1.0, 0.0),
            None => Complex::new(0.0, 0.0),
        };
        if let Some(l) = self.eval(zero) {
            ends.push((0.0, l));
        }
        if let Some(ts) = self.ts
            && let Some(l) = self.eval(Complex::new(-1.0, 0.0))
        {
            ends.push((std::f64::consts::PI / ts, l));
        }
        ends
    }

    /// The interior frequency grid (ascending, `0 < ω`, below `π / ts`).
    fn grid(&mut self, sys: &StateSpace) -> Vec<f64> {
        let mut features: Vec<Complex<f64>> = sys.poles().unwrap_or_default();
        features.extend(sys.zeros().unwrap_or_default());
        let features: Vec<Complex<f64>> = features
            .into_iter()
            .filter_map(|p| match self.ts {
                Some(ts) => (p.norm() > 0.0).then(|| p.ln() / ts),
                None => Some(p),
            })
            .filter(|s| s.norm() > 0.0 && s.norm().is_finite())
            .collect();
        let nyquist = self.ts.map(|ts| std::f64::consts::PI / ts);
        let (mut lo, mut hi) = features
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(lo, hi), s| {
                (lo.min(s.norm()), hi.max(s.norm()))
            });
        if lo.is_infinite() {
            (lo, hi) = (1.0, 1.0);
        }
        lo /= 100.0;
        hi *= 100.0;
        if let Some(top) = nyquist {
            hi = top;
            lo = lo.min(top * 1e-3);
        }
        lo = self.widen(lo, 0.1);
        if nyquist.is_none() {
            hi = self.widen(hi, 10.0);
        }
        // the range stays within the normal floating-point numbers, and the
        // grid within MAX_POINTS, whatever the scaling of the system
        let lo = lo.clamp(1e-306, 1e306);
        let top = nyquist.map_or(hi, |t| t * (1.0 - 1e-9)).clamp(lo, 1e306);
        let decades = (top / lo).log10();
        let count = (decades * PER_DECADE).ceil().clamp(2.0, MAX_POINTS) as usize;
        let mut grid: Vec<f64> = (0..=count)
            .map(|i| lo * 10f64.powf(decades * i as f64 / count as f64))
            .collect();
        for s in &features {
            let wn = s.norm();
            let zeta = (-s.re / wn).abs();
            if zeta < 0.1 {
                for t in -16..=16 {
                    let w = wn * (1.0 + zeta * f64::from(t) / 4.0);
                    if w > lo && w < top {
                        grid.push(w);
                    }
                }
                let wd = s.im.abs();
                if wd > lo && wd < top {
                    grid.push(wd);
                }
            }
        }
        grid.retain(|w| w.is_finite() && *w > 0.0);
        grid.sort_by(f64::total_cmp);
        grid.dedup_by(|a, b| (*a - *b).abs() <= 1e-13 * *b);
        grid
    }

    /// Moves the end `w` of the grid by factors `step` (0.1 downwards, 10
    /// upwards) until the asymptote `|L| ~ c ω^k` beyond it can no longer
    /// cross one.
    fn widen(&mut self, mut w: f64, step: f64) -> f64 {
        for _ in 0..32 {
            let (Some(l1), Some(l2)) = (self.at(w), self.at(w * step)) else {
                return w;
            };
            let (g1, g2) = (l1.norm().ln(), l2.norm().ln());
            if !(g1.is_finite() && g2.is_finite()) {
                return w;
            }
            // heading away from the data, ln |L| changes by `slope` a step
            let slope = g2 - g1;
            if slope.abs() < 0.5 || g1 * slope >= 0.0 {
                return w;
            }
            w *= step;
        }
        w
    }

    /// The roots of `f(L(ω))` bracketed by sign changes between grid points
    /// (a zero value counts as positive), refined by Brent's method; roots
    /// at which `|f|` stays above [`ROOT_CHECK`] are dropped.
    fn roots(
        &mut self,
        samples: &[(f64, Complex<f64>)],
        f: impl Fn(Complex<f64>) -> Option<f64>,
    ) -> Vec<f64> {
        let values: Vec<Option<f64>> = samples.iter().map(|&(_, l)| f(l)).collect();
        let mut roots = Vec::new();
        for i in 1..samples.len() {
            let (Some(fa), Some(fb)) = (values[i - 1], values[i]) else {
                continue;
            };
            // no sign change, or only rounding about zero on both sides (L
            // real, or |L| = 1, along a whole stretch: no transversal crossing)
            if (fa < 0.0) == (fb < 0.0) || fa.abs().max(fb.abs()) < FLAT {
                continue;
            }
            let (a, b) = (samples[i - 1].0, samples[i].0);
            let mut g = |w: f64| self.at(w).and_then(&f);
            if let Some(root) = brent_root(&mut g, a, b, fa, fb)
                && g(root).is_some_and(|v| v.abs() <= ROOT_CHECK)
            {
                roots.push(root);
            }
        }
        roots
    }

    /// The local minima `(ω, |1 + L|)` of the grid's interior points,
    /// refined by Brent's minimization on the two neighbouring intervals.
    fn minima(&mut self, samples: &[(f64, Complex<f64>)]) -> Vec<(f64, f64)> {
        let d: Vec<f64> = samples.iter().map(|&(_, l)| (l + 1.0).norm()).collect();
        let mut minima: Vec<(f64, f64)> = Vec::new();
        for i in 1..samples.len().saturating_sub(1) {
            if !(d[i] <= d[i - 1] && d[i] < d[i + 1]) {
                continue;
            }
            let (a, b) = (samples[i - 1].0, samples[i + 1].0);
            let mut g = |w: f64| self.at(w).map_or(f64::INFINITY, |l| (l + 1.0).norm());
            let (w, v) = brent_min(&mut g, a, samples[i].0, b, d[i]);
            if minima
                .last()
                .is_none_or(|last| (last.0 - w).abs() > 1e-10 * w)
            {
                minima.push((w, v));
            }
        }
        minima
    }
}

/// Brent's root finder (R. P. Brent, "Algorithms for minimization without
/// derivatives", 1973, ch. 4) on `[a, b]` with `f(a) = fa`, `f(b) = fb` of
/// opposite signs (or one zero); `None` when `f` fails to evaluate.
///
/// The exact comparisons of abscissae are those of the algorithm: they ask
/// whether two of its points are the same point.
#[allow(clippy::float_cmp)]
fn brent_root(
    f: &mut impl FnMut(f64) -> Option<f64>,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
) -> Option<f64> {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fa == 0.0 {
        return Some(a);
    }
    if fb == 0.0 {
        return Some(b);
    }
    let (mut c, mut fc) = (a, fa);
    let (mut d, mut e) = (b - a, b - a);
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            (c, fc) = (a, fa);
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            (a, b, c) = (b, c, b);
            (fa, fb, fc) = (fb, fc, fb);
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 1e-15 * b.abs();
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Some(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        (a, fa) = (b, fb);
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b)?;
    }
    Some(b)
}

/// Brent's minimization (golden section with parabolic steps, Brent 1973,
/// ch. 5) of `f` on `[a, b]` from the interior point `x` with `f(x) = fx`;
/// returns the minimizer and the minimum. The exact comparisons of
/// abscissae ask whether two of its points are the same point.
#[allow(clippy::float_cmp)]
fn brent_min(f: &mut impl FnMut(f64) -> f64, a: f64, x: f64, b: f64, fx: f64) -> (f64, f64) {
    const GOLD: f64 = 0.381_966_011_250_105_1;
    let (mut a, mut b) = (a, b);
    let (mut x, mut w, mut v) = (x, x, x);
    let (mut fx, mut fw, mut fv) = (fx, fx, fx);
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    for _ in 0..200 {
        let mid = 0.5 * (a + b);
        let tol = f64::EPSILON.sqrt() * x.abs() * 1e-3 + f64::MIN_POSITIVE;
        let tol2 = 2.0 * tol;
        if (x - mid).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol.copysign(mid - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= mid { a - x } else { b - x };
            d = GOLD * e;
        }
        let u = if d.abs() >= tol {
            x + d
        } else {
            x + tol.copysign(d)
        };
        let fu = f(u);
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv) = (w, fw);
            (w, fw) = (x, fx);
            (x, fx) = (u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv) = (w, fw);
                (w, fw) = (u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, fx)
}
