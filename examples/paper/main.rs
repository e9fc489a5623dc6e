//! Reproduces the seed paper ("Comfort Level Refinement of Military Tracked
//! Vehicle Crew through Optimal Control Study") from the models of
//! `lumped::models`: the 9-DoF vehicle-crew model (modes, chassis frequency,
//! road bump) and the 2-DoF crew seat (zeros, the paper's pole placement,
//! a DLQR design with integral action).
//!
//! Run with `cargo run --release --example paper`. Plots go to `target/paper/`.

mod seat_report;
mod table;
mod vehicle_report;

use std::path::PathBuf;
use std::time::Instant;

use lumped::models::{CrewSeat, VehicleCrew};
use lumped::nalgebra::Complex;
use table::title;

/// Errors of the numerics and of the plot backend.
pub type AnyResult<T> = std::result::Result<T, Box<dyn std::error::Error>>;

fn main() -> AnyResult<()> {
    let start = Instant::now();
    let dir = lumped::plot::plot_dir(target_dir().join("paper"))?;
    let vehicle = VehicleCrew::DEFAULT;
    let mut written = Vec::new();

    vehicle_report::print_modes(&vehicle)?;
    written.push(vehicle_report::plot_mode_shapes(&dir, &vehicle)?);
    vehicle_report::print_chassis_investigation()?;
    written.extend(vehicle_report::print_bump(&dir, &vehicle)?);
    written.extend(seat_report::print_seat(&dir, &CrewSeat::DEFAULT)?);

    title("Plots");
    for path in &written {
        println!("  {}", path.display());
    }
    println!("\nDone in {:.2} s.", start.elapsed().as_secs_f64());
    Ok(())
}

/// The build's target directory: `$CARGO_TARGET_DIR`, else `target`.
fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| PathBuf::from("target"), PathBuf::from)
}

/// Four decimals.
pub fn f4(v: f64) -> String {
    format!("{v:.4}")
}

/// A complex number, real when its imaginary part vanishes.
pub fn complex(z: &Complex<f64>) -> String {
    if z.im.abs() < 1e-12 {
        format!("{:.6}", z.re)
    } else {
        format!(
            "{:.6} {} {:.6}i",
            z.re,
            if z.im < 0.0 { '-' } else { '+' },
            z.im.abs()
        )
    }
}
