//! Interconnection: series, parallel and feedback against hand-built block
//! matrices and transfer matrices, the name-matched `series_names` and
//! `feedback_names`, `connect` against `state_feedback_on` on
//! the seat plant and against python-control's `interconnect`
//! (fixtures/make_connect_fixtures.py), and the errors of bad wiring.

use lumped_model::{
    Discretization, Error, FeedbackSign, SecondOrderModel, StateSpace, connect, feedback,
    feedback_names, parallel, series, series_names,
};
use nalgebra::{Complex, DMatrix};
use proptest::prelude::*;

mod common;
use common::{crew_seat_model, fixture, matrix, proptest_config, transfer};

fn system(n: usize, m: usize, p: usize, seed: f64) -> StateSpace {
    // deterministic, distinct entries
    let entry = |k: usize| ((k as f64 + 1.0) * seed).sin();
    let a = DMatrix::from_fn(n, n, |i, j| {
        entry(i * 7 + j) - if i == j { 2.0 } else { 0.0 }
    });
    let b = DMatrix::from_fn(n, m, |i, j| entry(100 + i * 5 + j));
    let c = DMatrix::from_fn(p, n, |i, j| entry(200 + i * 3 + j));
    let d = DMatrix::from_fn(p, m, |i, j| 0.3 * entry(300 + i * 11 + j));
    StateSpace::new(a, b, c, d).expect("finite")
}

fn static_gain(d: DMatrix<f64>) -> StateSpace {
    let (p, m) = d.shape();
    StateSpace::new(
        DMatrix::zeros(0, 0),
        DMatrix::zeros(0, m),
        DMatrix::zeros(p, 0),
        d,
    )
    .expect("finite")
}

fn blocks(rows: &[&[&DMatrix<f64>]]) -> DMatrix<f64> {
    let height: usize = rows.iter().map(|r| r[0].nrows()).sum();
    let width: usize = rows[0].iter().map(|b| b.ncols()).sum();
    let mut out = DMatrix::zeros(height, width);
    let mut i = 0;
    for row in rows {
        let mut j = 0;
        for block in *row {
            out.view_mut((i, j), block.shape()).copy_from(block);
            j += block.ncols();
        }
        i += row[0].nrows();
    }
    out
}

fn close(x: &DMatrix<f64>, y: &DMatrix<f64>, tol: f64) -> bool {
    x.shape() == y.shape() && (x - y).amax() <= tol * (1.0 + y.amax())
}

#[test]
fn series_is_the_block_product() {
    let (g1, g2) = (system(3, 2, 2, 0.7), system(2, 2, 1, 1.3));
    let s = series(&g1, &g2).expect("compatible");
    let z = |r, c| DMatrix::zeros(r, c);
    assert!(close(
        &s.a,
        &blocks(&[&[&g1.a, &z(3, 2)], &[&(&g2.b * &g1.c), &g2.a]]),
        1e-15
    ));
    assert!(close(
        &s.b,
        &blocks(&[&[&g1.b], &[&(&g2.b * &g1.d)]]),
        1e-15
    ));
    assert!(close(&s.c, &blocks(&[&[&(&g2.d * &g1.c), &g2.c]]), 1e-15));
    assert!(close(&s.d, &(&g2.d * &g1.d), 1e-15));
    assert_eq!(s.state_names(), ["0.x0", "0.x1", "0.x2", "1.x0", "1.x1"]);
    assert!(matches!(
        series(&g2, &g1),
        Err(Error::InvalidArgument { name: "second", .. })
    ));
}

