//! Models with lever-arm ports, point masses, families, loops and a chain
//! past the fixed-size limit: generated matrices against hand derivations.
#![deny(warnings, missing_docs)]

use approx::assert_relative_eq;
use lumped::nalgebra::{DMatrix, SMatrix};
use lumped::{FixedStateSpace, SecondOrderModel};

lumped::model! {
    /// A pitching beam on two supports, with an offset point mass.
    pub struct Beam {
        params {
            /// Beam mass
            m: 2.0, j: 3.0, k1: 5.0, k2: 7.0, l1: 1.5, l2: 0.5, mp: 0.25, c: 1.0,
            /// Force offset (zero: at the centre)
            xp: 0.0,
        }
        dofs { y: mass(m), theta: inertia(j) }
        inputs { a1: displacement, a2: displacement, f: force }
        elements {
            rear: spring(k1) between y + l1*theta, a1;
            front: spring_damper(k2, c) between y - l2*theta, a2;
            mass(mp) at y + (l1 - l2)/2*theta;
            force(f) on y + xp*theta;
        }
        outputs { rear_defl: deflection(rear), front_force: force(front), pitch_acc: acc(theta) }
    }
}

lumped::model! {
    /// A body on three road wheels.
    pub struct Track {
        params { m: 100.0, j: 50.0, mw: [5.0, 6.0, 7.0], ks: 1000.0, kt: 2000.0, l: [1.0, 0.0, -1.0] }
        dofs { y: mass(m), theta: inertia(j), wheel[3]: mass(mw) }
        inputs { a[3]: displacement }
        elements {
            for i in 0..3 {
                spring(ks) between y + l[i]*theta, wheel[i];
                tyre[i]: spring(kt) between wheel[i], a[i];
            }
        }
        outputs {
            t0: deflection(tyre[0]),
            t2: force(tyre[2]),
            /// Wheel travel relative to its station
            for i in 0..3 { travel[i]: wheel[i] - y - l[i]*theta, }
        }
    }
}

lumped::model! {
    /// A chain of 40 masses fixed at one end (past the fixed-size limit).
    pub struct Chain40 {
        params { m: 2.0, k: 3.0 }
        dofs { x[40]: mass(m) }
        inputs { push: force }
        elements {
            spring(k) on x[0];
            for i in 0..39 { spring(k) between x[i], x[i + 1]; }
            force(push) on x[39];
        }
        outputs { tip: x[39], tip_speed: vel(x[39]) }
    }
}

lumped::model! {
    /// The largest chain with the fixed-size API, on a moving base.
    pub struct Chain32 {
        params { m: 2.0, k: 4.0, c: 0.1 }
        dofs { x[32]: mass(m) }
        inputs { w: displacement }
        elements {
            spring_damper(k, c) between x[0], w;
            for i in 0..31 { spring_damper(k, c) between x[i], x[i + 1]; }
        }
        outputs { tip_acc: acc(x[31]) }
    }
}

const BEAM: Option<FixedStateSpace<4, 5, 3>> = Beam::DEFAULT.physical_state_space();
// evaluated by the compiler: 64 states, elimination on a 32 x 32 mass matrix
const CHAIN32: Option<FixedStateSpace<64, 2, 1>> = Chain32::DEFAULT.physical_state_space();

#[test]
fn largest_fixed_size_model_evaluates_in_const() -> Result<(), lumped::Error> {
    let ss = CHAIN32.ok_or(lumped::Error::Singular { what: "M" })?;
    let (m, k, c) = (2.0, 4.0, 0.1);
    assert_relative_eq!(ss.a[(32, 0)], -2.0 * k / m);
    assert_relative_eq!(ss.a[(32, 1)], k / m);
    assert_relative_eq!(ss.a[(63, 31)], -k / m);
    assert_relative_eq!(ss.a[(63, 63)], -c / m);
    assert_relative_eq!(ss.a[(0, 32)], 1.0);
    // inputs [w; w']: only the first mass feels the base
    assert_relative_eq!(ss.b[(32, 0)], k / m);
    assert_relative_eq!(ss.b[(32, 1)], c / m);
    assert_relative_eq!(ss.b[(33, 0)], 0.0);
    // the tip acceleration is the last row of [A B]
    assert_relative_eq!(ss.c[(0, 30)], k / m);
    assert_relative_eq!(ss.c[(0, 31)], -k / m);
    // x[31] does not meet the base damper through a diagonal M: proper
    assert_eq!(Chain32::PROPER_OUTPUTS, ["tip_acc"]);
    Ok(())
}

