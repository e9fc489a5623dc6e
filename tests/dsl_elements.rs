//! The inerter: its contribution to `M`, its force as an output, and the
//! generated `validate()` on coefficients written as sums.
#![deny(warnings, missing_docs)]
#![allow(clippy::float_cmp)] // matrices of integer-valued parameters: exact

use lumped::SecondOrderModel;
use lumped::nalgebra::SMatrix;

lumped::model! {
    /// Two masses coupled by an inerter, the second grounded through one on a lever.
    pub struct Inerters {
        params { m1: 2.0, m2: 3.0, b: 0.5, b0: 0.25, k: 100.0, l: 0.4 }
        dofs { x1: mass(m1), x2: mass(m2) }
        inputs { w: displacement }
        elements {
            spring(k) between x1, w;
            spring(k) between x1, x2;
            coupling: inerter(b) between x1, x2;
            inerter(b0) on x2 + l*x1;
        }
        outputs { coupling_force: force(coupling), stretch: deflection(coupling) }
    }
}

#[test]
fn an_inerter_adds_b_g_g_to_the_mass_matrix() {
    let (m1, m2, b, b0, l) = (2.0, 3.0, 0.5, 0.25, 0.4);
    let m: SMatrix<f64, 2, 2> = Inerters::DEFAULT.mass();
    // M = diag(m1, m2) + b [1 -1; -1 1] + b0 [l^2 l; l 1]
    let expected =
        SMatrix::<f64, 2, 2>::new(m1 + b + b0 * l * l, -b + b0 * l, -b + b0 * l, m2 + b + b0);
    assert!((m - expected).abs().max() < 1e-15, "{m}");
    assert_eq!(
        Inerters::DEFAULT.m(),
        lumped::nalgebra::DMatrix::from_column_slice(2, 2, m.as_slice())
    );
    // an inerter adds no stiffness or damping
    assert_eq!(Inerters::DEFAULT.damping(), SMatrix::<f64, 2, 2>::zeros());
    assert!((Inerters::DEFAULT.stiffness()[(0, 0)] - 200.0).abs() < 1e-12);
}

#[test]
fn the_force_of_an_inerter_is_b_times_the_relative_acceleration() {
    let a = Inerters::DEFAULT.output_a();
    assert_eq!((a[(0, 0)], a[(0, 1)]), (0.5, -0.5));
    let q = Inerters::DEFAULT.output_q();
    assert_eq!((q[(0, 0)], q[(0, 1)]), (0.0, 0.0));
    assert_eq!((q[(1, 0)], q[(1, 1)]), (1.0, -1.0));
    assert_eq!(Inerters::DEFAULT.validate(), Ok(()));
}

lumped::model! {
    /// A mass and a stiffness given as differences.
    pub struct Net {
        params { total: 5.0, tare: 1.0, k: 100.0, k2: 50.0, c: 2.0 }
        dofs { x: mass(total - tare) }
        elements { spring(k - k2) on x; damper(c) on x; }
    }
}

#[test]
fn validate_evaluates_coefficients_written_as_sums() {
    assert_eq!(Net::DEFAULT.validate(), Ok(()));
    assert!((Net::DEFAULT.mass()[(0, 0)] - 4.0).abs() < 1e-15);
    let heavy_tare = Net {
        tare: 6.0,
        ..Net::DEFAULT
    };
    match heavy_tare.validate() {
        Err(lumped::Error::InvalidParameter { name, value, .. }) => {
            assert_eq!((name.as_str(), value), ("total - tare", -1.0));
        }
        other => panic!("expected the mass `total - tare` to be rejected, got {other:?}"),
    }
    let soft = Net {
        k2: 100.0,
        ..Net::DEFAULT
    };
    match soft.validate() {
        Err(lumped::Error::InvalidParameter { name, value, .. }) => {
            assert_eq!((name.as_str(), value), ("k - k2", 0.0));
        }
        other => panic!("expected the stiffness `k - k2` to be rejected, got {other:?}"),
    }
}

lumped::model! {
    /// A bar on a spring at each end, the rear one on a lever arm.
    pub struct Lever {
        params { m: 10.0, j: 2.0, k: 100.0, lr: 1.5 }
        dofs { y: mass(m), theta: inertia(j) }
        inputs { w: displacement }
        elements {
            spring(k) between y, w;
            spring(k) between y + lr * theta, w;
        }
        outputs { rear: y + lr * theta }
    }
}

#[test]
fn validate_refuses_parameters_whose_matrices_overflow() {
    assert_eq!(Lever::DEFAULT.validate(), Ok(()));
    // 1e200 is a finite lever arm, but k lr^2 in K is not
    let long = Lever {
        lr: 1e200,
        ..Lever::DEFAULT
    };
    assert_eq!(
        long.validate(),
        Err(lumped::Error::NonFinite {
            what: "K",
            row: 1,
            col: 1,
        })
    );
    // just below the overflow: k lr^2 = 1e302 is finite
    let edge = Lever {
        lr: 1e150,
        ..Lever::DEFAULT
    };
    assert_eq!(edge.validate(), Ok(()));
}
