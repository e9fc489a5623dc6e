//! What a weighted value means: comfort reactions, health guidance, the EU
//! daily exposure values, and the vector sum over axes.

use std::fmt;

use crate::{Error, Result, scale};

/// Fails unless a daily exposure time lies in (0, 24] h.
fn checked_hours(hours: f64) -> Result<()> {
    if hours > 0.0 && hours <= 24.0 {
        Ok(())
    } else {
        Err(Error::InvalidArgument {
            name: "hours",
            reason: format!("daily exposure must lie in (0, 24] h, got {hours}"),
        })
    }
}

/// `value`, or [`Error::Unsupported`] naming `what` when it overflowed or
/// rounded to zero (`nonzero`: the true value is not zero).
fn representable(what: &str, value: f64, nonzero: bool) -> Result<f64> {
    let how = if !value.is_finite() {
        "overflows"
    } else if nonzero && value == 0.0 {
        "underflows"
    } else {
        return Ok(value);
    };
    Err(Error::Unsupported {
        reason: format!("the {what} {how} f64"),
    })
}

fn checked_value(name: &'static str, value: f64) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidArgument {
            name,
            reason: format!("must be finite and non-negative, got {value}"),
        })
    }
}

/// The likely reactions to a total weighted acceleration in public transport,
/// ISO 2631-1:1997, Annex C, C.2.3 (m/s², bands overlapping as printed).
///
/// | reaction | a_w (m/s²) |
/// |---|---|
/// | not uncomfortable | < 0.315 |
/// | a little uncomfortable | 0.315 to 0.63 |
/// | fairly uncomfortable | 0.5 to 1 |
/// | uncomfortable | 0.8 to 1.6 |
/// | very uncomfortable | 1.25 to 2.5 |
/// | extremely uncomfortable | > 2 |
///
/// # Examples
///
/// ```
/// use lumped_model::comfort::ComfortReaction;
///
/// use ComfortReaction::*;
/// assert_eq!(ComfortReaction::for_rms(0.2)?, vec![NotUncomfortable]);
/// assert_eq!(ComfortReaction::for_rms(0.9)?, vec![FairlyUncomfortable, Uncomfortable]);
/// assert_eq!(ComfortReaction::for_rms(3.0)?, vec![ExtremelyUncomfortable]);
/// assert_eq!(Uncomfortable.band(), (0.8, Some(1.6)));
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ComfortReaction {
    /// Less than 0.315 m/s².
    NotUncomfortable,
    /// 0.315 m/s² to 0.63 m/s².
    ALittleUncomfortable,
    /// 0.5 m/s² to 1 m/s².
    FairlyUncomfortable,
    /// 0.8 m/s² to 1.6 m/s².
    Uncomfortable,
    /// 1.25 m/s² to 2.5 m/s².
    VeryUncomfortable,
    /// Greater than 2 m/s².
    ExtremelyUncomfortable,
}

impl ComfortReaction {
    /// Every reaction, from the mildest.
    pub const ALL: [ComfortReaction; 6] = [
        ComfortReaction::NotUncomfortable,
        ComfortReaction::ALittleUncomfortable,
        ComfortReaction::FairlyUncomfortable,
        ComfortReaction::Uncomfortable,
        ComfortReaction::VeryUncomfortable,
        ComfortReaction::ExtremelyUncomfortable,
    ];

    /// The band `(from, to)` in m/s², `to = None` for the open top band
    /// (ISO 2631-1:1997, C.2.3). A value belongs to a band when
    /// `from <= a_w < to`.
    pub fn band(self) -> (f64, Option<f64>) {
        match self {
            ComfortReaction::NotUncomfortable => (0.0, Some(0.315)),
            ComfortReaction::ALittleUncomfortable => (0.315, Some(0.63)),
            ComfortReaction::FairlyUncomfortable => (0.5, Some(1.0)),
            ComfortReaction::Uncomfortable => (0.8, Some(1.6)),
            ComfortReaction::VeryUncomfortable => (1.25, Some(2.5)),
            ComfortReaction::ExtremelyUncomfortable => (2.0, None),
        }
    }