fn dm<const R: usize, const C: usize>(m: SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice())
}

#[test]
fn beam_matrices_by_hand() {
    let b = Beam::DEFAULT;
    let (m, j, k1, k2, l1, l2, mp, c) = (2.0, 3.0, 5.0, 7.0, 1.5, 0.5, 0.25, 1.0);
    let e = (l1 - l2) / 2.0;
    assert_relative_eq!(
        b.mass(),
        SMatrix::<f64, 2, 2>::new(m + mp, mp * e, mp * e, j + mp * e * e)
    );
    let k = SMatrix::<f64, 2, 2>::new(
        k1 + k2,
        k1 * l1 - k2 * l2,
        k1 * l1 - k2 * l2,
        k1 * l1 * l1 + k2 * l2 * l2,
    );
    assert_relative_eq!(b.stiffness(), k);
    assert_relative_eq!(
        b.damping(),
        SMatrix::<f64, 2, 2>::new(c, -c * l2, -c * l2, c * l2 * l2)
    );
    assert_relative_eq!(
        b.displacement_stiffness(),
        SMatrix::<f64, 2, 2>::new(-k1, -k2, -k1 * l1, k2 * l2)
    );
    assert_relative_eq!(
        b.displacement_damping(),
        SMatrix::<f64, 2, 2>::new(0.0, -c, 0.0, c * l2)
    );
    assert_relative_eq!(b.force_input(), SMatrix::<f64, 2, 1>::new(1.0, 0.0));
    // outputs: deflection of `rear`, force of `front`, pitch acceleration
    assert_relative_eq!(
        b.output_q(),
        SMatrix::<f64, 3, 2>::new(1.0, l1, k2, -k2 * l2, 0.0, 0.0)
    );
    assert_relative_eq!(
        b.output_v(),
        SMatrix::<f64, 3, 2>::new(0.0, 0.0, c, -c * l2, 0.0, 0.0)
    );
    assert_relative_eq!(
        b.output_a(),
        SMatrix::<f64, 3, 2>::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0)
    );
    assert_relative_eq!(
        b.output_w(),
        SMatrix::<f64, 3, 2>::new(-1.0, 0.0, 0.0, -k2, 0.0, 0.0)
    );
    assert_relative_eq!(
        b.output_wd(),
        SMatrix::<f64, 3, 2>::new(0.0, 0.0, 0.0, -c, 0.0, 0.0)
    );
    assert_eq!(b.validate(), Ok(()), "a zero lever arm is valid");
}

#[test]
fn beam_realizations_with_a_full_mass_matrix() -> Result<(), lumped::Error> {
    let b = Beam::DEFAULT;
    let ss = BEAM.ok_or(lumped::Error::Singular { what: "M" })?;
    let minv = dm(b.mass())
        .try_inverse()
        .ok_or(lumped::Error::Singular { what: "M" })?;
    let mk = -&minv * dm(b.stiffness());
    let mc = -&minv * dm(b.damping());
    let a = dm(ss.a);
    assert_relative_eq!(
        a.view((2, 0), (2, 2)).into_owned(),
        mk,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        a.view((2, 2), (2, 2)).into_owned(),
        mc,
        max_relative = 1e-12
    );
    assert_relative_eq!(a.view((0, 2), (2, 2)).into_owned(), DMatrix::identity(2, 2));
    // pitch acceleration output = second row of [-M^-1 K, -M^-1 C]
    assert_relative_eq!(
        dm(ss.c).row(2).into_owned(),
        a.row(3).into_owned(),
        max_relative = 1e-12
    );
    // proper realization: Bw = [-M^-1 Cw; M^-1 (C M^-1 Cw - Kw)]
    let p = b
        .proper_state_space()
        .ok_or(lumped::Error::Singular { what: "M" })?;
    let minv_cw = &minv * dm(b.displacement_damping());
    let lower = &minv * (dm(b.damping()) * &minv_cw - dm(b.displacement_stiffness()));
    let bp = dm(p.b);
    assert_relative_eq!(
        bp.view((0, 0), (2, 2)).into_owned(),
        -&minv_cw,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        bp.view((2, 0), (2, 2)).into_owned(),
        lower,
        max_relative = 1e-12
    );
    // the force of the damped support and the pitch acceleration need w'
    assert_eq!(Beam::PROPER_OUTPUTS, ["rear_defl"]);
    Ok(())
}

