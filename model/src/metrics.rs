//! Step-response metrics: peak, overshoot and undershoot relative to a
//! stated amplitude, settling time within a band, rise time.
//!
//! Overshoot is measured in percent **of the stated step amplitude**, not of
//! the final value: a disturbance-rejection response (a floor step felt by a
//! seat with integral action) settles back to zero, and a percentage of zero
//! means nothing. For a reference step of amplitude `A` that settles at `A`
//! both conventions agree.
//!
//! # Examples
//!
//! ```
//! use lumped_model::metrics::{StepInfo, StepInfoSettings};
//!
//! // a floor step of 0.1 m felt by a seat that returns to rest after a 4 mm excursion
//! let t = [0.0, 0.1, 0.2, 0.3];
//! let y = [0.0, -0.004, 0.001, 0.0];
//! let info = StepInfo::new(&t, &y, &StepInfoSettings::new(0.1).with_final_value(0.0))?;
//! assert!((info.overshoot_percent() - 4.0).abs() < 1e-12); // 4 % of the step
//! # Ok::<(), lumped_model::Error>(())
//! ```

use crate::simulate::Response;
use crate::{Error, Result};

/// How [`StepInfo`] reads a response.
///
/// * `amplitude`: the stated step amplitude `A` (required, non-zero);
/// * `band`: settling band half-width relative to `|A|` (default 0.02, i.e. 2 %);
/// * `final_value`: the value the response settles to (default: the last sample);
/// * `rise`: rise-time limits as fractions of the net motion (default 10 % to 90 %).
///
/// # Examples
///
/// ```
/// use lumped_model::metrics::StepInfoSettings;
///
/// let s = StepInfoSettings::new(0.1).with_band(0.05).with_final_value(0.0);
/// assert_eq!(s.band(), 0.05);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfoSettings {
    amplitude: f64,
    band: f64,
    final_value: Option<f64>,
    rise: (f64, f64),
}

impl StepInfoSettings {
    /// Settings for a step of amplitude `amplitude`, 2 % band, final value from the last sample.
    ///
    /// ```
    /// # use lumped_model::metrics::StepInfoSettings;
    /// assert_eq!(StepInfoSettings::new(2.0).amplitude(), 2.0);
    /// ```
    pub fn new(amplitude: f64) -> Self {
        Self {
            amplitude,
            band: 0.02,
            final_value: None,
            rise: (0.1, 0.9),
        }
    }

    /// Sets the settling band relative to `|amplitude|` (for instance 0.05 for 5 %).
    ///
    /// ```
    /// # use lumped_model::metrics::StepInfoSettings;
    /// assert_eq!(StepInfoSettings::new(1.0).with_band(0.05).band(), 0.05);
    /// ```
    pub fn with_band(mut self, band: f64) -> Self {
        self.band = band;
        self
    }

    /// Sets the final value instead of taking the last sample (0 for disturbance rejection).
    ///
    /// ```
    /// # use lumped_model::metrics::StepInfoSettings;
    /// assert_eq!(StepInfoSettings::new(1.0).with_final_value(0.0).final_value(), Some(0.0));
    /// ```
    pub fn with_final_value(mut self, final_value: f64) -> Self {
        self.final_value = Some(final_value);
        self
    }

    /// Sets the rise-time limits as fractions of the net motion (default 0.1 and 0.9).
    ///
    /// ```
    /// # use lumped_model::metrics::StepInfoSettings;
    /// assert_eq!(StepInfoSettings::new(1.0).with_rise_limits(0.05, 0.95).rise_limits(), (0.05, 0.95));
    /// ```
    pub fn with_rise_limits(mut self, low: f64, high: f64) -> Self {
        self.rise = (low, high);
        self
    }

    /// The stated amplitude.
    pub fn amplitude(&self) -> f64 {
        self.amplitude
    }

    /// The settling band relative to `|amplitude|`.
    pub fn band(&self) -> f64 {
        self.band
    }

    /// The given final value, if any.
    pub fn final_value(&self) -> Option<f64> {
        self.final_value
    }

