//! The crew-seat model of the seed paper declared with `model!`: matrices
//! against the hand-derived ones, const evaluation, and the trait impl.
#![deny(warnings, missing_docs)]

use approx::assert_relative_eq;
use lumped::nalgebra::{DMatrix, SMatrix};
use lumped::{FixedStateSpace, SecondOrderModel};

lumped::model! {
    /// Two-DoF crew-seat suspension.
    pub struct CrewSeat {
        params {
            /// Occupant (sprung) mass, kg
            ms: 61.0, mus: 10.0, ks: 49_340.0, kus: 90_000.0, cs: 2_475.0, cus: 400.0,
        }
        dofs   { u1: mass(ms), u2: mass(mus) }
        inputs { w: displacement, u: force }
        elements {
            spring(ks)  between u1, u2;   damper(cs)  between u1, u2;
            spring(kus) between u2, w;    damper(cus) between u2, w;
            force(u)    between u1, u2;
        }
        outputs { travel: u1 - u2, seat_acc: acc(u2) }
    }
}

const K: SMatrix<f64, 2, 2> = CrewSeat::DEFAULT.stiffness();
const PHYSICAL: Option<FixedStateSpace<4, 3, 2>> = CrewSeat::DEFAULT.physical_state_space();

#[test]
fn matrices_match_the_hand_derivation() {
    let p = CrewSeat::DEFAULT;
    let (ms, mus, ks, kus, cs, cus) = (61.0, 10.0, 49_340.0, 90_000.0, 2_475.0, 400.0);
    assert_relative_eq!(p.mass(), SMatrix::<f64, 2, 2>::new(ms, 0.0, 0.0, mus));
    assert_relative_eq!(K, SMatrix::<f64, 2, 2>::new(ks, -ks, -ks, ks + kus));
    assert_relative_eq!(
        p.damping(),
        SMatrix::<f64, 2, 2>::new(cs, -cs, -cs, cs + cus)
    );
    assert_relative_eq!(
        p.displacement_stiffness(),
        SMatrix::<f64, 2, 1>::new(0.0, -kus)
    );
    assert_relative_eq!(
        p.displacement_damping(),
        SMatrix::<f64, 2, 1>::new(0.0, -cus)
    );
    assert_relative_eq!(p.force_input(), SMatrix::<f64, 2, 1>::new(1.0, -1.0));
    assert_relative_eq!(p.output_q(), SMatrix::<f64, 2, 2>::new(1.0, -1.0, 0.0, 0.0));
    assert_relative_eq!(p.output_a(), SMatrix::<f64, 2, 2>::new(0.0, 0.0, 0.0, 1.0));
}

#[test]
fn names_and_sizes() {
    assert_eq!(
        (CrewSeat::N, CrewSeat::N_W, CrewSeat::N_U, CrewSeat::N_Y),
        (2, 1, 1, 2)
    );
    assert_eq!(CrewSeat::COORDINATES, ["u1", "u2"]);
    assert_eq!(CrewSeat::DISPLACEMENT_INPUTS, ["w"]);
    assert_eq!(CrewSeat::FORCE_INPUTS, ["u"]);
    assert_eq!(CrewSeat::OUTPUTS, ["travel", "seat_acc"]);
    // the seat acceleration under the damper to the floor needs w' in [q; v]
    assert_eq!(CrewSeat::PROPER_OUTPUTS, ["travel"]);
    assert_eq!(CrewSeat::default(), CrewSeat::DEFAULT);
}