    /// The reactions whose band holds `a_w` (one or two, as the bands overlap).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] unless `a_w` is finite and non-negative.
    pub fn for_rms(a_w: f64) -> Result<Vec<ComfortReaction>> {
        checked_value("a_w", a_w)?;
        Ok(Self::ALL
            .into_iter()
            .filter(|r| {
                let (from, to) = r.band();
                a_w >= from && to.is_none_or(|to| a_w < to)
            })
            .collect())
    }
}

/// The reaction in the words of ISO 2631-1:1997, C.2.3 ("a little
/// uncomfortable"), for reports.
///
/// ```
/// use lumped_model::comfort::ComfortReaction;
///
/// let words: Vec<String> = ComfortReaction::for_rms(0.9)?.iter().map(|r| r.to_string()).collect();
/// assert_eq!(words, ["fairly uncomfortable", "uncomfortable"]);
/// # Ok::<(), lumped_model::Error>(())
/// ```
impl fmt::Display for ComfortReaction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ComfortReaction::NotUncomfortable => "not uncomfortable",
            ComfortReaction::ALittleUncomfortable => "a little uncomfortable",
            ComfortReaction::FairlyUncomfortable => "fairly uncomfortable",
            ComfortReaction::Uncomfortable => "uncomfortable",
            ComfortReaction::VeryUncomfortable => "very uncomfortable",
            ComfortReaction::ExtremelyUncomfortable => "extremely uncomfortable",
        })
    }
}

/// Where an exposure lies against the health guidance caution zone of
/// ISO 2631-1:1997, Annex B (Figure B.1), ordered from the mildest; see
/// [`HealthGuidance`] for the verdict from both readings.
///
/// The 8 h bounds 0.43 and 0.86 m/s² are those of eq. (B.1) as the zone is
/// usually quoted. They have not been checked against the printed Annex B:
/// the stored copies of the standard end at the contents page. Secondary
/// sources give 0.45–0.9 m/s² read from Figure B.1, and 0.47–0.93 m/s² from
/// the VDV bounds.
///
/// # Examples
///
/// ```
/// use lumped_model::comfort::HealthZone;
///
/// assert_eq!(HealthZone::for_rms(0.3, 8.0)?, HealthZone::BelowCaution);
/// assert_eq!(HealthZone::for_rms(0.6, 8.0)?, HealthZone::Caution);
/// // eq. (B.1): the zone scales with T^-1/2; for 2 h it starts at 0.86 m/s²
/// assert_eq!(HealthZone::for_rms(0.6, 2.0)?, HealthZone::BelowCaution);
/// assert_eq!(HealthZone::for_vdv(20.0)?, HealthZone::AboveCaution);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum HealthZone {
    /// Below the zone: health effects not clearly documented or observed.
    BelowCaution,
    /// In the zone: caution with respect to potential health risks.
    Caution,
    /// Above the zone: health risks are likely.
    AboveCaution,
}

/// Lower bound of the caution zone at 8 h by eq. (B.1) (m/s²),
/// ISO 2631-1:1997, Figure B.1.
pub const CAUTION_RMS_8H_LOWER: f64 = 0.43;
/// Upper bound of the caution zone at 8 h by eq. (B.1) (m/s²),
/// ISO 2631-1:1997, Figure B.1.
pub const CAUTION_RMS_8H_UPPER: f64 = 0.86;
/// Lower bound of the caution zone in VDV (m/s^1.75), ISO 2631-1:1997, B.3.2.
pub const CAUTION_VDV_LOWER: f64 = 8.5;
/// Upper bound of the caution zone in VDV (m/s^1.75), ISO 2631-1:1997, B.3.2.
pub const CAUTION_VDV_UPPER: f64 = 17.0;

impl HealthZone {
    fn classify(value: f64, lower: f64, upper: f64) -> Self {
        if value < lower {
            HealthZone::BelowCaution
        } else if value <= upper {
            HealthZone::Caution
        } else {
            HealthZone::AboveCaution
        }
    }

