//! Realizations of second-order models: analytic single-DoF matrices, the
//! crew-seat model against numpy, agreement of the physical and proper
//! realizations, improper outputs, and every error for bad input.

use approx::assert_relative_eq;
use lumped_model::simulate::{self, InputHold};
use lumped_model::{Error, OutputMap, SecondOrderModel, SecondOrderSystem};
use nalgebra::{Complex, DMatrix, DVector};

mod common;
use common::{crew_seat_model, fixture, matrix, transfer};

fn scalar(x: f64) -> DMatrix<f64> {
    DMatrix::from_element(1, 1, x)
}

/// Mass m on spring k and damper c to the ground motion w: deflection q - w.
fn base_excited(m: f64, c: f64, k: f64, damper_to_base: bool) -> SecondOrderSystem {
    let cw = if damper_to_base { -c } else { 0.0 };
    let c_own = if damper_to_base { c } else { 0.0 };
    SecondOrderSystem::new(scalar(m), scalar(c_own), scalar(k))
        .unwrap()
        .with_coordinate_names(["x"])
        .unwrap()
        .with_displacement_inputs(["w"], scalar(-k), scalar(cw))
        .unwrap()
        .with_force_inputs(["f"], scalar(1.0))
        .unwrap()
}

/// Outputs: displacement, velocity, acceleration, relative displacement.
fn four_outputs() -> OutputMap {
    let mut out = OutputMap::zeros(4, 1, 1, 1);
    out.q[(0, 0)] = 1.0;
    out.v[(1, 0)] = 1.0;
    out.a[(2, 0)] = 1.0;
    out.q[(3, 0)] = 1.0;
    out.w[(3, 0)] = -1.0;
    out
}

fn assert_complex_close(a: &DMatrix<Complex<f64>>, b: &DMatrix<Complex<f64>>, tol: f64) {
    assert_eq!(a.shape(), b.shape());
    let scale = b.iter().map(|z| z.norm()).fold(1e-300, f64::max);
    for (x, y) in a.iter().zip(b.iter()) {
        assert!((x - y).norm() <= tol * scale, "{x} vs {y} (scale {scale})");
    }
}

#[test]
fn single_dof_physical_realization_is_the_equation_of_motion() {
    let (m, c, k) = (2.0, 3.0, 50.0);
    let sys = base_excited(m, c, k, true)
        .with_outputs(["x", "v", "a", "rel"], four_outputs())
        .unwrap();
    let ss = sys.physical().unwrap();
    // x = [q; q'], inputs [w; w'; f]
    assert_relative_eq!(
        ss.a,
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -k / m, -c / m]),
        epsilon = 1e-14
    );
    assert_relative_eq!(
        ss.b,
        DMatrix::from_row_slice(2, 3, &[0.0, 0.0, 0.0, k / m, c / m, 1.0 / m]),
        epsilon = 1e-14
    );
    let c_expected = DMatrix::from_row_slice(4, 2, &[1.0, 0.0, 0.0, 1.0, -k / m, -c / m, 1.0, 0.0]);
    assert_relative_eq!(ss.c, c_expected, epsilon = 1e-14);
    let d_expected = DMatrix::from_row_slice(
        4,
        3,
        &[
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            k / m,
            c / m,
            1.0 / m,
            -1.0,
            0.0,
            0.0,
        ],
    );
    assert_relative_eq!(ss.d, d_expected, epsilon = 1e-14);
}

#[test]
fn single_dof_proper_realization_matches_the_formulas() {
    let (m, c, k) = (2.0, 3.0, 50.0);
    let mut out = four_outputs().clone();
    // drop the acceleration: it is improper under a damper to the base
    out.a[(2, 0)] = 0.0;
    out.q[(2, 0)] = 1.0;
    let sys = base_excited(m, c, k, true)
        .with_outputs(["x", "v", "x2", "rel"], out)
        .unwrap();
    let ss = sys.proper().unwrap();
    let g = -c / m; // M^-1 Cw
    // Bw = [-G; M^-1 (C G - Kw)]
    let bw2 = (c * g + k) / m;
    assert_relative_eq!(
        ss.b,
        DMatrix::from_row_slice(2, 2, &[-g, 0.0, bw2, 1.0 / m]),
        epsilon = 1e-14
    );
    // velocity q' = v - G w
    assert_relative_eq!(
        ss.c.rows(1, 1).into_owned(),
        DMatrix::from_row_slice(1, 2, &[0.0, 1.0]),
        epsilon = 1e-14
    );
    assert_relative_eq!(ss.d[(1, 0)], -g, epsilon = 1e-14);
    assert_relative_eq!(ss.d[(3, 0)], -1.0, epsilon = 1e-14);
}

