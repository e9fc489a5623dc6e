//! Exact parameter derivatives of generated models: by hand on the crew
//! seat and the tracked vehicle's array members, against central
//! differences of the generated matrices (built from perturbed parameter
//! structs) for every parameter of the seed models and of models with
//! divisors and more coordinates than the fixed-size limit, the const fns
//! against the trait method, modal sensitivities against central
//! differences of the modes, and the errors.
#![deny(warnings, missing_docs)]
#![allow(clippy::float_cmp)] // exact derivatives of polynomials: compared exactly

use lumped::models::{CrewSeat, TrackedVehicleCrew, VehicleCrew};
use lumped::nalgebra::{DMatrix, SMatrix};
use lumped::{Error, ModelDerivative, SecondOrderModel, sensitivity};

lumped::model! {
    /// A rigid beam with a divisor in a port and outputs that depend on the parameters.
    pub struct Lever {
        params { m: 2.0, j: 3.0, k: [5.0e3, 7.0e3], c: 40.0, a: 1.5, b: 0.5, mp: 0.25 }
        dofs { y: mass(m), theta: inertia(j) }
        inputs { w: displacement, u: force }
        elements {
            front: spring_damper(k[0], c) between y + theta*a/b, w;
            rear: spring(k[1]) on y - b*theta;
            mass(mp) at y + a*theta;
            force(u) on y + theta/b;
        }
        outputs { front_force: force(front), rear_travel: deflection(rear), tip: vel(y + a*theta) }
    }
}

lumped::model! {
    /// A chain past the fixed-size limit: its trait impl sets sparse entries into `DMatrix`.
    pub struct LongChain {
        params {
            m: 1.0,
            k: [1000.0, 1010.0, 1020.0, 1030.0, 1040.0, 1050.0, 1060.0, 1070.0, 1080.0, 1090.0,
                1100.0, 1110.0, 1120.0, 1130.0, 1140.0, 1150.0, 1160.0, 1170.0, 1180.0, 1190.0,
                1200.0, 1210.0, 1220.0, 1230.0, 1240.0, 1250.0, 1260.0, 1270.0, 1280.0, 1290.0,
                1300.0, 1310.0, 1320.0],
            c: 2.0, a: 0.5, b: 2.0,
        }
        dofs { x[33]: mass(m) }
        inputs { w: displacement }
        elements {
            ground: spring_damper(k[0], c) between x[0], a*w/b;
            for i in 0..32 { link[i]: spring(k[i + 1]) between x[i], x[i + 1]; }
            mass(a) at x[32] - x[31]/b;
        }
        outputs {
            ground_force: force(ground),
            for i in 0..32 { link_force[i]: force(link[i]), }
        }
    }
}

lumped::model! {
    /// A model with nothing to differentiate by.
    pub struct Constant {
        params {}
        dofs { x: mass(2.0) }
        elements { spring(8.0) on x; }
    }
}

/// Write access to a model's parameter by its name in `PARAMETERS`.
trait Slots: SecondOrderModel + Copy {
    fn slot(&mut self, name: &str) -> Option<&mut f64>;
}

macro_rules! slots {
    ($model:ty { $($scalar:ident),* } [ $($array:ident),* ]) => {
        impl Slots for $model {
            #[allow(unused_variables)] // models without array parameters
            fn slot(&mut self, name: &str) -> Option<&mut f64> {
                $(if name == stringify!($scalar) { return Some(&mut self.$scalar); })*
                let (base, index) = name.strip_suffix(']')?.split_once('[')?;
                let index: usize = index.parse().ok()?;
                $(if base == stringify!($array) { return self.$array.get_mut(index); })*
                None
            }
        }
    };
}

slots!(CrewSeat { ms, mus, ks, kus, cs, cus } []);
slots!(VehicleCrew {
    m1, m2, m3, m4, c1, c2, c3, c4, k1, k2, k3, k4, m5, k5, c5, m6, iy, xp,
    mwr, mwf, kr, kf, cr, cf, kwr, kwf, cwr, cwf, l1, l2
} []);
slots!(TrackedVehicleCrew {
    m1, m2, m3, m4, c1, c2, c3, c4, k1, k2, k3, k4, m5, k5, c5, m6, iy, xp
} [mw, ks, cs, kw, cw, xw]);
slots!(Lever { m, j, c, a, b, mp }[k]);
slots!(LongChain { m, c, a, b }[k]);