    /// The zone of a daily exposure to `a_w` (m/s², the vector sum with the
    /// health factors) for `hours` hours, by eq. (B.1) of ISO 2631-1:1997,
    /// `a_w1 T1^½ = a_w2 T2^½`: the bounds at `T` are those at 8 h
    /// ([`CAUTION_RMS_8H_LOWER`], [`CAUTION_RMS_8H_UPPER`]) times `(8 h / T)^½`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] unless `a_w` is finite and non-negative and
    /// `hours` lies in (0, 24] (the range of Figure B.1 is 10 min to 24 h).
    pub fn for_rms(a_w: f64, hours: f64) -> Result<Self> {
        checked_value("a_w", a_w)?;
        checked_hours(hours)?;
        let scale = (8.0 / hours).sqrt();
        Ok(Self::classify(
            a_w,
            CAUTION_RMS_8H_LOWER * scale,
            CAUTION_RMS_8H_UPPER * scale,
        ))
    }

    /// The zone of a daily vibration dose value (m/s^1.75), ISO 2631-1:1997,
    /// B.3.2: 8.5 to 17 m/s^1.75.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] unless `vdv` is finite and non-negative.
    pub fn for_vdv(vdv: f64) -> Result<Self> {
        checked_value("vdv", vdv)?;
        Ok(Self::classify(vdv, CAUTION_VDV_LOWER, CAUTION_VDV_UPPER))
    }
}

/// The zone in words, for reports.
///
/// ```
/// use lumped_model::comfort::HealthZone;
///
/// assert_eq!(HealthZone::Caution.to_string(), "in the health guidance caution zone");
/// ```
impl fmt::Display for HealthZone {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            HealthZone::BelowCaution => "below the health guidance caution zone",
            HealthZone::Caution => "in the health guidance caution zone",
            HealthZone::AboveCaution => "above the health guidance caution zone",
        })
    }
}

/// The health guidance of ISO 2631-1:1997, Annex B, from both of its
/// readings of one daily exposure: the weighted r.m.s. `a_w` over the daily
/// exposure time against the zone of eq. (B.1), and the daily vibration dose
/// value against its zone (B.3.2).
///
/// The two readings can place one day in different zones: the r.m.s. zone
/// scales with `T^-½` and the VDV with `T^-¼`, and motion with shocks (a
/// high crest factor) has a VDV well above the steady-vibration estimate,
/// which the r.m.s. underestimates (6.2.1, 6.3.3). The verdict is the more severe of the two readings, and
/// [`decided_by`](Self::decided_by) says which one it is: a report gives
/// both, as 6.3.3 asks when the additional method applies.
///
/// # Examples
///
/// ```
/// use lumped_model::comfort::{DailyExposure, HealthGuidance, HealthZone};
///
/// // 0.4 m/s² over 8 h: below the r.m.s. zone; a VDV of 9 m/s^1.75 (shocks
/// // raise it above 1.4 a_w T^1/4 = 7.2) puts the day in the caution zone
/// let day = HealthGuidance::new(0.4, 8.0, 9.0)?;
/// assert_eq!(day.by_rms(), HealthZone::BelowCaution);
/// assert_eq!(day.by_vdv(), HealthZone::Caution);
/// assert_eq!(day.zone(), HealthZone::Caution);
/// assert_eq!(day.decided_by(), "VDV");
/// assert_eq!(day.to_string(), "in the health guidance caution zone (by the VDV; by the r.m.s.: below the health guidance caution zone)");
/// // steady vibration: the VDV estimated from the r.m.s. gives one verdict
/// let steady = HealthGuidance::new(0.4, 8.0, DailyExposure::estimated_vdv(0.4, 8.0 * 3600.0)?)?;
/// assert_eq!(steady.zone(), HealthZone::BelowCaution);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HealthGuidance {
    rms: HealthZone,
    vdv: HealthZone,
}

impl HealthGuidance {
    /// The guidance for a daily exposure to `a_w` (m/s², with the health
    /// axis factors) for `hours` hours whose daily vibration dose value is
    /// `vdv` (m/s^1.75; the VDV of the whole day, see
    /// [`DailyExposure::daily_vdv`] for a record shorter than the day).
    ///
    /// # Errors
    ///
    /// As [`HealthZone::for_rms`] and [`HealthZone::for_vdv`].
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::comfort::{HealthGuidance, HealthZone};
    ///
    /// assert_eq!(HealthGuidance::new(1.0, 8.0, 20.0)?.zone(), HealthZone::AboveCaution);
    /// assert!(HealthGuidance::new(1.0, 30.0, 20.0).is_err()); // more than a day
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn new(a_w: f64, hours: f64, vdv: f64) -> Result<Self> {
        Ok(Self {
            rms: HealthZone::for_rms(a_w, hours)?,
            vdv: HealthZone::for_vdv(vdv)?,
        })
    }