#[test]
fn crew_seat_proper_realization_matches_numpy() {
    let fx = fixture("so_crew_seat.json");
    let ss = crew_seat_model().proper().unwrap();
    assert_relative_eq!(
        ss.a,
        matrix(&fx["a"]),
        max_relative = 1e-13,
        epsilon = 1e-10
    );
    assert_relative_eq!(
        ss.b,
        matrix(&fx["b"]),
        max_relative = 1e-13,
        epsilon = 1e-10
    );
}

#[test]
fn realizations_share_the_poles() {
    let sys = crew_seat_model();
    let (p, q) = (sys.physical().unwrap(), sys.proper().unwrap());
    assert_relative_eq!(p.a, q.a, epsilon = 0.0);
    let fx = fixture("so_crew_seat.json");
    let re: Vec<f64> = serde_json::from_value(fx["poles_re"].clone()).unwrap();
    let im: Vec<f64> = serde_json::from_value(fx["poles_im"].clone()).unwrap();
    let mut expected: Vec<(f64, f64)> = re.into_iter().zip(im).collect();
    let mut got: Vec<(f64, f64)> =
        q.a.complex_eigenvalues()
            .iter()
            .map(|z| (z.re, z.im))
            .collect();
    for v in [&mut expected, &mut got] {
        v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    }
    for (a, b) in got.iter().zip(&expected) {
        assert_relative_eq!(a.0, b.0, max_relative = 1e-10);
        assert_relative_eq!(a.1, b.1, epsilon = 1e-8 * b.0.abs().max(1.0));
    }
}

/// The proper transfer from `w` equals the physical one from `w` plus `s`
/// times the one from `w'`, because `w' = s w`; force paths are identical.
#[test]
fn realizations_have_the_same_transfer_matrix() {
    let mut out = OutputMap::zeros(3, 2, 1, 1);
    out.q[(0, 0)] = 1.0;
    out.q[(0, 1)] = -1.0; // travel
    out.v[(1, 1)] = 1.0; // seat velocity
    out.q[(2, 1)] = 90000.0; // tyre spring force kus (u2 - w)
    out.w[(2, 0)] = -90000.0;
    let sys = crew_seat_model()
        .with_outputs(["travel", "seat_velocity", "spring"], out)
        .unwrap();
    let (p, q) = (sys.physical().unwrap(), sys.proper().unwrap());
    for s in [
        Complex::new(0.0, 3.0),
        Complex::new(-1.0, 40.0),
        Complex::new(5.0, -300.0),
        Complex::new(0.5, 0.0),
    ] {
        let hp = transfer(&p, s);
        let hq = transfer(&q, s);
        let from_w = hp.columns(0, 1) + hp.columns(1, 1) * s;
        assert_complex_close(&hq.columns(0, 1).into_owned(), &from_w.into_owned(), 1e-10);
        assert_complex_close(
            &hq.columns(1, 1).into_owned(),
            &hp.columns(2, 1).into_owned(),
            1e-10,
        );
    }
}

#[test]
fn without_base_damping_both_realizations_give_the_same_step_response() {
    let (m, c, k) = (2.0, 3.0, 50.0);
    let sys = SecondOrderSystem::new(scalar(m), scalar(c), scalar(k))
        .unwrap()
        .with_displacement_inputs(["w"], scalar(-k), scalar(0.0))
        .unwrap();
    let (p, q) = (sys.physical().unwrap(), sys.proper().unwrap());
    // 12 s: the envelope exp(-zeta wn t) = exp(-0.75 t) is down to 1.2e-4
    let steps = 6001;
    let mut u_phys = DMatrix::zeros(2, steps);
    u_phys.row_mut(0).fill(0.1);
    let u_prop = DMatrix::from_element(1, steps, 0.1);
    let h = 2e-3;
    let rp = simulate::lsim_continuous(&p, &u_phys, h, None, InputHold::Zoh).unwrap();
    let rq = simulate::lsim_continuous(&q, &u_prop, h, None, InputHold::Zoh).unwrap();
    assert_relative_eq!(rp.outputs(), rq.outputs(), epsilon = 1e-14);
    // and the response is that of the single-DoF oscillator: settles at 0.1
    assert_relative_eq!(rq.outputs()[(0, steps - 1)], 0.1, epsilon = 2e-5);
}

