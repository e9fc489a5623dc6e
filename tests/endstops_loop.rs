//! The active seat closed around the vehicle with end-stops by
//! `simulate::piecewise_loop`: with the stops beyond reach it is the linear
//! sampled-data loop (`connect` of the ZOH-discretized plant and the
//! controller, through `lsim`); with them, the bump makes it bottom out.

use lumped::control::{Regulator, dlqe, dlqr};
use lumped::models::{ActiveVehicleCrew, ActiveVehicleCrewWithStops, VehicleCrew, paper_bump};
use lumped::nalgebra::DMatrix;
use lumped::simulate::{self, ContactKind};
use lumped::{Discretization, SecondOrderModel, StateSpace, connect};

const TS: f64 = 0.0005;

fn vehicle() -> ActiveVehicleCrew {
    let swapped = VehicleCrew::DEFAULT.with_suspension_values_swapped();
    ActiveVehicleCrew {
        kf: swapped.kf,
        kr: swapped.kr,
        cf: swapped.cf,
        cr: swapped.cr,
        ..ActiveVehicleCrew::DEFAULT
    }
}

fn with_stops(v: &ActiveVehicleCrew, stroke: f64) -> ActiveVehicleCrewWithStops {
    ActiveVehicleCrewWithStops {
        kf: v.kf,
        kr: v.kr,
        cf: v.cf,
        cr: v.cr,
        stroke,
        ..ActiveVehicleCrewWithStops::DEFAULT
    }
}

/// An LQG seat controller from the library: DLQR on the ZOH plant (1 cm of
/// travel, 1 kN of force), a Kalman predictor from the travel (1 mm of road
/// disturbance, 10 um of measurement); input `seat_travel`, output `u`.
fn controller(v: &ActiveVehicleCrew) -> StateSpace {
    let plant = v
        .proper()
        .unwrap()
        .select_names(&["a1", "a2", "u"], &["seat_travel"])
        .unwrap()
        .discretize(TS, Discretization::Zoh)
        .unwrap();
    let n = plant.n_states();
    let c = plant.c.clone();
    let q = c.transpose() * &c / 1e-4 + DMatrix::identity(n, n) * 1e-9;
    let bu = plant.b.columns(2, 1).into_owned();
    let k = dlqr(&plant.a, &bu, &q, &DMatrix::from_element(1, 1, 1e-6)).unwrap();
    let g = plant.b.columns(0, 2).into_owned();
    let kf = dlqe(
        &plant.a,
        &g,
        &c,
        &(DMatrix::identity(2, 2) * 1e-6),
        &DMatrix::from_element(1, 1, 1e-10),
    )
    .unwrap();
    Regulator::new(&plant, k.gain(), kf.gain())
        .measured(&["seat_travel"])
        .inputs(&["u"])
        .build()
        .unwrap()
}

fn bump(l: f64, seconds: f64) -> DMatrix<f64> {
    let len = (seconds / TS) as usize + 1;
    let times: Vec<f64> = (0..len).map(|k| k as f64 * TS).collect();
    let heights = paper_bump(l)
        .event_displacements(&times)
        .expect("finite bump");
    DMatrix::from_fn(2, len, |i, k| heights[i][k])
}

