//! `ride_rms` through the physical realization (an output that needs the
//! road rate `w'`): a body on a spring and a damper to the road, its
//! Wk-weighted acceleration, against the Lyapunov equation of shaping
//! filter × body (with `w' = z'`) × weighting.

use lumped_model::comfort::{Weighting, ride_psd, ride_rms};
use lumped_model::control::lyap;
use lumped_model::road::{Iso8608, RoadInput};
use lumped_model::{OutputMap, SecondOrderModel, SecondOrderSystem};
use nalgebra::DMatrix;

#[test]
fn an_output_that_needs_the_road_rate_matches_lyapunov() {
    let (m, c, k) = (400.0, 1500.0, 20_000.0);
    let mut acc = OutputMap::zeros(1, 1, 1, 0);
    acc.a[(0, 0)] = 1.0;
    let body = SecondOrderSystem::new(
        DMatrix::from_element(1, 1, m),
        DMatrix::from_element(1, 1, c),
        DMatrix::from_element(1, 1, k),
    )
    .unwrap()
    .with_displacement_inputs(
        ["road"],
        DMatrix::from_element(1, 1, -k),
        DMatrix::from_element(1, 1, -c),
    )
    .unwrap()
    .with_outputs(["acc"], acc)
    .unwrap();
    // the acceleration needs w': the error names it
    assert!(matches!(
        body.proper(),
        Err(lumped_model::Error::NotProper { outputs, .. }) if outputs == ["acc"]
    ));
    let (speed, cutoff) = (12.0, 0.02);
    let road = RoadInput::iso8608(Iso8608::D, speed)
        .with_cutoff(cutoff)
        .wheel_at("road", 0.0);
    let spectral = ride_rms(&body, &road, "acc", Some(Weighting::Wk)).unwrap();

    // z' = -a z + b ξ; body x' = A x + Bw z + Bwd z'; y = C x + Dw z + Dwd z'
    let shaping = Iso8608::D.shaping_filter(speed, cutoff).unwrap();
    let (a, b) = (-shaping.a[(0, 0)], shaping.b[(0, 0)]);
    let p = body.physical().unwrap(); // inputs [w; w']
    let wk = Weighting::Wk.state_space();
    let (nb, nk) = (p.n_states(), wk.n_states());
    let n = 1 + nb + nk;
    let mut big = DMatrix::zeros(n, n);
    let mut input = DMatrix::zeros(n, 1);
    big[(0, 0)] = -a;
    input[(0, 0)] = b;
    let bw = p.b.column(0) - p.b.column(1) * a;
    big.view_mut((1, 0), (nb, 1)).copy_from(&bw);
    big.view_mut((1, 1), (nb, nb)).copy_from(&p.a);
    input
        .view_mut((1, 0), (nb, 1))
        .copy_from(&(p.b.column(1) * b));
    // y = C x + (Dw - a Dwd) z + b Dwd ξ into the weighting
    let dz = p.d[(0, 0)] - a * p.d[(0, 1)];
    big.view_mut((1 + nb, 0), (nk, 1)).copy_from(&(&wk.b * dz));
    big.view_mut((1 + nb, 1), (nk, nb))
        .copy_from(&(&wk.b * &p.c));
    big.view_mut((1 + nb, 1 + nb), (nk, nk)).copy_from(&wk.a);
    input
        .view_mut((1 + nb, 0), (nk, 1))
        .copy_from(&(&wk.b * (b * p.d[(0, 1)])));
    let mut out = DMatrix::zeros(1, n);
    out.view_mut((0, 1 + nb), (1, nk)).copy_from(&wk.c);
    let cov = lyap(&big, &(&input * input.transpose())).unwrap();
    let lyapunov = (&out * cov * out.transpose())[(0, 0)].sqrt();
    assert!(
        (spectral / lyapunov - 1.0).abs() < 1e-6,
        "{spectral} vs {lyapunov}"
    );
}

// ---- ride analysis of state-space systems ---------------------------------

use lumped_model::road::Profile;
use lumped_model::{Discretization, Error, StateSpace, series};

