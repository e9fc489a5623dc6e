//! Sensitivities of modes against central finite differences, on a model
//! whose exact derivatives are written by hand (generated models get theirs
//! from the compiler and are tested in the facade's tests).

mod common;

use lumped_model::{Error, ModelDerivative, OutputMap, SecondOrderModel, sensitivity};
use nalgebra::DMatrix;
use proptest::prelude::*;

/// A chain of masses `m[i]` joined by springs `k[i]` (spring 0 to ground),
/// with its parameters and their exact derivatives.
#[derive(Clone)]
struct Chain {
    m: Vec<f64>,
    k: Vec<f64>,
}

impl Chain {
    fn n(&self) -> usize {
        self.m.len()
    }

    /// `K` for springs `k`: spring `i` joins `i - 1` (ground for 0) and `i`.
    fn stiffness(k: &[f64]) -> DMatrix<f64> {
        let n = k.len();
        let mut out = DMatrix::zeros(n, n);
        for (i, ki) in k.iter().enumerate() {
            out[(i, i)] += ki;
            if i > 0 {
                out[(i - 1, i - 1)] += ki;
                out[(i - 1, i)] -= ki;
                out[(i, i - 1)] -= ki;
            }
        }
        out
    }

    fn names() -> Vec<String> {
        (0..8)
            .flat_map(|i| [format!("m[{i}]"), format!("k[{i}]")])
            .collect()
    }

    fn with(&self, name: &str, value: f64) -> Self {
        let mut out = self.clone();
        let (kind, index) = name.split_once('[').expect("member");
        let i: usize = index.trim_end_matches(']').parse().expect("index");
        match kind {
            "m" => out.m[i] = value,
            _ => out.k[i] = value,
        }
        out
    }

    fn value(&self, name: &str) -> f64 {
        let (kind, index) = name.split_once('[').expect("member");
        let i: usize = index.trim_end_matches(']').parse().expect("index");
        if kind == "m" { self.m[i] } else { self.k[i] }
    }
}

impl SecondOrderModel for Chain {
    fn m(&self) -> DMatrix<f64> {
        DMatrix::from_diagonal(&nalgebra::DVector::from_vec(self.m.clone()))
    }
    fn c(&self) -> DMatrix<f64> {
        DMatrix::zeros(self.n(), self.n())
    }
    fn k(&self) -> DMatrix<f64> {
        Self::stiffness(&self.k)
    }
    fn kw(&self) -> DMatrix<f64> {
        DMatrix::zeros(self.n(), 0)
    }
    fn cw(&self) -> DMatrix<f64> {
        DMatrix::zeros(self.n(), 0)
    }
    fn fu(&self) -> DMatrix<f64> {
        DMatrix::zeros(self.n(), 0)
    }
    fn coordinate_names(&self) -> Vec<&str> {
        ["x0", "x1", "x2", "x3", "x4", "x5", "x6", "x7"][..self.n()].to_vec()
    }
    fn displacement_input_names(&self) -> Vec<&str> {
        Vec::new()
    }
    fn force_input_names(&self) -> Vec<&str> {
        Vec::new()
    }
    fn output_names(&self) -> Vec<&str> {
        Vec::new()
    }
    fn outputs(&self) -> OutputMap {
        OutputMap::zeros(0, self.n(), 0, 0)
    }
    fn parameter_names(&self) -> Vec<&str> {
        // the leaked names live as long as the test process
        let n = self.n();
        Self::names()
            .into_iter()
            .filter(|p| p[2..p.len() - 1].parse::<usize>().is_ok_and(|i| i < n))
            .map(|p| &*Box::leak(p.into_boxed_str()))
            .collect()
    }
    fn derivative(&self, name: &str) -> lumped_model::Result<ModelDerivative> {
        let known = self.parameter_names();
        if !known.contains(&name) {
            return Err(lumped_model::__private::unknown_parameter(name, &known));
        }
        let n = self.n();
        let (kind, index) = name.split_once('[').expect("member");
        let i: usize = index.trim_end_matches(']').parse().expect("index");
        let mut dm = DMatrix::zeros(n, n);
        let mut dk = DMatrix::zeros(n, n);
        if kind == "m" {
            dm[(i, i)] = 1.0;
        } else {
            let mut unit = vec![0.0; n];
            unit[i] = 1.0;
            dk = Self::stiffness(&unit);
        }
        ModelDerivative::new(
            name,
            dm,
            DMatrix::zeros(n, n),
            dk,
            DMatrix::zeros(n, 0),
            DMatrix::zeros(n, 0),
            DMatrix::zeros(n, 0),
            OutputMap::zeros(0, n, 0, 0),
        )
    }
}

