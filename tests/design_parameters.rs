//! Reading and rebuilding generated models by parameter name:
//! `SecondOrderModel::parameter` and `with_parameter` on a model declared
//! here (scalar and array parameters, a fixed-size and a large model), the
//! check of the new value and the errors naming what is wrong.
#![deny(warnings, missing_docs)]
#![allow(clippy::float_cmp)] // values are stored and read back exactly

use lumped::{Error, SecondOrderModel};

lumped::model! {
    /// A seat on a cab on a frame, with an array of frame mounts.
    pub struct SeatCab {
        params { ms: 70.0, mc: 300.0, mf: 900.0, ks: 30_000.0, cs: 900.0, kc: [2.0e5, 3.0e5], cc: 4_000.0, kf: 8.0e5, cf: 9_000.0 }
        dofs { zs: mass(ms), zc: mass(mc), zf: mass(mf) }
        inputs { w: displacement }
        elements {
            seat: spring_damper(ks, cs) between zs, zc;
            spring_damper(kc[0], cc) between zc, zf;
            spring(kc[1]) between zc, zf;
            spring_damper(kf, cf) between zf, w;
        }
        outputs { seat_acc: acc(zs), seat_travel: deflection(seat) }
    }
}

lumped::model! {
    /// A chain past the fixed-size limit (dynamic trait impl).
    pub struct LongChain {
        params { m: 1.0, k: [1000.0, 1010.0, 1020.0, 1030.0, 1040.0, 1050.0, 1060.0, 1070.0, 1080.0, 1090.0, 1100.0, 1110.0, 1120.0, 1130.0, 1140.0, 1150.0, 1160.0, 1170.0, 1180.0, 1190.0, 1200.0, 1210.0, 1220.0, 1230.0, 1240.0, 1250.0, 1260.0, 1270.0, 1280.0, 1290.0, 1300.0, 1310.0, 1320.0], c: 2.0 }
        dofs { x[33]: mass(m) }
        inputs { w: displacement }
        elements {
            spring_damper(k[0], c) between x[0], w;
            for i in 0..32 { spring(k[i + 1]) between x[i], x[i + 1]; }
        }
        outputs { tip: x[32] }
    }
}

#[test]
fn every_parameter_reads_back_its_field() {
    let m = SeatCab::DEFAULT;
    assert_eq!(SeatCab::PARAMETERS.len(), 10);
    let expected = [
        70.0, 300.0, 900.0, 30_000.0, 900.0, 2.0e5, 3.0e5, 4_000.0, 8.0e5, 9_000.0,
    ];
    for (name, v) in SeatCab::PARAMETERS.iter().zip(expected) {
        assert_eq!(m.parameter(name).unwrap(), v, "{name}");
    }
    assert_eq!(m.parameter("kc[1]").unwrap(), 3.0e5);
}

#[test]
fn with_parameter_changes_one_field_only() {
    let m = SeatCab::DEFAULT;
    let n = m.with_parameter("ks", 12_345.0).unwrap();
    assert_eq!(n.ks, 12_345.0);
    assert_eq!(SeatCab { ks: 30_000.0, ..n }, m);
    let a = m.with_parameter("kc[1]", 1.5e5).unwrap();
    assert_eq!(a.kc, [2.0e5, 1.5e5]);
    assert_eq!(a.k()[(1, 1)], 30_000.0 + 2.0e5 + 1.5e5);
    // the original is untouched
    assert_eq!(m.kc, [2.0e5, 3.0e5]);
}

#[test]
fn with_parameter_validates_the_new_value() {
    let m = SeatCab::DEFAULT;
    match m.with_parameter("ms", -1.0) {
        Err(Error::InvalidParameter { name, value, .. }) => {
            assert_eq!(name, "ms");
            assert_eq!(value, -1.0);
        }
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
    match m.with_parameter("kc[0]", f64::NAN) {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "kc[0]"),
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn unknown_names_list_the_known_ones() {
    let m = SeatCab::DEFAULT;
    for err in [
        m.parameter("kz").unwrap_err(),
        m.with_parameter("kz", 1.0).unwrap_err(),
        m.parameter("kc[2]").unwrap_err(),
        m.parameter("kc").unwrap_err(),
    ] {
        match err {
            Error::UnknownName { kind, name, known } => {
                assert_eq!(kind, "parameter");
                assert!(name.starts_with('k'));
                assert_eq!(known, SeatCab::PARAMETERS.map(String::from).to_vec());
            }
            other => panic!("expected UnknownName, got {other:?}"),
        }
    }
}

#[test]
fn large_models_read_and_write_array_members() {
    let m = LongChain::DEFAULT;
    assert_eq!(m.parameter("k[32]").unwrap(), 1320.0);
    let n = m.with_parameter("k[32]", 5.0).unwrap();
    assert_eq!(n.k[32], 5.0);
    assert_eq!(n.k()[(32, 32)], 5.0);
    assert!(matches!(
        n.with_parameter("k[33]", 1.0),
        Err(Error::UnknownName { .. })
    ));
    assert!(matches!(
        n.with_parameter("m", 0.0),
        Err(Error::InvalidParameter { .. })
    ));
}

#[test]
fn hand_built_systems_have_no_parameter() {
    use lumped::SecondOrderSystem;
    use lumped::nalgebra::DMatrix;
    let one = |v| DMatrix::from_element(1, 1, v);
    let sys = SecondOrderSystem::new(one(1.0), one(0.1), one(1.0)).unwrap();
    assert!(
        matches!(sys.parameter("k"), Err(Error::UnknownName { known, .. }) if known.is_empty())
    );
    assert!(matches!(
        sys.with_parameter("k", 1.0),
        Err(Error::UnknownName { kind: "parameter", known, .. }) if known.is_empty()
    ));
}
