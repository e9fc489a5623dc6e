//! Criterion benches of `lumped::design`: the seat-and-cab problem of
//! tests/design_scipy.py (7-DoF truck, ks, cs, cc, travel <= 8 mm, class D
//! at 12 m/s; scipy SLSQP's CPU times are in tests/fixtures/design_scipy.json)
//! and the seat of examples/comfort/seat.rs (9-DoF vehicle-crew, k5 and c5,
//! travel <= 16.7 mm, class C at 40 km/h, the physical reading of Table 3;
//! reference optimum k5 5000 N/m on its bound, c5 302.37 N s/m).
//!
//! `cargo bench -p lumped-benches --bench design`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lumped::comfort::Weighting;
use lumped::design::{Problem, RideRms};
use lumped::models::VehicleCrew;
use lumped::road::{Iso8608, RoadInput};

/// The paper's 40 km/h (m/s).
const PAPER_SPEED: f64 = 40.0 / 3.6;

lumped::model! {
    /// A truck in pitch and bounce, with a cab on mounts, a seat and a driver.
    pub struct Truck {
        params {
            mb: 3000.0, jb: 4000.0, a: 1.3, b: 1.6, e: 1.0, mwf: 200.0, mwr: 250.0,
            kf: 1.2e5, cf: 8.0e3, kr: 1.5e5, cr: 9.0e3, ktf: 9.0e5, ctf: 500.0, ktr: 1.1e6, ctr: 600.0,
            mc: 400.0, kc: 6.0e4, cc: 3.0e3, ms: 25.0, ks: 2.0e4, cs: 600.0, md: 60.0, kd: 6.0e4, cd: 1.2e3,
        }
        dofs { y: mass(mb), theta: inertia(jb), yf: mass(mwf), yr: mass(mwr), zc: mass(mc), zs: mass(ms), zd: mass(md) }
        inputs { front: displacement, rear: displacement }
        elements {
            spring_damper(kf, cf) between y - a*theta, yf;
            spring_damper(kr, cr) between y + b*theta, yr;
            spring_damper(ktf, ctf) between yf, front;
            spring_damper(ktr, ctr) between yr, rear;
            spring_damper(kc, cc) between zc, y - e*theta;
            seat: spring_damper(ks, cs) between zs, zc;
            spring_damper(kd, cd) between zd, zs;
        }
        outputs { seat_acc: acc(zs), driver_acc: acc(zd), seat_travel: deflection(seat) }
    }
}

fn truck() -> lumped::Result<f64> {
    let road = RoadInput::iso8608(Iso8608::D, 12.0)
        .wheel_at("front", 0.0)
        .wheel_at("rear", 2.9);
    let o = Problem::new(Truck::DEFAULT)
        .vary("ks", 5_000.0, 150_000.0)
        .vary("cs", 100.0, 10_000.0)
        .vary("cc", 500.0, 20_000.0)
        .minimise(RideRms::new(&road, "seat_acc").weighted(Weighting::Wk))
        .subject_to(RideRms::new(&road, "seat_travel").at_most(0.008))
        .solve()?;
    Ok(o.objective())
}

fn crew(model: &VehicleCrew, road: &RoadInput) -> lumped::Result<(f64, f64, f64)> {
    let o = Problem::new(*model)
        .vary("k5", 5.0e3, 2.0e5)
        .vary("c5", 50.0, 2.0e4)
        .minimise(RideRms::new(road, "head_acc").weighted(Weighting::Wk))
        .subject_to(RideRms::new(road, "seat_travel").at_most(0.05 / 3.0))
        .solve()?;
    Ok((o.value("k5")?, o.value("c5")?, o.objective()))
}

fn bench(c: &mut Criterion) {
    let model = VehicleCrew::DEFAULT.with_suspension_values_swapped();
    let road = RoadInput::iso8608(Iso8608::C, PAPER_SPEED)
        .wheel_at("a1", 0.0)
        .wheel_at("a2", model.l1 + model.l2);
    let new = crew(&model, &road).expect("converges");
    println!(
        "crew seat: k5 {:.6} c5 {:.6} a_w {:.9} (reference 5000, 302.37, 0.4101)",
        new.0, new.1, new.2
    );
    let mut group = c.benchmark_group("design");
    group.sample_size(20);
    group.bench_function("truck seat and cab (7-DoF, 3 parameters + travel)", |b| {
        b.iter(|| truck().expect("converges"))
    });
    group.bench_function("crew seat (9-DoF, 2 parameters + travel)", |b| {
        b.iter(|| crew(black_box(&model), &road).expect("converges"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