/// Central differences of the frequencies and shapes with a relative step.
fn central_difference(model: &Chain, name: &str) -> (DMatrix<f64>, DMatrix<f64>) {
    let p = model.value(name);
    let h = 1e-5 * p;
    let up = lumped_model::modal::undamped_of(&model.with(name, p + h)).expect("modes");
    let down = lumped_model::modal::undamped_of(&model.with(name, p - h)).expect("modes");
    let omega = (up.angular_frequencies() - down.angular_frequencies()) / (2.0 * h);
    let shapes = (up.shapes() - down.shapes()) / (2.0 * h);
    (
        DMatrix::from_column_slice(omega.len(), 1, omega.as_slice()),
        shapes,
    )
}

fn assert_matches_finite_differences(model: &Chain) {
    let modes = lumped_model::modal::undamped_of(model).expect("modes");
    for name in model.parameter_names() {
        let exact = sensitivity::modes_of(model, name).expect("sensitivity");
        let (omega, shapes) = central_difference(model, name);
        for j in 0..model.n() {
            let (e, f) = (exact.angular_frequencies()[j], omega[j]);
            // relative to the mode's own rate scale, omega / p
            let scale = modes.angular_frequencies()[j] / model.value(name);
            assert!(
                (e - f).abs() <= 1e-6 * scale.max(e.abs()),
                "{name}: domega[{j}] exact {e:e}, difference {f:e}"
            );
            let shape = exact.shape(j).expect("simple mode");
            let gap = (&shape - shapes.column(j)).amax();
            let shape_scale = modes.shapes().column(j).amax() / model.value(name);
            assert!(
                gap <= 1e-6 * shape_scale.max(shape.amax()),
                "{name}: dphi[{j}] off by {gap:e}"
            );
        }
    }
}

#[test]
fn three_masses_match_central_differences() {
    let chain = Chain {
        m: vec![2.0, 1.0, 3.0],
        k: vec![1000.0, 400.0, 2500.0],
    };
    assert_matches_finite_differences(&chain);
}

#[test]
fn single_mass_is_analytic() -> lumped_model::Result<()> {
    // omega = sqrt(k/m): domega/dk = 1/(2 m omega), domega/dm = -omega/(2 m)
    let chain = Chain {
        m: vec![4.0],
        k: vec![100.0],
    };
    let w = 5.0;
    let dk = sensitivity::modes_of(&chain, "k[0]")?;
    assert!((dk.angular_frequencies()[0] - 1.0 / (2.0 * 4.0 * w)).abs() < 1e-15);
    let dm = sensitivity::modes_of(&chain, "m[0]")?;
    assert!((dm.angular_frequencies()[0] + w / (2.0 * 4.0)).abs() < 1e-15);
    // phi = 1/sqrt(m): dphi/dm = -1/(2 m^1.5); dphi/dk = 0
    assert!((dm.shape(0)?[0] + 0.5 * 4f64.powf(-1.5)).abs() < 1e-15);
    assert!(dk.shape(0)?[0].abs() < 1e-15);
    Ok(())
}

#[test]
fn repeated_frequencies_get_group_derivatives_and_no_shape() -> lumped_model::Result<()> {
    // two identical masses on their own springs (the second grounded through
    // a stiff link to nothing else): equal frequencies
    let m = DMatrix::from_diagonal_element(2, 2, 1.0);
    let k = DMatrix::from_diagonal_element(2, 2, 4.0);
    let mut dk = DMatrix::zeros(2, 2);
    dk[(0, 0)] = 1.0; // stiffen the first spring only
    let d = ModelDerivative::new(
        "k0",
        DMatrix::zeros(2, 2),
        DMatrix::zeros(2, 2),
        dk,
        DMatrix::zeros(2, 0),
        DMatrix::zeros(2, 0),
        DMatrix::zeros(2, 0),
        OutputMap::zeros(0, 2, 0, 0),
    )?;
    let s = sensitivity::modes(&m, &k, &d)?;
    // one frequency stays, the other moves by 1/(2 m omega) = 1/4
    let mut rates: Vec<f64> = s.angular_frequencies().iter().copied().collect();
    rates.sort_by(f64::total_cmp);
    assert!(rates[0].abs() < 1e-15 && (rates[1] - 0.25).abs() < 1e-15);
    assert!(!s.is_simple(0) && !s.is_simple(1));
    assert!(matches!(s.shape(0), Err(Error::Unsupported { .. })));
    Ok(())
}

