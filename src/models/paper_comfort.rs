//! The seat controllers of the comfort study on the whole vehicle, which
//! `examples/comfort` and `examples/endstops` print and
//! `tests/comfort_vehicle.rs` pins: the paper's pole placement (Fig. 5) and
//! a DLQR with integral action, both designed on the 2-DoF [`CrewSeat`] and
//! given the measurement they were designed around (the seat travel)
//! through a Kalman predictor of the 2-DoF model; and an LQG redesigned on
//! the discretized 9-DoF vehicle. Every controller reads `seat_travel` and
//! drives `u`, the names of [`ActiveVehicleCrew`], so
//! [`connect`] closes it around the vehicle by name.
//!
//! ```
//! use lumped::models::paper_comfort::{self, Design};
//!
//! let plant = paper_comfort::plant(&paper_comfort::vehicle())?;
//! let controller = Design::SeatLqr.controller(&plant)?;
//! let closed = paper_comfort::closed_loop(&plant, controller.as_ref())?;
//! assert!(paper_comfort::spectral_radius(&closed)? < 1.0);
//! assert_eq!(closed.output_names().last().map(String::as_str), Some("u"));
//! # Ok::<(), lumped::Error>(())
//! ```

use lumped::control::{Regulator, augment_integral_names, dlqe, dlqr, place};
use lumped::models::{ActiveVehicleCrew, CrewSeat, VehicleCrew};
use lumped::nalgebra::{Complex, DMatrix};
use lumped::{Discretization, Result, SecondOrderModel, StateSpace, connect, series_names};

/// Sampling time of the paper's controller (s).
pub const TS: f64 = 0.0005;
/// The measurement every controller reads.
pub const MEASURED: &str = "seat_travel";
/// The seat actuator's force every controller drives.
pub const FORCE: &str = "u";
/// The road inputs of the two-station vehicle: front, then rear.
pub const ROAD: [&str; 2] = ["a1", "a2"];
/// Outputs of the vehicle plant kept for the analyses.
pub const OUTPUTS: [&str; 6] = [
    "seat_travel",
    "head_acc",
    "seat_acc",
    "head",
    "chassis",
    "seat",
];

/// The vehicle: [`ActiveVehicleCrew`] with the suspension values of Table 3
/// interchanged (as printed the suspension is damped at 24 times critical;
/// interchanged, the chassis modes come near the paper's frequencies).
///
/// ```
/// use lumped::models::paper_comfort as pc;
/// let v = pc::vehicle();
/// assert_eq!((v.kf, v.cf), (1.043658e6, 0.51905e5)); // Table 3's kf and cf interchanged
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn vehicle() -> ActiveVehicleCrew {
    let s = VehicleCrew::DEFAULT.with_suspension_values_swapped();
    ActiveVehicleCrew {
        kf: s.kf,
        kr: s.kr,
        cf: s.cf,
        cr: s.cr,
        ..ActiveVehicleCrew::DEFAULT
    }
}

/// The vehicle discrete at `TS` (ZOH), inputs `[a1, a2, u]`, outputs [`OUTPUTS`].
///
/// ```
/// use lumped::models::paper_comfort as pc;
/// let plant = pc::plant(&pc::vehicle())?;
/// assert_eq!(plant.input_names(), ["a1", "a2", "u"]);
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn plant(vehicle: &ActiveVehicleCrew) -> Result<StateSpace> {
    vehicle
        .proper()?
        .select_names(&["a1", "a2", FORCE], &OUTPUTS)?
        .discretize(TS, Discretization::Zoh)
}

/// The 2-DoF seat discrete at `TS`, inputs `[w, u]`, output `seat_travel`.
///
/// ```
/// use lumped::models::paper_comfort as pc;
/// assert_eq!(pc::seat_plant()?.output_names(), [pc::MEASURED]);
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn seat_plant() -> Result<StateSpace> {
    CrewSeat::DEFAULT
        .proper()?
        .select_names(&["w", FORCE], &["travel"])?
        .discretize(TS, Discretization::Zoh)?
        .with_output_names([MEASURED])
}

/// The poles Fig. 5 asks for: the zeros of the sampled `u -> travel` of the
/// paper's realization (the sampling zero at -0.9477 among them), 0.9992 and 0.5.
///
/// ```
/// use lumped::models::paper_comfort as pc;
/// let poles = pc::paper_poles()?;
/// assert!(poles.iter().any(|p| (p.re + 0.9477).abs() < 1e-3));
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn paper_poles() -> Result<Vec<Complex<f64>>> {
    let tutorial = CrewSeat::DEFAULT
        .tutorial_realization()?
        .discretize(TS, Discretization::Zoh)?;
    let mut poles = tutorial.select_names(&[FORCE], &["travel"])?.zeros()?;
    poles.extend([Complex::new(0.9992, 0.0), Complex::new(0.5, 0.0)]);
    Ok(poles)
}

