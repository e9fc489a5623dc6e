//! The filter against a plain sequential recursion on the cascade
//! realization (no block-diagonal form, no rotation, one sample a step).

use nalgebra::DVector;

use super::*;

/// `y[k] = C x[k] + D v[k]`, `x[k+1] = Φ x[k] + Γa v[k] + Γb v[k+1]` from
/// rest, on the (balanced) cascade realization of `w`, with the five-tap
/// correction written out on the padded record.
fn reference(w: Weighting, x: &[f64], fs: f64) -> Vec<f64> {
    let sys = w.state_space();
    let sampled = Sampled::new(&sys, 1.0 / fs, InputHold::Linear).unwrap();
    let n = x.len();
    let last = x[n - 1];
    let slope = if n > 1 { last - x[n - 2] } else { 0.0 };
    // two zeros, the record, and its linear continuation far enough for v[n]
    let padded: Vec<f64> = (0..n + 5)
        .map(|i| match i {
            0 | 1 => 0.0,
            i if i < n + 2 => x[i - 2],
            i => last + slope * (i - n - 1) as f64,
        })
        .collect();
    let taps = [
        1.0 / 90.0,
        -23.0 / 180.0,
        37.0 / 30.0,
        -23.0 / 180.0,
        1.0 / 90.0,
    ];
    let v: Vec<f64> = (0..=n)
        .map(|k| (0..5).map(|j| taps[j] * padded[k + j]).sum())
        .collect();
    let b1 = sampled.b1.clone().unwrap_or_else(|| sampled.b0.scale(0.0));
    let mut state = DVector::<f64>::zeros(sys.n_states());
    let mut y = Vec::with_capacity(n);
    for k in 0..n {
        y.push((&sys.c * &state)[0] + sys.d[(0, 0)] * v[k]);
        state = &sampled.phi * &state + &sampled.b0 * v[k] + &b1 * v[k + 1];
    }
    y
}

/// The largest deviation of `y` from `r`, relative to the peak of `r` or of
/// the record `x`, whichever is larger (the output of a short record may not
/// have built up yet, while the rounding is that of the record's size).
fn deviation(y: &[f64], r: &[f64], x: &[f64]) -> f64 {
    assert_eq!(y.len(), r.len());
    let peak = r.iter().chain(x).fold(0.0_f64, |m, v| m.max(v.abs()));
    let worst = y
        .iter()
        .zip(r)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    if peak == 0.0 { worst } else { worst / peak }
}

/// Uniform noise in [-1, 1) from a fixed linear congruential sequence.
fn noise(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        })
        .collect()
}

/// The rates each weighting is checked at: its lowest and 1 kHz (10 Hz and
/// 100 Hz for `Wf`).
fn rates(w: Weighting) -> [f64; 2] {
    if w == Weighting::Wf {
        [w.min_sampling_rate(), 100.0]
    } else {
        [w.min_sampling_rate(), 1000.0]
    }
}

#[test]
fn the_two_sample_recursion_follows_the_sequential_one_on_noise() {
    for w in Weighting::ALL {
        for fs in rates(w) {
            // odd and even lengths across chunk boundaries
            for n in [3001, 5000] {
                let x = noise(n, 7);
                let d = deviation(&w.filter(&x, fs).unwrap(), &reference(w, &x, fs), &x);
                assert!(d < 1e-12, "{w:?} at {fs} Hz, {n} samples: {d:e}");
            }
        }
    }
}

#[test]
fn the_two_sample_recursion_follows_the_sequential_one_on_the_sines() {
    // the comparison record: 4 Hz and 31 Hz at 1 kHz, long enough for the
    // slowest pole (the 0.4 Hz high pass) to reach steady state
    let fs = 1000.0;
    let x: Vec<f64> = (0..30_000)
        .map(|k| {
            let t = k as f64 / fs;
            (2.0 * std::f64::consts::PI * 4.0 * t).sin()
                + 0.3 * (2.0 * std::f64::consts::PI * 31.0 * t).sin()
        })
        .collect();
    for w in [Weighting::Wk, Weighting::Wd, Weighting::Wb] {
        let d = deviation(&w.filter(&x, fs).unwrap(), &reference(w, &x, fs), &x);
        assert!(d < 1e-12, "{w:?}: {d:e}");
    }
}

#[test]
fn short_records_follow_the_sequential_recursion() {
    for w in Weighting::ALL {
        let fs = rates(w)[1];
        for n in (1..=100).chain([255, 256, 257, 511, 512, 513]) {
            let x = noise(n, n as u64);
            let d = deviation(&w.filter(&x, fs).unwrap(), &reference(w, &x, fs), &x);
            assert!(d < 1e-12, "{w:?}, {n} samples: {d:e}");
        }
    }
}

#[test]
fn records_from_1e_300_to_1e300_scale_the_output() {
    let fs = 1000.0;
    let x = noise(4000, 3);
    for w in [Weighting::Wk, Weighting::Wf, Weighting::Wj] {
        let fs = if w == Weighting::Wf { 100.0 } else { fs };
        let base = reference(w, &x, fs);
        for e in [
            -300, -250, -200, -151, -150, -100, 0, 100, 150, 151, 200, 250, 300,
        ] {
            let s = 10f64.powi(e);
            let scaled: Vec<f64> = x.iter().map(|v| v * s).collect();
            let expected: Vec<f64> = base.iter().map(|v| v * s).collect();
            let d = deviation(&w.filter(&scaled, fs).unwrap(), &expected, &scaled);
            assert!(d < 1e-12, "{w:?} at 1e{e}: {d:e}");
        }
    }
}

#[test]
fn a_bad_sample_anywhere_is_reported_at_its_index() {
    let x = noise(5000, 11);
    for (k, bad) in [
        (0, f64::NAN),
        (1234, f64::INFINITY),
        (4999, f64::NEG_INFINITY),
    ] {
        let mut y = x.clone();
        y[k] = bad;
        match Weighting::Wk.filter(&y, 1000.0) {
            Err(Error::NonFinite { what, row, col }) => {
                assert_eq!((what, row, col), ("signal", k, 0));
            }
            other => panic!("sample {k}: {other:?}"),
        }
    }
    // a bad record is reported before a bad rate
    assert!(matches!(
        Weighting::Wk.filter(&[1.0, f64::NAN], 10.0),
        Err(Error::NonFinite { row: 1, .. })
    ));
}