#[test]
fn parallel_is_the_block_sum() {
    let (g1, g2) = (system(2, 2, 3, 0.4), system(3, 2, 3, 0.9));
    let g2 = g2.with_state_names(["a", "b", "c"]).expect("three states");
    let s = parallel(&g1, &g2).expect("compatible");
    let z = |r, c| DMatrix::zeros(r, c);
    assert!(close(
        &s.a,
        &blocks(&[&[&g1.a, &z(2, 3)], &[&z(3, 2), &g2.a]]),
        1e-15
    ));
    assert!(close(&s.b, &blocks(&[&[&g1.b], &[&g2.b]]), 1e-15));
    assert!(close(&s.c, &blocks(&[&[&g1.c, &g2.c]]), 1e-15));
    assert!(close(&s.d, &(&g1.d + &g2.d), 1e-15));
    // no clash: every state keeps its name
    assert_eq!(s.state_names(), ["x0", "x1", "a", "b", "c"]);
    assert!(matches!(
        parallel(&g1, &system(2, 1, 3, 0.2)),
        Err(lumped_model::Error::InvalidArgument { name: "b", reason }) if reason.contains("2 inputs of a")
    ));
}

#[test]
fn feedback_matches_the_closed_loop_transfer_matrix() {
    let plant = system(3, 2, 2, 0.8);
    let controller = system(2, 2, 2, 1.7);
    for (sign, s) in [
        (FeedbackSign::Negative, -1.0),
        (FeedbackSign::Positive, 1.0),
    ] {
        let closed = feedback(&plant, &controller, sign).expect("well posed");
        assert_eq!(closed.n_states(), 5);
        for w in [0.0, 0.3, 2.0, 10.0] {
            let z = Complex::new(0.1, w);
            let g = transfer(&plant, z);
            let h = transfer(&controller, z);
            // y = G (r + s H y)  =>  y = (I - s G H)^-1 G r
            let loop_ = DMatrix::<Complex<f64>>::identity(2, 2) - &g * &h * Complex::new(s, 0.0);
            let want = loop_.lu().solve(&g).expect("regular");
            let got = transfer(&closed, z);
            assert!(
                (got - &want).camax() < 1e-12 * (1.0 + want.camax()),
                "s = {z}"
            );
        }
    }
}

#[test]
fn ill_posed_loops_are_algebraic_loop_errors() {
    // y = u + ..., controller u = y: positive loop with I - D_H D_G = 0
    let plant = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
    )
    .expect("valid");
    let unit = static_gain(DMatrix::from_element(1, 1, 1.0));
    let err = feedback(&plant, &unit, FeedbackSign::Positive).unwrap_err();
    assert!(
        matches!(&err, Error::AlgebraicLoop { signals } if signals.len() == 2),
        "{err}"
    );
    // the negative loop through the same feedthroughs is well posed (MATLAB's rule)
    let closed = feedback(&plant, &unit, FeedbackSign::Negative).expect("I + 1 invertible");
    assert!((closed.d[(0, 0)] - 0.5).abs() < 1e-15);

    let a = static_gain(DMatrix::from_element(1, 1, 1.0))
        .with_names(Vec::<String>::new(), ["p"], ["q"])
        .expect("names");
    let b = static_gain(DMatrix::from_element(1, 1, 1.0))
        .with_names(Vec::<String>::new(), ["q"], ["p"])
        .expect("names");
    match connect(&[&a, &b], &[], &["p"]) {
        Err(Error::AlgebraicLoop { signals }) => {
            assert_eq!(signals, ["q (system 0)", "p (system 1)"]);
        }
        other => panic!("{other:?}"),
    }
}

/// The seed paper's seat plant (proper realization, ZOH at 0.5 ms) with its
/// states as outputs, named after them.
fn seat_with_state_outputs() -> StateSpace {
    let plant = crew_seat_model()
        .proper()
        .and_then(|p| p.discretize(0.0005, Discretization::Zoh))
        .expect("seat plant");
    let states = plant.state_names().to_vec();
    let n = plant.n_states();
    plant
        .with_outputs(DMatrix::identity(n, n), DMatrix::zeros(n, 2))
        .and_then(|p| p.with_output_names(&states))
        .expect("state outputs")
}

