//! The seat optimisation alone (the seat part of `cargo run --release
//! --example comfort`, docs/comfort.md): the seat `k5`, `c5` of the 9-DoF
//! vehicle (Table 3, suspension values interchanged) that minimise the
//! Wk-weighted head a_w on ISO 8608 roads with the r.m.s. seat travel at most
//! a third of an assumed +-50 mm stroke; the seat-surface a_w, its ISO 2631-1
//! comfort reaction and the static sag under the crew's weight.
//!
//! `cargo run --release --example seat`

use lumped::comfort::{ComfortReaction, Weighting, ride_rms};
use lumped::design::{Problem, RideRms, StaticDeflection};
use lumped::models::VehicleCrew;
use lumped::road::{Iso8608, RoadInput};

fn main() -> Result<(), lumped::Error> {
    let model = VehicleCrew::DEFAULT.with_suspension_values_swapped();
    for (class, kmh) in [(Iso8608::C, 40.0), (Iso8608::D, 40.0), (Iso8608::E, 40.0)] {
        let road = RoadInput::iso8608(class, kmh / 3.6)
            .wheel_at("a1", 0.0)
            .wheel_at("a2", model.l1 + model.l2);
        let optimum = Problem::new(model)
            .vary("k5", 5.0e3, 2.0e5)
            .vary("c5", 50.0, 2.0e4)
            .minimise(RideRms::new(&road, "head_acc").weighted(Weighting::Wk))
            .subject_to(RideRms::new(&road, "seat_travel").at_most(0.05 / 3.0))
            .solve()?;
        let seat = optimum.model();
        let aw = ride_rms(seat, &road, "seat_acc", Some(Weighting::Wk))?;
        let sag = -StaticDeflection::under_gravity("seat_travel").deflection(seat)?;
        let reaction: Vec<String> = ComfortReaction::for_rms(aw)?
            .iter()
            .map(ToString::to_string)
            .collect();
        println!(
            "class {class:?} at {kmh} km/h: k5 = {:.0} N/m, c5 = {:.1} N s/m (decided by {}); seat a_w {aw:.3} m/s^2, {}; static sag {:.0} mm",
            optimum.value("k5")?,
            optimum.value("c5")?,
            optimum.decided_by().join(" and "),
            reaction.join(" / "),
            1e3 * sag
        );
    }
    Ok(())
}
