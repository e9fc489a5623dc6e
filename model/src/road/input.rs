//! Which displacement inputs of a model meet the road, with which delay.

use std::f64::consts::PI;

use super::Iso8608;
use super::iso8608::representable;
use crate::{Error, Result, check, scale};

/// A deterministic road event at distance `start` (m) along the road, of
/// `height` (m) and `length` (m), as the road wheels meet it (the seed
/// paper's cosine bump generalized).
///
/// ```text
/// Cosine    z = h/2 (1 - cos(2π s / L))   for 0 <= s <= L   (the paper's bump)
/// HalfSine  z = h sin(π s / L)            for 0 <= s <= L
/// Step      z = h                         for s >= 0
/// Ramp      z = h s / L  (0 <= s <= L),   h beyond
/// ```
///
/// with `s = x - start`, zero before the event.
///
/// # Examples
///
/// ```
/// use lumped_model::road::RoadEvent;
///
/// let bump = RoadEvent::Cosine { height: 0.1, length: 2.0, start: 5.0 };
/// assert_eq!(bump.height_at(4.0), 0.0);
/// assert!((bump.height_at(6.0) - 0.1).abs() < 1e-15);
/// assert!((RoadEvent::Ramp { height: 0.2, length: 4.0, start: 0.0 }.height_at(1.0) - 0.05).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RoadEvent {
    /// A one-period cosine bump.
    Cosine {
        /// Peak height (m).
        height: f64,
        /// Length along the road (m).
        length: f64,
        /// Distance at which it starts (m).
        start: f64,
    },
    /// A half-sine bump.
    HalfSine {
        /// Peak height (m).
        height: f64,
        /// Length along the road (m).
        length: f64,
        /// Distance at which it starts (m).
        start: f64,
    },
    /// A step up (down for a negative height).
    Step {
        /// Height (m).
        height: f64,
        /// Distance of the step (m).
        start: f64,
    },
    /// A ramp to `height` over `length`, then level.
    Ramp {
        /// Final height (m).
        height: f64,
        /// Length of the ramp (m).
        length: f64,
        /// Distance at which it starts (m).
        start: f64,
    },
}

/// The distance `x - start` into an event of `length` when `x` lies on it.
fn inside(x: f64, start: f64, length: f64) -> Option<f64> {
    let s = x - start;
    (0.0..=length).contains(&s).then_some(s)
}

impl RoadEvent {
    /// The road height (m) at distance `x` (m).
    pub fn height_at(&self, x: f64) -> f64 {
        match *self {
            RoadEvent::Cosine {
                height,
                length,
                start,
            } => inside(x, start, length).map_or(0.0, |s| {
                height / 2.0 * (1.0 - (2.0 * PI * s / length).cos())
            }),
            RoadEvent::HalfSine {
                height,
                length,
                start,
            } => inside(x, start, length).map_or(0.0, |s| height * (PI * s / length).sin()),
            RoadEvent::Step { height, start } => {
                if x >= start {
                    height
                } else {
                    0.0
                }
            }
            RoadEvent::Ramp {
                height,
                length,
                start,
            } => height * ((x - start) / length).clamp(0.0, 1.0),
        }
    }

    /// The slope `dz/dx` of the road at distance `x` (m): the rate a wheel
    /// at speed `V` sees is `V dz/dx`. Zero off the event and for a step
    /// (whose jump is an impulse in the rate, which no sample can hold).
    ///
    /// ```
    /// use lumped_model::road::RoadEvent;
    /// use std::f64::consts::PI;
    ///
    /// let bump = RoadEvent::Cosine { height: 0.1, length: 2.0, start: 0.0 };
    /// // steepest a quarter of the way in: h/2 * 2π/L
    /// assert!((bump.slope_at(0.5) - 0.05 * PI).abs() < 1e-15);
    /// assert_eq!(RoadEvent::Ramp { height: 0.2, length: 4.0, start: 0.0 }.slope_at(1.0), 0.05);
    /// ```
    pub fn slope_at(&self, x: f64) -> f64 {
        match *self {
            RoadEvent::Cosine {
                height,
                length,
                start,
            } => inside(x, start, length).map_or(0.0, |s| {
                height / 2.0 * (2.0 * PI / length) * (2.0 * PI * s / length).sin()
            }),
            RoadEvent::HalfSine {
                height,
                length,
                start,
            } => inside(x, start, length)
                .map_or(0.0, |s| height * PI / length * (PI * s / length).cos()),
            RoadEvent::Step { .. } => 0.0,
            RoadEvent::Ramp {
                height,
                length,
                start,
            } => inside(x, start, length).map_or(0.0, |_| height / length),
        }
    }