#[test]
fn connect_of_a_static_gain_equals_state_feedback_on_the_seat() {
    let full = seat_with_state_outputs();
    let states = full.state_names().to_vec();
    let n = full.n_states();
    let k = DMatrix::from_row_slice(1, n, &[1.2e4, -3.0e3, 150.0, -20.0]);
    let controller = static_gain(-&k)
        .with_names(Vec::<String>::new(), &states, ["u"])
        .and_then(|c| {
            let ts = full.ts.expect("discrete");
            StateSpace::new_discrete(c.a.clone(), c.b.clone(), c.c.clone(), c.d.clone(), ts)
                .and_then(|d| d.with_names(Vec::<String>::new(), c.input_names(), c.output_names()))
        })
        .expect("controller");
    let outputs: Vec<&str> = states.iter().map(String::as_str).collect();
    let closed = connect(&[&full, &controller], &["w", "u"], &outputs).expect("wired");
    let reference = full.state_feedback_on(&["u"], &k).expect("feedback");
    for (got, want) in [
        (&closed.a, &reference.a),
        (&closed.b, &reference.b),
        (&closed.c, &reference.c),
        (&closed.d, &reference.d),
    ] {
        assert!(close(got, want, 1e-15), "{got} vs {want}");
    }
    assert_eq!(closed.state_names(), reference.state_names());
    assert_eq!(closed.input_names(), ["w", "u"]);
    assert_eq!(closed.ts, reference.ts);
    // a continuous controller cannot close a discrete plant
    let continuous = static_gain(-&k)
        .with_names(Vec::<String>::new(), &states, ["u"])
        .expect("names");
    assert!(matches!(
        connect(&[&full, &continuous], &["w"], &["u1"]),
        Err(Error::InvalidArgument {
            name: "systems",
            ..
        })
    ));
}

fn fixture_system(v: &serde_json::Value) -> StateSpace {
    let names = |key: &str| -> Vec<String> {
        v[key]
            .as_array()
            .expect("names")
            .iter()
            .map(|s| s.as_str().expect("name").to_owned())
            .collect()
    };
    let (a, b, c, d) = (
        matrix(&v["a"]),
        matrix(&v["b"]),
        matrix(&v["c"]),
        matrix(&v["d"]),
    );
    let (n, m) = (names("states").len(), names("inputs").len());
    // an empty matrix is stored as [[]]: rebuild it with the right shape
    let fit = |x: DMatrix<f64>, r: usize, c: usize| {
        if x.is_empty() {
            DMatrix::zeros(r, c)
        } else {
            x
        }
    };
    let p = names("outputs").len();
    StateSpace::new(fit(a, n, n), fit(b, n, m), fit(c, p, n), d)
        .and_then(|s| s.with_names(names("states"), names("inputs"), names("outputs")))
        .expect("fixture system")
}

#[test]
fn connect_matches_python_control_interconnect() {
    let data = fixture("ss_interconnect.json");
    let cases = data["cases"].as_array().expect("cases");
    let str_list = |v: &serde_json::Value| -> Vec<String> {
        v.as_array()
            .expect("list")
            .iter()
            .map(|s| s.as_str().expect("str").to_owned())
            .collect()
    };
    for case in cases {
        let systems: Vec<StateSpace> = case["systems"]
            .as_array()
            .expect("systems")
            .iter()
            .map(fixture_system)
            .collect();
        let refs: Vec<&StateSpace> = systems.iter().collect();
        let inputs = str_list(&case["inputs"]);
        let outputs = str_list(&case["outputs"]);
        let inputs: Vec<&str> = inputs.iter().map(String::as_str).collect();
        let outputs: Vec<&str> = outputs.iter().map(String::as_str).collect();
        let closed = connect(&refs, &inputs, &outputs).expect("well posed");
        let states: Vec<String> = systems
            .iter()
            .flat_map(|s| s.state_names().to_vec())
            .collect();
        assert_eq!(closed.state_names(), states);
        if case.get("a").is_some() {
            for (got, key) in [
                (&closed.a, "a"),
                (&closed.b, "b"),
                (&closed.c, "c"),
                (&closed.d, "d"),
            ] {
                assert!(close(got, &matrix(&case[key]), 1e-14), "{key}: {got}");
            }
        } else {
            // the well-posed algebraic loop: python-control's feedback from r to y
            let omega = case["omega"].as_array().expect("omega");
            let want = case["r_to_y"].as_array().expect("r_to_y");
            for (w, h) in omega.iter().zip(want) {
                let s = Complex::new(0.0, w.as_f64().expect("w"));
                let got = transfer(&closed, s)[(0, 0)];
                let want = Complex::new(h[0].as_f64().expect("re"), h[1].as_f64().expect("im"));
                assert!((got - want).norm() < 1e-12, "omega {s}: {got} vs {want}");
            }
        }
    }
}