#[test]
fn family_with_a_loop() {
    let t = Track::DEFAULT;
    let (ks, kt) = (1000.0, 2000.0);
    let l = [1.0, 0.0, -1.0];
    let k = t.stiffness();
    assert_relative_eq!(k[(0, 0)], 3.0 * ks);
    assert_relative_eq!(k[(0, 1)], 0.0);
    assert_relative_eq!(k[(1, 1)], ks * (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]));
    for i in 0..3 {
        assert_relative_eq!(k[(0, 2 + i)], -ks);
        assert_relative_eq!(k[(1, 2 + i)], -ks * l[i]);
        assert_relative_eq!(k[(2 + i, 2 + i)], ks + kt);
        assert_relative_eq!(t.displacement_stiffness()[(2 + i, i)], -kt);
    }
    assert_relative_eq!(
        t.mass(),
        SMatrix::<f64, 5, 5>::from_diagonal(&lumped::nalgebra::vector![100.0, 50.0, 5.0, 6.0, 7.0])
    );
    assert_eq!(
        Track::COORDINATES,
        ["y", "theta", "wheel[0]", "wheel[1]", "wheel[2]"]
    );
    assert_eq!(Track::DISPLACEMENT_INPUTS, ["a[0]", "a[1]", "a[2]"]);
    assert_relative_eq!(t.output_q()[(1, 4)], kt);
    assert_relative_eq!(t.output_w()[(1, 2)], -kt);
    assert_eq!(
        Track::OUTPUTS,
        ["t0", "t2", "travel[0]", "travel[1]", "travel[2]"]
    );
    for (i, arm) in l.iter().enumerate() {
        assert_relative_eq!(t.output_q()[(2 + i, 2 + i)], 1.0);
        assert_relative_eq!(t.output_q()[(2 + i, 0)], -1.0);
        assert_relative_eq!(t.output_q()[(2 + i, 1)], -arm);
    }
    let bad = Track {
        mw: [5.0, 0.0, 7.0],
        ..Track::DEFAULT
    };
    assert!(
        matches!(bad.validate(), Err(lumped::Error::InvalidParameter { ref name, .. }) if name == "mw[1]")
    );
}

#[test]
fn trait_impl_agrees_with_const_matrices() {
    let b = Beam::DEFAULT;
    assert_eq!(b.m(), dm(b.mass()));
    assert_eq!(b.c(), dm(b.damping()));
    assert_eq!(b.k(), dm(b.stiffness()));
    assert_eq!(b.kw(), dm(b.displacement_stiffness()));
    assert_eq!(b.cw(), dm(b.displacement_damping()));
    assert_eq!(b.fu(), dm(b.force_input()));
    let out = b.outputs();
    assert_eq!(
        (out.q, out.v, out.a),
        (dm(b.output_q()), dm(b.output_v()), dm(b.output_a()))
    );
    assert_eq!(
        (out.w, out.wd, out.u),
        (dm(b.output_w()), dm(b.output_wd()), dm(b.output_u()))
    );
    assert_eq!(b.displacement_input_names(), vec!["a1", "a2"]);
    assert_eq!(b.force_input_names(), vec!["f"]);
}

#[test]
fn large_chain_assembles_sparse_matrices() {
    let c = Chain40::DEFAULT;
    let (m, k) = (2.0, 3.0);
    let kk = c.k();
    assert_eq!(kk.shape(), (40, 40));
    for i in 0..40 {
        let diag = if i == 39 { k } else { 2.0 * k };
        assert_relative_eq!(kk[(i, i)], diag);
        if i + 1 < 40 {
            assert_relative_eq!(kk[(i, i + 1)], -k);
            assert_relative_eq!(kk[(i + 1, i)], -k);
        }
    }
    assert_eq!(kk.iter().filter(|v| v.abs() > 0.0).count(), 40 + 2 * 39);
    assert_eq!(c.m(), DMatrix::from_diagonal_element(40, 40, m));
    assert_relative_eq!(c.fu()[(39, 0)], 1.0);
    let out = c.outputs();
    assert_relative_eq!(out.q[(0, 39)], 1.0);
    assert_relative_eq!(out.v[(1, 39)], 1.0);
    assert_eq!(Chain40::N, 40);
    assert_eq!(Chain40::COORDINATES[39], "x[39]");
}