    fn checked(&self) -> Result<()> {
        let (height, length, start) = match *self {
            RoadEvent::Cosine {
                height,
                length,
                start,
            }
            | RoadEvent::HalfSine {
                height,
                length,
                start,
            }
            | RoadEvent::Ramp {
                height,
                length,
                start,
            } => (height, length, start),
            RoadEvent::Step { height, start } => (height, 1.0, start),
        };
        if height.is_finite() && start.is_finite() && length.is_finite() && length > 0.0 {
            Ok(())
        } else {
            Err(Error::InvalidArgument {
                name: "event",
                reason: format!("height and start must be finite, length positive: {self:?}"),
            })
        }
    }
}

/// One displacement input of a model that meets the road, `position` metres
/// behind the first wheel: at speed `V` it meets the profile `position / V`
/// seconds later ([`RoadInput::delay`], [`RoadEvents::delay`]).
///
/// # Examples
///
/// ```
/// use lumped_model::road::{Iso8608, RoadInput};
///
/// let road = RoadInput::iso8608(Iso8608::C, 10.0).wheel_at("front", 0.0).wheel_at("rear", 2.9);
/// let rear = &road.wheels()[1];
/// assert_eq!((rear.input.as_str(), rear.position), ("rear", 2.9));
/// assert!((road.delay(rear) - 0.29).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Wheel {
    /// Name of the model's displacement input.
    pub input: String,
    /// Distance (m) behind the first wheel.
    pub position: f64,
}

/// Checks the speed and the wheels of a road.
fn check_wheels(speed: f64, wheels: &[Wheel]) -> Result<()> {
    if !(speed.is_finite() && speed > 0.0) {
        return Err(Error::InvalidArgument {
            name: "speed",
            reason: format!("road speed must be positive and finite, got {speed}"),
        });
    }
    if wheels.is_empty() {
        return Err(Error::InvalidArgument {
            name: "wheels",
            reason: "the road meets no input; add one with `wheel_at`".to_owned(),
        });
    }
    for (i, w) in wheels.iter().enumerate() {
        if !(w.position.is_finite() && w.position >= 0.0) {
            return Err(Error::InvalidArgument {
                name: "position",
                reason: format!(
                    "wheel `{}`: position must be finite and >= 0 m behind the first wheel, got {}",
                    w.input, w.position
                ),
            });
        }
        if wheels[..i].iter().any(|o| o.input == w.input) {
            return Err(Error::InvalidArgument {
                name: "wheels",
                reason: format!("input `{}` is given twice", w.input),
            });
        }
    }
    Ok(())
}

/// A stationary random ISO 8608 road under a vehicle at `speed`, met by the
/// named displacement inputs of a model at their positions along the road.
/// Deterministic events are the other type, [`RoadEvents`]: a ride r.m.s.
/// needs this one.
///
/// The builder records; the checks (speed > 0, positions >= 0 and finite,
/// at least one wheel, no wheel twice, and the names against a model) are
/// done by the functions that use the road, which return typed errors.
///
/// # Examples
///
/// ```
/// use lumped_model::road::{Iso8608, RoadInput};
///
/// // the paper's crew vehicle: a1 under the front wheel, a2 3.2 m behind
/// let speed = 10.0;
/// let road = RoadInput::iso8608(Iso8608::C, speed)
///     .wheel_at("a1", 0.0)
///     .wheel_at("a2", 3.2);
/// assert_eq!(road.wheels().len(), 2);
/// assert!((road.delay(&road.wheels()[1]) - 0.32).abs() < 1e-15);
/// // the temporal PSD under every wheel
/// assert!((road.temporal_psd(1.0)? - Iso8608::C.temporal_psd(speed, 1.0)?).abs() < 1e-18);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RoadInput {
    class: Iso8608,
    speed: f64,
    cutoff: Option<f64>,
    wheels: Vec<Wheel>,
}