/// A gain `[K, Kaug]` on the 2-DoF seat with the integral of the travel
/// (`[A 0; TS C I]`, the paper's augmentation), and that augmented plant.
pub struct SeatGain {
    /// `[K, Kaug]`, one row.
    pub gain: DMatrix<f64>,
    /// The discrete seat with the integral of the travel, the last state.
    pub augmented: StateSpace,
}

/// Fig. 5: the paper's poles placed on the generated 2-DoF model.
///
/// ```
/// use lumped::models::paper_comfort as pc;
/// let fig5 = pc::paper_gain()?;
/// assert_eq!(fig5.gain.ncols(), fig5.augmented.n_states());
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn paper_gain() -> Result<SeatGain> {
    let augmented = augment_integral_names(&seat_plant()?, &[MEASURED])?;
    let b = augmented.select_names(&[FORCE], &[MEASURED])?.b;
    Ok(SeatGain {
        gain: place(&augmented.a, &b, &paper_poles()?)?,
        augmented,
    })
}

/// The DLQR on the same augmented seat (Bryson: 0.2 mm of travel, 1e-5 m s
/// of its integral, 5 kN).
///
/// ```
/// use lumped::models::paper_comfort as pc;
/// let lqr = pc::seat_lqr_gain()?;
/// assert_eq!(lqr.gain.nrows(), 1);
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn seat_lqr_gain() -> Result<SeatGain> {
    let augmented = augment_integral_names(&seat_plant()?, &[MEASURED])?;
    let sys = augmented.select_names(&[FORCE], &[MEASURED])?;
    let mut q = sys.c.transpose() * &sys.c / 2e-4_f64.powi(2);
    let i = augmented.state_index(&format!("int({MEASURED})"))?;
    q[(i, i)] += 1e-5_f64.powi(-2);
    let gain = dlqr(
        &sys.a,
        &sys.b,
        &q,
        &DMatrix::from_element(1, 1, 5_000f64.powi(-2)),
    )?
    .gain()
    .clone();
    Ok(SeatGain { gain, augmented })
}

/// Noise of a Kalman predictor: variance per sample of each disturbance
/// input and of the measured travel.
#[derive(Debug, Clone, Copy)]
pub struct Noise {
    /// Variance of each disturbance input per sample (m^2).
    pub disturbance: f64,
    /// Variance of the measured travel per sample (m^2).
    pub measurement: f64,
}

/// The 2-DoF predictor's: 1 mm of floor motion, 10 um of sensor noise.
pub const SEAT_NOISE: Noise = Noise {
    disturbance: 1e-6,
    measurement: 1e-10,
};
/// The 9-DoF predictor's: 1 mm of road, 1 mm of sensor noise.
pub const VEHICLE_NOISE: Noise = Noise {
    disturbance: 1e-6,
    measurement: 1e-6,
};

/// The steady-state Kalman predictor gain of `model` (disturbances the
/// inputs `disturbances`, measured [`MEASURED`]).
///
/// ```
/// use lumped::models::paper_comfort as pc;
/// let seat = pc::seat_plant()?;
/// let l = pc::kalman(&seat, &["w"], pc::SEAT_NOISE)?;
/// assert_eq!(l.shape(), (seat.n_states(), 1));
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn kalman(model: &StateSpace, disturbances: &[&str], noise: Noise) -> Result<DMatrix<f64>> {
    let g = model.select_names(disturbances, &[MEASURED])?;
    let qn = DMatrix::identity(disturbances.len(), disturbances.len()) * noise.disturbance;
    let rn = DMatrix::from_element(1, 1, noise.measurement);
    Ok(dlqe(&g.a, &g.b, &g.c, &qn, &rn)?.gain().clone())
}

