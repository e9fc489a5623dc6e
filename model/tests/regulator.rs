//! Observer-based regulators against python-control (`fixtures/make_regulator_fixtures.py`:
//! the controller assembled by `interconnect` from estimator, integrator and
//! gain blocks, and the loop it closes), the separation principle, the
//! seed paper's seat with integral action, and the typed errors.

use lumped_model::control::{Regulator, augment_integral_names, dlqe, dlqr};
use lumped_model::{Discretization, Error, StateSpace, connect};
use nalgebra::{Complex, DMatrix};
use serde_json::Value;

mod common;
use common::{complex_list, fixture, match_error, matrix, paper_seat_plant, transfer};

fn plant(case: &Value) -> StateSpace {
    let m = |k: &str| matrix(&case[k]);
    let sys = match case["ts"].as_f64() {
        Some(ts) => StateSpace::new_discrete(m("a"), m("b"), m("c"), m("d"), ts),
        None => StateSpace::new(m("a"), m("b"), m("c"), m("d")),
    };
    sys.unwrap()
        .with_names(["p", "v", "f"], ["u", "d"], ["travel", "rate", "load"])
        .unwrap()
}

fn eig(m: &DMatrix<f64>) -> Vec<Complex<f64>> {
    m.complex_eigenvalues().iter().copied().collect()
}

fn size(z: &[Complex<f64>]) -> f64 {
    z.iter().fold(0.0_f64, |s, p| s.max(p.norm()))
}

#[test]
fn matches_python_control_interconnect() {
    let fx = fixture("regulator.json");
    for case in fx["cases"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let plant = plant(case);
        let (k, ki, l) = (matrix(&case["k"]), matrix(&case["ki"]), matrix(&case["l"]));
        let ctrl = Regulator::new(&plant, &k, &l)
            .measured(&["travel", "rate"])
            .inputs(&["u"])
            .with_integral(&["travel"], &ki)
            .unwrap()
            .build()
            .unwrap();
        assert_eq!(ctrl.input_names(), ["ref(travel)", "travel", "rate"]);
        assert_eq!(ctrl.output_names(), ["u"]);
        assert_eq!(
            ctrl.state_names(),
            ["est(p)", "est(v)", "est(f)", "int(travel)"]
        );
        assert_eq!(ctrl.ts, plant.ts);

        // the controller's frequency response against the interconnected blocks
        let omega: Vec<f64> = case["omega"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| w.as_f64().unwrap())
            .collect();
        let mut worst_fr = 0.0_f64;
        for (j, want) in case["controller"].as_array().unwrap().iter().enumerate() {
            let want = complex_list(want);
            for (w, want) in omega.iter().zip(&want) {
                let s = match plant.ts {
                    Some(ts) => Complex::from_polar(1.0, w * ts),
                    None => Complex::new(0.0, *w),
                };
                let got = transfer(&ctrl, s)[(0, j)];
                worst_fr = worst_fr.max((got - want).norm() / want.norm());
            }
        }

        // the loop closed by names, against python-control's closed loop
        let closed = connect(
            &[&plant, &ctrl],
            &["ref(travel)", "d"],
            &["travel", "rate", "load", "u"],
        )
        .unwrap();
        let want = complex_list(&case["closed_poles"]);
        let got = closed.poles().unwrap();
        let pole_err = match_error(&got, &want) / size(&want);

        // separation: eig(Aa - Ba [K Ki]) and eig(A - L Cy)
        let n = 3;
        let (h, keep) = plant.ts.map_or((1.0, 0.0), |ts| (ts, 1.0));
        let mut aa = DMatrix::zeros(n + 1, n + 1);
        aa.view_mut((0, 0), (n, n)).copy_from(&plant.a);
        aa.view_mut((n, 0), (1, n))
            .copy_from(&(plant.c.rows(0, 1) * -h));
        aa[(n, n)] = keep;
        let mut ba = DMatrix::zeros(n + 1, 1);
        ba.view_mut((0, 0), (n, 1))
            .copy_from(&plant.b.columns(0, 1));
        ba[(n, 0)] = -h * plant.d[(0, 0)];
        let mut kaug = DMatrix::zeros(1, n + 1);
        kaug.view_mut((0, 0), (1, n)).copy_from(&k);
        kaug[(0, n)] = ki[(0, 0)];
        let mut union = eig(&(&aa - &ba * &kaug));
        union.extend(eig(&(&plant.a - &l * plant.c.rows(0, 2))));
        let sep_err = match_error(&got, &union) / size(&union);
        eprintln!(
            "{name}: controller response {worst_fr:.1e}, closed-loop poles vs python-control \
             {pole_err:.1e}, vs separation {sep_err:.1e}"
        );
        assert!(worst_fr < 1e-10, "{name}: {worst_fr:e}");
        assert!(pole_err < 1e-10, "{name}: {pole_err:e}");
        assert!(sep_err < 1e-10, "{name}: {sep_err:e}");
    }
}