    /// The rise-time limits.
    pub fn rise_limits(&self) -> (f64, f64) {
        self.rise
    }

    /// Fails with [`Error::InvalidArgument`] naming the first setting out of range.
    fn validate(&self) -> Result<()> {
        if !(self.amplitude.is_finite() && self.amplitude.abs() > 0.0) {
            return Err(Error::InvalidArgument {
                name: "amplitude",
                reason: format!("must be finite and non-zero, got {}", self.amplitude),
            });
        }
        if !(self.band > 0.0 && self.band < 1.0) {
            return Err(Error::InvalidArgument {
                name: "band",
                reason: format!("must lie in (0, 1), got {}", self.band),
            });
        }
        if self.final_value.is_some_and(|v| !v.is_finite()) {
            return Err(Error::InvalidArgument {
                name: "final_value",
                reason: "must be finite".to_owned(),
            });
        }
        let (low, high) = self.rise;
        if !(0.0 < low && low < high && high < 1.0) {
            return Err(Error::InvalidArgument {
                name: "rise",
                reason: format!("limits must satisfy 0 < low < high < 1, got ({low}, {high})"),
            });
        }
        Ok(())
    }
}

/// Metrics of a step response `y(t)` to a step of stated amplitude `A`.
///
/// With `y0` the first sample and `yf` the final value, the response *moves*
/// when `|yf - y0|` exceeds the settling band `band |A|`; its direction is
/// then `sign(yf - y0)`.
///
/// * peak: the sample of largest `|y|` (signed) and its time;
/// * overshoot (%): `100 max(0, max_k d (y_k - yf)) / |A|` for a moving
///   response with direction `d`; for a response that returns to where it
///   started (disturbance rejection) it is the largest excursion
///   `100 max_k |y_k - yf| / |A|`;
/// * undershoot (%): `100 max(0, max_k -d (y_k - y0)) / |A|` for a moving
///   response (initial motion against the final direction), 0 otherwise;
/// * settling time: the first sample time after which `|y - yf| <= band |A|`
///   holds to the end of the record; `None` when the last sample is outside;
/// * rise time: the time from the first crossing of `y0 + low (yf - y0)` to
///   the first crossing of `y0 + high (yf - y0)`, linearly interpolated
///   between samples; `None` for a response that does not move or never
///   reaches the upper limit.
///
/// # Examples
///
/// ```
/// use lumped_model::metrics::{StepInfo, StepInfoSettings};
///
/// let t = [0.0, 1.0, 2.0, 3.0, 4.0];
/// let y = [0.0, 0.8, 1.1, 0.99, 1.0];
/// let info = StepInfo::new(&t, &y, &StepInfoSettings::new(1.0))?;
/// assert!((info.overshoot_percent() - 10.0).abs() < 1e-12);
/// assert_eq!(info.peak_time(), 2.0);
/// assert_eq!(info.settling_time(), Some(3.0));
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfo {
    peak: f64,
    peak_time: f64,
    overshoot_percent: f64,
    undershoot_percent: f64,
    settling_time: Option<f64>,
    rise_time: Option<f64>,
    final_value: f64,
}

/// A record read in place: the samples `span[k * stride]`.
///
/// A response stores its outputs column-major (`p x N`), so one output is a
/// strided row; reading it through this view avoids copying it out.
#[derive(Debug, Clone, Copy)]
struct Strided<'a> {
    /// Exactly the span from the first to the last sample.
    span: &'a [f64],
    stride: usize,
}

impl<'a> Strided<'a> {
    /// Row `row` of a column-major `rows x cols` storage, `None` when out of range.
    fn row(data: &'a [f64], rows: usize, cols: usize, row: usize) -> Option<Self> {
        if row >= rows || cols == 0 {
            return None;
        }
        let last = row.checked_add((cols - 1).checked_mul(rows)?)?;
        let span = data.get(row..=last)?;
        Some(Self { span, stride: rows })
    }
}

/// The few ways the metrics read a record: in order, backwards, and one
/// pass for the extremes.
trait Signal: Copy {
    /// The samples in time order.
    type Samples: DoubleEndedIterator<Item = f64> + ExactSizeIterator;