#[test]
fn bad_wiring_is_reported_by_name() {
    let plant = system(2, 1, 1, 0.5)
        .with_names(["q", "v"], ["u"], ["y"])
        .expect("names");
    let other = system(1, 1, 1, 0.6)
        .with_names(["z"], ["e"], ["y"])
        .expect("names");
    match connect(&[&plant, &other], &["u", "e"], &["y"]) {
        Err(Error::NameClash { name, .. }) => assert_eq!(name, "y"),
        other => panic!("{other:?}"),
    }
    // an external input that no system has
    match connect(&[&plant], &["u", "r"], &["y"]) {
        Err(Error::UnknownName {
            kind: "input",
            name,
            known,
        }) => {
            assert_eq!((name.as_str(), known), ("r", vec!["u".to_owned()]));
        }
        other => panic!("{other:?}"),
    }
    // an output that no system has
    assert!(matches!(
        connect(&[&plant], &["u"], &["travel"]),
        Err(Error::UnknownName { kind: "output", .. })
    ));
    // an input driven by nothing
    assert!(matches!(
        connect(&[&plant], &[], &["y"]),
        Err(Error::InvalidArgument { name: "inputs", .. })
    ));
    assert!(matches!(
        connect(&[&plant], &["u", "u"], &["y"]),
        Err(Error::InvalidArgument { name: "inputs", .. })
    ));
    assert!(matches!(
        connect(&[], &[], &[]),
        Err(Error::InvalidArgument {
            name: "systems",
            ..
        })
    ));
    // a single system passes through unchanged
    let same = connect(&[&plant], &["u"], &["y"]).expect("trivial");
    assert_eq!(same, plant);
}

#[test]
fn feedback_by_names_reads_states_in_any_order() {
    let full = seat_with_state_outputs();
    let states = full.state_names().to_vec();
    let n = full.n_states();
    let k = DMatrix::from_row_slice(1, n, &[1.2e4, -3.0e3, 150.0, -20.0]);
    // the controller reads the states in reverse order: its gain row is reversed too
    let reversed: Vec<String> = states.iter().rev().cloned().collect();
    let k_reversed = DMatrix::from_fn(1, n, |_, j| k[(0, n - 1 - j)]);
    let ts = full.ts.expect("discrete");
    let controller = StateSpace::new_discrete(
        DMatrix::zeros(0, 0),
        DMatrix::zeros(0, n),
        DMatrix::zeros(1, 0),
        k_reversed,
        ts,
    )
    .and_then(|c| c.with_names(Vec::<String>::new(), &reversed, ["u"]))
    .expect("controller");
    let closed = feedback_names(&full, &controller, FeedbackSign::Negative).expect("wired");
    let reference = full.state_feedback_on(&["u"], &k).expect("feedback");
    assert!(close(&closed.a, &reference.a, 1e-15));
    assert!(close(&closed.b, &reference.b, 1e-15));
    assert_eq!(closed.input_names(), ["w", "u"]);
    // a controller reading a signal the plant does not have
    let stray = controller
        .clone()
        .with_output_names(["force"])
        .expect("one output");
    assert!(matches!(
        feedback_names(&full, &stray, FeedbackSign::Negative),
        Err(Error::UnknownName { kind: "input", .. })
    ));
}