impl RoadInput {
    /// A stationary random road of `class` at `speed` (m/s), no wheel yet.
    ///
    /// ```
    /// use lumped_model::road::{Iso8608, RoadInput};
    /// assert_eq!(RoadInput::iso8608(Iso8608::B, 20.0).class(), Iso8608::B);
    /// ```
    pub fn iso8608(class: Iso8608, speed: f64) -> Self {
        Self {
            class,
            speed,
            cutoff: None,
            wheels: Vec::new(),
        }
    }

    /// Adds the displacement input `input`, `position` metres behind the
    /// first wheel (0 for the first); its delay is `position / speed`.
    ///
    /// ```
    /// use lumped_model::road::{Iso8608, RoadInput};
    /// let road = RoadInput::iso8608(Iso8608::C, 20.0).wheel_at("front", 0.0).wheel_at("rear", 2.9);
    /// assert!((road.delay(&road.wheels()[1]) - 0.145).abs() < 1e-15);
    /// ```
    pub fn wheel_at(mut self, input: &str, position: f64) -> Self {
        self.wheels.push(Wheel {
            input: input.to_owned(),
            position,
        });
        self
    }

    /// The delay (s) after the first wheel at which `wheel` meets the
    /// profile: `position / speed`.
    ///
    /// ```
    /// use lumped_model::road::{Iso8608, RoadInput};
    /// let road = RoadInput::iso8608(Iso8608::C, 10.0).wheel_at("w", 5.0);
    /// assert_eq!(road.delay(&road.wheels()[0]), 0.5);
    /// ```
    pub fn delay(&self, wheel: &Wheel) -> f64 {
        wheel.position / self.speed
    }

    /// Levels the random profile's PSD below the cut-off `n_c` (cycle/m):
    /// `Gd(n0) n0² / (n² + n_c²)`, the spectrum of
    /// [`Iso8608::shaping_filter`].
    pub fn with_cutoff(mut self, cutoff: f64) -> Self {
        self.cutoff = Some(cutoff);
        self
    }

    /// The speed (m/s).
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// The roughness class of the profile.
    pub fn class(&self) -> Iso8608 {
        self.class
    }

    /// The cut-off of the profile's PSD (cycle/m), if any.
    pub fn cutoff(&self) -> Option<f64> {
        self.cutoff
    }

    /// The wheels, in the order added.
    pub fn wheels(&self) -> &[Wheel] {
        &self.wheels
    }

    /// Checks everything that does not need a model.
    pub(crate) fn checked(&self) -> Result<()> {
        if let Some(c) = self.cutoff {
            check::positive("cutoff", c)?;
        }
        check_wheels(self.speed, &self.wheels)
    }