/// The model with parameter `name` moved by `by`.
fn moved<T: Slots>(model: &T, name: &str, by: f64) -> T {
    let mut p = *model;
    let slot = p.slot(name);
    assert!(slot.is_some(), "no field for `{name}`");
    if let Some(v) = slot {
        *v += by;
    }
    p
}

/// The value of parameter `name`.
fn value<T: Slots>(model: &T, name: &str) -> f64 {
    let mut p = *model;
    p.slot(name).map_or(f64::NAN, |v| *v)
}

/// The twelve matrices of a model, or of a derivative, in one order.
fn matrices_of<T: SecondOrderModel>(model: &T) -> [DMatrix<f64>; 12] {
    let o = model.outputs();
    [
        model.m(),
        model.c(),
        model.k(),
        model.kw(),
        model.cw(),
        model.fu(),
        o.q,
        o.v,
        o.a,
        o.w,
        o.wd,
        o.u,
    ]
}

fn matrices_of_derivative(d: &ModelDerivative) -> [DMatrix<f64>; 12] {
    let o = d.outputs();
    [
        d.m(),
        d.c(),
        d.k(),
        d.kw(),
        d.cw(),
        d.fu(),
        &o.q,
        &o.v,
        &o.a,
        &o.w,
        &o.wd,
        &o.u,
    ]
    .map(Clone::clone)
}

fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0f64, |a, v| a.max(v.abs()))
}

/// Every parameter: each matrix's derivative against the central difference
/// of the generated matrices, with step `step * max(|p|, 1)`, to `tol`
/// relative (of the largest entry of the derivative). Returns the number of
/// parameters checked.
fn check_against_central_differences<T: Slots>(
    model: &T,
    step: f64,
    tol: f64,
) -> Result<usize, Error> {
    let names: Vec<String> = model
        .parameter_names()
        .into_iter()
        .map(str::to_owned)
        .collect();
    for name in &names {
        let exact = model.derivative(name)?;
        assert_eq!(exact.parameter(), name);
        let x = value(model, name);
        let h = step * x.abs().max(1.0);
        let (up, down) = (
            matrices_of(&moved(model, name, h)),
            matrices_of(&moved(model, name, -h)),
        );
        for (b, d) in matrices_of_derivative(&exact).iter().enumerate() {
            let central = (&up[b] - &down[b]) / (2.0 * h);
            let err = max_abs(&(&central - d));
            assert!(
                err <= tol * max_abs(d),
                "d/d{name} of block {b}: exact {d} central {central}"
            );
        }
    }
    Ok(names.len())
}

#[test]
fn crew_seat_derivatives_by_hand() -> Result<(), Error> {
    let seat = CrewSeat::DEFAULT;
    assert_eq!(
        CrewSeat::PARAMETERS,
        ["ms", "mus", "ks", "kus", "cs", "cus"]
    );
    assert_eq!(seat.parameter_names(), CrewSeat::PARAMETERS.to_vec());
    let zero = DMatrix::<f64>::zeros(2, 2);
    let zero_w = DMatrix::<f64>::zeros(2, 1);
    // K = [ks, -ks; -ks, ks + kus], Kw = [0; -kus]
    let ks = seat.derivative("ks")?;
    assert_eq!(
        ks.k(),
        &DMatrix::from_row_slice(2, 2, &[1.0, -1.0, -1.0, 1.0])
    );
    assert_eq!(
        (ks.m(), ks.c(), ks.kw(), ks.cw()),
        (&zero, &zero, &zero_w, &zero_w)
    );
    let kus = seat.derivative("kus")?;
    assert_eq!(
        kus.k(),
        &DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 1.0])
    );
    assert_eq!(kus.kw(), &DMatrix::from_row_slice(2, 1, &[0.0, -1.0]));
    let cus = seat.derivative("cus")?;
    assert_eq!(
        cus.c(),
        &DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 1.0])
    );
    assert_eq!(cus.cw(), &DMatrix::from_row_slice(2, 1, &[0.0, -1.0]));
    assert_eq!(cus.k(), &zero);
    let ms = seat.derivative("ms")?;
    assert_eq!(
        ms.m(),
        &DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.0])
    );
    // the force input and the outputs (travel, occupant acceleration) hold no parameter
    for p in CrewSeat::PARAMETERS {
        let d = seat.derivative(p)?;
        assert_eq!(d.fu(), &zero_w);
        assert!(
            d.outputs()
                .q
                .iter()
                .chain(d.outputs().a.iter())
                .all(|v| *v == 0.0)
        );
    }
    Ok(())
}