    /// The samples in time order.
    fn samples(self) -> Self::Samples;

    /// Smallest and largest sample and whether all are finite, in one pass.
    fn extremes(self) -> Extremes {
        self.samples().fold(Extremes::EMPTY, Extremes::with)
    }
}

impl<'a> Signal for &'a [f64] {
    type Samples = std::iter::Copied<std::slice::Iter<'a, f64>>;

    fn samples(self) -> Self::Samples {
        self.iter().copied()
    }

    fn extremes(self) -> Extremes {
        // Independent accumulators per lane break the dependency chain of a
        // single running minimum and maximum, and let the compiler vectorize.
        const LANES: usize = 4;
        let (chunks, rest) = self.as_chunks::<LANES>();
        let mut lanes = [Extremes::EMPTY; LANES];
        for chunk in chunks {
            for (lane, &y) in lanes.iter_mut().zip(chunk) {
                *lane = lane.with(y);
            }
        }
        let tail = rest.iter().copied().fold(Extremes::EMPTY, Extremes::with);
        lanes.into_iter().fold(tail, Extremes::merge)
    }
}

impl<'a> Signal for Strided<'a> {
    type Samples = std::iter::Copied<std::iter::StepBy<std::slice::Iter<'a, f64>>>;

    fn samples(self) -> Self::Samples {
        self.span.iter().step_by(self.stride).copied()
    }
}

/// Running minimum, maximum and finiteness of a record.
#[derive(Debug, Clone, Copy)]
struct Extremes {
    min: f64,
    max: f64,
    finite: bool,
}

impl Extremes {
    const EMPTY: Self = Self {
        min: f64::INFINITY,
        max: f64::NEG_INFINITY,
        finite: true,
    };

    /// Adds one sample. Written as selects rather than `f64::min` / `max`
    /// so that it maps onto the plain vector min / max instructions; a NaN
    /// is caught by `finite`, so how it compares does not matter.
    #[inline]
    fn with(self, y: f64) -> Self {
        Self {
            min: if y < self.min { y } else { self.min },
            max: if y > self.max { y } else { self.max },
            finite: self.finite & y.is_finite(),
        }
    }

    fn merge(self, other: Self) -> Self {
        Self {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
            finite: self.finite & other.finite,
        }
    }
}

/// The error for an empty record.
fn empty_record() -> Error {
    Error::InvalidArgument {
        name: "signal",
        reason: "empty record".to_owned(),
    }
}

/// Fails unless every time is finite (the first check of a record).
fn check_time_finite(time: &[f64]) -> Result<()> {
    match time.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(row) => Err(Error::NonFinite {
            what: "time",
            row,
            col: 0,
        }),
    }
}

/// Fails unless `time` increases strictly.
fn check_time_increasing(time: &[f64]) -> Result<()> {
    if time.windows(2).any(|w| w[1] <= w[0]) {
        return Err(Error::InvalidArgument {
            name: "time",
            reason: "must increase strictly".to_owned(),
        });
    }
    Ok(())
}

/// The extremes of `signal`; fails at its first NaN or infinity.
fn finite_extremes<S: Signal>(signal: S) -> Result<Extremes> {
    let extremes = signal.extremes();
    if !extremes.finite {
        // Only on failure: find where.
        let row = signal.samples().position(|v| !v.is_finite()).unwrap_or(0);
        return Err(Error::NonFinite {
            what: "signal",
            row,
            col: 0,
        });
    }
    Ok(extremes)
}

