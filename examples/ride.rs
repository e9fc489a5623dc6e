//! Seat design on a 7-DoF truck: the seat suspension's stiffness and
//! damping that minimise the ISO 2631-1 Wk-weighted r.m.s. acceleration at
//! the seat surface on an ISO 8608 class-D road at 12 m/s, with the r.m.s.
//! seat travel at most 10 mm.
use std::time::Instant;

use lumped::comfort::Weighting;
use lumped::design::{Problem, RideRms};
use lumped::road::{Iso8608, RoadInput};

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
        outputs { seat_acc: acc(zs), seat_travel: deflection(seat) }
    }
}

fn main() -> Result<(), lumped::Error> {
    let road = RoadInput::iso8608(Iso8608::D, 12.0).wheel_at("front", 0.0);
    let road = road.wheel_at("rear", 2.9);
    let start = Instant::now();
    let optimum = Problem::new(Truck::DEFAULT)
        .vary("ks", 5_000.0, 150_000.0)
        .vary("cs", 100.0, 10_000.0)
        .minimise(RideRms::new(&road, "seat_acc").weighted(Weighting::Wk))
        .subject_to(RideRms::new(&road, "seat_travel").at_most(0.010))
        .solve()?;
    let ms = start.elapsed().as_secs_f64() * 1e3;
    let (a0, a) = (optimum.start_objective(), optimum.objective());
    println!("a_w {a0:.4} -> {a:.4} m/s^2 in {ms:.1} ms");
    for b in optimum.bounds() {
        let (p, v, on, m) = (&b.parameter, b.value, b.active, b.multiplier);
        println!("{p} = {v:.2} (bound {on:?}, multiplier {m:.2e})");
    }
    for c in optimum.constraints() {
        let (name, v, on, m) = (&c.name, c.value, c.active, c.multiplier);
        println!("{name} = {v:.5} m (active {on}, multiplier {m:.3})");
    }
    let (kkt, n) = (optimum.kkt_residual(), optimum.evaluations());
    let q = optimum.quadrature_error();
    println!("KKT residual {kkt:.1e}, {n} evaluations, rule vs ride_rms {q:.1e}");
    Ok(())
}