#[test]
fn series_by_names_picks_the_outputs_it_reads() {
    let g1 = system(2, 1, 3, 0.4)
        .with_output_names(["a", "b", "c"])
        .expect("names");
    let g2 = system(1, 2, 1, 1.1)
        .with_input_names(["c", "a"])
        .expect("names");
    let by_name = series_names(&g1, &g2).expect("wired");
    let by_position = series(&g1.select(&[0], &[2, 0]).expect("valid"), &g2).expect("wired");
    assert!(close(&by_name.a, &by_position.a, 1e-15));
    assert!(close(&by_name.b, &by_position.b, 1e-15));
    assert!(close(&by_name.c, &by_position.c, 1e-15));
    assert!(close(&by_name.d, &by_position.d, 1e-15));
    let g3 = system(1, 1, 1, 0.3).with_input_names(["z"]).expect("names");
    match series_names(&g1, &g3) {
        Err(Error::UnknownName {
            kind: "output",
            name,
            known,
        }) => {
            assert_eq!(name, "z");
            assert_eq!(known, ["a", "b", "c"]);
        }
        other => panic!("{other:?}"),
    }
}

/// A random system of the given sizes with entries in (-1, 1), `A` shifted
/// left so that `s = 0.1 + i w` is not a pole.
fn random_system(n: usize, m: usize, p: usize) -> impl Strategy<Value = StateSpace> {
    prop::collection::vec(-1.0..1.0_f64, n * n + n * m + p * n + p * m).prop_map(move |v| {
        let (a, rest) = v.split_at(n * n);
        let (b, rest) = rest.split_at(n * m);
        let (c, d) = rest.split_at(p * n);
        let a = DMatrix::from_column_slice(n, n, a) - DMatrix::identity(n, n) * (n as f64 + 1.0);
        StateSpace::new(
            a,
            DMatrix::from_column_slice(n, m, b),
            DMatrix::from_column_slice(p, n, c),
            DMatrix::from_column_slice(p, m, d) * 0.4,
        )
        .expect("finite")
    })
}

/// `transfer`, also for a static system (no states).
fn response(sys: &StateSpace, s: Complex<f64>) -> DMatrix<Complex<f64>> {
    if sys.n_states() == 0 {
        sys.d.map(|x| Complex::new(x, 0.0))
    } else {
        transfer(sys, s)
    }
}

fn loop_pair() -> impl Strategy<Value = (StateSpace, StateSpace)> {
    (0usize..=4, 0usize..=3, 1usize..=3, 1usize..=3)
        .prop_flat_map(|(n1, n2, m, p)| (random_system(n1, m, p), random_system(n2, p, m)))
}

proptest! {
    #![proptest_config(proptest_config(48, 0xc0_22ec7))]

    /// `connect` of a plant and a negated controller, wired by names, is the
    /// negative feedback loop `(I + G H)^-1 G` (feedthroughs of 0.4 keep
    /// `I + D_G D_H` regular).
    #[test]
    fn connect_by_names_is_the_feedback_loop((plant, controller) in loop_pair()) {
        let (m, p) = (plant.n_inputs(), plant.n_outputs());
        let u: Vec<String> = (0..m).map(|i| format!("u{i}")).collect();
        let y: Vec<String> = (0..p).map(|i| format!("y{i}")).collect();
        let plant = plant.with_input_names(&u).and_then(|s| s.with_output_names(&y)).expect("names");
        let negated = StateSpace::new(controller.a.clone(), controller.b.clone(), -&controller.c, -&controller.d)
            .and_then(|s| s.with_input_names(&y))
            .and_then(|s| s.with_output_names(&u))
            .expect("names");
        let ur: Vec<&str> = u.iter().map(String::as_str).collect();
        let yr: Vec<&str> = y.iter().map(String::as_str).collect();
        let closed = connect(&[&plant, &negated], &ur, &yr);
        let closed = closed.map_err(|e| TestCaseError::fail(format!("{e}")))?;
        let by_position = feedback(&plant, &controller, FeedbackSign::Negative).expect("well posed");
        for w in [0.0, 1.0, 7.0] {
            let s = Complex::new(0.1, w);
            let g = response(&plant, s);
            let h = response(&controller, s);
            let want = (DMatrix::<Complex<f64>>::identity(p, p) + &g * &h)
                .lu()
                .solve(&g)
                .expect("regular");
            for got in [response(&closed, s), response(&by_position, s)] {
                prop_assert!((got - &want).camax() < 1e-10 * (1.0 + want.camax()));
            }
        }
    }
}