/// Time at which the record first reaches `level` going in direction `d`,
/// interpolated linearly between the samples around the crossing, and the
/// index of the sample on or past it.
///
/// The search starts at sample `from`, which must not be past the crossing
/// and, unless it is 0, must lie strictly on the near side of the level.
fn crossing<S: Signal>(
    time: &[f64],
    signal: S,
    level: f64,
    d: f64,
    from: usize,
) -> Option<(usize, f64)> {
    let mut previous = None;
    for (k, y) in signal.samples().enumerate().skip(from) {
        if d * (y - level) >= 0.0 {
            let t1 = *time.get(k)?;
            // Sample k - 1 is strictly on the near side of the level and
            // sample k on or past it, so y1 != y0 and the interpolation is
            // well defined.
            let t = match (previous, k.checked_sub(1).and_then(|j| time.get(j))) {
                (Some(y0), Some(&t0)) => {
                    let t: f64 = t0 + (t1 - t0) * (level - y0) / (y - y0);
                    if t.is_finite() {
                        t
                    } else {
                        // Near the ends of the f64 range: in halves and as a
                        // convex combination of t0 and t1, which cannot overflow.
                        let fraction = (level / 2.0 - y0 / 2.0) / (y / 2.0 - y0 / 2.0);
                        t0 * (1.0 - fraction) + t1 * fraction
                    }
                }
                _ => t1,
            };
            return Some((k, t));
        }
        previous = Some(y);
    }
    None
}

/// The sample of largest magnitude and its index (the first one on ties).
///
/// The largest magnitude is that of the smallest or of the largest sample;
/// the scan for its first occurrence stops there.
fn peak<S: Signal>(signal: S, extremes: &Extremes) -> (usize, f64) {
    let largest = extremes.min.abs().max(extremes.max.abs());
    if largest > 0.0 {
        // `|y| >= largest` holds exactly for the samples of largest magnitude.
        if let Some((k, y)) = signal
            .samples()
            .enumerate()
            .find(|(_, y)| y.abs() >= largest)
        {
            return (k, y);
        }
    }
    (0, 0.0)
}

/// Overshoot and undershoot in half the units of the signal (see
/// [`StepInfo`]): halves, so that a difference of two samples near
/// `±f64::MAX` does not overflow.
///
/// Subtracting a constant preserves the order of the samples (rounding is
/// monotone), so the largest `d (y - yf)` is that of the largest or the
/// smallest sample: the extremes give the excursions without another pass.
fn half_excursions(extremes: &Extremes, y0: f64, yf: f64, moves: bool) -> (f64, f64) {
    let half = |a: f64, b: f64| a / 2.0 - b / 2.0;
    let (above_final, below_final) = (half(extremes.max, yf), half(yf, extremes.min));
    let (above_start, below_start) = (half(extremes.max, y0), half(y0, extremes.min));
    let (over, under) = if !moves {
        (above_final.max(below_final), 0.0)
    } else if yf > y0 {
        (above_final, below_start)
    } else {
        (below_final, above_start)
    };
    (over.max(0.0), under.max(0.0))
}

/// `100 excursion / scale` for an excursion given in halves: `200 half /
/// scale` is the same number, and when it overflows on the way,
/// `200 (half / scale)` may not.
fn percent(half: f64, scale: f64) -> f64 {
    let p = 200.0 * half / scale;
    if p.is_finite() {
        p
    } else {
        200.0 * (half / scale)
    }
}

/// The first sample time after which `|y - yf| <= band` holds to the end:
/// a backward scan that stops at the last sample outside the band.
fn settling_time<S: Signal>(time: &[f64], signal: S, yf: f64, band: f64) -> Option<f64> {
    match signal.samples().rposition(|y| (y - yf).abs() > band) {
        None => time.first().copied(),
        Some(last_out) => time.get(last_out + 1).copied(),
    }
}

/// Time between the crossings of the rise limits `(low, high)`, fractions of
/// the net motion `yf - y0` (non-zero: only called for a moving response).
fn rise_time<S: Signal>(
    time: &[f64],
    signal: S,
    y0: f64,
    yf: f64,
    (low, high): (f64, f64),
) -> Option<f64> {
    let d = (yf - y0).signum();
    let level = |fraction: f64| {
        let level = y0 + fraction * (yf - y0);
        if level.is_finite() {
            level
        } else {
            // yf - y0 overflowed: the convex combination cannot.
            y0 * (1.0 - fraction) + yf * fraction
        }
    };
    let (k_low, t_low) = crossing(time, signal, level(low), d, 0)?;
    // The upper level lies beyond the lower one in direction d, so its first
    // crossing is not before `k_low`, and the sample before `k_low` is short
    // of both levels: the search resumes there.
    let (_, t_high) = crossing(time, signal, level(high), d, k_low.saturating_sub(1))?;
    Some(t_high - t_low)
}

