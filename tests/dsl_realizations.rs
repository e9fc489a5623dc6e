//! Properties of the generated realizations over random parameters: the
//! `const fn` state space agrees with `M^-1` computed by nalgebra, and the
//! proper realization (`x = [q; v]`, inputs `[w; u]`) has the transfer
//! functions of the physical one (`x = [q; q']`, inputs `[w; w'; u]`) with
//! `w' = s w`, output by output.
#![deny(warnings, missing_docs)]

use lumped::nalgebra::{Complex, DMatrix, SMatrix};
use lumped::{FixedStateSpace, StateSpace};
use proptest::prelude::*;

lumped::model! {
    /// A pitching body with an offset payload (full mass matrix), damped
    /// supports on two road inputs and an actuator.
    pub struct Body {
        params { m: 2.0, j: 3.0, k1: 5.0, k2: 7.0, c1: 0.3, c2: 0.5, kt: 40.0, ct: 0.2,
                 mw: 0.5, l1: 1.5, l2: 0.5, mp: 0.25, e: 0.2 }
        dofs { y: mass(m), theta: inertia(j), wr: mass(mw), wf: mass(mw) }
        inputs { a1: displacement, a2: displacement, f: force }
        elements {
            rear: spring_damper(k1, c1) between y + l1*theta, wr;
            front: spring_damper(k2, c2) between y - l2*theta, wf;
            tyre: spring_damper(kt, ct) between wr, a1;
            spring(kt) between wf, a2;
            mass(mp) at y + e*theta;
            force(f) between y + e*theta, wr;
        }
        outputs {
            bounce: y,
            rear_travel: deflection(rear),
            rear_force: force(rear),
            pitch_acc: acc(theta),
            rate: vel(y - wf),
            tyre_force: force(tyre),
            wheel_acc: acc(wr),
        }
    }
}

fn dm<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice())
}

/// `C (sI - A)^-1 B + D` at one complex frequency.
fn response(sys: &StateSpace, s: Complex<f64>) -> Option<DMatrix<Complex<f64>>> {
    let cx = |m: &DMatrix<f64>| m.map(|v| Complex::new(v, 0.0));
    let n = sys.a.nrows();
    let shifted = DMatrix::<Complex<f64>>::identity(n, n) * s - cx(&sys.a);
    let x = shifted.lu().solve(&cx(&sys.b))?;
    Some(cx(&sys.c) * x + cx(&sys.d))
}