/// `const` items: the index by name and the derivative, evaluated at compile time.
const KS: usize = match CrewSeat::parameter_index("ks") {
    Some(i) => i,
    None => usize::MAX,
};
const DK: SMatrix<f64, 2, 2> = CrewSeat::DEFAULT.stiffness_derivative(KS);
const DKW: SMatrix<f64, 2, 1> =
    CrewSeat::DEFAULT.displacement_stiffness_derivative(CrewSeat::parameter_index("kus").unwrap());

#[test]
fn const_fns_in_const_items() {
    assert_eq!(KS, 2);
    assert_eq!(DK, SMatrix::<f64, 2, 2>::new(1.0, -1.0, -1.0, 1.0));
    assert_eq!(DKW, SMatrix::<f64, 2, 1>::new(0.0, -1.0));
    assert_eq!(CrewSeat::parameter_index("k"), None);
    assert_eq!(CrewSeat::parameter_index("kss"), None);
    assert_eq!(CrewSeat::parameter_index(""), None);
    assert_eq!(
        TrackedVehicleCrew::parameter_index("xw[3]"),
        Some(18 + 5 * 7 + 3)
    );
}

/// A fixed-size matrix as a `DMatrix`.
fn dynamic<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice())
}

/// The const fns of a fixed-size model give what the trait method gives.
fn const_fns_equal_the_trait_method<T, F>(model: &T, fixed: F) -> Result<(), Error>
where
    T: SecondOrderModel,
    F: Fn(usize) -> [DMatrix<f64>; 12],
{
    for (i, name) in model.parameter_names().iter().enumerate() {
        let d = model.derivative(name)?;
        assert_eq!(fixed(i), matrices_of_derivative(&d), "d/d{name}");
    }
    Ok(())
}

macro_rules! fixed_derivatives {
    ($model:expr) => {{
        let model = $model;
        move |i: usize| {
            [
                dynamic(&model.mass_derivative(i)),
                dynamic(&model.damping_derivative(i)),
                dynamic(&model.stiffness_derivative(i)),
                dynamic(&model.displacement_stiffness_derivative(i)),
                dynamic(&model.displacement_damping_derivative(i)),
                dynamic(&model.force_input_derivative(i)),
                dynamic(&model.output_q_derivative(i)),
                dynamic(&model.output_v_derivative(i)),
                dynamic(&model.output_a_derivative(i)),
                dynamic(&model.output_w_derivative(i)),
                dynamic(&model.output_wd_derivative(i)),
                dynamic(&model.output_u_derivative(i)),
            ]
        }
    }};
}

#[test]
fn const_fns_match_the_trait() -> Result<(), Error> {
    let vehicle = VehicleCrew::DEFAULT;
    const_fns_equal_the_trait_method(&vehicle, fixed_derivatives!(vehicle))?;
    let tracked = TrackedVehicleCrew::DEFAULT;
    const_fns_equal_the_trait_method(&tracked, fixed_derivatives!(tracked))?;
    let lever = Lever::DEFAULT;
    const_fns_equal_the_trait_method(&lever, fixed_derivatives!(lever))?;
    Ok(())
}

/// Models without divisors are polynomials of degree two at most in each
/// parameter: their central difference is exact up to rounding.
const POLYNOMIAL: (f64, f64) = (1e-3, 1e-9);
/// With divisors (`theta*a/b`) the difference has a truncation error `O(h^2)`.
const RATIONAL: (f64, f64) = (1e-5, 1e-6);