#[test]
fn unknown_parameters_and_rigid_modes_are_errors() {
    let chain = Chain {
        m: vec![1.0, 1.0],
        k: vec![1.0, 1.0],
    };
    match sensitivity::modes_of(&chain, "c[0]") {
        Err(Error::UnknownName {
            kind: "parameter",
            known,
            ..
        }) => assert_eq!(known, ["m[0]", "k[0]", "m[1]", "k[1]"]),
        other => panic!("{other:?}"),
    }
    // free-free pair: a rigid mode
    let m = DMatrix::identity(2, 2);
    let k = DMatrix::from_row_slice(2, 2, &[1.0, -1.0, -1.0, 1.0]);
    let d = chain.derivative("k[1]").expect("derivative");
    assert!(matches!(
        sensitivity::modes(&m, &k, &d),
        Err(Error::Unsupported { .. })
    ));
}

proptest! {
    #![proptest_config(common::proptest_config(32, 0x5e45))]

    /// Random grounded chains of 2 to 6 masses over two decades of mass and
    /// stiffness: exact derivatives match central differences to 1e-6.
    #[test]
    fn random_chains_match_central_differences(
        n in 2usize..=6,
        masses in proptest::collection::vec(0.0f64..2.0, 6),
        springs in proptest::collection::vec(0.0f64..2.0, 6),
    ) {
        let chain = Chain {
            m: masses[..n].iter().map(|e| 10f64.powf(*e)).collect(),
            k: springs[..n].iter().map(|e| 1e3 * 10f64.powf(*e)).collect(),
        };
        let lambda = lumped_model::modal::undamped_of(&chain).expect("modes").angular_frequencies().map(|w| w * w);
        // well separated frequencies only: near-repeated shapes are ill-conditioned for differences
        let gap = lambda.as_slice().windows(2).map(|p| (p[1] - p[0]) / p[1]).fold(1.0, f64::min);
        prop_assume!(gap > 1e-2);
        assert_matches_finite_differences(&chain);
    }
}

/// Two masses over a moving base: `m1` on `k1, c1` to the base `w`, `m2` on
/// `k2, c2` to `m1`, a force `u` between them; outputs the acceleration of
/// `m2` (it needs `w'` through `c1`) and the force in the base mount
/// `k1 (x1 - w) + c1 (x1' - w')`, which depends on the parameters itself.
#[derive(Clone, Copy)]
struct Mount {
    p: [f64; 6], // m1, m2, k1, k2, c1, c2
}

const MOUNT_PARAMETERS: [&str; 6] = ["m1", "m2", "k1", "k2", "c1", "c2"];

impl Mount {
    /// The matrices as functions of the parameter vector, so that their
    /// derivatives are the same functions of a unit vector (all are linear
    /// in the parameters).
    fn matrices(p: &[f64; 6]) -> [DMatrix<f64>; 6] {
        let [m1, m2, k1, k2, c1, c2] = *p;
        let two = |a: f64, b: f64, c: f64, d: f64| DMatrix::from_row_slice(2, 2, &[a, b, c, d]);
        [
            two(m1, 0.0, 0.0, m2),
            two(c1 + c2, -c2, -c2, c2),
            two(k1 + k2, -k2, -k2, k2),
            DMatrix::from_column_slice(2, 1, &[-k1, 0.0]),
            DMatrix::from_column_slice(2, 1, &[-c1, 0.0]),
            DMatrix::from_column_slice(2, 1, &[1.0, -1.0]),
        ]
    }

    fn outputs_of(p: &[f64; 6], force_scale: f64) -> OutputMap {
        let [_, _, k1, _, c1, _] = *p;
        let mut out = OutputMap::zeros(2, 2, 1, 1);
        out.a[(0, 1)] = 1.0 * force_scale;
        out.q[(1, 0)] = k1;
        out.v[(1, 0)] = c1;
        out.w[(1, 0)] = -k1;
        out.wd[(1, 0)] = -c1;
        out
    }
}