/// Under damper-coupled base motion, a smooth w(t) = sin(2 t) fed to the
/// physical realization as (w, w') and to the proper one as w gives the same
/// displacement and velocity (the velocity through q' = v - M^-1 Cw w).
#[test]
fn with_base_damping_smooth_input_gives_consistent_responses() {
    let (m, c, k) = (2.0, 3.0, 50.0);
    let mut out = OutputMap::zeros(2, 1, 1, 1);
    out.q[(0, 0)] = 1.0;
    out.v[(1, 0)] = 1.0;
    let sys = base_excited(m, c, k, true)
        .with_outputs(["x", "v"], out)
        .unwrap();
    let (p, q) = (sys.physical().unwrap(), sys.proper().unwrap());
    let (h, steps) = (1e-3, 3001);
    let t = DVector::from_fn(steps, |i, _| i as f64 * h);
    let u_phys = DMatrix::from_fn(3, steps, |r, i| match r {
        0 => (2.0 * t[i]).sin(),
        1 => 2.0 * (2.0 * t[i]).cos(),
        _ => 0.0,
    });
    let u_prop = DMatrix::from_fn(
        2,
        steps,
        |r, i| if r == 0 { (2.0 * t[i]).sin() } else { 0.0 },
    );
    let rp = simulate::lsim_continuous(&p, &u_phys, h, None, InputHold::Linear).unwrap();
    let rq = simulate::lsim_continuous(&q, &u_prop, h, None, InputHold::Linear).unwrap();
    let diff = (rp.outputs() - rq.outputs()).amax();
    assert!(diff < 1e-6, "largest difference {diff}");
    assert!(rq.outputs().amax() > 0.1, "the responses are not trivial");
}

#[test]
fn acceleration_under_damper_coupled_base_motion_is_not_proper() {
    let sys = base_excited(2.0, 3.0, 50.0, true)
        .with_outputs(["x", "v", "accel", "rel"], four_outputs())
        .unwrap();
    let err = sys.proper().unwrap_err();
    let Error::NotProper { outputs, reason } = &err else {
        panic!("expected NotProper, got {err:?}")
    };
    // the acceleration only: x, v and the relative displacement are proper
    assert_eq!(outputs, &["accel"]);
    assert!(reason.contains("physical()"), "{reason}");
    assert!(reason.contains("`accel`"), "{reason}");
    assert!(reason.contains("`w`"), "{reason}");
    assert!(reason.contains("damper"), "{reason}");
    // the physical realization takes w' as an input and is fine
    assert!(sys.physical().is_ok());
}

#[test]
fn damper_force_across_the_base_is_not_proper() {
    let c = 3.0;
    let mut out = OutputMap::zeros(1, 1, 1, 1);
    out.v[(0, 0)] = c;
    out.wd[(0, 0)] = -c;
    let sys = base_excited(2.0, c, 50.0, true)
        .with_outputs(["damper_force"], out)
        .unwrap();
    let err = sys.proper().unwrap_err();
    let Error::NotProper { outputs, reason } = &err else {
        panic!("expected NotProper, got {err:?}")
    };
    assert_eq!(outputs, &["damper_force"]);
    assert!(reason.contains("`damper_force`"), "{reason}");
}

#[test]
fn acceleration_without_base_damping_is_proper() {
    let (m, k) = (2.0, 50.0);
    let sys = base_excited(m, 0.0, k, false)
        .with_outputs(["x", "v", "a", "rel"], four_outputs())
        .unwrap();
    let ss = sys.proper().unwrap();
    // q'' = -k/m q + k/m w + f/m
    assert_relative_eq!(
        ss.c.rows(2, 1).into_owned(),
        DMatrix::from_row_slice(1, 2, &[-k / m, 0.0]),
        epsilon = 1e-14
    );
    assert_relative_eq!(
        ss.d.rows(2, 1).into_owned(),
        DMatrix::from_row_slice(1, 2, &[k / m, 1.0 / m]),
        epsilon = 1e-14
    );
}

#[test]
fn default_outputs_are_the_coordinates() {
    let sys = crew_seat_model();
    let bare = SecondOrderSystem::new(sys.m(), sys.c(), sys.k()).unwrap();
    assert_eq!(bare.output_names(), ["q0", "q1"]);
    let ss = bare.physical().unwrap();
    assert_eq!((ss.n_inputs(), ss.n_outputs()), (0, 2));
    assert_relative_eq!(
        ss.c.columns(0, 2).into_owned(),
        DMatrix::identity(2, 2),
        epsilon = 0.0
    );
}