    /// The zone by the r.m.s. reading (eq. B.1).
    pub fn by_rms(&self) -> HealthZone {
        self.rms
    }

    /// The zone by the VDV reading (B.3.2).
    pub fn by_vdv(&self) -> HealthZone {
        self.vdv
    }

    /// The verdict: the more severe of the two readings.
    pub fn zone(&self) -> HealthZone {
        self.rms.max(self.vdv)
    }

    /// Which reading decides the verdict: `"r.m.s."`, `"VDV"`, or
    /// `"r.m.s. and VDV"` when they agree.
    pub fn decided_by(&self) -> &'static str {
        match self.rms.cmp(&self.vdv) {
            std::cmp::Ordering::Greater => "r.m.s.",
            std::cmp::Ordering::Less => "VDV",
            std::cmp::Ordering::Equal => "r.m.s. and VDV",
        }
    }
}

/// The verdict and, when the two readings disagree, the milder one.
impl fmt::Display for HealthGuidance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.rms.cmp(&self.vdv) {
            std::cmp::Ordering::Equal => write!(f, "{} (by the r.m.s. and the VDV)", self.rms),
            std::cmp::Ordering::Greater => {
                write!(f, "{} (by the r.m.s.; by the VDV: {})", self.rms, self.vdv)
            }
            std::cmp::Ordering::Less => {
                write!(f, "{} (by the VDV; by the r.m.s.: {})", self.vdv, self.rms)
            }
        }
    }
}

/// Where a daily exposure lies against Directive 2002/44/EC of the European
/// Parliament and Council (whole-body vibration), Article 3(2).
///
/// # Examples
///
/// ```
/// use lumped_model::comfort::{DailyExposure, EuLevel};
///
/// // 0.7 m/s² for 4 h: A(8) = 0.7 (4/8)^½ = 0.49 m/s², below the action value
/// let a8 = DailyExposure::a8(0.7, 4.0)?;
/// assert!((a8 - 0.7 * 0.5_f64.sqrt()).abs() < 1e-15);
/// assert_eq!(DailyExposure::level_a8(a8)?, EuLevel::BelowAction);
/// assert_eq!(DailyExposure::level_vdv(25.0)?, EuLevel::AboveLimit);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DailyExposure;

/// Against the action and limit values of Directive 2002/44/EC.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EuLevel {
    /// Below the daily exposure action value.
    BelowAction,
    /// At or above the action value, below the limit value.
    AboveAction,
    /// Above the daily exposure limit value.
    AboveLimit,
}

/// The level in words, for reports.
///
/// ```
/// use lumped_model::comfort::EuLevel;
///
/// assert_eq!(EuLevel::AboveAction.to_string(), "at or above the daily exposure action value, below the limit value");
/// ```
impl fmt::Display for EuLevel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            EuLevel::BelowAction => "below the daily exposure action value",
            EuLevel::AboveAction => {
                "at or above the daily exposure action value, below the limit value"
            }
            EuLevel::AboveLimit => "above the daily exposure limit value",
        })
    }
}

/// Daily exposure action value `A(8)` (m/s²), Directive 2002/44/EC, Art. 3(2)(b).
pub const EU_ACTION_A8: f64 = 0.5;
/// Daily exposure limit value `A(8)` (m/s²), Directive 2002/44/EC, Art. 3(2)(a).
pub const EU_LIMIT_A8: f64 = 1.15;
/// Daily exposure action value as VDV (m/s^1.75), Directive 2002/44/EC, Art. 3(2)(b).
pub const EU_ACTION_VDV: f64 = 9.1;
/// Daily exposure limit value as VDV (m/s^1.75), Directive 2002/44/EC, Art. 3(2)(a).
pub const EU_LIMIT_VDV: f64 = 21.0;