/// A quarter car with an actuator force `u` between body and wheel:
/// states `[zs, zu, zs', zu']`, inputs `[w, u]`, outputs `[body_acc, travel]`.
fn quarter_car() -> StateSpace {
    let (ms, mu, ks, cs, kt) = (300.0, 40.0, 20_000.0, 1500.0, 180_000.0);
    #[rustfmt::skip]
    let a = DMatrix::from_row_slice(4, 4, &[
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        -ks / ms, ks / ms, -cs / ms, cs / ms,
        ks / mu, -(ks + kt) / mu, cs / mu, -cs / mu,
    ]);
    #[rustfmt::skip]
    let b = DMatrix::from_row_slice(4, 2, &[
        0.0, 0.0,
        0.0, 0.0,
        0.0, 1.0 / ms,
        kt / mu, -1.0 / mu,
    ]);
    let mut c = DMatrix::zeros(2, 4);
    c.row_mut(0).copy_from(&a.row(2));
    c[(1, 0)] = 1.0;
    c[(1, 1)] = -1.0;
    let mut d = DMatrix::zeros(2, 2);
    d.row_mut(0).copy_from(&b.row(2));
    StateSpace::new(a, b, c, d)
        .unwrap()
        .with_names(["zs", "zu", "vs", "vu"], ["w", "u"], ["body_acc", "travel"])
        .unwrap()
}

/// The loop with `u = -K x`: a skyhook damper of 2500 N s/m.
fn closed_loop() -> StateSpace {
    let k = DMatrix::from_row_slice(1, 4, &[0.0, 0.0, 2500.0, 0.0]);
    quarter_car().state_feedback_on(&["u"], &k).unwrap()
}

/// The shaping filter `z' = -a z + b ξ` in front of `sys`'s input `w`
/// (the first), only `output` kept: driven by unit white noise.
fn shaped(sys: &StateSpace, output: usize, speed: f64, cutoff: f64) -> StateSpace {
    let filter = Iso8608::D.shaping_filter(speed, cutoff).unwrap();
    let n = sys.n_states();
    let mut a = DMatrix::zeros(n + 1, n + 1);
    a[(0, 0)] = filter.a[(0, 0)];
    a.view_mut((1, 0), (n, 1)).copy_from(&sys.b.column(0));
    a.view_mut((1, 1), (n, n)).copy_from(&sys.a);
    let mut b = DMatrix::zeros(n + 1, 1);
    b[(0, 0)] = filter.b[(0, 0)];
    let mut c = DMatrix::zeros(1, n + 1);
    c[(0, 0)] = sys.d[(output, 0)];
    c.view_mut((0, 1), (1, n)).copy_from(&sys.c.row(output));
    StateSpace::new(a, b, c, DMatrix::zeros(1, 1)).unwrap()
}

#[test]
fn a_closed_loop_from_state_feedback_matches_lyapunov() {
    let closed = closed_loop();
    let (speed, cutoff) = (20.0, 0.02);
    let road = RoadInput::iso8608(Iso8608::D, speed)
        .with_cutoff(cutoff)
        .wheel_at("w", 0.0);
    for (output, row) in [("body_acc", 0), ("travel", 1)] {
        let spectral = ride_rms(&closed, &road, output, None).unwrap();
        let lyapunov = shaped(&closed, row, speed, cutoff)
            .covariance(&DMatrix::identity(1, 1))
            .unwrap()[(0, 0)]
            .sqrt();
        assert!(
            (spectral / lyapunov - 1.0).abs() < 1e-8,
            "{output}: {spectral} vs {lyapunov}"
        );
    }
    // Wk-weighted: the weighting in series after the loop
    let spectral = ride_rms(&closed, &road, "body_acc", Some(Weighting::Wk)).unwrap();
    let chain = series(
        &shaped(&closed, 0, speed, cutoff),
        &Weighting::Wk.state_space(),
    )
    .unwrap();
    let lyapunov = chain.covariance(&DMatrix::identity(1, 1)).unwrap()[(0, 0)].sqrt();
    assert!(
        (spectral / lyapunov - 1.0).abs() < 1e-8,
        "{spectral} vs {lyapunov}"
    );
    // the skyhook loop is smoother than the open loop (2.33 vs 2.39 m/s²)
    let open = ride_rms(&quarter_car(), &road, "body_acc", Some(Weighting::Wk)).unwrap();
    assert!(spectral < 0.98 * open, "{spectral} vs {open}");
}