#[test]
fn state_renaming_never_clashes_with_a_given_name() {
    // states `x`, `x` and `0.x`: prefixing the first two by position gives
    // `0.x`, which the third system already uses; the first system's prefix
    // is repeated instead of the connection failing on a name never given
    let one = |state: &str, k: usize| {
        system(1, 1, 1, 0.3 + k as f64)
            .with_names([state], [format!("u{k}")], [format!("y{k}")])
            .expect("one of each")
    };
    let (a, b, c) = (one("x", 0), one("x", 1), one("0.x", 2));
    let joined = connect(&[&a, &b, &c], &["u0", "u1", "u2"], &["y0", "y1", "y2"])
        .expect("the renaming is the connection's own business");
    assert_eq!(joined.state_names(), ["0.0.x", "1.x", "0.x"]);
    // the prefix is repeated as often as needed
    let d = one("0.0.x", 3);
    let joined = connect(
        &[&a, &b, &c, &d],
        &["u0", "u1", "u2", "u3"],
        &["y0", "y1", "y2", "y3"],
    )
    .expect("still distinct");
    assert_eq!(joined.state_names(), ["0.0.0.x", "1.x", "0.x", "0.0.x"]);
    // series and parallel go through the same renaming
    let both = parallel(&a, &a.clone().with_state_names(["x"]).expect("one")).expect("parallel");
    assert_eq!(both.state_names(), ["0.x", "1.x"]);
}

#[test]
fn sampling_times_that_differ_by_rounding_are_one() {
    let sampled = |ts: f64, k: usize| {
        let g = system(1, 1, 1, 0.5 + k as f64);
        StateSpace::new_discrete(g.a, g.b, g.c, g.d, ts)
            .and_then(|g| g.with_names([format!("x{k}")], [format!("u{k}")], [format!("y{k}")]))
            .expect("discrete")
    };
    let summed: f64 = 0.1 + 0.2; // 0.30000000000000004
    assert_ne!(summed.to_bits(), 0.3f64.to_bits());
    let (g, h) = (sampled(summed, 0), sampled(0.3, 1));
    let h_named = h.clone().with_input_names(["y0"]).expect("one input");
    let fed_back = h
        .clone()
        .with_names(["x1"], ["y0"], ["u0"])
        .expect("one of each");
    let results = [
        series(&g, &h).expect("series"),
        parallel(&g, &h).expect("parallel"),
        feedback(&g, &h, FeedbackSign::Negative).expect("feedback"),
        series_names(&g, &h_named).expect("series by names"),
        feedback_names(&g, &fed_back, FeedbackSign::Negative).expect("feedback by names"),
        connect(&[&g, &h], &["u0", "u1"], &["y0", "y1"]).expect("connect"),
    ];
    // the result carries the sampling time of the first system
    for r in &results {
        assert_eq!(r.ts, Some(summed));
    }
    assert_eq!(series(&h, &g).expect("series").ts, Some(0.3));
    // really different sampling times are still refused, as is continuous
    // against discrete
    let far = sampled(0.3 * (1.0 + 1e-7), 1);
    let continuous = system(1, 1, 1, 1.5);
    for (other, shown) in [(&far, "Some(0.30000003"), (&continuous, "None")] {
        match series(&g, other) {
            Err(Error::InvalidArgument {
                name: "systems",
                reason,
            }) => {
                assert!(
                    reason.contains(&format!("system 1 has sampling time {shown}")),
                    "{reason}"
                );
                assert!(reason.contains("(to 1e-9 relative)"), "{reason}");
            }
            other => panic!("expected the sampling times refused, got {other:?}"),
        }
    }
}