impl SecondOrderModel for Mount {
    fn m(&self) -> DMatrix<f64> {
        Self::matrices(&self.p)[0].clone()
    }
    fn c(&self) -> DMatrix<f64> {
        Self::matrices(&self.p)[1].clone()
    }
    fn k(&self) -> DMatrix<f64> {
        Self::matrices(&self.p)[2].clone()
    }
    fn kw(&self) -> DMatrix<f64> {
        Self::matrices(&self.p)[3].clone()
    }
    fn cw(&self) -> DMatrix<f64> {
        Self::matrices(&self.p)[4].clone()
    }
    fn fu(&self) -> DMatrix<f64> {
        Self::matrices(&self.p)[5].clone()
    }
    fn coordinate_names(&self) -> Vec<&str> {
        vec!["x1", "x2"]
    }
    fn displacement_input_names(&self) -> Vec<&str> {
        vec!["w"]
    }
    fn force_input_names(&self) -> Vec<&str> {
        vec!["u"]
    }
    fn output_names(&self) -> Vec<&str> {
        vec!["acc2", "mount_force"]
    }
    fn outputs(&self) -> OutputMap {
        Self::outputs_of(&self.p, 1.0)
    }
    fn parameter_names(&self) -> Vec<&str> {
        MOUNT_PARAMETERS.to_vec()
    }
    fn derivative(&self, name: &str) -> lumped_model::Result<ModelDerivative> {
        let i = MOUNT_PARAMETERS
            .iter()
            .position(|p| *p == name)
            .ok_or_else(|| lumped_model::__private::unknown_parameter(name, &MOUNT_PARAMETERS))?;
        let mut unit = [0.0; 6];
        unit[i] = 1.0;
        let [m, c, k, kw, cw, _] = Self::matrices(&unit);
        // Fu does not depend on the parameters; the acceleration row neither
        ModelDerivative::new(
            name,
            m,
            c,
            k,
            kw,
            cw,
            DMatrix::zeros(2, 1),
            Self::outputs_of(&unit, 0.0),
        )
    }
}

fn mount_nodes() -> Vec<sensitivity::SpectralNode> {
    use nalgebra::{Complex, DVector};
    (1..40)
        .map(|i| {
            let omega = 0.7 * f64::from(i);
            // the base motion and a force a quarter period behind it, delayed
            let delay = Complex::from_polar(1.0, -omega * 0.05);
            sensitivity::SpectralNode {
                omega,
                weight: 0.7 / (1.0 + omega * omega),
                inputs: DVector::from_vec(vec![delay, Complex::new(0.0, -30.0)]),
            }
        })
        .collect()
}

#[test]
fn spectral_gradients_match_central_differences() -> lumped_model::Result<()> {
    let model = Mount {
        p: [20.0, 60.0, 8.0e4, 3.0e4, 900.0, 1400.0],
    };
    let nodes = mount_nodes();
    for output in ["acc2", "mount_force"] {
        let exact = sensitivity::spectral_gradient(&model, output, &nodes, &MOUNT_PARAMETERS)?;
        assert!(exact.value() > 0.0);
        for (i, name) in MOUNT_PARAMETERS.iter().enumerate() {
            let h = 1e-5 * model.p[i];
            let (mut up, mut down) = (model, model);
            up.p[i] += h;
            down.p[i] -= h;
            let j_up = sensitivity::spectral_gradient(&up, output, &nodes, &[])?.value();
            let j_down = sensitivity::spectral_gradient(&down, output, &nodes, &[])?.value();
            let difference = (j_up - j_down) / (2.0 * h);
            let g = exact.gradient()[i];
            // relative to the objective's own scale J / p
            let scale = exact.value() / model.p[i];
            assert!(
                (g - difference).abs() <= 1e-6 * scale.max(g.abs()),
                "{output}, d/d{name}: exact {g:e}, difference {difference:e}"
            );
        }
    }
    Ok(())
}