/// A model that hands out whatever it holds, to reach the checks of the realizations.
struct Raw {
    m: DMatrix<f64>,
    c: DMatrix<f64>,
    k: DMatrix<f64>,
    kw: DMatrix<f64>,
    cw: DMatrix<f64>,
    fu: DMatrix<f64>,
    out: OutputMap,
    coordinates: Vec<&'static str>,
}

impl Raw {
    fn good() -> Self {
        let mut out = OutputMap::zeros(1, 2, 1, 1);
        out.q[(0, 0)] = 1.0;
        Self {
            m: DMatrix::identity(2, 2),
            c: DMatrix::zeros(2, 2),
            k: DMatrix::from_row_slice(2, 2, &[2.0, -1.0, -1.0, 1.0]),
            kw: DMatrix::from_column_slice(2, 1, &[-1.0, 0.0]),
            cw: DMatrix::zeros(2, 1),
            fu: DMatrix::from_column_slice(2, 1, &[0.0, 1.0]),
            out,
            coordinates: vec!["a", "b"],
        }
    }
}

impl SecondOrderModel for Raw {
    fn m(&self) -> DMatrix<f64> {
        self.m.clone()
    }
    fn c(&self) -> DMatrix<f64> {
        self.c.clone()
    }
    fn k(&self) -> DMatrix<f64> {
        self.k.clone()
    }
    fn kw(&self) -> DMatrix<f64> {
        self.kw.clone()
    }
    fn cw(&self) -> DMatrix<f64> {
        self.cw.clone()
    }
    fn fu(&self) -> DMatrix<f64> {
        self.fu.clone()
    }
    fn coordinate_names(&self) -> Vec<&str> {
        self.coordinates.clone()
    }
    fn displacement_input_names(&self) -> Vec<&str> {
        vec!["w"]
    }
    fn force_input_names(&self) -> Vec<&str> {
        vec!["u"]
    }
    fn output_names(&self) -> Vec<&str> {
        vec!["y"]
    }
    fn outputs(&self) -> OutputMap {
        self.out.clone()
    }
}

fn both_fail(model: &Raw) -> Error {
    let a = model.physical().unwrap_err();
    let b = model.proper().unwrap_err();
    assert_eq!(a, b);
    a
}

#[test]
fn a_trait_implementor_is_checked_like_the_runtime_struct() {
    assert!(Raw::good().physical().is_ok());
    assert!(Raw::good().proper().is_ok());

    let mut r = Raw::good();
    r.m = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0]);
    assert_eq!(both_fail(&r), Error::NotPositiveDefinite { what: "M" });

    let mut r = Raw::good();
    r.m = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    assert_eq!(both_fail(&r), Error::NotPositiveDefinite { what: "M" });

    let mut r = Raw::good();
    r.k[(0, 1)] = -1.5;
    assert!(matches!(
        both_fail(&r),
        Error::NotSymmetric { what: "K", .. }
    ));

    let mut r = Raw::good();
    r.c[(1, 0)] = 0.3;
    assert!(matches!(
        both_fail(&r),
        Error::NotSymmetric { what: "C", .. }
    ));

    let mut r = Raw::good();
    r.m[(0, 1)] = 0.1;
    assert!(matches!(
        both_fail(&r),
        Error::NotSymmetric { what: "M", .. }
    ));

    let mut r = Raw::good();
    r.k[(1, 1)] = f64::NAN;
    assert_eq!(
        both_fail(&r),
        Error::NonFinite {
            what: "K",
            row: 1,
            col: 1
        }
    );

    let mut r = Raw::good();
    r.fu[(0, 0)] = f64::INFINITY;
    assert_eq!(
        both_fail(&r),
        Error::NonFinite {
            what: "Fu",
            row: 0,
            col: 0
        }
    );

    let mut r = Raw::good();
    r.m = DMatrix::identity(2, 3);
    assert!(matches!(both_fail(&r), Error::Shape { what: "M", .. }));

    let mut r = Raw::good();
    r.c = DMatrix::zeros(3, 3);
    assert!(matches!(
        both_fail(&r),
        Error::Shape {
            what: "C",
            rows: 3,
            cols: 3,
            ..
        }
    ));

    let mut r = Raw::good();
    r.kw = DMatrix::zeros(3, 1);
    assert!(matches!(both_fail(&r), Error::Shape { what: "Kw", .. }));

    let mut r = Raw::good();
    r.cw = DMatrix::zeros(2, 2);
    assert!(matches!(both_fail(&r), Error::Shape { what: "Cw", .. }));

    let mut r = Raw::good();
    r.out.q = DMatrix::zeros(1, 3);
    assert!(matches!(
        both_fail(&r),
        Error::Shape {
            what: "outputs.q",
            ..
        }
    ));

    let mut r = Raw::good();
    r.out.wd = DMatrix::zeros(1, 2);
    assert!(matches!(
        both_fail(&r),
        Error::Shape {
            what: "outputs.wd",
            ..
        }
    ));

    let mut r = Raw::good();
    r.out.a[(0, 1)] = f64::NAN;
    assert_eq!(
        both_fail(&r),
        Error::NonFinite {
            what: "outputs.a",
            row: 0,
            col: 1
        }
    );

    let mut r = Raw::good();
    r.coordinates = vec!["a"];
    assert!(matches!(
        both_fail(&r),
        Error::InvalidArgument {
            name: "coordinate_names",
            ..
        }
    ));

    let mut r = Raw::good();
    r.coordinates = vec!["a", "a"];
    assert!(matches!(
        both_fail(&r),
        Error::InvalidArgument {
            name: "coordinate_names",
            ..
        }
    ));

    let mut r = Raw::good();
    r.m = DMatrix::zeros(0, 0);
    assert!(matches!(both_fail(&r), Error::Shape { what: "M", .. }));
}

