//! The seat controllers compared on the vehicle: the paper's pole placement
//! (Fig. 5) and a DLQR with integral action, both designed on the 2-DoF
//! [`CrewSeat`] and given the measurement they were designed around (the
//! seat travel) through a Kalman predictor of the 2-DoF model; and an LQG
//! redesigned on the discretized 9-DoF vehicle. Every controller reads
//! `seat_travel` and drives `u`, the names of [`ActiveVehicleCrew`], so
//! `connect` closes it around the vehicle by name.

use lumped::control::{Regulator, augment_integral_names, dlqe, dlqr, place};
use lumped::models::{ActiveVehicleCrew, CrewSeat, VehicleCrew};
use lumped::nalgebra::{Complex, DMatrix};
use lumped::{Discretization, Result, SecondOrderModel, StateSpace, connect, series_names};

/// Sampling time of the paper's controller (s).
pub const TS: f64 = 0.0005;
/// The measurement every controller reads and the force it drives.
pub const MEASURED: &str = "seat_travel";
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
pub fn plant(vehicle: &ActiveVehicleCrew) -> Result<StateSpace> {
    vehicle
        .proper()?
        .select_names(&["a1", "a2", FORCE], &OUTPUTS)?
        .discretize(TS, Discretization::Zoh)
}

/// The 2-DoF seat discrete at `TS`, inputs `[w, u]`, output `seat_travel`.
pub fn seat_plant() -> Result<StateSpace> {
    CrewSeat::DEFAULT
        .proper()?
        .select_names(&["w", FORCE], &["travel"])?
        .discretize(TS, Discretization::Zoh)?
        .with_output_names([MEASURED])
}

/// The poles Fig. 5 asks for: the zeros of the sampled `u -> travel` of the
/// paper's realization (the sampling zero at -0.9477 among them), 0.9992 and 0.5.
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
    pub gain: DMatrix<f64>,
    pub augmented: StateSpace,
}

/// Fig. 5: the paper's poles placed on the generated 2-DoF model.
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
    pub disturbance: f64,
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
pub fn kalman(model: &StateSpace, disturbances: &[&str], noise: Noise) -> Result<DMatrix<f64>> {
    let g = model.select_names(disturbances, &[MEASURED])?;
    let qn = DMatrix::identity(disturbances.len(), disturbances.len()) * noise.disturbance;
    let rn = DMatrix::from_element(1, 1, noise.measurement);
    Ok(dlqe(&g.a, &g.b, &g.c, &qn, &rn)?.gain().clone())
}

/// The observer-based controller of `model` with the gain `[K, Kaug]`
/// (designed on `[A 0; TS C I]`) and the estimator gain `l`: input
/// `seat_travel` (the regulator's reference input is kept at zero), output `u`.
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
pub fn seat_controller(gain: &DMatrix<f64>, noise: Noise) -> Result<StateSpace> {
    let seat = seat_plant()?;
    regulator(&seat, gain, &kalman(&seat, &["w"], noise)?)
}

/// Weights of the full-model LQR (Bryson): travel, its integral, head
/// acceleration, force.
#[derive(Debug, Clone, Copy)]
pub struct Weights {
    pub travel: f64,
    pub integral: f64,
    pub head_acc: f64,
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
    pub const ALL: [Design; 6] = [
        Design::Passive,
        Design::OptimisedPassive,
        Design::Paper,
        Design::SeatLqr,
        Design::VehicleLqg,
        Design::OptimisedLqg,
    ];

    pub fn on_optimised_seat(self) -> bool {
        matches!(self, Design::OptimisedPassive | Design::OptimisedLqg)
    }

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
pub fn loop_transfer(plant: &StateSpace, controller: &StateSpace) -> Result<StateSpace> {
    let mut l = series_names(&plant.select_names(&[FORCE], &[MEASURED])?, controller)?;
    l.c = -l.c;
    l.d = -l.d;
    Ok(l)
}

/// The loop transfer of a state feedback `u = -K x` on `sys` (its input
/// [`FORCE`]): `L = K (zI - A)^-1 B`.
pub fn state_feedback_transfer(sys: &StateSpace, gain: &DMatrix<f64>) -> Result<StateSpace> {
    let b = sys.select_names(&[FORCE], &[MEASURED])?.b;
    StateSpace::new_discrete(sys.a.clone(), b, gain.clone(), DMatrix::zeros(1, 1), TS)
}

/// Largest pole modulus.
pub fn spectral_radius(sys: &StateSpace) -> Result<f64> {
    Ok(sys.poles()?.iter().fold(0.0_f64, |m, p| m.max(p.norm())))
}