#[test]
fn spectral_nodes_are_checked() {
    use nalgebra::{Complex, DVector};
    let model = Mount {
        p: [20.0, 60.0, 8.0e4, 3.0e4, 900.0, 1400.0],
    };
    let node = |omega: f64, weight: f64, n: usize| sensitivity::SpectralNode {
        omega,
        weight,
        inputs: DVector::from_element(n, Complex::new(1.0, 0.0)),
    };
    let bad = [
        node(-1.0, 1.0, 2),
        node(f64::NAN, 1.0, 2),
        node(1.0, -1.0, 2),
        node(1.0, 1.0, 3),
    ];
    let named = ["omega", "omega", "weight"];
    for (k, b) in bad.into_iter().enumerate() {
        let err = sensitivity::spectral_gradient(&model, "acc2", &[b], &[]).unwrap_err();
        match named.get(k) {
            Some(&want) => assert!(
                matches!(&err, Error::InvalidArgument { name, .. } if *name == want),
                "{err}"
            ),
            None => assert!(
                matches!(
                    err,
                    Error::Shape {
                        what: "node inputs",
                        rows: 3,
                        ..
                    }
                ),
                "{err}"
            ),
        }
    }
    assert!(matches!(
        sensitivity::spectral_gradient(&model, "head", &[node(1.0, 1.0, 2)], &[]),
        Err(Error::UnknownName { kind: "output", .. })
    ));
    assert!(matches!(
        sensitivity::spectral_gradient(&model, "acc2", &[node(1.0, 1.0, 2)], &["k9"]),
        Err(Error::UnknownName {
            kind: "parameter",
            ..
        })
    ));
}

#[test]
fn several_outputs_share_the_nodes_with_their_own_weights() -> lumped_model::Result<()> {
    let model = Mount {
        p: [20.0, 60.0, 8.0e4, 3.0e4, 900.0, 1400.0],
    };
    let nodes = mount_nodes();
    let shaping: Vec<f64> = nodes.iter().map(|n| 1.0 / (1.0 + n.omega)).collect();
    let both = sensitivity::spectral_gradients(
        &model,
        &[
            sensitivity::SpectralOutput {
                name: "mount_force",
                weights: None,
            },
            sensitivity::SpectralOutput {
                name: "acc2",
                weights: Some(&shaping),
            },
        ],
        &nodes,
        &MOUNT_PARAMETERS,
    )?;
    // each equals its own single-output objective, the second on nodes whose weight carries the shaping
    let force = sensitivity::spectral_gradient(&model, "mount_force", &nodes, &MOUNT_PARAMETERS)?;
    let shaped: Vec<sensitivity::SpectralNode> = nodes
        .iter()
        .zip(&shaping)
        .map(|(n, s)| sensitivity::SpectralNode {
            weight: n.weight * s,
            ..n.clone()
        })
        .collect();
    let acc = sensitivity::spectral_gradient(&model, "acc2", &shaped, &MOUNT_PARAMETERS)?;
    for (multi, single) in both.iter().zip([&force, &acc]) {
        assert!((multi.value() - single.value()).abs() <= 1e-13 * single.value());
        for (a, b) in multi.gradient().iter().zip(single.gradient()) {
            assert!((a - b).abs() <= 1e-12 * b.abs().max(single.value() * 1e-6));
        }
        assert_eq!(multi.parameters(), single.parameters());
    }
    // no outputs, no nodes: nothing to sum
    assert!(sensitivity::spectral_gradients(&model, &[], &nodes, &[])?.is_empty());
    assert!(sensitivity::spectral_gradient(&model, "acc2", &[], &["k1"])?.value() == 0.0);
    Ok(())
}

#[test]
fn output_weights_are_checked() {
    let model = Mount {
        p: [20.0, 60.0, 8.0e4, 3.0e4, 900.0, 1400.0],
    };
    let nodes = mount_nodes();
    let n = nodes.len();
    let with = |weights: &[f64]| {
        sensitivity::spectral_gradients(
            &model,
            &[sensitivity::SpectralOutput {
                name: "acc2",
                weights: Some(weights),
            }],
            &nodes,
            &["k1"],
        )
    };
    assert!(matches!(with(&vec![1.0; n - 1]), Err(Error::Shape { .. })));
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let mut w = vec![1.0; n];
        w[3] = bad;
        assert!(
            matches!(with(&w), Err(Error::InvalidArgument { .. })),
            "{bad}"
        );
    }
    // finite weights whose product with the node weight overflows: an error, never an infinite Ok
    assert!(matches!(
        with(&vec![f64::MAX; n]),
        Err(Error::InvalidArgument { .. })
    ));
    assert!(matches!(
        sensitivity::spectral_gradients(
            &model,
            &[sensitivity::SpectralOutput {
                name: "head",
                weights: None
            }],
            &nodes,
            &[],
        ),
        Err(Error::UnknownName { kind: "output", .. })
    ));
}

