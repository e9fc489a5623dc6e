//! Properties over random second-order models (random SPD `M`, symmetric `C`,
//! positive definite `K`, random couplings): structure of both realizations,
//! equal transfer behaviour, and the identities of the undamped modes.

use approx::assert_relative_eq;
use lumped_model::{OutputMap, SecondOrderModel, SecondOrderSystem, modal};
use nalgebra::{Complex, DMatrix};
use proptest::prelude::*;

mod common;
use common::{proptest_config, transfer};

#[derive(Debug)]
struct Model {
    sys: SecondOrderSystem,
    n: usize,
}

fn square(n: usize) -> impl Strategy<Value = DMatrix<f64>> {
    prop::collection::vec(-1.0..1.0_f64, n * n).prop_map(move |v| DMatrix::from_vec(n, n, v))
}

fn rect(rows: usize, cols: usize) -> impl Strategy<Value = DMatrix<f64>> {
    prop::collection::vec(-2.0..2.0_f64, rows * cols)
        .prop_map(move |v| DMatrix::from_vec(rows, cols, v))
}

/// `X X' + shift I`, scaled by `scale`: symmetric positive definite.
fn spd(x: &DMatrix<f64>, shift: f64, scale: f64) -> DMatrix<f64> {
    let n = x.nrows();
    (x * x.transpose() + DMatrix::<f64>::identity(n, n) * shift) * scale
}

fn model() -> impl Strategy<Value = Model> {
    (1usize..=5, 0usize..=2, 0usize..=2)
        .prop_flat_map(|(n, n_w, n_u)| {
            (
                square(n),
                square(n),
                square(n),
                rect(n, n_w),
                rect(n, n_w),
                rect(n, n_u),
                0.1..100.0_f64,
                Just((n, n_w, n_u)),
            )
        })
        .prop_map(|(xm, xc, xk, kw, cw, fu, stiffness, (n, n_w, n_u))| {
            let m = spd(&xm, 0.2, 1.0);
            let c = (&xc + xc.transpose()) * 0.5;
            let k = spd(&xk, 0.1, stiffness);
            // outputs: every displacement and every velocity
            let mut out = OutputMap::zeros(2 * n, n, n_w, n_u);
            out.q.view_mut((0, 0), (n, n)).fill_with_identity();
            out.v.view_mut((n, 0), (n, n)).fill_with_identity();
            let names: Vec<String> = (0..2 * n).map(|i| format!("y{i}")).collect();
            let sys = SecondOrderSystem::new(m, c, k)
                .unwrap()
                .with_displacement_inputs((0..n_w).map(|i| format!("w{i}")), kw * stiffness, cw)
                .unwrap()
                .with_force_inputs((0..n_u).map(|i| format!("u{i}")), fu)
                .unwrap()
                .with_outputs(names, out)
                .unwrap();
            Model { sys, n }
        })
}

/// Largest entry of `a`, for relative tolerances.
fn size(a: &DMatrix<f64>) -> f64 {
    a.amax().max(1.0)
}