#[test]
fn state_space_systems_name_their_errors() {
    let closed = closed_loop();
    let road = RoadInput::iso8608(Iso8608::C, 10.0).wheel_at("kerb", 0.0);
    match ride_rms(&closed, &road, "body_acc", None) {
        Err(Error::UnknownName { kind, name, known }) => {
            assert_eq!((kind, name.as_str()), ("input", "kerb"));
            assert_eq!(known, ["w", "u"]);
        }
        other => panic!("{other:?}"),
    }
    let road = RoadInput::iso8608(Iso8608::C, 10.0).wheel_at("w", 0.0);
    assert!(matches!(
        ride_rms(&closed, &road, "head_acc", None),
        Err(Error::UnknownName { kind: "output", name, .. }) if name == "head_acc"
    ));
    // a discrete system: whole-sample delays only, and no rate input
    let discrete = closed.discretize(0.01, Discretization::Zoh).unwrap();
    let two = RoadInput::iso8608(Iso8608::C, 10.0)
        .wheel_at("w", 0.0)
        .wheel_at("u", 0.05);
    match ride_rms(&discrete, &two, "body_acc", None) {
        Err(Error::Unsupported { reason }) => {
            assert!(reason.contains("wheel `u` is 0.5 samples"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    let rate = discrete.clone().with_input_names(["w", "w'"]).unwrap();
    match ride_rms(&rate, &road, "body_acc", None) {
        Err(Error::Unsupported { reason }) => {
            assert!(reason.contains("wheel `w` drives a rate input"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_physical_realization_gives_the_model_value() {
    let (m, c, k) = (400.0, 1500.0, 20_000.0);
    let mut acc = OutputMap::zeros(1, 1, 1, 0);
    acc.a[(0, 0)] = 1.0;
    let body = SecondOrderSystem::new(
        DMatrix::from_element(1, 1, m),
        DMatrix::from_element(1, 1, c),
        DMatrix::from_element(1, 1, k),
    )
    .unwrap()
    .with_displacement_inputs(
        ["road"],
        DMatrix::from_element(1, 1, -k),
        DMatrix::from_element(1, 1, -c),
    )
    .unwrap()
    .with_outputs(["acc"], acc)
    .unwrap();
    let road = RoadInput::iso8608(Iso8608::C, 15.0).wheel_at("road", 0.0);
    let model = ride_rms(&body, &road, "acc", Some(Weighting::Wk)).unwrap();
    // inputs `road` and `road'`: the rate column gets jω
    let physical = body.physical().unwrap();
    assert_eq!(physical.input_names(), ["road", "road'"]);
    let state_space = ride_rms(&physical, &road, "acc", Some(Weighting::Wk)).unwrap();
    assert!(
        (model / state_space - 1.0).abs() < 1e-10,
        "{model} vs {state_space}"
    );
    // without its rate input the acceleration is a different (stiffer) response
    let no_rate = physical.select_names(&["road"], &["acc"]).unwrap();
    let partial = ride_rms(&no_rate, &road, "acc", Some(Weighting::Wk)).unwrap();
    assert!((partial / model - 1.0).abs() > 0.01, "{partial} vs {model}");
}

/// The discrete loop (ZOH at `ts`) with the exact sampled road
/// `z[k+1] = φ z[k] + σ (1 - φ²)^½ e[k]` in front: the output variance of
/// the loop driven by the sampled road sequence.
fn sampled_lyapunov(discrete: &StateSpace, output: usize, road: &RoadInput) -> f64 {
    let ts = discrete.ts.unwrap();
    let c = road.cutoff().unwrap() * road.speed();
    let variance = road.temporal_psd(0.0).unwrap() * c * c * std::f64::consts::PI / (2.0 * c);
    let phi = (-2.0 * std::f64::consts::PI * c * ts).exp();
    let n = discrete.n_states();
    let mut a = DMatrix::zeros(n + 1, n + 1);
    a[(0, 0)] = phi;
    a.view_mut((1, 0), (n, 1)).copy_from(&discrete.b.column(0));
    a.view_mut((1, 1), (n, n)).copy_from(&discrete.a);
    let mut b = DMatrix::zeros(n + 1, 1);
    b[(0, 0)] = (variance * (1.0 - phi * phi)).sqrt();
    let mut cc = DMatrix::zeros(1, n + 1);
    cc[(0, 0)] = discrete.d[(output, 0)];
    cc.view_mut((0, 1), (1, n))
        .copy_from(&discrete.c.row(output));
    StateSpace::new_discrete(a, b, cc, DMatrix::zeros(1, 1), ts)
        .unwrap()
        .covariance(&DMatrix::identity(1, 1))
        .unwrap()[(0, 0)]
}

#[test]
fn a_discrete_loop_sees_the_aliased_sampled_road() {
    let (speed, cutoff, ts) = (20.0, 0.02, 0.02);
    let discrete = closed_loop().discretize(ts, Discretization::Zoh).unwrap();
    let road = RoadInput::iso8608(Iso8608::D, speed)
        .with_cutoff(cutoff)
        .wheel_at("w", 0.0);
    for (output, row) in [("body_acc", 0), ("travel", 1)] {
        let spectral = ride_rms(&discrete, &road, output, None).unwrap();
        let exact = sampled_lyapunov(&discrete, row, &road).sqrt();
        assert!(
            (spectral / exact - 1.0).abs() < 1e-8,
            "{output}: {spectral} vs {exact}"
        );
    }
    // an ideal anti-alias band limit (the road PSD cut at fs/2) would give
    // less: the aliased power of the 1/f² road above 25 Hz is not negligible
    let f: Vec<f64> = (1..=25_000).map(|k| k as f64 * 1e-3).collect();
    let psd = ride_psd(&discrete, &road, "body_acc", None, &f).unwrap();
    let mut band_limited = 0.0;
    let h = discrete
        .frequency_response(
            &f.iter()
                .map(|f| 2.0 * std::f64::consts::PI * f)
                .collect::<Vec<_>>(),
        )
        .unwrap();
    for (k, &fk) in f.iter().enumerate() {
        band_limited += h.at(k)[(0, 0)].norm_sqr() * road.temporal_psd(fk).unwrap() * 1e-3;
    }
    let aliased: f64 = psd.iter().sum::<f64>() * 1e-3;
    assert!(aliased > 1.05 * band_limited, "{aliased} vs {band_limited}");

    // a long simulation on the exact sampled Ornstein-Uhlenbeck road
    let count = 1_000_000;
    let w = Profile::shaped_samples(Iso8608::D, cutoff, speed * ts, count, 11).unwrap();
    let (a, b, c, d) = (&discrete.a, &discrete.b, &discrete.c, &discrete.d);
    let mut x = [0.0_f64; 4];
    let mut y = Vec::with_capacity(count);
    for &wk in &w {
        y.push((0..4).map(|j| c[(0, j)] * x[j]).sum::<f64>() + d[(0, 0)] * wk);
        let next: Vec<f64> = (0..4)
            .map(|i| (0..4).map(|j| a[(i, j)] * x[j]).sum::<f64>() + b[(i, 0)] * wk)
            .collect();
        x.copy_from_slice(&next);
    }
    let y = &y[1000..];
    // batch means over 100 batches of 200 s: the standard error of the variance
    let batches: Vec<f64> = y
        .chunks(y.len() / 100)
        .filter(|b| b.len() == y.len() / 100)
        .map(|b| b.iter().map(|v| v * v).sum::<f64>() / b.len() as f64)
        .collect();
    let mean = batches.iter().sum::<f64>() / batches.len() as f64;
    let sd = (batches.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (batches.len() - 1) as f64)
        .sqrt();
    let se = sd / (batches.len() as f64).sqrt();
    let spectral = ride_rms(&discrete, &road, "body_acc", None)
        .unwrap()
        .powi(2);
    assert!(
        (mean - spectral).abs() < 4.0 * se,
        "simulated {mean} ± {se} vs {spectral}"
    );
    assert!(se < 0.02 * spectral, "{se} {spectral}");
}

#[test]
fn the_loop_exposes_its_control_force_by_name() {
    let k = DMatrix::from_row_slice(1, 4, &[0.0, 0.0, 2500.0, 0.0]);
    let closed = quarter_car()
        .state_feedback_on_with_inputs(&["u"], &k)
        .unwrap();
    assert_eq!(closed.output_names(), ["body_acc", "travel", "u"]);
    // the force r.m.s. on the road: 2500 N s/m times the body velocity r.m.s.
    let (speed, cutoff) = (20.0, 0.02);
    let road = RoadInput::iso8608(Iso8608::D, speed)
        .with_cutoff(cutoff)
        .wheel_at("w", 0.0);
    let force = ride_rms(&closed, &road, "u", None).unwrap();
    let velocity = closed
        .with_outputs(
            DMatrix::from_row_slice(1, 4, &[0.0, 0.0, 1.0, 0.0]),
            DMatrix::zeros(1, 2),
        )
        .unwrap();
    let lyapunov = shaped(&velocity, 0, speed, cutoff)
        .covariance(&DMatrix::identity(1, 1))
        .unwrap()[(0, 0)]
        .sqrt();
    assert!(
        (force / (2500.0 * lyapunov) - 1.0).abs() < 1e-8,
        "{force} {lyapunov}"
    );
    // and a simulation reads it by name: u = -2500 zs' at every sample
    let discrete = closed.discretize(0.01, Discretization::Zoh).unwrap();
    let mut input = DMatrix::zeros(2, 50);
    input.row_mut(0).fill(0.01);
    let r = lumped_model::simulate::lsim(&discrete, &input, None).unwrap();
    let u = r.output("u").unwrap();
    for (i, u) in u.iter().enumerate() {
        assert!((u + 2500.0 * r.states()[(2, i)]).abs() < 1e-9 * (1.0 + u.abs()));
    }
    assert!(matches!(
        r.output("force"),
        Err(Error::UnknownName { kind: "output", name, .. }) if name == "force"
    ));
    // an exposed input may not shadow an output
    let renamed = quarter_car().with_output_names(["u", "travel"]).unwrap();
    assert!(matches!(
        renamed.state_feedback_on_with_inputs(&["u"], &k),
        Err(Error::InvalidArgument {
            name: "output_names",
            ..
        })
    ));
}