#[test]
fn an_undamped_resonance_on_a_node_is_an_error() {
    // no damping: Z = K - w^2 M is singular at each natural frequency
    let model = Mount {
        p: [20.0, 60.0, 8.0e4, 3.0e4, 0.0, 0.0],
    };
    let modes = lumped_model::modal::undamped_of(&model).expect("modes");
    let omega = 2.0 * std::f64::consts::PI * modes.frequencies_hz()[0];
    let node = sensitivity::SpectralNode {
        omega,
        weight: 1.0,
        inputs: nalgebra::DVector::from_element(2, nalgebra::Complex::new(1.0, 0.0)),
    };
    let result = sensitivity::spectral_gradient(&model, "acc2", &[node], &["k1"]);
    assert!(
        matches!(result, Err(Error::InvalidArgument { name: "omega", .. })),
        "{result:?}"
    );
}

/// An undamped mode exactly on a node (the double nearest the modal
/// frequency) is an error at every scale of mass and stiffness, from grams
/// on 1e-3 N/m to tonnes on 1e9 N/m: never an `Ok` holding the rounding
/// residual of `K - w^2 M` inverted.
#[test]
fn an_undamped_mode_on_a_node_is_an_error_at_every_scale() {
    let mut wrong = Vec::new();
    for mass in [1e-4, 1e-2, 1.0, 1e2] {
        for stiffness in [1e-7, 1e-4, 1.0, 1e2] {
            for ratio in [1.0, 0.37, 3.3] {
                let model = Mount {
                    p: [
                        20.0 * mass,
                        60.0 * mass * ratio,
                        8.0e4 * stiffness,
                        3.0e4 * stiffness,
                        0.0,
                        0.0,
                    ],
                };
                let modes = lumped_model::modal::undamped_of(&model).expect("modes");
                for &omega in modes.angular_frequencies().iter() {
                    let node = sensitivity::SpectralNode {
                        omega,
                        weight: 1.0,
                        inputs: nalgebra::DVector::from_element(
                            2,
                            nalgebra::Complex::new(1.0, 0.0),
                        ),
                    };
                    let result = sensitivity::spectral_gradient(&model, "acc2", &[node], &["k1"]);
                    if !matches!(result, Err(Error::InvalidArgument { name: "omega", .. })) {
                        wrong.push(format!(
                            "{:?} at {omega}: {:?}",
                            model.p,
                            result.map(|j| j.value())
                        ));
                    }
                }
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "{} cases:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}

/// Very light damping (damping ratios 1e-10 to 1e-7) with nodes on the
/// modal frequencies, 1e-6 beside them and an octave away, from grams on
/// mN/m to tonnes on GN/m: the objective and its gradient against 50-digit
/// values (`fixtures/make_spectral_fixtures.py`). On a resonance `Z` has a
/// condition number of about `1 / (2 zeta)`, so the bound on `J` is
/// `50 eps / (2 zeta)` (errors found: up to 1.7e-10 against bounds of 5e-9
/// to 1.5e-5); the gradients, over the nodes beside the resonances, agree
/// to 3.4e-10 of the size of their terms (bound 1.1e-8).
#[test]
fn very_light_damping_matches_50_digit_values() -> lumped_model::Result<()> {
    use nalgebra::{Complex, DVector};
    let data = common::fixture("spectral_light_damping.json");
    let input = |i: usize| {
        let v = &data["inputs"][i];
        Complex::new(v[0].as_f64().expect("re"), v[1].as_f64().expect("im"))
    };
    let inputs = DVector::from_vec(vec![input(0), input(1)]);
    for case in data["cases"].as_array().expect("cases") {
        let label = case["label"].as_str().expect("label");
        let numbers = |v: &serde_json::Value| -> Vec<f64> {
            v.as_array()
                .expect("array")
                .iter()
                .map(|x| x.as_f64().expect("number"))
                .collect()
        };
        let p = numbers(&case["p"]);
        let model = Mount {
            p: p.clone().try_into().expect("six parameters"),
        };
        let nodes_of = |key: &str| -> Vec<sensitivity::SpectralNode> {
            case[key]
                .as_array()
                .expect("nodes")
                .iter()
                .map(|n| {
                    let n = numbers(n);
                    sensitivity::SpectralNode {
                        omega: n[0],
                        weight: n[1],
                        inputs: inputs.clone(),
                    }
                })
                .collect()
        };
        let (nodes, beside) = (nodes_of("nodes"), nodes_of("beside"));
        // the smallest damping ratio of the two modes, c / (2 sqrt(k m)) of each mass
        let zeta = (p[4] / (2.0 * (p[2] * p[0]).sqrt())).min(p[5] / (2.0 * (p[3] * p[1]).sqrt()));
        let bound = 50.0 * f64::EPSILON / (2.0 * zeta);
        for output in ["acc2", "mount_force"] {
            let reference = &case["outputs"][output];
            let value = reference["value"].as_f64().expect("value");
            let j = sensitivity::spectral_gradient(&model, output, &nodes, &[])?;
            let error = (j.value() - value).abs() / value;
            assert!(
                error <= bound,
                "{label}, {output}: J {:e} vs {value:e}, error {error:e} > {bound:e}",
                j.value()
            );
            // the gradient beside the resonances (on one it is that of the rounding residual of Re Z)
            let value = reference["value_beside"].as_f64().expect("value");
            let gradient = numbers(&reference["gradient_beside"]);
            let j = sensitivity::spectral_gradient(&model, output, &beside, &MOUNT_PARAMETERS)?;
            let error = (j.value() - value).abs() / value;
            assert!(
                error <= bound,
                "{label}, {output} beside: J {:e} vs {value:e}, error {error:e} > {bound:e}",
                j.value()
            );
            let size = numbers(&reference["gradient_terms_size"]);
            // 1e-6 beside a resonance the condition number is about 1 / 2e-6
            let beside_bound = 100.0 * f64::EPSILON / 2e-6;
            for (i, ((g, r), s)) in j.gradient().iter().zip(&gradient).zip(&size).enumerate() {
                // relative to the sizes of the nodes' terms: the pairs of nodes
                // beside a resonance contribute nearly opposite terms
                let error = (g - r).abs() / s;
                assert!(
                    error <= beside_bound,
                    "{label}, {output}, d/d{}: {g:e} vs {r:e}, error {error:e} > {beside_bound:e}",
                    MOUNT_PARAMETERS[i]
                );
            }
        }
    }
    Ok(())
}

/// Frequencies and inputs so large that `Z` or `H` overflow are errors that
/// say so; unknown names list the known ones; a parameter asked twice gets
/// its derivative twice.
#[test]
fn overflowing_nodes_and_odd_requests() -> lumped_model::Result<()> {
    use nalgebra::{Complex, DVector};
    let model = Mount {
        p: [20.0, 60.0, 8.0e4, 3.0e4, 900.0, 1400.0],
    };
    let node = |omega: f64, scale: f64| sensitivity::SpectralNode {
        omega,
        weight: 1.0,
        inputs: DVector::from_element(2, Complex::new(scale, 0.0)),
    };
    // w^2 m overflows; a finite Z whose response overflows (inputs of 1e300 at 1e6 rad/s)
    for bad in [node(1e200, 1.0), node(1e6, 1e300)] {
        match sensitivity::spectral_gradient(&model, "acc2", &[bad], &["k1"]) {
            Err(Error::InvalidArgument {
                name: "omega",
                reason,
            }) => {
                assert!(reason.contains("overflow"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
    }
    // at 1e100 rad/s (Z ~ 1e201) the acceleration of m2 is the limit of the
    // dampers' path, x2'' = (c1 c2 / m1 - 1) / m2 per unit input, to O(1 / w)
    let far = sensitivity::spectral_gradient(&model, "acc2", &[node(1e100, 1.0)], &["k1", "k1"])?;
    let limit = ((900.0 * 1400.0 / 20.0 - 1.0) / 60.0_f64).powi(2);
    assert!(
        (far.value() - limit).abs() <= 1e-12 * limit,
        "{} vs {limit}",
        far.value()
    );
    assert_eq!(far.gradient()[0].to_bits(), far.gradient()[1].to_bits());
    assert_eq!(far.parameters(), ["k1", "k1"]);
    match sensitivity::spectral_gradient(&model, "head", &[node(1.0, 1.0)], &[]) {
        Err(Error::UnknownName {
            kind: "output",
            known,
            ..
        }) => {
            assert_eq!(known, ["acc2", "mount_force"]);
        }
        other => panic!("{other:?}"),
    }
    match sensitivity::spectral_gradient(&model, "acc2", &[node(1.0, 1.0)], &["k9"]) {
        Err(Error::UnknownName {
            kind: "parameter",
            known,
            ..
        }) => {
            assert_eq!(known, MOUNT_PARAMETERS);
        }
        other => panic!("{other:?}"),
    }
    Ok(())
}