proptest! {
    #![proptest_config(proptest_config(48, 0x5eed_0001_u64))]

    #[test]
    fn physical_realization_has_the_second_order_structure(model in model()) {
        let Model { sys, n } = model;
        let ss = sys.physical().unwrap();
        let (m, c, k) = (sys.m(), sys.c(), sys.k());
        prop_assert!(ss.a.view((0, 0), (n, n)).iter().all(|x| *x == 0.0));
        prop_assert_eq!(ss.a.view((0, n), (n, n)).into_owned(), DMatrix::<f64>::identity(n, n));
        // M A21 = -K and M A22 = -C: symmetric blocks once multiplied by M
        let ma21 = &m * ss.a.view((n, 0), (n, n));
        let ma22 = &m * ss.a.view((n, n), (n, n));
        prop_assert!((&ma21 + &k).amax() <= 1e-10 * size(&k));
        prop_assert!((&ma22 + &c).amax() <= 1e-10 * size(&c));
        prop_assert!((&ma21 - ma21.transpose()).amax() <= 1e-10 * size(&k));
        // B = [0; M^-1 [-Kw, -Cw, Fu]]
        prop_assert!(ss.b.rows(0, n).iter().all(|x| *x == 0.0));
        let mut coupling = DMatrix::zeros(n, ss.n_inputs());
        let (n_w, n_u) = (sys.kw().ncols(), sys.fu().ncols());
        coupling.columns_mut(0, n_w).copy_from(&-sys.kw());
        coupling.columns_mut(n_w, n_w).copy_from(&-sys.cw());
        coupling.columns_mut(2 * n_w, n_u).copy_from(&sys.fu());
        prop_assert!((&m * ss.b.rows(n, n) - &coupling).amax() <= 1e-10 * size(&coupling));
        // displacement outputs read q directly; velocities read q'
        prop_assert_eq!(ss.c.view((0, 0), (n, n)).into_owned(), DMatrix::<f64>::identity(n, n));
        prop_assert_eq!(ss.c.view((n, n), (n, n)).into_owned(), DMatrix::<f64>::identity(n, n));
        prop_assert!(ss.d.iter().all(|x| *x == 0.0));
    }

    #[test]
    fn proper_realization_matches_its_formulas(model in model()) {
        let Model { sys, n } = model;
        let (p, q) = (sys.physical().unwrap(), sys.proper().unwrap());
        prop_assert_eq!(&p.a, &q.a);
        let (m, c, kw, cw) = (sys.m(), sys.c(), sys.kw(), sys.cw());
        let n_w = kw.ncols();
        // M G = Cw with G = -Bw top; M Bw bottom = C G - Kw
        let g = -q.b.view((0, 0), (n, n_w)).into_owned();
        prop_assert!((&m * &g - &cw).amax() <= 1e-10 * size(&cw));
        let bw2 = q.b.view((n, 0), (n, n_w)).into_owned();
        let rhs = &c * &g - &kw;
        prop_assert!((&m * bw2 - &rhs).amax() <= 1e-9 * size(&rhs));
        // velocity outputs q' = v - G w
        let dv = q.d.view((n, 0), (n, n_w)).into_owned();
        prop_assert!((dv + &g).amax() <= 1e-12 * size(&g));
    }

    #[test]
    fn both_realizations_have_the_same_transfer(model in model(), omega in 0.01..30.0_f64, sigma in -1.0..1.0_f64) {
        let Model { sys, .. } = model;
        let (p, q) = (sys.physical().unwrap(), sys.proper().unwrap());
        let n_w = sys.kw().ncols();
        let s = Complex::new(sigma, omega);
        let (hp, hq) = (transfer(&p, s), transfer(&q, s));
        let scale = hq.iter().chain(hp.iter()).map(|z| z.norm()).fold(1.0, f64::max);
        for j in 0..n_w {
            let expected = hp.column(j) + hp.column(n_w + j) * s;
            prop_assert!((hq.column(j) - expected).iter().map(|z| z.norm()).fold(0.0, f64::max) <= 1e-8 * scale);
        }
        for j in 0..sys.fu().ncols() {
            prop_assert!((hq.column(n_w + j) - hp.column(2 * n_w + j)).iter().map(|z| z.norm()).fold(0.0, f64::max) <= 1e-8 * scale);
        }
    }

    #[test]
    fn undamped_modes_reconstruct_the_eigenproblem(model in model()) {
        let Model { sys, n } = model;
        let (m, k) = (sys.m(), sys.k());
        let modes = lumped_model::modal::undamped_of(&sys).unwrap();
        let w = modes.angular_frequencies();
        prop_assert!(w.iter().all(|w| w.is_finite() && *w > 0.0), "{w}");
        prop_assert!(w.as_slice().windows(2).all(|p| p[0] <= p[1]));
        let phi = modes.shapes();
        let w2 = DMatrix::from_diagonal(&w.map(|w| w * w));
        let residual = &k * phi - &m * phi * &w2;
        prop_assert!(residual.amax() <= 1e-9 * size(&k) * size(phi), "K phi - M phi W^2 = {:e}", residual.amax());
        let orth = phi.transpose() * &m * phi - DMatrix::<f64>::identity(n, n);
        prop_assert!(orth.amax() <= 1e-9, "phi' M phi - I = {:e}", orth.amax());
        for j in 0..n {
            prop_assert!((modes.energy_shares().column(j).sum() - 1.0).abs() <= 1e-9);
        }
        // the Hz accessor is the rad/s one over 2 pi
        assert_relative_eq!(modes.frequencies_hz() * std::f64::consts::TAU, w.clone(), max_relative = 1e-14);
    }

    #[test]
    fn damped_modes_without_damping_are_the_undamped_ones(model in model()) {
        let Model { sys, .. } = model;
        let undamped = SecondOrderSystem::new(sys.m(), sys.c() * 0.0, sys.k()).unwrap();
        let modes = lumped_model::modal::undamped_of(&undamped).unwrap();
        let damped = modal::damped(&undamped.physical().unwrap().a).unwrap();
        prop_assert_eq!(damped.len(), modes.len());
        for (d, w) in damped.iter().zip(modes.angular_frequencies().iter()) {
            prop_assert!((d.natural_frequency() - w).abs() <= 1e-7 * w.max(1.0), "{} vs {w}", d.natural_frequency());
            prop_assert!(d.damping_ratio().abs() <= 1e-7);
        }
    }
}