    /// The one-sided temporal PSD (m²/Hz) of the random profile under each
    /// wheel at `f_hz`: `Gd(f/V)/V`, or with the cut-off
    /// `Gd(n0) n0² V / (f² + (n_c V)²)`.
    ///
    /// Formed on mantissas and exponents (`n_c V` and `f² + (n_c V)²` may
    /// overflow where the PSD does not), like [`Iso8608::temporal_psd`].
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] for a road without a random profile, an
    /// invalid road (see the type), or `f_hz` not positive and finite
    /// (zero is allowed with a cut-off); [`Error::Unsupported`] when the PSD
    /// overflows `f64` or rounds to zero.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{Error, road::{Iso8608, RoadInput}};
    ///
    /// // (n_c V)² = 1e400 overflows, the PSD 2.56e-6 · 1e200 / 1e400 does not
    /// let road = RoadInput::iso8608(Iso8608::C, 1e200).wheel_at("w", 0.0).with_cutoff(1.0);
    /// assert!((road.temporal_psd(0.0)? / 2.56e-206 - 1.0).abs() < 1e-15);
    /// let plain = RoadInput::iso8608(Iso8608::C, 10.0).wheel_at("w", 0.0);
    /// assert!(matches!(plain.temporal_psd(1e-300), Err(Error::Unsupported { .. })));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn temporal_psd(&self, f_hz: f64) -> Result<f64> {
        let scaled = self.scaled_psd(f_hz)?;
        representable(scaled, || {
            format!("the road PSD at f = {f_hz:e} Hz and {:e} m/s", self.speed)
        })
    }

    /// `G(f)^½` (m/Hz^½), from the same mantissa and exponent as
    /// [`RoadInput::temporal_psd`]: finite wherever the PSD is within
    /// `(5e-324)² .. (1.8e308)²`, zero or infinite beyond.
    pub(crate) fn temporal_amplitude(&self, f_hz: f64) -> Result<f64> {
        let (m, e) = self.scaled_psd(f_hz)?;
        Ok(scale::sqrt_scaled(m, e))
    }

    /// The temporal PSD as `(m, e)`, the value `m 2^e`.
    fn scaled_psd(&self, f_hz: f64) -> Result<(f64, i32)> {
        self.checked()?;
        let class = self.class;
        let v = self.speed;
        match self.cutoff {
            Some(c) if f_hz.is_finite() && f_hz >= 0.0 => {
                // h = (f² + (n_c V)²)^½ scaled by 2^-k, k the larger exponent
                let (mc, ec) = scale::frexp(c);
                let (mv, ev) = scale::frexp(v);
                let (mcv, ecv) = (mc * mv, ec + ev);
                let k = if f_hz > 0.0 {
                    scale::exponent(f_hz).max(ecv)
                } else {
                    ecv
                };
                let h = scale::ldexp(f_hz, -k).hypot(scale::ldexp(mcv, ecv - k));
                let (m, e) = class.level(v, h);
                Ok((m, e - 2 * k))
            }
            _ => {
                check::positive("speed", v)?;
                check::positive("f_hz", f_hz)?;
                Ok(class.level(v, f_hz))
            }
        }
    }
}

/// Deterministic road events (bumps, steps, ramps) under a vehicle at
/// `speed`, met by the named displacement inputs of a model at their
/// positions along the road. The random road is the other type,
/// [`RoadInput`]; this one is for simulation, not for a ride r.m.s.
///
/// # Examples
///
/// ```
/// use lumped_model::road::{RoadEvent, RoadEvents};
///
/// // a bump met by both wheels, the rear one 3.2 m behind: 0.32 s later
/// let bump = RoadEvents::new(10.0)
///     .wheel_at("a1", 0.0)
///     .wheel_at("a2", 3.2)
///     .event(RoadEvent::Cosine { height: 0.05, length: 1.0, start: 1.0 });
/// let z = bump.event_displacements(&[0.15, 0.47])?;
/// assert!((z[0][0] - 0.05).abs() < 1e-12 && (z[1][1] - 0.05).abs() < 1e-12);
/// # Ok::<(), lumped_model::Error>(())
/// ```
///
/// A ride r.m.s. needs a random road: on events it does not compile.
///
/// ```compile_fail
/// use lumped_model::comfort::ride_rms;
/// use lumped_model::road::RoadEvents;
/// use lumped_model::StateSpace;
///
/// # let sys: StateSpace = unimplemented!();
/// let road = RoadEvents::new(10.0).wheel_at("w", 0.0);
/// let _ = ride_rms(&sys, &road, "y", None);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RoadEvents {
    speed: f64,
    wheels: Vec<Wheel>,
    events: Vec<RoadEvent>,
}

impl RoadEvents {
    /// A level road at `speed` (m/s), no wheel and no event yet.
    ///
    /// ```
    /// use lumped_model::road::RoadEvents;
    /// assert_eq!(RoadEvents::new(8.0).speed(), 8.0);
    /// ```
    pub fn new(speed: f64) -> Self {
        Self {
            speed,
            wheels: Vec::new(),
            events: Vec::new(),
        }
    }

    /// Adds the displacement input `input`, `position` metres behind the
    /// first wheel.
    ///
    /// ```
    /// use lumped_model::road::RoadEvents;
    /// let road = RoadEvents::new(5.0).wheel_at("front", 0.0).wheel_at("rear", 2.5);
    /// assert_eq!(road.delay(&road.wheels()[1]), 0.5);
    /// ```
    pub fn wheel_at(mut self, input: &str, position: f64) -> Self {
        self.wheels.push(Wheel {
            input: input.to_owned(),
            position,
        });
        self
    }

