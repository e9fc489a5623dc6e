//! The nine-DoF crew with end-stops on the seat mount over the paper's bump,
//! against SciPy's `solve_ivp` with event location on the same model built
//! from its topology (`tests/make_endstop_fixtures.py`).

use lumped::models::VehicleCrewWithStops;
use lumped::nalgebra::DMatrix;
use lumped::simulate::{self, ContactKind, StopSide};
use serde_json::Value;

fn fixture() -> Value {
    let path = format!(
        "{}/tests/fixtures/endstop_vehicle.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn list(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn the_seat_bottoms_out_on_the_bump_as_solve_ivp_says() {
    let fx = fixture();
    let rows: Vec<Vec<f64>> = fx["inputs"].as_array().unwrap().iter().map(list).collect();
    let inputs = DMatrix::from_fn(2, rows[0].len(), |i, k| rows[i][k]);
    let ts = fx["ts"].as_f64().unwrap();
    let model = VehicleCrewWithStops::DEFAULT.with_suspension_values_swapped();
    let r = simulate::piecewise(&model, ts, &inputs).unwrap();

    let want = fx["events"].as_array().unwrap();
    assert_eq!(want.len(), 10);
    assert_eq!(r.events().len(), want.len(), "{:#?}", r.events());
    let mut worst_time = 0.0_f64;
    for (got, want) in r.events().iter().zip(want) {
        let kind = if want["kind"] == "contact" {
            ContactKind::Contact
        } else {
            ContactKind::Release
        };
        let side = if want["side"].as_f64().unwrap() > 0.0 {
            StopSide::Upper
        } else {
            StopSide::Lower
        };
        assert_eq!(
            (got.element.as_str(), got.kind, got.side),
            ("seat_stop", kind, side)
        );
        worst_time = worst_time.max((got.time - want["time"].as_f64().unwrap()).abs());
    }
    assert!(worst_time < 1e-9, "event times differ by {worst_time:e} s");

    let mut worst = 0.0_f64;
    for (name, key) in [("seat_travel", "travel"), ("head", "head")] {
        for (a, b) in r.output(name).unwrap().iter().zip(list(&fx[key])) {
            worst = worst.max((a - b).abs());
        }
    }
    assert!(worst < 1e-8, "records differ by {worst:e} m");
    // five impacts; 62.6 mm of travel, 12.6 mm into the buffer, against 188 mm without stops
    let stop = &r.stops()[0];
    assert_eq!(stop.contacts, 5);
    let peak = list(&fx["travel"])
        .iter()
        .fold(0.0_f64, |m, d| m.max(d.abs()));
    assert!((peak - 0.0626).abs() < 1e-4, "{peak}");
    assert!((stop.peak_penetration - (peak - 0.05)).abs() < 2e-4);
    println!(
        "{} events within {worst_time:e} s, records within {worst:e} m",
        r.events().len()
    );
}