#[test]
fn every_parameter_matches_central_differences() -> Result<(), Error> {
    let (step, tol) = POLYNOMIAL;
    assert_eq!(
        check_against_central_differences(&CrewSeat::DEFAULT, step, tol)?,
        6
    );
    assert_eq!(
        check_against_central_differences(&VehicleCrew::DEFAULT, step, tol)?,
        30
    );
    assert_eq!(
        check_against_central_differences(&TrackedVehicleCrew::DEFAULT, step, tol)?,
        18 + 6 * 7
    );
    // away from the defaults: a lever arm off zero, the seat moved
    let mut vehicle = VehicleCrew::DEFAULT;
    vehicle.xp = 0.75;
    vehicle.l2 = 1.25;
    check_against_central_differences(&vehicle, step, tol)?;
    // a divisor, a point mass on a lever, parameter-dependent outputs
    let (step, tol) = RATIONAL;
    assert_eq!(
        check_against_central_differences(&Lever::DEFAULT, step, tol)?,
        8
    );
    // past the fixed-size limit: the `DMatrix` path
    assert_eq!(LongChain::N, 33);
    assert_eq!(
        check_against_central_differences(&LongChain::DEFAULT, step, tol)?,
        37
    );
    Ok(())
}

#[test]
fn array_members_by_hand() -> Result<(), Error> {
    let tracked = TrackedVehicleCrew::DEFAULT;
    let names = tracked.parameter_names();
    assert_eq!(names.len(), 18 + 6 * 7);
    assert_eq!(&names[18..21], ["mw[0]", "mw[1]", "mw[2]"]);
    assert_eq!(names.last(), Some(&"xw[6]"));
    let at = |name: &str| {
        TrackedVehicleCrew::COORDINATES
            .iter()
            .position(|c| *c == name)
    };
    let (Some(y), Some(theta), Some(yw3), Some(yw2)) =
        (at("y"), at("theta"), at("yw[3]"), at("yw[2]"))
    else {
        panic!("coordinates {:?}", TrackedVehicleCrew::COORDINATES);
    };
    // dM/dmw[2]: one entry, on its wheel
    let d = tracked.derivative("mw[2]")?;
    assert_eq!(d.m()[(yw2, yw2)], 1.0);
    assert_eq!(d.m().iter().filter(|v| **v != 0.0).count(), 1);
    // station 3 at y + xw[3]*theta against yw[3], xw[3] = 0:
    // K(y, theta) = ... + ks[3] xw[3], K(theta, theta) = ... + ks[3] xw[3]^2, K(theta, yw[3]) = ... - ks[3] xw[3]
    let d = tracked.derivative("xw[3]")?;
    let ks3 = tracked.ks[3];
    assert_eq!(d.k()[(y, theta)], ks3);
    assert_eq!(d.k()[(theta, y)], ks3);
    assert_eq!(d.k()[(theta, theta)], 0.0);
    assert_eq!(d.k()[(theta, yw3)], -ks3);
    assert_eq!(d.c()[(theta, yw3)], -tracked.cs[3]);
    // its deflection output y + xw[3]*theta - yw[3]: d/dxw[3] = theta
    let row = TrackedVehicleCrew::OUTPUTS
        .iter()
        .position(|o| *o == "station_travel[3]");
    assert_eq!(row.map(|r| d.outputs().q[(r, theta)]), Some(1.0));
    assert_eq!(d.outputs().q.iter().filter(|v| **v != 0.0).count(), 1);
    Ok(())
}

/// Groups of modes whose neighbouring frequencies are less than 1e-3 apart
/// (relative), as index ranges in ascending order.
fn clusters(omega: &[f64]) -> Vec<std::ops::Range<usize>> {
    let mut out: Vec<std::ops::Range<usize>> = Vec::new();
    for j in 0..omega.len() {
        match out.last_mut() {
            Some(last) if (omega[j] - omega[j - 1]) / omega[j] < 1e-3 => last.end = j + 1,
            _ => out.push(j..j + 1),
        }
    }
    out
}