    /// Adds a deterministic event.
    ///
    /// ```
    /// use lumped_model::road::{RoadEvent, RoadEvents};
    /// let road = RoadEvents::new(5.0).event(RoadEvent::Step { height: 0.1, start: 2.0 });
    /// assert_eq!(road.events().len(), 1);
    /// ```
    pub fn event(mut self, event: RoadEvent) -> Self {
        self.events.push(event);
        self
    }

    /// The speed (m/s).
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// The wheels, in the order added.
    pub fn wheels(&self) -> &[Wheel] {
        &self.wheels
    }

    /// The events, in the order added.
    pub fn events(&self) -> &[RoadEvent] {
        &self.events
    }

    /// The delay (s) after the first wheel at which `wheel` meets the road:
    /// `position / speed`.
    ///
    /// ```
    /// # use lumped_model::road::RoadEvents;
    /// let road = RoadEvents::new(4.0).wheel_at("w", 2.0);
    /// assert_eq!(road.delay(&road.wheels()[0]), 0.5);
    /// ```
    pub fn delay(&self, wheel: &Wheel) -> f64 {
        wheel.position / self.speed
    }

    fn checked(&self) -> Result<()> {
        check_wheels(self.speed, &self.wheels)?;
        self.events.iter().try_for_each(RoadEvent::checked)
    }

    /// The height of the deterministic events under each wheel at each of
    /// `times` (s): `out[wheel][k] = Σ events at x = V t_k - position`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] for an invalid road or a non-finite time;
    /// [`Error::Unsupported`] when the heights of overlapping events add up
    /// beyond `f64::MAX` (two steps of `1e308`), naming the wheel and time.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::road::{RoadEvent, RoadEvents};
    /// let road = RoadEvents::new(2.0).wheel_at("w", 1.0).event(RoadEvent::Step { height: 0.1, start: 0.0 });
    /// assert_eq!(road.event_displacements(&[0.4, 0.6])?, vec![vec![0.0, 0.1]]);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn event_displacements(&self, times: &[f64]) -> Result<Vec<Vec<f64>>> {
        self.sum_over_events(times, "heights", RoadEvent::height_at, 1.0)
    }

    /// The rate (m/s) of the deterministic events under each wheel at each
    /// of `times` (s): `out[wheel][k] = V Σ slope at x = V t_k - position`
    /// ([`RoadEvent::slope_at`]), the input `X'` of a physical realization.
    ///
    /// # Errors
    ///
    /// As [`RoadEvents::event_displacements`].
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::road::{RoadEvent, RoadEvents};
    /// let road = RoadEvents::new(2.0).wheel_at("w", 0.0).event(RoadEvent::Ramp { height: 0.1, length: 1.0, start: 0.0 });
    /// assert_eq!(road.event_rates(&[0.25, 1.0])?, vec![vec![0.2, 0.0]]);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn event_rates(&self, times: &[f64]) -> Result<Vec<Vec<f64>>> {
        self.sum_over_events(times, "rates", RoadEvent::slope_at, self.speed)
    }

    /// `factor Σ_events value(event, x)` under each wheel at each time.
    fn sum_over_events(
        &self,
        times: &[f64],
        what: &str,
        value: fn(&RoadEvent, f64) -> f64,
        factor: f64,
    ) -> Result<Vec<Vec<f64>>> {
        self.checked()?;
        if let Some(t) = times.iter().find(|t| !t.is_finite()) {
            return Err(Error::InvalidArgument {
                name: "times",
                reason: format!("non-finite time {t}"),
            });
        }
        self.wheels
            .iter()
            .map(|w| {
                times
                    .iter()
                    .map(|t| {
                        let x = self.speed * (t - self.delay(w));
                        let z = factor * self.events.iter().map(|e| value(e, x)).sum::<f64>();
                        if z.is_finite() {
                            Ok(z)
                        } else {
                            Err(Error::Unsupported {
                                reason: format!(
                                    "the road events' {what} under wheel `{}` at t = {t} s add up beyond f64::MAX",
                                    w.input
                                ),
                            })
                        }
                    })
                    .collect()
            })
            .collect()
    }
}