/// The observer-based controller of `model` with the gain `[K, Kaug]`
/// (designed on `[A 0; TS C I]`) and the estimator gain `l`: input
/// `seat_travel` (the regulator's reference input is kept at zero), output `u`.
///
/// ```
/// use lumped::models::paper_comfort as pc;
/// let seat = pc::seat_plant()?;
/// let l = pc::kalman(&seat, &["w"], pc::SEAT_NOISE)?;
/// let k = pc::regulator(&seat, &pc::seat_lqr_gain()?.gain, &l)?;
/// assert_eq!(k.input_names(), [pc::MEASURED]);
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn regulator(model: &StateSpace, gain: &DMatrix<f64>, l: &DMatrix<f64>) -> Result<StateSpace> {
    let n = model.n_states();
    let k = gain.columns(0, n).into_owned();
    let ki = -gain.columns(n, 1); // the library integrates r - y
    let zero = |sys: StateSpace| sys.select_names(&[MEASURED], &[FORCE]);
    zero(
        Regulator::new(model, &k, l)
            .measured(&[MEASURED])
            .inputs(&[FORCE])
            .with_integral(&[MEASURED], &ki)?
            .build()?,
    )
}

/// A 2-DoF design given the travel through the 2-DoF Kalman predictor.
///
/// ```
/// use lumped::models::paper_comfort as pc;
/// let k = pc::seat_controller(&pc::paper_gain()?.gain, pc::SEAT_NOISE)?;
/// assert_eq!(k.output_names(), [pc::FORCE]);
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn seat_controller(gain: &DMatrix<f64>, noise: Noise) -> Result<StateSpace> {
    let seat = seat_plant()?;
    regulator(&seat, gain, &kalman(&seat, &["w"], noise)?)
}

/// Weights of the full-model LQR (Bryson): travel, its integral, head
/// acceleration, force.
#[derive(Debug, Clone, Copy)]
pub struct Weights {
    /// Acceptable travel (m).
    pub travel: f64,
    /// Acceptable integral of the travel (m s).
    pub integral: f64,
    /// Acceptable head acceleration (m/s^2).
    pub head_acc: f64,
    /// Acceptable force (N).
    pub force: f64,
}

/// 1 cm of travel, 1 mm s of its integral, 1 m/s^2 at the head, 1 kN.
pub const VEHICLE_WEIGHTS: Weights = Weights {
    travel: 0.01,
    integral: 1e-3,
    head_acc: 1.0,
    force: 1e3,
};
/// On the optimised soft seat: 2 cm and 1 cm s (room to isolate; with
/// [`VEHICLE_WEIGHTS`] the loop pulls the seat back to the chassis).
pub const SOFT_SEAT_WEIGHTS: Weights = Weights {
    travel: 0.02,
    integral: 1e-2,
    ..VEHICLE_WEIGHTS
};

/// The LQG on the 9-DoF `plant`.
///
/// ```
/// use lumped::models::paper_comfort as pc;
/// let plant = pc::plant(&pc::vehicle())?;
/// let k = pc::vehicle_lqg(&plant, &pc::VEHICLE_WEIGHTS, pc::VEHICLE_NOISE)?;
/// let closed = pc::closed_loop(&plant, Some(&k))?;
/// assert!(pc::spectral_radius(&closed)? < 1.0);
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn vehicle_lqg(plant: &StateSpace, w: &Weights, noise: Noise) -> Result<StateSpace> {
    let aug = augment_integral_names(plant, &[MEASURED])?;
    let row = |name: &str| -> Result<DMatrix<f64>> {
        Ok(aug.c.rows(aug.output_index(name)?, 1).into_owned())
    };
    let (travel, head) = (row(MEASURED)?, row("head_acc")?);
    let mut q = travel.transpose() * &travel / w.travel.powi(2)
        + head.transpose() * &head / w.head_acc.powi(2);
    let i = aug.n_states() - 1;
    q[(i, i)] += w.integral.powi(-2);
    let b = aug.select_names(&[FORCE], &[MEASURED])?.b;
    let gain = dlqr(
        &aug.a,
        &b,
        &q,
        &DMatrix::from_element(1, 1, w.force.powi(-2)),
    )?
    .gain()
    .clone();
    regulator(plant, &gain, &kalman(plant, &ROAD, noise)?)
}

/// The designs compared on the vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Design {
    /// No force, the seat of Table 3.
    Passive,
    /// No force, the seat's `k5`, `c5` optimised (`seat.rs`).
    OptimisedPassive,
    /// Fig. 5 on the 2-DoF model, through the 2-DoF predictor.
    Paper,
    /// The DLQR on the 2-DoF model, through the 2-DoF predictor.
    SeatLqr,
    /// LQG on the 9-DoF model.
    VehicleLqg,
    /// LQG on the vehicle with the optimised seat ([`SOFT_SEAT_WEIGHTS`]).
    OptimisedLqg,
}

impl Design {
    /// Every design, in the order the study prints them.
    pub const ALL: [Design; 6] = [
        Design::Passive,
        Design::OptimisedPassive,
        Design::Paper,
        Design::SeatLqr,
        Design::VehicleLqg,
        Design::OptimisedLqg,
    ];