/// Modal sensitivities from the exact derivatives against central
/// differences of `modal::undamped_of`, for every parameter, to 1e-6 relative:
/// each mode 1e-3 or more apart from all others by its frequency and its
/// mass-normalized shape; a cluster of closer modes (the vehicle's two road
/// wheels are 5e-7 apart, the tracked vehicle's seven nearly repeated) by
/// the sum of its eigenvalues `ω²`, the only quantity of a cluster that a
/// step wider than its gap differentiates (its members exchange character
/// within the step). Above the floor of the eigensolver's rounding divided
/// by the step, where a mode hardly depends on `p`: `1e-12 λmax / h` for
/// eigenvalues (backward stable: an absolute error of a few `eps λmax`),
/// over `2ω` for frequencies, times `max |φ| / gap` (the gap in `λ` to the
/// nearest mode) for shapes. Returns the number of (parameter, mode or
/// cluster) pairs compared.
fn modal_sensitivities_match_central_differences<T: Slots>(model: &T) -> Result<usize, Error> {
    let base = lumped::modal::undamped_of(model)?;
    let omega: Vec<f64> = base.angular_frequencies().iter().copied().collect();
    let phi = base.shapes().clone();
    let groups = clusters(&omega);
    let lambda_max = omega.iter().fold(0.0f64, |m, w| m.max(w * w));
    let mut checked = 0;
    for name in model.parameter_names() {
        let s = sensitivity::modes_of(model, name)?;
        let x = value(model, name);
        let h = 1e-4 * x.abs().max(1.0);
        let (up, down) = (
            lumped::modal::undamped_of(&moved(model, name, h))?,
            lumped::modal::undamped_of(&moved(model, name, -h))?,
        );
        let d_omega = s.angular_frequencies();
        for group in &groups {
            let sum_sq = |m: &lumped::modal::UndampedModes| -> f64 {
                group
                    .clone()
                    .map(|j| m.angular_frequencies()[j].powi(2))
                    .sum()
            };
            let central = (sum_sq(&up) - sum_sq(&down)) / (2.0 * h);
            let exact: f64 = group.clone().map(|j| 2.0 * omega[j] * d_omega[j]).sum();
            let floor = 1e-12 * lambda_max / h;
            assert!(
                (exact - central).abs() <= 1e-6 * exact.abs() + floor,
                "d(sum ω²) of modes {group:?} / d{name}: exact {exact}, central {central}"
            );
            checked += 1;
            if group.len() > 1 {
                continue;
            }
            let j = group.start;
            assert!(s.is_simple(j));
            let central = (up.angular_frequencies()[j] - down.angular_frequencies()[j]) / (2.0 * h);
            let exact = d_omega[j];
            let floor = 1e-12 * lambda_max / (2.0 * omega[j] * h);
            assert!(
                (exact - central).abs() <= 1e-6 * exact.abs() + floor,
                "dω{j}/d{name}: exact {exact}, central {central}"
            );
            // shapes up to sign: aligned with the unperturbed shape
            let align = |m: &DMatrix<f64>| {
                let col = m.column(j).into_owned();
                if col.dot(&phi.column(j)) < 0.0 {
                    -col
                } else {
                    col
                }
            };
            let central = (align(up.shapes()) - align(down.shapes())) / (2.0 * h);
            let exact = s.shape(j)?;
            let gap = (0..omega.len())
                .filter(|k| *k != j)
                .map(|k| (omega[k].powi(2) - omega[j].powi(2)).abs())
                .fold(f64::INFINITY, f64::min);
            let floor = 1e-12 * lambda_max / h * phi.column(j).amax() / gap;
            assert!(
                (&exact - &central).amax() <= 1e-6 * exact.amax() + floor,
                "dφ{j}/d{name}: exact {exact} central {central}"
            );
        }
    }
    Ok(checked)
}

#[test]
fn modal_sensitivities_of_the_seed_models() -> Result<(), Error> {
    let k5 = sensitivity::modes_of(&VehicleCrew::DEFAULT, "k5")?;
    assert_eq!(k5.parameter(), "k5");
    assert!(k5.angular_frequencies().iter().any(|v| *v > 0.0));
    // nine modes, the two road wheels one cluster: eight per parameter
    assert_eq!(
        modal_sensitivities_match_central_differences(&VehicleCrew::DEFAULT)?,
        30 * 8
    );
    assert_eq!(
        modal_sensitivities_match_central_differences(&CrewSeat::DEFAULT)?,
        6 * 2
    );
    // fourteen modes, the seven road wheels one cluster
    let tracked = modal_sensitivities_match_central_differences(&TrackedVehicleCrew::DEFAULT)?;
    assert_eq!(tracked, (18 + 6 * 7) * 8);
    Ok(())
}