fn body() -> impl Strategy<Value = Body> {
    let positive = || 0.2f64..5.0;
    (
        (
            positive(),
            positive(),
            positive(),
            positive(),
            positive(),
            positive(),
        ),
        (positive(), positive(), positive(), positive(), positive()),
        (-1.0f64..1.0, positive()),
    )
        .prop_map(
            |((m, j, k1, k2, c1, c2), (kt, ct, mw, l1, l2), (e, mp))| Body {
                m,
                j,
                k1,
                k2,
                c1,
                c2,
                kt: 10.0 * kt,
                ct,
                mw,
                l1,
                l2,
                mp,
                e,
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]

    #[test]
    fn const_realization_matches_nalgebra(b in body()) {
        prop_assert!(b.validate().is_ok());
        let ss: FixedStateSpace<8, 5, 7> = b.physical_state_space().ok_or_else(|| TestCaseError::fail("singular M"))?;
        let minv = dm(&b.mass()).try_inverse().ok_or_else(|| TestCaseError::fail("singular M"))?;
        let a = dm(&ss.a);
        let tol = 1e-9 * (1.0 + a.amax());
        prop_assert!((a.view((4, 0), (4, 4)) + &minv * dm(&b.stiffness())).amax() < tol);
        prop_assert!((a.view((4, 4), (4, 4)) + &minv * dm(&b.damping())).amax() < tol);
        let bm = dm(&ss.b);
        prop_assert!((bm.view((4, 4), (4, 1)) - &minv * dm(&b.force_input())).amax() < tol);
        prop_assert!((bm.view((4, 0), (4, 2)) + &minv * dm(&b.displacement_stiffness())).amax() < tol);
    }

    #[test]
    fn proper_realization_has_the_same_transfer_functions(b in body(), omega in 0.1f64..20.0) {
        let phys = b.physical_state_space().ok_or_else(|| TestCaseError::fail("singular M"))?.to_dynamic();
        let prop = b.proper_state_space().ok_or_else(|| TestCaseError::fail("singular M"))?.to_dynamic();
        let s = Complex::new(0.0, omega);
        let gp = response(&phys, s).ok_or_else(|| TestCaseError::fail("singular sI - A"))?;
        let gq = response(&prop, s).ok_or_else(|| TestCaseError::fail("singular sI - A"))?;
        // physical inputs [a1, a2, a1', a2', f]; proper inputs [a1, a2, f]
        for (k, name) in Body::PROPER_OUTPUTS.iter().enumerate() {
            let r = Body::OUTPUTS.iter().position(|o| o == name).ok_or_else(|| TestCaseError::fail("unknown output"))?;
            for w in 0..2 {
                let expected = gp[(r, w)] + s * gp[(r, 2 + w)];
                let scale = 1.0 + expected.norm();
                prop_assert!((gq[(k, w)] - expected).norm() < 1e-8 * scale, "{name} from a{}: {} vs {}", w + 1, gq[(k, w)], expected);
            }
            prop_assert!((gq[(k, 2)] - gp[(r, 4)]).norm() < 1e-8 * (1.0 + gp[(r, 4)].norm()));
        }
    }
}

#[test]
fn improper_outputs_are_left_out_of_the_proper_realization() {
    // the tyre damper `ct` carries a1': the tyre force has a1' itself, the rear
    // wheel's acceleration gets it through M^-1 Cw; the body is coupled to the
    // wheel only through springs and dampers, so its outputs stay proper
    assert_eq!(
        Body::OUTPUTS,
        [
            "bounce",
            "rear_travel",
            "rear_force",
            "pitch_acc",
            "rate",
            "tyre_force",
            "wheel_acc"
        ]
    );
    assert_eq!(
        Body::PROPER_OUTPUTS,
        ["bounce", "rear_travel", "rear_force", "pitch_acc", "rate"]
    );
}

#[test]
fn outputs_that_need_the_road_rate_are_where_they_are_used() {
    use lumped::comfort::{Weighting, ride_rms};
    use lumped::road::{Iso8608, RoadInput};
    use lumped::{Error, SecondOrderModel};

    let body = Body::DEFAULT;
    // proper() names every output that needs a1' and where they are
    match body.proper() {
        Err(Error::NotProper { outputs, reason }) => {
            assert_eq!(outputs, ["tyre_force", "wheel_acc"]);
            assert!(reason.contains("physical()"), "{reason}");
        }
        other => panic!("expected NotProper, got {other:?}"),
    }
    // ride analysis takes them (through the physical realization), and the
    // physical realization as a plain state space (inputs a1, a2, a1', a2', f)
    // gives the same value
    let road = RoadInput::iso8608(Iso8608::C, 10.0)
        .wheel_at("a1", 0.0)
        .wheel_at("a2", 2.0);
    let physical = body.physical().unwrap();
    let via_model = ride_rms(&body, &road, "wheel_acc", Some(Weighting::Wk)).unwrap();
    let via_physical = ride_rms(&physical, &road, "wheel_acc", Some(Weighting::Wk)).unwrap();
    assert!(
        (via_model / via_physical - 1.0).abs() < 1e-10,
        "{via_model} vs {via_physical}"
    );
    // the const proper realization, named, gives the proper outputs' values
    let fixed = body.proper_state_space().unwrap();
    let named = fixed
        .to_dynamic_named(
            (0..fixed.a.nrows()).map(|i| format!("x{i}")),
            body.proper_input_names(),
            Body::PROPER_OUTPUTS,
        )
        .unwrap();
    let proper = ride_rms(&named, &road, "pitch_acc", Some(Weighting::Wk)).unwrap();
    let reference = ride_rms(&body, &road, "pitch_acc", Some(Weighting::Wk)).unwrap();
    assert!(
        (proper / reference - 1.0).abs() < 1e-10,
        "{proper} vs {reference}"
    );
}
