//! Why Fig. 5's controller is unstable on the vehicle, and how much of
//! that verdict is a modelling choice: its own loop's margin on the 2-DoF
//! model, the observer put around it (sensor noise of the Kalman predictor,
//! Luenberger observers), the vehicle replaced by a rigid mass, and direct
//! feedback of measured seat states.

use std::f64::consts::PI;

use lumped::control::place;
use lumped::models::ActiveVehicleCrew;
use lumped::nalgebra::{Complex, DMatrix};
use lumped::{Discretization, Margins, Result, SecondOrderModel, StateSpace};

use crate::designs::{
    self, FORCE, MEASURED, Noise, ROAD, SEAT_NOISE, TS, closed_loop, regulator, seat_plant,
    spectral_radius,
};

/// Discrete poles.
type Poles = Vec<Complex<f64>>;

lumped::model! {
    /// Occupant and seat as one rigid mass on the seat suspension over a
    /// fixed floor, the actuator between them.
    pub struct RigidOccupant {
        params { m: 65.2, k5: 18_000.0, c5: 200.0 }
        dofs { y: mass(m) }
        inputs { floor: displacement, u: force }
        elements { mount: spring_damper(k5, c5) between y, floor; force(u) on y; }
        outputs { seat_travel: deflection(mount) }
    }
}

/// Fig. 5's state feedback on its own augmented 2-DoF model: the loop's
/// margins and the distance of its nearest closed-loop pole to the
/// sampling zero.
pub fn own_loop() -> Result<(Margins, Complex<f64>, f64)> {
    let paper = designs::paper_gain()?;
    let margins =
        designs::state_feedback_transfer(&paper.augmented, &paper.gain)?.stability_margins()?;
    let zero = designs::paper_poles()?
        .into_iter()
        .fold(
            Complex::new(0.0, 0.0),
            |m, z| if z.re < m.re { z } else { m },
        );
    let closed = paper
        .augmented
        .state_feedback_on(&[FORCE], &paper.gain)?
        .poles()?;
    let gap = closed
        .iter()
        .map(|p| (p - zero).norm())
        .fold(f64::INFINITY, f64::min);
    Ok((margins, zero, gap))
}

/// The paper's controller on `plant` through a 2-DoF predictor of
/// measurement noise `sigma` (m, a standard deviation): spectral radius.
pub fn with_sensor_noise(plant: &StateSpace, sigma: f64) -> Result<f64> {
    let noise = Noise {
        measurement: sigma * sigma,
        ..SEAT_NOISE
    };
    let k = designs::seat_controller(&designs::paper_gain()?.gain, noise)?;
    spectral_radius(&closed_loop(plant, Some(&k))?)
}

/// The smallest sensor noise (m) on `[lo, hi]` with a stable loop, by
/// bisection in `ln sigma` (the loop is taken to be stable above it).
pub fn noise_threshold(plant: &StateSpace, lo: f64, hi: f64) -> Result<f64> {
    let (mut a, mut b) = (lo.ln(), hi.ln());
    for _ in 0..30 {
        let m = 0.5 * (a + b);
        if with_sensor_noise(plant, m.exp())? < 1.0 {
            b = m
        } else {
            a = m
        }
    }
    Ok(b.exp())
}

/// The paper's gain through a Luenberger observer of the 2-DoF seat with
/// its four poles on a Butterworth pattern of `f_hz`: spectral radius.
pub fn with_luenberger(plant: &StateSpace, f_hz: f64) -> Result<f64> {
    let seat = seat_plant()?;
    let w = 2.0 * PI * f_hz;
    let poles: Vec<Complex<f64>> = [5.0, 7.0, 9.0, 11.0]
        .iter()
        .map(|k: &f64| (Complex::from_polar(w, k * PI / 8.0) * TS).exp())
        .collect();
    let l = place(&seat.a.transpose(), &seat.c.transpose(), &poles)?.transpose();
    let k = regulator(&seat, &designs::paper_gain()?.gain, &l)?;
    spectral_radius(&closed_loop(plant, Some(&k))?)
}

/// The poles outside the unit circle of the paper's controller (10 um
/// predictor) around the 9-DoF vehicle and around [`RigidOccupant`] on the
/// vehicle's `k5`, `c5`: `(vehicle, rigid mass)`.
pub fn vehicle_and_rigid_mass(plant: &StateSpace, v: &ActiveVehicleCrew) -> Result<(Poles, Poles)> {
    let k = designs::seat_controller(&designs::paper_gain()?.gain, SEAT_NOISE)?;
    let unstable = |sys: StateSpace| -> Result<Vec<Complex<f64>>> {
        Ok(sys
            .poles()?
            .into_iter()
            .filter(|p| p.norm() >= 1.0)
            .collect())
    };
    let mass = RigidOccupant {
        m: v.m1 + v.m2 + v.m3 + v.m4 + v.m5,
        k5: v.k5,
        c5: v.c5,
    };
    let rigid = mass
        .proper()?
        .select_names(&["floor", FORCE], &[MEASURED])?
        .discretize(TS, Discretization::Zoh)?;
    let on_rigid = lumped::connect(&[&rigid, &k], &["floor"], &[MEASURED])?;
    Ok((
        unstable(closed_loop(plant, Some(&k))?)?,
        unstable(on_rigid)?,
    ))
}

/// A 2-DoF gain `[K, Kaug]` fed back directly from measured vehicle states:
/// `U1` the centre of mass of seat and occupant (`y1..y5`), `U2` the floor
/// under the seat, their velocities, and the integral of the measured
/// travel. Returns the loop (inputs `[a1, a2]`) and its loop transfer.
pub fn direct_feedback(
    v: &ActiveVehicleCrew,
    plant: &StateSpace,
    gain: &DMatrix<f64>,
) -> Result<(StateSpace, StateSpace)> {
    let aug = lumped::control::augment_integral_names(plant, &[MEASURED])?;
    let n = aug.n_states();
    let masses = [v.m1, v.m2, v.m3, v.m4, v.m5];
    let total: f64 = masses.iter().sum();
    let mut t = DMatrix::zeros(5, n);
    for (i, m) in masses.iter().enumerate() {
        t[(0, aug.state_index(&format!("y{}", i + 1))?)] = m / total;
        t[(2, aug.state_index(&format!("v(y{})", i + 1))?)] = m / total;
    }
    for (row, q) in [(1, ""), (3, "v")] {
        let name = |s: &str| {
            if q.is_empty() {
                s.to_owned()
            } else {
                format!("v({s})")
            }
        };
        t[(row, aug.state_index(&name("y"))?)] = 1.0;
        t[(row, aug.state_index(&name("theta"))?)] = v.xp;
    }
    t[(4, n - 1)] = 1.0;
    let k = gain * t;
    let closed = aug.state_feedback_on_with_inputs(&[FORCE], &k)?;
    let mut outputs = designs::OUTPUTS.to_vec();
    outputs.push(FORCE);
    Ok((
        closed.select_names(&ROAD, &outputs)?,
        designs::state_feedback_transfer(&aug, &k)?,
    ))
}