#[test]
fn runtime_struct_rejects_bad_input() {
    let i2 = || DMatrix::<f64>::identity(2, 2);
    let sym = DMatrix::from_row_slice(2, 2, &[2.0, -1.0, -1.0, 1.0]);
    // singular and indefinite mass matrices
    let singular = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0]);
    assert_eq!(
        SecondOrderSystem::new(singular, i2(), i2()).unwrap_err(),
        Error::NotPositiveDefinite { what: "M" }
    );
    let nearly = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0 + 1e-17]);
    assert_eq!(
        SecondOrderSystem::new(nearly, i2(), i2()).unwrap_err(),
        Error::NotPositiveDefinite { what: "M" }
    );
    // shapes
    let err = SecondOrderSystem::new(i2(), DMatrix::zeros(2, 3), i2()).unwrap_err();
    assert!(matches!(
        err,
        Error::Shape {
            what: "C",
            rows: 2,
            cols: 3,
            ..
        }
    ));
    let err = SecondOrderSystem::new(i2(), i2(), DMatrix::zeros(3, 3)).unwrap_err();
    assert!(matches!(err, Error::Shape { what: "K", .. }));
    let err = SecondOrderSystem::new(DMatrix::zeros(2, 1), i2(), i2()).unwrap_err();
    assert!(matches!(err, Error::Shape { what: "M", .. }));
    // NaN, asymmetry
    let mut nan = sym.clone();
    nan[(0, 1)] = f64::NAN;
    assert_eq!(
        SecondOrderSystem::new(i2(), i2(), nan).unwrap_err(),
        Error::NonFinite {
            what: "K",
            row: 0,
            col: 1
        }
    );
    let mut asym = sym.clone();
    asym[(1, 0)] = -1.2;
    let err = SecondOrderSystem::new(i2(), i2(), asym).unwrap_err();
    assert!(
        matches!(err, Error::NotSymmetric { what: "K", asymmetry } if (asymmetry - 0.2).abs() < 1e-12)
    );

    let sys = SecondOrderSystem::new(i2(), i2(), sym).unwrap();
    let err = sys
        .clone()
        .with_displacement_inputs(["w"], DMatrix::zeros(3, 1), DMatrix::zeros(2, 1))
        .unwrap_err();
    assert!(matches!(err, Error::Shape { what: "Kw", .. }));
    let err = sys
        .clone()
        .with_displacement_inputs(["w"], DMatrix::zeros(2, 1), DMatrix::zeros(2, 2))
        .unwrap_err();
    assert!(matches!(err, Error::Shape { what: "Cw", .. }));
    let err = sys
        .clone()
        .with_displacement_inputs(["w", "v"], DMatrix::zeros(2, 1), DMatrix::zeros(2, 1))
        .unwrap_err();
    assert!(matches!(
        err,
        Error::InvalidArgument {
            name: "displacement_input_names",
            ..
        }
    ));
    let err = sys
        .clone()
        .with_force_inputs(["u"], DMatrix::from_element(2, 1, f64::NAN))
        .unwrap_err();
    assert_eq!(
        err,
        Error::NonFinite {
            what: "Fu",
            row: 0,
            col: 0
        }
    );
    let err = sys
        .clone()
        .with_force_inputs(["u", "u"], DMatrix::zeros(2, 2))
        .unwrap_err();
    assert!(matches!(
        err,
        Error::InvalidArgument {
            name: "force_input_names",
            ..
        }
    ));
    let err = sys
        .clone()
        .with_outputs(["y"], OutputMap::zeros(1, 3, 0, 0))
        .unwrap_err();
    assert!(matches!(
        err,
        Error::Shape {
            what: "outputs.q",
            ..
        }
    ));
    let err = sys
        .clone()
        .with_outputs(["y", "z"], OutputMap::zeros(1, 2, 0, 0))
        .unwrap_err();
    assert!(matches!(
        err,
        Error::InvalidArgument {
            name: "output_names",
            ..
        }
    ));
    let err = sys
        .clone()
        .with_coordinate_names(["a", "b", "c"])
        .unwrap_err();
    assert!(matches!(
        err,
        Error::InvalidArgument {
            name: "coordinate_names",
            ..
        }
    ));
    // outputs declared before inputs that change their width
    let with_out = sys
        .clone()
        .with_outputs(["y"], OutputMap::zeros(1, 2, 0, 0))
        .unwrap();
    let err = with_out
        .with_displacement_inputs(["w"], DMatrix::zeros(2, 1), DMatrix::zeros(2, 1))
        .unwrap_err();
    assert!(matches!(
        err,
        Error::Shape {
            what: "outputs.w",
            ..
        }
    ));
}