impl DailyExposure {
    /// The daily exposure `A(8) = a_w (T / 8 h)^½` (Directive 2002/44/EC,
    /// Annex A, point 1), `a_w` the highest of the axis values `1.4 a_wx`,
    /// `1.4 a_wy`, `a_wz` (m/s²) and `hours` the daily exposure time.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] unless `a_w` is finite and non-negative
    /// and `hours` in (0, 24]; [`Error::Unsupported`] when `A(8)` overflows
    /// `f64` (`a_w` near `f64::MAX` over more than 8 h) or rounds to zero.
    pub fn a8(a_w: f64, hours: f64) -> Result<f64> {
        checked_value("a_w", a_w)?;
        checked_hours(hours)?;
        representable("A(8)", a_w * (hours / 8.0).sqrt(), a_w > 0.0)
    }

    /// The estimated vibration dose value `eVDV = 1.4 a_w T^¼` (m/s^1.75) of
    /// an exposure to the weighted r.m.s. `a_w` (m/s²) for `seconds`
    /// (BS 6841:1987; M. J. Griffin, Handbook of Human Vibration, 1990): the
    /// VDV of steady, Gaussian-like vibration. Motion with shocks has a larger measured VDV
    /// ([`Exposure::vdv`](super::Exposure::vdv)), which is then the one to use.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] unless `a_w` and `seconds` are finite and
    /// non-negative; [`Error::Unsupported`] when the value overflows.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::comfort::DailyExposure;
    ///
    /// // 0.5 m/s² for 8 h: 1.4 * 0.5 * 28800^1/4 = 9.1 m/s^1.75
    /// let evdv = DailyExposure::estimated_vdv(0.5, 8.0 * 3600.0)?;
    /// assert!((evdv - 0.7 * 28800f64.powf(0.25)).abs() < 1e-12);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn estimated_vdv(a_w: f64, seconds: f64) -> Result<f64> {
        checked_value("a_w", a_w)?;
        checked_value("seconds", seconds)?;
        representable(
            "estimated VDV",
            1.4 * a_w * seconds.sqrt().sqrt(),
            a_w > 0.0 && seconds > 0.0,
        )
    }

    /// The daily VDV of a record of `record_seconds` whose VDV is `vdv`,
    /// repeated over a daily exposure of `day_seconds`:
    /// `vdv (day / record)^¼` (the fourth powers of the VDV add over the day).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] unless `vdv` is finite and non-negative and
    /// both durations are positive and finite; [`Error::Unsupported`] when
    /// the value overflows.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::comfort::DailyExposure;
    ///
    /// // 10 min measured with VDV 4 m/s^1.75, repeated over 8 h (48 times)
    /// let day = DailyExposure::daily_vdv(4.0, 600.0, 8.0 * 3600.0)?;
    /// assert!((day - 4.0 * 48f64.powf(0.25)).abs() < 1e-12);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn daily_vdv(vdv: f64, record_seconds: f64, day_seconds: f64) -> Result<f64> {
        checked_value("vdv", vdv)?;
        for (name, t) in [
            ("record_seconds", record_seconds),
            ("day_seconds", day_seconds),
        ] {
            if !(t.is_finite() && t > 0.0) {
                return Err(Error::InvalidArgument {
                    name,
                    reason: format!("must be positive and finite, got {t}"),
                });
            }
        }
        let ratio = (day_seconds / record_seconds).sqrt().sqrt();
        representable("daily VDV", vdv * ratio, vdv > 0.0)
    }

    fn level(value: f64, action: f64, limit: f64) -> EuLevel {
        if value > limit {
            EuLevel::AboveLimit
        } else if value >= action {
            EuLevel::AboveAction
        } else {
            EuLevel::BelowAction
        }
    }

    /// `A(8)` against [`EU_ACTION_A8`] and [`EU_LIMIT_A8`].
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] unless `a8` is finite and non-negative.
    pub fn level_a8(a8: f64) -> Result<EuLevel> {
        checked_value("a8", a8)?;
        Ok(Self::level(a8, EU_ACTION_A8, EU_LIMIT_A8))
    }

    /// A daily VDV against [`EU_ACTION_VDV`] and [`EU_LIMIT_VDV`].
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] unless `vdv` is finite and non-negative.
    pub fn level_vdv(vdv: f64) -> Result<EuLevel> {
        checked_value("vdv", vdv)?;
        Ok(Self::level(vdv, EU_ACTION_VDV, EU_LIMIT_VDV))
    }
}

