//! Seven road-wheel stations against two: the [`TrackedVehicleCrew`] and
//! the 9-DoF [`VehicleCrew`], both with the suspension values of Table 3
//! interchanged (the reading whose chassis modes are near the paper's).
//! Modes, transmissibility road -> head under heave, and the ride comfort
//! on the same random roads (the fixed-grid integral of `ride.rs` on the
//! exact continuous responses; `comfort::ride_rms` checks it in the tests).
//! Computations only.

use lumped::comfort::Weighting;
use lumped::models::{TrackedVehicleCrew, VehicleCrew};
use lumped::nalgebra::Complex;
use lumped::road::Iso8608;
use lumped::{Result, SecondOrderModel};

use crate::ride::{self, RoadResponse};

/// The two-station vehicle of the comparison.
pub fn two_stations() -> VehicleCrew {
    VehicleCrew::DEFAULT.with_suspension_values_swapped()
}

/// The seven-station vehicle of the comparison.
pub fn seven_stations() -> TrackedVehicleCrew {
    TrackedVehicleCrew::DEFAULT.with_suspension_values_swapped()
}

/// Undamped natural frequency (Hz) of the mode in which `coordinate`
/// holds the largest share of kinetic energy.
pub fn mode_hz<M: SecondOrderModel>(model: &M, coordinate: &str) -> Result<f64> {
    let modes = lumped::modal::undamped_of(model)?;
    Ok(modes.frequencies_hz()[modes.mode_for_name(coordinate)?])
}

/// The modes compared: (label, coordinate).
pub const MODES: [(&str, &str); 4] = [
    ("chassis bounce", "y"),
    ("chassis pitch", "theta"),
    ("seat", "y5"),
    ("head", "y1"),
];

/// `|head / a|` with every road input moving together (heave), at `f_hz`.
pub fn heave_to_head<M: SecondOrderModel>(model: &M, f_hz: &[f64]) -> Result<Vec<f64>> {
    let omega: Vec<f64> = f_hz
        .iter()
        .map(|f| 2.0 * std::f64::consts::PI * f)
        .collect();
    let fr = model.frequency_response(&omega)?;
    let o = fr.output_index("head")?;
    let inputs = model.displacement_input_names();
    let cols = inputs
        .iter()
        .map(|name| fr.input_index(name))
        .collect::<Result<Vec<_>>>()?;
    Ok((0..omega.len())
        .map(|k| {
            cols.iter()
                .map(|&j| fr.at(k)[(o, j)])
                .sum::<Complex<f64>>()
                .norm()
        })
        .collect())
}

/// Delays of the two stations at `speed`: the front wheel first, the rear
/// `(l1 + l2) / V` later.
pub fn two_station_delays(v: &VehicleCrew, speed: f64) -> Vec<f64> {
    vec![0.0, (v.l1 + v.l2) / speed]
}

/// Delays of the seven stations: station `i` `(xw[i] - xw[0]) / V` after
/// the front one.
pub fn seven_station_delays(v: &TrackedVehicleCrew, speed: f64) -> Vec<f64> {
    v.xw.iter().map(|x| (x - v.xw[0]) / speed).collect()
}

/// Both vehicles' exact (continuous) responses on an integration grid.
pub struct Comparison {
    pub two: VehicleCrew,
    pub seven: TrackedVehicleCrew,
    two_response: RoadResponse,
    seven_response: RoadResponse,
}

impl Comparison {
    /// The responses on `ride::grid(df)`.
    pub fn new(df: f64) -> Result<Self> {
        let (two, seven) = (two_stations(), seven_stations());
        let f = ride::grid(df);
        let names = |m: Vec<&str>| m.into_iter().map(str::to_owned).collect::<Vec<_>>();
        Ok(Self {
            two_response: RoadResponse::of_model(&two, &names(two.displacement_input_names()), &f)?,
            seven_response: RoadResponse::of_model(
                &seven,
                &names(seven.displacement_input_names()),
                &f,
            )?,
            two,
            seven,
        })
    }

    /// Head `a_w` (Wk) on `class` at `speed`: `(two stations, seven stations)`.
    pub fn head_aw(&self, class: Iso8608, speed: f64) -> Result<(f64, f64)> {
        let w = Some(Weighting::Wk);
        Ok((
            self.two_response.rms(
                "head_acc",
                w,
                class,
                speed,
                &two_station_delays(&self.two, speed),
            )?,
            self.seven_response.rms(
                "head_acc",
                w,
                class,
                speed,
                &seven_station_delays(&self.seven, speed),
            )?,
        ))
    }
}

/// Speeds of the comparison (m/s).
pub const SPEEDS: [f64; 5] = [5.0, 8.0, 11.11, 15.0, 20.0];
