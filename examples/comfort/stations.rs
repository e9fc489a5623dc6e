//! Seven road-wheel stations against two: [`TrackedVehicleCrew`] and the
//! 9-DoF [`VehicleCrew`], both with the suspension values of Table 3
//! interchanged. The seven stations' values are an assumption (Table 3's
//! two virtual stations spread evenly over +-2.5 m), so the pitch result is
//! shown against the assumed span.

use lumped::comfort::{Weighting, ride_rms};
use lumped::models::{TrackedVehicleCrew, VehicleCrew};
use lumped::road::{Iso8608, RoadInput};
use lumped::{Result, SecondOrderModel};

use crate::{road, table, title};

pub fn two_stations() -> VehicleCrew {
    VehicleCrew::DEFAULT.with_suspension_values_swapped()
}

pub fn seven_stations() -> TrackedVehicleCrew {
    TrackedVehicleCrew::DEFAULT.with_suspension_values_swapped()
}

/// The seven stations spread evenly over `+-half_span` (m).
pub fn seven_over(half_span: f64) -> TrackedVehicleCrew {
    let mut v = seven_stations();
    for (i, x) in v.xw.iter_mut().enumerate() {
        *x = half_span * (i as f64 / 3.0 - 1.0);
    }
    v
}

/// Frequency (Hz) of the mode in which `coordinate` has the largest share of kinetic energy.
pub fn mode_hz<M: SecondOrderModel>(model: &M, coordinate: &str) -> Result<f64> {
    let modes = lumped::modal::undamped_of(model)?;
    Ok(modes.frequencies_hz()[modes.mode_for_name(coordinate)?])
}

/// The road under the seven stations at `speed`.
pub fn seven_road(v: &TrackedVehicleCrew, class: Iso8608, speed: f64) -> RoadInput {
    (0..7).fold(RoadInput::iso8608(class, speed), |r, i| {
        r.wheel_at(&format!("a[{i}]"), v.xw[i] - v.xw[0])
    })
}

/// `|head / a|` with every road input moving together.
pub fn heave_to_head<M: SecondOrderModel>(model: &M, f_hz: &[f64]) -> Result<Vec<f64>> {
    let w: Vec<f64> = f_hz
        .iter()
        .map(|f| 2.0 * std::f64::consts::PI * f)
        .collect();
    let fr = model.frequency_response(&w)?;
    let o = fr.output_index("head")?;
    let cols = model
        .displacement_input_names()
        .iter()
        .map(|n| fr.input_index(n))
        .collect::<Result<Vec<_>>>()?;
    Ok((0..w.len())
        .map(|k| {
            cols.iter()
                .map(|&j| fr.at(k)[(o, j)])
                .sum::<lumped::nalgebra::Complex<f64>>()
                .norm()
        })
        .collect())
}

/// Seat-surface and head a_w (Wk) of both on `class` at `speed`: `[two seat, seven seat, two head, seven head]`.
pub fn aw(seven: &TrackedVehicleCrew, class: Iso8608, speed: f64) -> Result<[f64; 4]> {
    let two = two_stations();
    let r2 = road(class, speed, two.l1 + two.l2);
    let r7 = seven_road(seven, class, speed);
    let w = Some(Weighting::Wk);
    Ok([
        ride_rms(&two, &r2, "seat_acc", w)?,
        ride_rms(seven, &r7, "seat_acc", w)?,
        ride_rms(&two, &r2, "head_acc", w)?,
        ride_rms(seven, &r7, "head_acc", w)?,
    ])
}

pub fn print() -> Result<()> {
    title("Seven road-wheel stations against two (Table 3 suspension values interchanged)");
    let (two, seven) = (two_stations(), seven_stations());
    let mut rows = Vec::new();
    for (label, q) in [
        ("chassis bounce", "y"),
        ("chassis pitch", "theta"),
        ("seat", "y5"),
        ("head", "y1"),
    ] {
        let (a, b) = (mode_hz(&two, q)?, mode_hz(&seven, q)?);
        rows.push(vec![
            label.to_owned(),
            format!("{a:.4}"),
            format!("{b:.4}"),
            format!("{:.3}", b / a),
        ]);
    }
    table(
        &["mode", "2 stations (Hz)", "7 stations (Hz)", "ratio"],
        &rows,
    );
    let f = [0.5, 1.0, 1.5, 2.0, 3.0, 5.0, 8.0, 12.0, 20.0];
    let (ta, tb) = (heave_to_head(&two, &f)?, heave_to_head(&seven, &f)?);
    let rows: Vec<Vec<String>> = f
        .iter()
        .zip(&ta)
        .zip(&tb)
        .map(|((f, a), b)| {
            vec![
                format!("{f}"),
                format!("{a:.4}"),
                format!("{b:.4}"),
                format!("{:.3}", b / a),
            ]
        })
        .collect();
    table(&["f (Hz)", "|head / a| 2 st.", "7 st.", "ratio"], &rows);
    let mut rows = Vec::new();
    for speed in [5.0, 8.0, 11.11, 15.0, 20.0] {
        let a = aw(&seven, Iso8608::C, speed)?;
        rows.push(vec![
            format!("{speed}"),
            format!("{:.3}", a[0]),
            format!("{:.3}", a[1]),
            format!("{:.3}", a[1] / a[0]),
            format!("{:.3}", a[2]),
            format!("{:.3}", a[3]),
        ]);
    }
    println!("  a_w (Wk) on the class-C road (every class scales both by 2 per class):");
    table(
        &[
            "speed (m/s)",
            "seat 2 st.",
            "seat 7 st.",
            "ratio",
            "head 2 st.",
            "head 7 st.",
        ],
        &rows,
    );
    println!(
        "  the 2-station pitch is higher because its two virtual stations put all the suspension at +-2.5 m; with the same"
    );
    println!(
        "  total stiffness over seven stations the pitch stiffness is sum ks xw^2: it follows from the assumed span:"
    );
    let pitch2 = mode_hz(&two, "theta")?;
    let mut rows = Vec::new();
    for half in [2.5, 3.0, 3.5, 3.75, 4.0] {
        let v = seven_over(half);
        let a = aw(&v, Iso8608::C, 11.11)?;
        rows.push(vec![
            format!("{half}"),
            format!("{:.4}", mode_hz(&v, "theta")?),
            format!("{:.3}", mode_hz(&v, "theta")? / pitch2),
            format!("{:.3}", a[1] / a[0]),
        ]);
    }
    table(
        &[
            "7 stations over +- (m)",
            "pitch (Hz)",
            "vs 2 stations",
            "seat a_w ratio at 11.11 m/s",
        ],
        &rows,
    );
    Ok(())
}