/// Multiplying factors `k_x, k_y, k_z` of the vector sum (ISO 2631-1:1997, 7.2.3 and 8.2.3).
///
/// # Examples
///
/// ```
/// use lumped_model::comfort::AxisFactors;
///
/// // a_v = (1.4² 0.3² + 1.4² 0.2² + 0.5²)^½
/// let a_v = AxisFactors::HEALTH_SEATED.vector_sum([0.3, 0.2, 0.5])?;
/// assert!((a_v - (1.96f64 * 0.09 + 1.96 * 0.04 + 0.25).sqrt()).abs() < 1e-15);
/// let vdv = AxisFactors::HEALTH_SEATED.vector_sum_vdv([1.0, 1.0, 2.0])?;
/// assert!((vdv - (2.0 * 1.4f64.powi(4) + 16.0).powf(0.25)).abs() < 1e-14);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisFactors {
    /// Fore-and-aft factor `k_x`.
    pub x: f64,
    /// Lateral factor `k_y`.
    pub y: f64,
    /// Vertical factor `k_z`.
    pub z: f64,
}

impl AxisFactors {
    /// Health, seated person: `k_x = k_y = 1.4`, `k_z = 1` (ISO 2631-1:1997, 7.2.3).
    pub const HEALTH_SEATED: AxisFactors = AxisFactors {
        x: 1.4,
        y: 1.4,
        z: 1.0,
    };
    /// Comfort, seat surface of a seated person: all 1 (ISO 2631-1:1997, 8.2.3).
    pub const COMFORT_SEAT: AxisFactors = AxisFactors {
        x: 1.0,
        y: 1.0,
        z: 1.0,
    };

    /// The terms `k_i v_i` as `(s_i, e)`, `k_i v_i = s_i 2^e`, formed on
    /// mantissas and exponents so that no product over- or underflows; the
    /// largest `s_i` lies in `[1, 4)` (all zero for a zero sum).
    fn checked(&self, values: [f64; 3]) -> Result<([f64; 3], i32)> {
        for v in values {
            checked_value("values", v)?;
        }
        for k in [self.x, self.y, self.z] {
            checked_value("factors", k)?;
        }
        let terms: [(f64, i32); 3] = std::array::from_fn(|i| {
            let k = [self.x, self.y, self.z][i];
            let ((mk, ek), (mv, ev)) = (scale::frexp(k), scale::frexp(values[i]));
            (mk * mv, ek + ev)
        });
        let e = terms
            .iter()
            .filter(|(m, _)| *m != 0.0)
            .map(|(_, e)| *e)
            .max()
            .unwrap_or(0);
        Ok((terms.map(|(m, ei)| scale::ldexp(m, ei - e)), e))
    }

    /// `a_v = (k_x² a_wx² + k_y² a_wy² + k_z² a_wz²)^½` (ISO 2631-1:1997, eq. 10).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] for a negative or non-finite value or
    /// factor; [`Error::Unsupported`] when the sum overflows `f64` or rounds
    /// to zero though a term is not zero (each `k_i a_wi` is formed without
    /// over- or underflow, so only a sum that `f64` cannot hold is refused).
    pub fn vector_sum(&self, rms: [f64; 3]) -> Result<f64> {
        let ([x, y, z], e) = self.checked(rms)?;
        representable(
            "vector sum",
            scale::ldexp(x.hypot(y).hypot(z), e),
            x > 0.0 || y > 0.0 || z > 0.0,
        )
    }

    /// The total VDV `(Σ (k_i VDV_i)⁴)^¼` (ISO 2631-1:1997, 7.2.3 applied to VDV).
    ///
    /// # Errors
    ///
    /// As [`AxisFactors::vector_sum`].
    pub fn vector_sum_vdv(&self, vdv: [f64; 3]) -> Result<f64> {
        let ([x, y, z], e) = self.checked(vdv)?;
        // scaled by a power of two so that the fourth powers cannot overflow
        let root = (x.powi(4) + y.powi(4) + z.powi(4)).powf(0.25);
        representable(
            "VDV vector sum",
            scale::ldexp(root, e),
            x > 0.0 || y > 0.0 || z > 0.0,
        )
    }
}