#[test]
fn physical_realization_by_hand() -> Result<(), lumped::Error> {
    let ss = PHYSICAL.ok_or(lumped::Error::Singular { what: "M" })?;
    let (ms, mus, ks, kus, cs, cus) = (61.0, 10.0, 49_340.0, 90_000.0, 2_475.0, 400.0);
    #[rustfmt::skip]
    let a = SMatrix::<f64, 4, 4>::from_row_slice(&[
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        -ks / ms, ks / ms, -cs / ms, cs / ms,
        ks / mus, -(ks + kus) / mus, cs / mus, -(cs + cus) / mus,
    ]);
    assert_relative_eq!(ss.a, a, max_relative = 1e-14);
    // inputs [w; w'; u]
    #[rustfmt::skip]
    let b = SMatrix::<f64, 4, 3>::from_row_slice(&[
        0.0, 0.0, 0.0,
        0.0, 0.0, 0.0,
        0.0, 0.0, 1.0 / ms,
        kus / mus, cus / mus, -1.0 / mus,
    ]);
    assert_relative_eq!(ss.b, b, max_relative = 1e-14);
    // travel = u1 - u2; seat acceleration = row 4 of [A B]
    assert_relative_eq!(
        ss.c.row(0).into_owned(),
        SMatrix::<f64, 1, 4>::new(1.0, -1.0, 0.0, 0.0)
    );
    assert_relative_eq!(
        ss.c.row(1).into_owned(),
        a.row(3).into_owned(),
        max_relative = 1e-14
    );
    assert_relative_eq!(
        ss.d.row(1).into_owned(),
        b.row(3).into_owned(),
        max_relative = 1e-14
    );
    Ok(())
}

#[test]
fn proper_realization_by_hand() -> Result<(), lumped::Error> {
    let p = CrewSeat::DEFAULT;
    let ss = p
        .proper_state_space()
        .ok_or(lumped::Error::Singular { what: "M" })?;
    let (mus, cs, cus, kus) = (10.0, 2_475.0, 400.0, 90_000.0);
    // Bw = [-M^-1 Cw; M^-1 (C M^-1 Cw - Kw)] with M^-1 Cw = [0; -cus/mus]
    let minv_cw = [0.0, -cus / mus];
    let c = p.damping();
    let lower0 = (c[(0, 1)] * minv_cw[1]) / 61.0;
    let lower1 = (c[(1, 1)] * minv_cw[1] + kus) / mus;
    assert_relative_eq!(
        ss.b.column(0).into_owned(),
        SMatrix::<f64, 4, 1>::new(0.0, cus / mus, lower0, lower1),
        max_relative = 1e-14
    );
    assert_relative_eq!(lower0, cs * cus / (61.0 * mus), max_relative = 1e-14);
    assert_relative_eq!(ss.b[(2, 1)], 1.0 / 61.0, max_relative = 1e-14);
    assert_eq!(ss.c.nrows(), 1);
    Ok(())
}

#[test]
fn trait_impl_agrees_with_the_const_matrices() {
    let p = CrewSeat::DEFAULT;
    let dynamic = |m: &[f64], r, c| DMatrix::from_column_slice(r, c, m);
    assert_eq!(p.m(), dynamic(p.mass().as_slice(), 2, 2));
    assert_eq!(p.k(), dynamic(K.as_slice(), 2, 2));
    assert_eq!(p.c(), dynamic(p.damping().as_slice(), 2, 2));
    assert_eq!(p.kw(), dynamic(p.displacement_stiffness().as_slice(), 2, 1));
    assert_eq!(p.cw(), dynamic(p.displacement_damping().as_slice(), 2, 1));
    assert_eq!(p.fu(), dynamic(p.force_input().as_slice(), 2, 1));
    let out = p.outputs();
    assert_eq!(out.q, dynamic(p.output_q().as_slice(), 2, 2));
    assert_eq!(out.a, dynamic(p.output_a().as_slice(), 2, 2));
    assert_eq!(p.coordinate_names(), vec!["u1", "u2"]);
    assert_eq!(p.output_names(), vec!["travel", "seat_acc"]);
}

#[test]
fn validate_and_equations() {
    assert_eq!(CrewSeat::DEFAULT.validate(), Ok(()));
    let bad = CrewSeat {
        ks: -1.0,
        ..CrewSeat::DEFAULT
    };
    assert!(
        matches!(bad.validate(), Err(lumped::Error::InvalidParameter { ref name, .. }) if name == "ks")
    );
    let nan = CrewSeat {
        mus: f64::NAN,
        ..CrewSeat::DEFAULT
    };
    assert!(matches!(
        nan.validate(),
        Err(lumped::Error::InvalidParameter { name, .. }) if name == "mus"
    ));
    assert_eq!(
        CrewSeat::equations(),
        "ms*u1'' + cs*u1' - cs*u2' + ks*u1 - ks*u2 = u\n\
         mus*u2'' - cs*u1' + (cs + cus)*u2' - ks*u1 + (ks + kus)*u2 = kus*w + cus*w' - u"
    );
    assert!(CrewSeat::equations_latex().starts_with("\\begin{aligned}"));
}
