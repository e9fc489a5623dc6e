//! `endstop` in `model!`: the free regime's matrices, the stops listed for
//! the runtime, their parameters checked, and their exact simulation.

use lumped::nalgebra::DMatrix;
use lumped::simulate::{self, ContactKind, InputHold, StopSide};
use lumped::{EndStop, Error, OutputMap, SecondOrderModel, SecondOrderSystem};

lumped::model! {
    /// A seat on a moving floor with its travel stops and a one-sided cushion limit.
    pub struct StoppedSeat {
        params {
            mo: 70.0, ms: 12.0, ko: 50_000.0, co: 800.0, ks: 15_000.0, cs: 300.0,
            /// Rubber stop stiffness, N/m
            kst: 3.0e5,
            /// Rubber stop damping, N s/m
            cst: 1_000.0,
            /// Clearance of the suspension travel, m
            gap: 0.04,
            lo: 0.01, hi: 0.5,
        }
        dofs { zo: mass(ms + mo - ms), zs: mass(ms) }
        inputs { floor: displacement }
        elements {
            spring_damper(ko, co) between zo, zs;
            suspension: spring_damper(ks, cs) between zs, floor;
            travel_stop: endstop(kst, cst, gap) between zs, floor;
            endstop(kst, cst, lo, hi) between zo, zs;
        }
        outputs { travel: deflection(travel_stop), occupant: zo }
    }
}

/// The same model built by hand.
fn by_hand() -> SecondOrderSystem {
    let s = StoppedSeat::DEFAULT;
    let mut out = OutputMap::zeros(2, 2, 1, 0);
    out.q[(0, 1)] = 1.0;
    out.w[(0, 0)] = -1.0;
    out.q[(1, 0)] = 1.0;
    SecondOrderSystem::new(
        DMatrix::from_row_slice(2, 2, &[s.mo, 0.0, 0.0, s.ms]),
        DMatrix::from_row_slice(2, 2, &[s.co, -s.co, -s.co, s.co + s.cs]),
        DMatrix::from_row_slice(2, 2, &[s.ko, -s.ko, -s.ko, s.ko + s.ks]),
    )
    .unwrap()
    .with_displacement_inputs(
        ["floor"],
        DMatrix::from_column_slice(2, 1, &[0.0, -s.ks]),
        DMatrix::from_column_slice(2, 1, &[0.0, -s.cs]),
    )
    .unwrap()
    .with_outputs(["travel", "occupant"], out)
    .unwrap()
    .with_end_stops([
        EndStop::symmetric(
            "travel_stop",
            vec![0.0, 1.0],
            vec![-1.0],
            s.kst,
            s.cst,
            s.gap,
        ),
        EndStop {
            lower: s.lo,
            upper: s.hi,
            ..EndStop::symmetric("endstop[1]", vec![1.0, -1.0], vec![0.0], s.kst, s.cst, 0.0)
        },
    ])
    .unwrap()
}

#[test]
fn the_matrices_are_the_free_regime_and_the_stops_are_listed() {
    let seat = StoppedSeat::DEFAULT;
    let hand = by_hand();
    assert_eq!(seat.k(), hand.k());
    assert_eq!(seat.c(), hand.c());
    assert_eq!(seat.kw(), hand.kw());
    assert_eq!(seat.end_stops(), hand.end_stops());
    // the stop's parameters are ordinary parameters: a field change shows in the list
    let stiffer = StoppedSeat {
        kst: 6.0e5,
        gap: 0.05,
        ..seat
    };
    let stops = stiffer.end_stops();
    assert_eq!(
        (stops[0].k, stops[0].upper, stops[0].lower),
        (6.0e5, 0.05, 0.05)
    );
    assert_eq!((stops[1].lower, stops[1].upper), (0.01, 0.5));
    // derivatives by them exist (and the free matrices do not depend on them)
    let d = seat.derivative("kst").unwrap();
    assert_eq!(d.k(), &DMatrix::zeros(2, 2));
    // validate() checks them as stiffness, damping and clearance
    match (StoppedSeat { gap: -0.01, ..seat }).validate() {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "gap"),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        (StoppedSeat { cst: 0.0, ..seat }).validate(),
        Err(Error::InvalidParameter { .. })
    ));
}

#[test]
fn the_generated_model_simulates_as_the_hand_built_one() {
    // a 100 mm half-cosine floor bump over 0.2 s, 1 kHz
    let ts = 1e-3;
    let floor = DMatrix::from_fn(1, 1500, |_, k| {
        let t = k as f64 * ts;
        let x = ((t - 0.1) / 0.2).clamp(0.0, 1.0);
        0.05 * (1.0 - (2.0 * std::f64::consts::PI * x).cos())
    });
    let r = simulate::piecewise(&StoppedSeat::DEFAULT, ts, &floor).unwrap();
    let h = simulate::piecewise(&by_hand(), ts, &floor).unwrap();
    assert_eq!(r.events().len(), h.events().len());
    assert!(r.events().len() >= 2, "{:?}", r.events());
    for (a, b) in r.events().iter().zip(h.events()) {
        assert_eq!((&a.element, a.kind, a.side), (&b.element, b.kind, b.side));
        assert!((a.time - b.time).abs() < 1e-12);
    }
    // the cushion bottoms out first (10 mm), then the suspension hits its lower stop
    let first = &r.events()[0];
    assert_eq!(
        (first.element.as_str(), first.kind, first.side),
        ("endstop[1]", ContactKind::Contact, StopSide::Lower)
    );
    assert!(
        r.events()
            .iter()
            .any(|e| (e.element.as_str(), e.kind, e.side)
                == ("travel_stop", ContactKind::Contact, StopSide::Lower))
    );
    for (a, b) in r
        .output("travel")
        .unwrap()
        .iter()
        .zip(h.output("travel").unwrap())
    {
        assert!((a - b).abs() < 1e-12);
    }
    // the linear seat travels beyond its stroke; with the stops it stays near it
    let linear = simulate::lsim_continuous(
        &StoppedSeat::DEFAULT.proper().unwrap(),
        &floor,
        ts,
        None,
        InputHold::Linear,
    )
    .unwrap();
    let free_peak = linear.outputs().row(0).amax();
    let stopped_peak = r
        .output("travel")
        .unwrap()
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(free_peak > 0.05, "{free_peak}");
    assert!(
        stopped_peak < free_peak && stopped_peak > 0.04,
        "{stopped_peak} vs {free_peak}"
    );
    assert_eq!(
        r.stops()[0].contacts,
        r.events()
            .iter()
            .filter(|e| e.element == "travel_stop" && e.kind == ContactKind::Contact)
            .count()
    );
}