#[test]
fn unknown_names_list_the_known_ones() {
    for name in ["kz", "mw", "mw[7]", "ks[0] ", ""] {
        match TrackedVehicleCrew::DEFAULT.derivative(name) {
            Err(Error::UnknownName {
                kind,
                name: asked,
                known,
            }) => {
                assert_eq!((kind, asked.as_str()), ("parameter", name));
                assert_eq!(known, TrackedVehicleCrew::PARAMETERS.to_vec());
            }
            other => panic!("`{name}`: {other:?}"),
        }
    }
    assert!(Constant::PARAMETERS.is_empty());
    assert_eq!(Constant::parameter_index("x"), None);
    assert!(matches!(
        Constant::DEFAULT.derivative("k"),
        Err(Error::UnknownName { known, .. }) if known.is_empty()
    ));
    assert!(matches!(
        sensitivity::modes_of(&CrewSeat::DEFAULT, "k"),
        Err(Error::UnknownName { .. })
    ));
}

#[test]
fn a_derivative_that_is_not_finite_is_an_error() {
    // theta*a/b with b = 0: the derivatives are infinite, never an `Ok` holding them
    let mut lever = Lever::DEFAULT;
    lever.b = 0.0;
    assert!(matches!(
        lever.derivative("a"),
        Err(Error::NonFinite { .. })
    ));
    lever.b = 0.5;
    lever.a = f64::NAN;
    assert!(matches!(
        lever.derivative("k[0]"),
        Err(Error::NonFinite { .. })
    ));
    assert!(Lever::DEFAULT.derivative("k[0]").is_ok());
}

/// The spectral objectives the way `spectral_gradient` first computed
/// them, as an oracle: per node, `Z`, `b` and the output row built as
/// nalgebra matrices, `Z` factored by nalgebra's LU, `x = Z^-1 b`, the
/// adjoint `psi = Z^-1 r'` and `dH = dr x + psi' (db - dZ x) + dd` from the
/// dense derivative matrices. Returns `(J, dJ/dp)` per output.
fn per_node_oracle<T: SecondOrderModel>(
    model: &T,
    outputs: &[&str],
    nodes: &[sensitivity::SpectralNode],
    parameters: &[&str],
) -> Vec<(f64, Vec<f64>, f64)> {
    use lumped::nalgebra::{Complex, DVector};
    type Row = (DVector<Complex<f64>>, Complex<f64>);
    let z_of = |k: &DMatrix<f64>, m: &DMatrix<f64>, c: &DMatrix<f64>, w: f64| {
        DMatrix::from_fn(k.nrows(), k.ncols(), |i, j| {
            Complex::new(k[(i, j)] - w * w * m[(i, j)], w * c[(i, j)])
        })
    };
    let b_of = |kw: &DMatrix<f64>,
                cw: &DMatrix<f64>,
                fu: &DMatrix<f64>,
                w: f64,
                c: &DVector<Complex<f64>>| {
        let n_w = kw.ncols();
        DVector::from_fn(kw.nrows(), |i, _| {
            let motion: Complex<f64> = (0..n_w)
                .map(|j| -Complex::new(kw[(i, j)], w * cw[(i, j)]) * c[j])
                .sum();
            let force: Complex<f64> = (0..fu.ncols()).map(|j| c[n_w + j] * fu[(i, j)]).sum();
            motion + force
        })
    };
    // the output row Cq + j w Cv - w^2 Ca and the direct term [Dw + j w Dwd, Du] c
    let row_of = |o: &lumped::OutputMap, row: usize, w: f64, c: &DVector<Complex<f64>>| -> Row {
        let r = DVector::from_fn(o.q.ncols(), |j, _| {
            Complex::new(o.q[(row, j)] - w * w * o.a[(row, j)], w * o.v[(row, j)])
        });
        let n_w = o.w.ncols();
        let d: Complex<f64> = (0..n_w)
            .map(|j| Complex::new(o.w[(row, j)], w * o.wd[(row, j)]) * c[j])
            .sum::<Complex<f64>>()
            + (0..o.u.ncols())
                .map(|j| c[n_w + j] * o.u[(row, j)])
                .sum::<Complex<f64>>();
        (r, d)
    };
    let names = model.output_names();
    let derivatives: Vec<ModelDerivative> = parameters
        .iter()
        .map(|p| model.derivative(p).expect("a parameter"))
        .collect();
    let (m, c, k, kw, cw, fu, out) = (
        model.m(),
        model.c(),
        model.k(),
        model.kw(),
        model.cw(),
        model.fu(),
        model.outputs(),
    );
    outputs
        .iter()
        .map(|name| {
            let row = names.iter().position(|n| n == name).expect("an output");
            let (mut j, mut g, mut scale) = (0.0, vec![0.0; parameters.len()], 0.0);
            for node in nodes {
                let w = node.omega;
                let lu = z_of(&k, &m, &c, w).lu();
                let x = lu
                    .solve(&b_of(&kw, &cw, &fu, w, &node.inputs))
                    .expect("regular");
                let (r, d) = row_of(&out, row, w, &node.inputs);
                let psi = lu.solve(&r).expect("regular");
                let h = r.dot(&x) + d;
                j += node.weight * h.norm_sqr();
                for (gp, dp) in g.iter_mut().zip(&derivatives) {
                    let (dr, dd) = row_of(dp.outputs(), row, w, &node.inputs);
                    let db = b_of(dp.kw(), dp.cw(), dp.fu(), w, &node.inputs);
                    let dz = z_of(dp.k(), dp.m(), dp.c(), w);
                    let dh = dr.dot(&x) + psi.dot(&(db - dz * &x)) + dd;
                    *gp += node.weight * 2.0 * (h.conj() * dh).re;
                    scale += node.weight * 2.0 * h.norm() * dh.norm();
                }
            }
            (j, g, scale)
        })
        .collect()
}