#[test]
fn seat_with_integral_action_separates() {
    // the seed paper's seat sampled at 0.5 ms, force `u` controlled, road `U`
    // a disturbance, travel measured and integrated; the LQR gain designed
    // on augment_integral (which integrates +travel), so Ki = -Kaug
    let ts = 0.0005;
    let plant = paper_seat_plant()
        .discretize(ts, Discretization::Zoh)
        .unwrap()
        .with_names(["X1", "X1'", "Y1", "Y1'"], ["u", "U"], ["travel"])
        .unwrap();
    let force = plant.clone().b.columns(0, 1).into_owned();
    let design = StateSpace::new_discrete(
        plant.a.clone(),
        force.clone(),
        plant.c.clone(),
        DMatrix::zeros(1, 1),
        ts,
    )
    .unwrap()
    .with_names(["X1", "X1'", "Y1", "Y1'"], ["u"], ["travel"])
    .unwrap();
    let aug = augment_integral_names(&design, &["travel"]).unwrap();
    let mut q = DMatrix::from_diagonal_element(5, 5, 1e-6);
    q[(2, 2)] = 1.0 / 0.002_f64.powi(2);
    q[(4, 4)] = 1e3;
    let lqr = dlqr(
        &aug.a,
        &aug.b,
        &q,
        &DMatrix::from_element(1, 1, 1.0 / 500.0_f64.powi(2)),
    )
    .unwrap();
    let kaug = lqr.gain();
    let k = kaug.columns(0, 4).into_owned();
    let ki = -kaug.columns(4, 1).into_owned();
    let road = plant.b.columns(1, 1).into_owned();
    let kf = dlqe(
        &plant.a,
        &road,
        &plant.c,
        &DMatrix::from_element(1, 1, 1e-4),
        &DMatrix::from_element(1, 1, 1e-10),
    )
    .unwrap();
    let ctrl = Regulator::new(&plant, &k, kf.gain())
        .inputs(&["u"])
        .measured(&["travel"])
        .with_integral(&["travel"], &ki)
        .unwrap()
        .build()
        .unwrap();
    let closed = connect(&[&plant, &ctrl], &["ref(travel)", "U"], &["travel", "u"]).unwrap();
    let got = closed.poles().unwrap();
    let mut want = lqr.closed_loop_poles().to_vec();
    want.extend_from_slice(kf.closed_loop_poles());
    let err = match_error(&got, &want);
    eprintln!("seat at 0.5 ms with integral action: separation {err:.1e}");
    assert!(err < 1e-10, "{err:e}");
    assert!(got.iter().all(|z| z.norm() < 1.0));
    // integral action: zero static error from the reference to the travel
    let dc = closed.dc_gain().unwrap();
    assert!((dc[(0, 0)] - 1.0).abs() < 1e-9, "{}", dc[(0, 0)]);
}