impl StepInfo {
    /// Metrics of the record `signal` sampled at `time` (seconds, strictly increasing).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] for an empty record, `time` and `signal` of
    /// different lengths, times not strictly increasing, a zero or non-finite
    /// amplitude, a band outside (0, 1), rise limits not `0 < low < high < 1`;
    /// [`Error::NonFinite`] with `"time"` or `"signal"` at the first NaN or
    /// infinity; [`Error::Unsupported`] when a metric overflows `f64` (an
    /// overshoot percentage beyond `f64::MAX`, a rise time over times that
    /// span more than it). Differences of samples are formed in halves, so
    /// records anywhere in the f64 range are measured.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{Error, metrics::{StepInfo, StepInfoSettings}};
    ///
    /// // a disturbance-rejection record: returns to zero after a 0.004 excursion
    /// let t = [0.0, 0.1, 0.2, 0.3];
    /// let y = [0.0, -0.004, 0.001, 0.0];
    /// let info = StepInfo::new(&t, &y, &StepInfoSettings::new(0.1).with_final_value(0.0))?;
    /// assert!((info.overshoot_percent() - 4.0).abs() < 1e-12); // 4 % of the 0.1 step
    /// assert_eq!(info.rise_time(), None);
    ///
    /// let err = StepInfo::new(&t, &y, &StepInfoSettings::new(0.0)).unwrap_err();
    /// assert!(matches!(err, Error::InvalidArgument { name: "amplitude", .. }));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn new(time: &[f64], signal: &[f64], settings: &StepInfoSettings) -> Result<Self> {
        settings.validate()?;
        if signal.is_empty() {
            return Err(empty_record());
        }
        if time.len() != signal.len() {
            return Err(Error::InvalidArgument {
                name: "time",
                reason: format!("{} times for {} samples", time.len(), signal.len()),
            });
        }
        check_time_finite(time)?;
        let extremes = finite_extremes(signal)?;
        check_time_increasing(time)?;
        Self::measure(time, signal, &extremes, settings)
    }

    /// Metrics of output `output` of a simulated response.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] when `output` is out of range, then as [`StepInfo::new`].
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{StateSpace, metrics::{StepInfo, StepInfoSettings}, simulate::{self, StepSettings}};
    /// use nalgebra::DMatrix;
    ///
    /// let sys = StateSpace::new_discrete(
    ///     DMatrix::from_element(1, 1, 0.5),
    ///     DMatrix::from_element(1, 1, 0.5),
    ///     DMatrix::from_element(1, 1, 1.0),
    ///     DMatrix::zeros(1, 1),
    ///     0.1,
    /// )?;
    /// let r = simulate::step(&sys, &StepSettings::new(0, 3.0))?;
    /// let info = StepInfo::from_response(&r, 0, &StepInfoSettings::new(1.0).with_final_value(1.0))?;
    /// assert_eq!(info.overshoot_percent(), 0.0);
    /// assert!(info.settling_time().is_some());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn from_response(
        response: &Response,
        output: usize,
        settings: &StepInfoSettings,
    ) -> Result<Self> {
        let outputs = response.outputs();
        let (rows, cols) = outputs.shape();
        let signal = Strided::row(outputs.as_slice(), rows, cols, output).ok_or_else(|| {
            Error::InvalidArgument {
                name: "output",
                reason: format!("output {output} out of range for {rows} outputs"),
            }
        })?;
        settings.validate()?;
        let time = response.time().as_slice();
        if time.len() != cols {
            return Err(Error::InvalidArgument {
                name: "time",
                reason: format!("{} times for {cols} samples", time.len()),
            });
        }
        // A simulation samples at t_k = k h with h positive and finite and
        // fewer than 2^52 samples, so its times increase strictly; only the
        // last, largest one could have overflowed.
        if !time.last().is_some_and(|t| t.is_finite()) {
            check_time_finite(time)?;
        }
        if rows == 1 {
            // A single output is contiguous: the plain slice path.
            let signal = signal.span;
            let extremes = finite_extremes(signal)?;
            Self::measure(time, signal, &extremes, settings)
        } else {
            // One gathering pass, then the contiguous path: its vectorized
            // extremes and plain scans more than pay for the copy (the
            // travel of a two-output step of 10,001 samples measured in
            // two thirds of the time of the strided passes).
            let row: Vec<f64> = signal.samples().collect();
            let signal = row.as_slice();
            let extremes = finite_extremes(signal)?;
            Self::measure(time, signal, &extremes, settings)
        }
    }

    /// The metrics of a checked record: valid settings, `time` finite,
    /// strictly increasing and as long as `signal`, `extremes` those of a
    /// finite `signal`.
    fn measure<S: Signal>(
        time: &[f64],
        signal: S,
        extremes: &Extremes,
        settings: &StepInfoSettings,
    ) -> Result<Self> {
        let Some(y0) = signal.samples().next() else {
            return Err(empty_record());
        };
        let yf = settings
            .final_value
            .unwrap_or_else(|| signal.samples().next_back().unwrap_or(y0));
        let scale = settings.amplitude.abs();
        let band = settings.band * scale;
        let (peak_index, peak) = peak(signal, extremes);
        // An overflowing yf - y0 is +inf here: it moves.
        let moves = (yf - y0).abs() > band;
        let (overshoot, undershoot) = half_excursions(extremes, y0, yf, moves);
        let rise_time = if moves {
            rise_time(time, signal, y0, yf, settings.rise)
        } else {
            None
        };
        let info = Self {
            peak,
            peak_time: time.get(peak_index).copied().unwrap_or(0.0),
            overshoot_percent: percent(overshoot, scale),
            undershoot_percent: percent(undershoot, scale),
            settling_time: settling_time(time, signal, yf, band),
            rise_time,
            final_value: yf,
        };
        info.finite()
    }

    /// `self`, or [`Error::Unsupported`] when a metric overflows `f64`
    /// (an excursion of 1e300 against an amplitude of 1e-10, a rise over
    /// times spanning more than `f64::MAX`): never an `Ok` holding an infinity.
    fn finite(self) -> Result<Self> {
        let metrics = [
            ("overshoot", self.overshoot_percent),
            ("undershoot", self.undershoot_percent),
            ("rise time", self.rise_time.unwrap_or(0.0)),
            ("settling time", self.settling_time.unwrap_or(0.0)),
            ("peak time", self.peak_time),
        ];
        match metrics.iter().find(|(_, v)| !v.is_finite()) {
            None => Ok(self),
            Some((what, v)) => Err(Error::Unsupported {
                reason: format!("the {what} of this record overflows f64 ({v})"),
            }),
        }
    }

    /// The sample of largest magnitude (with its sign).
    pub fn peak(&self) -> f64 {
        self.peak
    }

    /// Time of the [`peak`](Self::peak) in seconds.
    pub fn peak_time(&self) -> f64 {
        self.peak_time
    }

    /// Overshoot in percent of the stated amplitude (see the type documentation).
    pub fn overshoot_percent(&self) -> f64 {
        self.overshoot_percent
    }

    /// Undershoot in percent of the stated amplitude: initial motion against
    /// the direction of the final value (a non-minimum-phase response).
    pub fn undershoot_percent(&self) -> f64 {
        self.undershoot_percent
    }

    /// Settling time in seconds, `None` when the record ends outside the band.
    pub fn settling_time(&self) -> Option<f64> {
        self.settling_time
    }

    /// Rise time in seconds between the rise limits (default 10 % to 90 % of the net motion).
    pub fn rise_time(&self) -> Option<f64> {
        self.rise_time
    }

    /// The final value used (given, or the last sample).
    pub fn final_value(&self) -> f64 {
        self.final_value
    }
}