/// A deterministic generator of numbers in `[0, 1)` (xorshift64*).
struct Draws(u64);

impl Draws {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The multi-output path (one factorization per node, flat buffers, its own
/// LU) equals the per-node oracle to 1e-12 relative, for every output and
/// parameter of `model` at once, over nodes from 0.05 to 300 rad/s with
/// random input combinations (for at most about four outputs spread over
/// the model's list, to keep the dense oracle cheap unoptimised). Returns
/// the number of values compared.
fn spectral_paths_agree<T: SecondOrderModel>(model: &T, draws: &mut Draws) -> Result<usize, Error> {
    use lumped::nalgebra::{Complex, DVector};
    let n_inputs = model.displacement_input_names().len() + model.force_input_names().len();
    let nodes: Vec<sensitivity::SpectralNode> = (0..12)
        .map(|i| sensitivity::SpectralNode {
            omega: 0.05 * 6000f64.powf((f64::from(i) + draws.next()) / 12.0),
            weight: 0.1 + draws.next(),
            inputs: DVector::from_fn(n_inputs, |_, _| {
                Complex::from_polar(0.5 + draws.next(), 6.3 * draws.next())
            }),
        })
        .collect();
    let all = model.output_names();
    let outputs: Vec<&str> = all.iter().copied().step_by(all.len().div_ceil(4)).collect();
    let parameters = model.parameter_names();
    let spectral: Vec<sensitivity::SpectralOutput<'_>> = outputs
        .iter()
        .map(|name| sensitivity::SpectralOutput {
            name,
            weights: None,
        })
        .collect();
    let fast = sensitivity::spectral_gradients(model, &spectral, &nodes, &parameters)?;
    let oracle = per_node_oracle(model, &outputs, &nodes, &parameters);
    let mut compared = 0;
    for ((name, f), (j, g, scale)) in outputs.iter().zip(&fast).zip(&oracle) {
        assert!(
            (f.value() - j).abs() <= 1e-12 * j,
            "{name}: J {} against {j}",
            f.value()
        );
        for ((p, a), b) in parameters.iter().zip(f.gradient()).zip(g) {
            // relative to the sum of the terms' sizes: a gradient that cancels is compared absolutely
            assert!(
                (a - b).abs() <= 1e-12 * scale.max(b.abs()),
                "{name}, d/d{p}: {a:e} against {b:e} (scale {scale:e})"
            );
        }
        // one output alone, through spectral_gradient, gives the same numbers
        let single = sensitivity::spectral_gradient(model, name, &nodes, &parameters)?;
        assert!((single.value() - f.value()).abs() <= 1e-14 * f.value());
        compared += 1 + parameters.len();
    }
    Ok(compared)
}

/// `model` with every parameter scaled by a random factor in `[0.8, 1.25]`.
fn scattered<T: Slots>(model: &T, draws: &mut Draws) -> T {
    let mut p = *model;
    for name in model.parameter_names() {
        let factor = 0.8 * (1.25f64 / 0.8).powf(draws.next());
        if let Some(v) = p.slot(name) {
            *v *= factor;
        }
    }
    p
}

#[test]
fn spectral_gradients_equal_the_per_node_solve() -> Result<(), Error> {
    let mut draws = Draws(0x5eed_0011);
    let physical = VehicleCrew::DEFAULT.with_suspension_values_swapped();
    // the seed models (VehicleCrew's two road wheels nearly share a frequency)
    assert!(spectral_paths_agree(&CrewSeat::DEFAULT, &mut draws)? >= 2 * 7);
    spectral_paths_agree(&VehicleCrew::DEFAULT, &mut draws)?;
    spectral_paths_agree(&physical, &mut draws)?;
    spectral_paths_agree(&TrackedVehicleCrew::DEFAULT, &mut draws)?;
    spectral_paths_agree(&Lever::DEFAULT, &mut draws)?;
    spectral_paths_agree(&LongChain::DEFAULT, &mut draws)?;
    // declared models with random parameters
    for _ in 0..3 {
        spectral_paths_agree(&scattered(&CrewSeat::DEFAULT, &mut draws), &mut draws)?;
        spectral_paths_agree(&scattered(&physical, &mut draws), &mut draws)?;
        spectral_paths_agree(&scattered(&Lever::DEFAULT, &mut draws), &mut draws)?;
    }
    spectral_paths_agree(
        &scattered(&TrackedVehicleCrew::DEFAULT, &mut draws),
        &mut draws,
    )?;
    spectral_paths_agree(&scattered(&LongChain::DEFAULT, &mut draws), &mut draws)?;
    Ok(())
}

/// `model` with its masses scaled by `mass`, its stiffnesses by `stiffness`
/// and its dampers by their geometric mean (the damping ratios stay).
fn rescaled(model: &Lever, mass: f64, stiffness: f64) -> Lever {
    let mut p = *model;
    for v in [&mut p.m, &mut p.j, &mut p.mp] {
        *v *= mass;
    }
    for v in &mut p.k {
        *v *= stiffness;
    }
    p.c *= (mass * stiffness).sqrt();
    p
}

/// Randomly scattered levers from grams on 5 mN/m to tonnes on 5 GN/m
/// (modes near 1.6 rad/s to 5e4 rad/s, nodes two decades either side, from
/// 0.016 to 5e6 rad/s): every gradient of every output matches central
/// differences of the objective to 1e-6 of `max(|dJ/dp|, J/p)`.
#[test]
fn spectral_gradients_match_central_differences_from_grams_to_tonnes() -> Result<(), Error> {
    use lumped::nalgebra::{Complex, DVector};
    let mut draws = Draws(0x5eed_0015);
    for (mass, stiffness) in [
        (1e-3, 1e-6),
        (1.0, 1.0),
        (1e3, 1e6),
        (1e3, 1e9),
        (1e-3, 1e3),
    ] {
        let model = rescaled(&scattered(&Lever::DEFAULT, &mut draws), mass, stiffness);
        let centre = (stiffness / mass).sqrt() * 50.0;
        let nodes: Vec<sensitivity::SpectralNode> = (0..16)
            .map(|i| sensitivity::SpectralNode {
                omega: centre * 1e-2 * 1e4f64.powf((f64::from(i) + draws.next()) / 16.0),
                weight: 0.1 + draws.next(),
                inputs: DVector::from_fn(2, |_, _| {
                    Complex::from_polar(0.5 + draws.next(), 6.3 * draws.next())
                }),
            })
            .collect();
        let parameters = model.parameter_names();
        for output in model.output_names() {
            let exact = sensitivity::spectral_gradient(&model, output, &nodes, &parameters)?;
            assert!(exact.value() > 0.0 && exact.value().is_finite());
            for (name, g) in parameters.iter().zip(exact.gradient()) {
                let p = value(&model, name);
                let h = 1e-6 * p.abs();
                let j = |m: &Lever| sensitivity::spectral_gradient(m, output, &nodes, &[]);
                let difference = (j(&moved(&model, name, h))?.value()
                    - j(&moved(&model, name, -h))?.value())
                    / (2.0 * h);
                let scale = g.abs().max(exact.value() / p.abs());
                assert!(
                    (g - difference).abs() <= 1e-6 * scale,
                    "mass x{mass:e}, stiffness x{stiffness:e}, {output}, d/d{name}: exact {g:e}, difference {difference:e}"
                );
            }
        }
    }
    Ok(())
}
