//! The 7-station tracked vehicle against the 2-station model it refines.
//!
//! With the stations' values spread evenly (the documented assumption), the
//! seven wheels moving together are the two virtual wheels moving together:
//! every mode that is symmetric fore and aft (crew, seat, bounce, in-phase
//! wheel hop) has the same frequency in both models, exactly. Pitch and the
//! wheels moving against each other are where the models differ.

use lumped::SecondOrderModel;
use lumped::models::{TrackedVehicleCrew, VehicleCrew};
use lumped::nalgebra::DMatrix;

/// The station values add up to the virtual stations' of Table 3.
#[test]
fn totals_match_table_3() {
    let (tracked, two) = (TrackedVehicleCrew::DEFAULT, VehicleCrew::DEFAULT);
    let sum = |a: &[f64; 7]| a.iter().sum::<f64>();
    assert!((sum(&tracked.mw) - (two.mwr + two.mwf)).abs() < 1e-9);
    assert!((sum(&tracked.ks) - (two.kr + two.kf)).abs() < 1e-6);
    assert!((sum(&tracked.cs) - (two.cr + two.cf)).abs() < 1e-6);
    assert!((sum(&tracked.kw) - (two.kwr + two.kwf)).abs() < 1e-3);
    assert!((sum(&tracked.cw) - (two.cwr + two.cwf)).abs() < 1e-6);
    // pitch stiffness of the suspension: 4/9 of the virtual stations'
    let pitch: f64 = (0..7).map(|i| tracked.ks[i] * tracked.xw[i].powi(2)).sum();
    let virtual_pitch = two.kr * two.l1.powi(2) + two.kf * two.l2.powi(2);
    assert!((pitch / virtual_pitch - 4.0 / 9.0).abs() < 1e-12);
}

#[test]
fn matrices_are_symmetric_and_the_road_enters_through_each_wheel() {
    let model = TrackedVehicleCrew::DEFAULT;
    for (name, m) in [("M", model.m()), ("C", model.c()), ("K", model.k())] {
        assert!(
            (&m - m.transpose()).amax() == 0.0,
            "{name} is not symmetric"
        );
    }
    let kw = model.kw();
    for i in 0..7 {
        // the wheel yw[i] (coordinate 7 + i) feels only its own road input
        for j in 0..7 {
            let expected = if i == j { -model.kw[i] } else { 0.0 };
            assert!(
                (kw[(7 + i, j)] - expected).abs() < 1e-9,
                "Kw[yw[{i}], a[{j}]]"
            );
        }
    }
}

fn frequencies(m: DMatrix<f64>, k: DMatrix<f64>) -> Vec<f64> {
    lumped::modal::undamped(&m, &k)
        .expect("modes")
        .frequencies_hz()
        .iter()
        .copied()
        .collect()
}

fn symmetric_modes_agree(tracked: TrackedVehicleCrew, two: VehicleCrew) {
    let seven = frequencies(tracked.m(), tracked.k());
    let virtual_stations = frequencies(two.m(), two.k());
    let modes = lumped::modal::undamped_of(&two).expect("modes");
    let mut compared = 0;
    for (j, f) in virtual_stations.iter().enumerate() {
        let shape = modes.shape(j).expect("mode");
        // fore-aft symmetric: no pitch and the two wheels in phase
        let symmetric = shape[6].abs() < 1e-9 * shape.amax()
            && (shape[7] - shape[8]).abs() < 1e-9 * shape.amax();
        if !symmetric {
            continue;
        }
        let nearest = seven
            .iter()
            .map(|g| (g - f).abs() / f)
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < 1e-9,
            "symmetric mode at {f} Hz: nearest 7-station mode off by {nearest:e}"
        );
        compared += 1;
    }
    // the crew (4), the seat, bounce and the in-phase wheel hop
    assert_eq!(compared, 7);
}

#[test]
fn fore_aft_symmetric_modes_are_those_of_the_two_station_model() {
    symmetric_modes_agree(TrackedVehicleCrew::DEFAULT, VehicleCrew::DEFAULT);
    symmetric_modes_agree(
        TrackedVehicleCrew::DEFAULT.with_suspension_values_swapped(),
        VehicleCrew::DEFAULT.with_suspension_values_swapped(),
    );
}

#[test]
fn pitch_is_softer_on_seven_stations() {
    let pitch = |m: &lumped::modal::UndampedModes| {
        m.frequencies_hz()[m.mode_for_name("theta").expect("pitch")]
    };
    let seven =
        lumped::modal::undamped_of(&TrackedVehicleCrew::DEFAULT.with_suspension_values_swapped())
            .expect("modes");
    let two = lumped::modal::undamped_of(&VehicleCrew::DEFAULT.with_suspension_values_swapped())
        .expect("modes");
    // the pitch stiffness is 4/9, so the (suspension-dominated) pitch
    // frequency drops by roughly 2/3
    let ratio = pitch(&seven) / pitch(&two);
    assert!((0.55..0.8).contains(&ratio), "pitch ratio {ratio}");
}