#[test]
fn runtime_struct_accessors_return_what_was_given() {
    let sys = crew_seat_model();
    assert_eq!(sys.n_coordinates(), 2);
    assert_eq!(sys.coordinate_names(), ["u1", "u2"]);
    assert_eq!(sys.displacement_input_names(), ["w"]);
    assert_eq!(sys.force_input_names(), ["u"]);
    assert_eq!(sys.output_names(), ["travel"]);
    assert_relative_eq!(sys.mass().clone(), sys.m(), epsilon = 0.0);
    assert_relative_eq!(sys.damping()[(1, 1)], 2875.0, epsilon = 0.0);
    assert_relative_eq!(sys.stiffness()[(1, 1)], 139340.0, epsilon = 0.0);
    assert_relative_eq!(sys.kw()[(1, 0)], -90000.0, epsilon = 0.0);
    assert_relative_eq!(sys.cw()[(1, 0)], -400.0, epsilon = 0.0);
    assert_relative_eq!(sys.fu()[(1, 0)], -1.0, epsilon = 0.0);
    assert_eq!(sys.outputs().n_outputs(), 1);
}

/// `q'' + M^-1 Cw w'` is the rate of `v = q' + M^-1 Cw w`: its `w'` terms
/// cancel, so it is proper, and it equals the second block row of `A x + B u`.
#[test]
fn an_output_whose_rate_terms_cancel_is_proper() {
    let (m, c, k) = (2.0, 3.0, 50.0);
    let mut out = OutputMap::zeros(1, 1, 1, 1);
    out.a[(0, 0)] = 1.0;
    out.wd[(0, 0)] = -c / m; // M^-1 Cw
    let sys = base_excited(m, c, k, true)
        .with_outputs(["v_rate"], out)
        .unwrap();
    let ss = sys.proper().unwrap();
    assert_relative_eq!(
        ss.c.rows(0, 1).into_owned(),
        ss.a.rows(1, 1).into_owned(),
        epsilon = 1e-14
    );
    assert_relative_eq!(
        ss.d.rows(0, 1).into_owned(),
        ss.b.rows(1, 1).into_owned(),
        epsilon = 1e-14
    );
}

#[test]
fn input_names_follow_the_realizations() {
    let sys = crew_seat_model();
    assert_eq!(sys.physical_input_names(), ["w", "w'", "u"]);
    assert_eq!(sys.proper_input_names(), ["w", "u"]);
    assert_eq!(sys.physical().unwrap().n_inputs(), 3);
    assert_eq!(sys.proper().unwrap().n_inputs(), 2);
}