#[test]
fn continuous_without_integral_separates() {
    // a lightly damped mass, position measured, LQR and Kalman gains by the
    // continuous designs
    let (m, c, k) = (2.0, 0.1, 50.0);
    let plant = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -k / m, -c / m]),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0 / m]),
        DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
        DMatrix::zeros(1, 1),
    )
    .unwrap()
    .with_names(["x", "xd"], ["f"], ["x"])
    .unwrap();
    let lqr = lumped_model::control::lqr(
        &plant.a,
        &plant.b,
        &DMatrix::identity(2, 2),
        &DMatrix::from_element(1, 1, 0.01),
    )
    .unwrap();
    let kf = lumped_model::control::lqe(
        &plant.a,
        &plant.b,
        &plant.c,
        &DMatrix::from_element(1, 1, 1.0),
        &DMatrix::from_element(1, 1, 1e-4),
    )
    .unwrap();
    let ctrl = Regulator::new(&plant, lqr.gain(), kf.gain())
        .build()
        .unwrap();
    assert_eq!(ctrl.ts, None);
    let closed = connect(&[&plant, &ctrl], &[], &["x"]).unwrap();
    let mut want = lqr.closed_loop_poles().to_vec();
    want.extend_from_slice(kf.closed_loop_poles());
    let err = match_error(&closed.poles().unwrap(), &want) / size(&want);
    assert!(err < 1e-10, "{err:e}");
}

#[test]
fn typed_errors() {
    let fx = fixture("regulator.json");
    let case = &fx["cases"][0];
    let plant = plant(case);
    let (k, ki, l) = (matrix(&case["k"]), matrix(&case["ki"]), matrix(&case["l"]));
    let reg = || {
        Regulator::new(&plant, &k, &l)
            .measured(&["travel", "rate"])
            .inputs(&["u"])
    };
    match reg().measured(&["travel", "speed"]).build().unwrap_err() {
        Error::UnknownName { kind, name, known } => {
            assert_eq!((kind, name.as_str()), ("output", "speed"));
            assert_eq!(known, ["travel", "rate", "load"]);
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        reg().inputs(&["force"]).build().unwrap_err(),
        Error::UnknownName { kind: "input", .. }
    ));
    assert!(matches!(
        reg().inputs(&[]).build().unwrap_err(),
        Error::InvalidArgument { name: "inputs", .. }
    ));
    assert!(matches!(
        reg().measured(&["rate", "rate"]).build().unwrap_err(),
        Error::InvalidArgument {
            name: "measured",
            ..
        }
    ));
    // K has a row per control, L a column per measurement
    assert!(matches!(
        reg().inputs(&["u", "d"]).build().unwrap_err(),
        Error::Shape {
            what: "K",
            rows: 1,
            cols: 3,
            ..
        }
    ));
    assert!(matches!(
        reg().measured(&["travel"]).build().unwrap_err(),
        Error::Shape {
            what: "L",
            rows: 3,
            cols: 2,
            ..
        }
    ));
    let two = DMatrix::zeros(1, 2);
    assert!(matches!(
        reg()
            .with_integral(&["travel"], &two)
            .unwrap()
            .build()
            .unwrap_err(),
        Error::Shape {
            what: "Ki",
            rows: 1,
            cols: 2,
            ..
        }
    ));
    match reg()
        .with_integral(&["load"], &ki)
        .unwrap()
        .build()
        .unwrap_err()
    {
        Error::InvalidArgument { name, reason } => {
            assert_eq!(name, "outputs");
            assert!(
                reason.contains("`load` is integrated but not measured"),
                "{reason}"
            );
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        reg().with_integral(&["height"], &ki).unwrap_err(),
        Error::UnknownName { kind: "output", .. }
    ));
    assert!(matches!(
        reg().with_integral(&[], &ki).unwrap_err(),
        Error::InvalidArgument {
            name: "outputs",
            ..
        }
    ));
    let mut nan = ki.clone();
    nan[(0, 0)] = f64::NAN;
    assert!(matches!(
        reg().with_integral(&["travel"], &nan).unwrap_err(),
        Error::NonFinite { what: "Ki", .. }
    ));
    let mut nan = l.clone();
    nan[(2, 1)] = f64::INFINITY;
    assert_eq!(
        Regulator::new(&plant, &k, &nan)
            .measured(&["travel", "rate"])
            .inputs(&["u"])
            .build()
            .unwrap_err(),
        Error::NonFinite {
            what: "L",
            row: 2,
            col: 1
        }
    );
}
