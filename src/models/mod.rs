//! The models of the seed paper, declared with [`model!`](crate::model).
//!
//! The paper is "Comfort Level Refinement of Military Tracked Vehicle Crew
//! through Optimal Control Study" (Defence Science Journal, 2018). It has two
//! models:
//!
//! * [`VehicleCrew`]: the 9-DoF vehicle-crew half-plane model of its Fig. 1,
//!   equations (1)-(10), parameters of Tables 2 and 3;
//! * [`CrewSeat`]: the 2-DoF crew-seat suspension of its Fig. 2 and Section 5.
//!
//! Both are derived here from their topology (which element connects what),
//! not from the printed equations; `docs/validation.md` lists where the
//! printed equations differ and why the topology is right.
//!
//! Beyond the paper, for the refinement of the crew's comfort:
//!
//! * [`ActiveVehicleCrew`]: [`VehicleCrew`] with a seat actuator, to close
//!   the paper's seat controller around the whole vehicle;
//! * [`TrackedVehicleCrew`]: the same crew and seat on a tracked vehicle
//!   with seven road-wheel stations, the paper's "more detailed model";
//! * [`VehicleCrewWithStops`], [`ActiveVehicleCrewWithStops`]: the vehicle
//!   with end-stops on the seat mount (a `+-50 mm` stroke), simulated with
//!   [`simulate::piecewise`](crate::simulate::piecewise).
//!
//! And the paper's computations on them, which `examples/paper` prints and
//! `tests/paper.rs` pins: [`paper_seat`] (the seat controllers of Fig. 5
//! and a DLQR design) and [`paper_vehicle`] (modes, the chassis frequency,
//! the road bump); and [`paper_comfort`], the seat controllers closed around
//! the whole vehicle that `examples/comfort` compares.

mod crew;
mod crew_seat;
pub mod paper_comfort;
pub mod paper_seat;
pub mod paper_vehicle;
mod road_bump;
mod tracked;
mod vehicle_crew;

pub use crew_seat::CrewSeat;
pub use road_bump::{PAPER_BUMP_HEIGHT, PAPER_BUMP_LENGTH, PAPER_BUMP_SPEED, paper_bump};
pub use tracked::TrackedVehicleCrew;
pub use vehicle_crew::{
    ActiveVehicleCrew, ActiveVehicleCrewWithStops, VehicleCrew, VehicleCrewWithStops,
};