    /// Whether the design sits on the optimised passive seat (`k5`, `c5`).
    pub fn on_optimised_seat(self) -> bool {
        matches!(self, Design::OptimisedPassive | Design::OptimisedLqg)
    }

    /// The design's name in the study's tables.
    pub fn label(self) -> &'static str {
        match self {
            Design::Passive => "passive",
            Design::OptimisedPassive => "optimised passive",
            Design::Paper => "paper (2-DoF)",
            Design::SeatLqr => "DLQR (2-DoF)",
            Design::VehicleLqg => "LQG (9-DoF)",
            Design::OptimisedLqg => "LQG, optimised seat",
        }
    }

    /// The controller on `plant` (`None` for a passive seat).
    ///
    /// ```
    /// use lumped::models::paper_comfort as pc;
    /// let plant = pc::plant(&pc::vehicle())?;
    /// assert!(pc::Design::Passive.controller(&plant)?.is_none());
    /// # Ok::<(), lumped::Error>(())
    /// ```
    pub fn controller(self, plant: &StateSpace) -> Result<Option<StateSpace>> {
        Ok(match self {
            Design::Passive | Design::OptimisedPassive => None,
            Design::Paper => Some(seat_controller(&paper_gain()?.gain, SEAT_NOISE)?),
            Design::SeatLqr => Some(seat_controller(&seat_lqr_gain()?.gain, SEAT_NOISE)?),
            Design::VehicleLqg => Some(vehicle_lqg(plant, &VEHICLE_WEIGHTS, VEHICLE_NOISE)?),
            Design::OptimisedLqg => Some(vehicle_lqg(plant, &SOFT_SEAT_WEIGHTS, VEHICLE_NOISE)?),
        })
    }
}

/// The loop of `plant` and `controller` (or the passive plant): inputs the
/// road `[a1, a2]`, outputs [`OUTPUTS`] and, closed, the force `u`.
///
/// ```
/// use lumped::models::paper_comfort as pc;
/// let plant = pc::plant(&pc::vehicle())?;
/// let passive = pc::closed_loop(&plant, None)?;
/// assert_eq!(passive.input_names(), pc::ROAD);
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn closed_loop(plant: &StateSpace, controller: Option<&StateSpace>) -> Result<StateSpace> {
    match controller {
        None => plant.select_names(&ROAD, &OUTPUTS),
        Some(k) => {
            let mut outputs = OUTPUTS.to_vec();
            outputs.push(FORCE);
            connect(&[plant, k], &ROAD, &outputs)
        }
    }
}

/// The loop transfer broken at the actuator, `L = -K G` (`u = K y`
/// closes `1 + L`), of `plant` (`u -> seat_travel`) and `controller`.
///
/// ```
/// use lumped::models::paper_comfort as pc;
/// let plant = pc::plant(&pc::vehicle())?;
/// let k = pc::seat_controller(&pc::seat_lqr_gain()?.gain, pc::SEAT_NOISE)?;
/// let margins = pc::loop_transfer(&plant, &k)?.stability_margins()?;
/// assert!(margins.stability_margin() > 0.0);
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn loop_transfer(plant: &StateSpace, controller: &StateSpace) -> Result<StateSpace> {
    let mut l = series_names(&plant.select_names(&[FORCE], &[MEASURED])?, controller)?;
    l.c = -l.c;
    l.d = -l.d;
    Ok(l)
}

/// The loop transfer of a state feedback `u = -K x` on `sys` (its input
/// [`FORCE`]): `L = K (zI - A)^-1 B`.
///
/// ```
/// use lumped::models::paper_comfort as pc;
/// let fig5 = pc::paper_gain()?;
/// let margins = pc::state_feedback_transfer(&fig5.augmented, &fig5.gain)?.stability_margins()?;
/// assert!(margins.gain_margin() > 1.0);
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn state_feedback_transfer(sys: &StateSpace, gain: &DMatrix<f64>) -> Result<StateSpace> {
    let b = sys.select_names(&[FORCE], &[MEASURED])?.b;
    StateSpace::new_discrete(sys.a.clone(), b, gain.clone(), DMatrix::zeros(1, 1), TS)
}

/// Largest pole modulus.
///
/// ```
/// use lumped::models::paper_comfort as pc;
/// let seat = pc::seat_plant()?;
/// assert!(pc::spectral_radius(&seat)? < 1.0);
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn spectral_radius(sys: &StateSpace) -> Result<f64> {
    Ok(sys.poles()?.iter().fold(0.0_f64, |m, p| m.max(p.norm())))
}