#[test]
fn the_active_seat_without_contact_is_the_zoh_closed_loop() {
    // (1 m of stroke: never reached)
    let v = vehicle();
    let k = controller(&v);
    assert_eq!(k.input_names(), ["seat_travel"]);
    assert_eq!(k.output_names(), ["u"]);
    let road = bump(v.l1 + v.l2, 2.0);
    // stops 1 m away: the regime machinery runs, no contact
    let r = simulate::piecewise_loop(
        &with_stops(&v, 1.0),
        TS,
        &road,
        &k,
        &["seat_travel"],
        &["u"],
    )
    .unwrap();
    assert!(r.events().is_empty());

    // reference: the road linear between samples as the held rate of an
    // integrator, plant ZOH-discretized, connected by name, through lsim
    let outputs = ["seat_travel", "seat_acc"];
    let p = v
        .proper()
        .unwrap()
        .select_names(&["a1", "a2", "u"], &outputs)
        .unwrap();
    let np = p.n_states();
    let mut a = DMatrix::zeros(np + 2, np + 2);
    a.view_mut((0, 0), (np, np)).copy_from(&p.a);
    a.view_mut((0, np), (np, 2)).copy_from(&p.b.columns(0, 2));
    let mut b = DMatrix::zeros(np + 2, 3);
    b.view_mut((0, 2), (np, 1)).copy_from(&p.b.column(2));
    b[(np, 0)] = 1.0;
    b[(np + 1, 1)] = 1.0;
    let mut c = DMatrix::zeros(2, np + 2);
    c.view_mut((0, 0), (2, np)).copy_from(&p.c);
    c.view_mut((0, np), (2, 2)).copy_from(&p.d.columns(0, 2));
    let mut d = DMatrix::zeros(2, 3);
    d.view_mut((0, 2), (2, 1)).copy_from(&p.d.column(2));
    let plant = StateSpace::new(a, b, c, d)
        .unwrap()
        .with_input_names(["a1_rate", "a2_rate", "u"])
        .unwrap()
        .with_output_names(outputs)
        .unwrap()
        .discretize(TS, Discretization::Zoh)
        .unwrap();
    let closed = connect(
        &[&plant, &k],
        &["a1_rate", "a2_rate"],
        &["seat_travel", "seat_acc", "u"],
    )
    .unwrap();
    let len = road.ncols();
    let rate = DMatrix::from_fn(2, len, |i, j| {
        if j + 1 < len {
            (road[(i, j + 1)] - road[(i, j)]) / TS
        } else {
            0.0
        }
    });
    let lin = simulate::lsim(&closed, &rate, None).unwrap();
    let mut errors = Vec::new();
    for (i, got) in [
        r.output("seat_travel").unwrap().to_vec(),
        r.output("seat_acc").unwrap().to_vec(),
        r.input("u").unwrap(),
    ]
    .into_iter()
    .enumerate()
    {
        let want = lin.outputs().row(i);
        // the last sample's acceleration takes the road rate of the step
        // ending there in piecewise, of none in the reference
        let m = len - 1;
        let scale = want.columns(0, m).amax();
        let e = (0..m).map(|j| (got[j] - want[j]).abs()).fold(0.0, f64::max) / scale;
        errors.push(e);
    }
    println!("travel, seat acc, force: {errors:?} relative");
    assert!(errors.iter().all(|e| *e < 5e-12), "{errors:?}");
    // the loop is a real one: it pushes (tens of newtons) and holds the travel
    let peak_u = r
        .input("u")
        .unwrap()
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let peak = r
        .output("seat_travel")
        .unwrap()
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    println!("peak force {peak_u:.1} N, peak travel {:.1} mm", 1e3 * peak);
    assert!(peak_u > 10.0, "{peak_u}");
}

#[test]
fn the_active_seat_bottoms_out_on_the_bump_with_a_10_mm_stroke() {
    let v = vehicle();
    let k = controller(&v);
    let road = bump(v.l1 + v.l2, 2.0);
    let free = simulate::piecewise_loop(&v, TS, &road, &k, &["seat_travel"], &["u"]).unwrap();
    let stopped = simulate::piecewise_loop(
        &with_stops(&v, 0.01),
        TS,
        &road,
        &k,
        &["seat_travel"],
        &["u"],
    )
    .unwrap();
    let peak = |r: &simulate::PiecewiseResponse| {
        r.output("seat_travel")
            .unwrap()
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()))
    };
    let impacts = stopped
        .events()
        .iter()
        .filter(|e| e.kind == ContactKind::Contact)
        .count();
    println!(
        "free {:.1} mm, stops {:.1} mm, {impacts} impacts",
        1e3 * peak(&free),
        1e3 * peak(&stopped)
    );
    // this controller holds the travel to 15.4 mm on the bump (the
    // assumed 50 mm stroke is never reached): a 10 mm stroke is
    assert!((peak(&free) - 0.0154).abs() < 1e-4, "{}", peak(&free));
    assert_eq!(impacts, 5);
    assert_eq!(stopped.stops()[0].contacts, 5);
    // 2.6 mm into the buffer (2e5 N/m), short of the free peak
    assert!((peak(&stopped) - 0.0126).abs() < 1e-4, "{}", peak(&stopped));
}
