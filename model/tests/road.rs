//! ISO 8608 roads: class values, the sample PSD of synthesized profiles,
//! the shaping-filter spectrum, events and wheel delays, bad input.

use std::f64::consts::PI;

use lumped_model::Error;
use lumped_model::control::lyap;
use lumped_model::road::{Iso8608, Profile, RoadEvent, RoadEvents, RoadInput};

#[test]
fn classes_are_four_times_apart_with_their_bounds() {
    let expected = [
        16.0, 64.0, 256.0, 1024.0, 4096.0, 16384.0, 65536.0, 262144.0,
    ];
    for (class, g) in Iso8608::ALL.into_iter().zip(expected) {
        assert!((class.gd_n0() / (g * 1e-6) - 1.0).abs() < 1e-15);
        let (lo, hi) = class.bounds();
        assert!((hi / class.gd_n0() - 2.0).abs() < 1e-15);
        if class != Iso8608::A {
            assert!((lo / class.gd_n0() - 0.5).abs() < 1e-15);
        }
        assert_eq!(Iso8608::classify(class.gd_n0()).unwrap(), class);
        assert_eq!(Iso8608::classify(hi * 0.999).unwrap(), class);
    }
    assert!(matches!(
        Iso8608::classify(0.0),
        Err(Error::InvalidArgument { name: "gd_n0", .. })
    ));
    assert!(matches!(
        Iso8608::C.psd(-1.0),
        Err(Error::InvalidArgument { name: "n", .. })
    ));
    assert!(matches!(
        Iso8608::C.temporal_psd(0.0, 1.0),
        Err(Error::InvalidArgument { name: "speed", .. })
    ));
}

/// The periodogram `2 |Σ z_k e^{-j2πnx_k}|² dx / N` of samples at spacing dx.
fn periodogram(z: &[f64], dx: f64, n: f64) -> f64 {
    let (mut re, mut im) = (0.0, 0.0);
    for (k, v) in z.iter().enumerate() {
        let p = 2.0 * PI * n * k as f64 * dx;
        re += v * p.cos();
        im -= v * p.sin();
    }
    2.0 * (re * re + im * im) * dx / z.len() as f64
}

#[test]
fn the_sample_psd_of_a_long_profile_is_the_class_psd() {
    // one full period 1/dn of the profile, sampled finely: the periodogram at
    // each grid frequency is exactly Gd(n_k)
    let dn = 0.01;
    let p = Profile::sinusoids(Iso8608::D, 0.05, 2.0, dn, 42).expect("valid");
    let dx = 0.05;
    let count = (1.0 / dn / dx).round() as usize;
    let z: Vec<f64> = (0..count).map(|k| p.height(k as f64 * dx)).collect();
    for &n in p.frequencies().iter().step_by(17) {
        let sample = periodogram(&z, dx, n);
        let class = Iso8608::D.psd(n).unwrap();
        assert!(
            (sample / class - 1.0).abs() < 1e-9,
            "at {n}: {sample} vs {class}"
        );
        let (lo, hi) = Iso8608::D.bounds();
        let normalized = sample * (n / Iso8608::N0).powi(2);
        assert!(lo <= normalized && normalized <= hi);
    }
    // another seed: another profile, the same spectrum
    let q = Profile::sinusoids(Iso8608::D, 0.05, 2.0, dn, 43).expect("valid");
    assert!((q.height(3.0) - p.height(3.0)).abs() > 1e-6);
    assert!((q.variance() - p.variance()).abs() < 1e-18);
}

#[test]
fn the_shaping_filter_has_the_levelled_class_spectrum() {
    let (speed, cutoff) = (15.0, 0.02);
    let f = Iso8608::E.shaping_filter(speed, cutoff).unwrap();
    // variance by Lyapunov against the closed form π Gd(n0) n0² / (2 n_c)
    let p = lyap(&f.a, &(&f.b * f.b.transpose())).unwrap();
    let exact = PI * Iso8608::E.gd_n0() * 0.01 / (2.0 * cutoff);
    assert!((p[(0, 0)] / exact - 1.0).abs() < 1e-12);
    // PSD: 2 |H(jω)|² for unit-intensity white noise, one-sided in Hz
    let road = RoadInput::iso8608(Iso8608::E, speed)
        .with_cutoff(cutoff)
        .wheel_at("w", 0.0);
    for hz in [0.01, 0.3, 1.0, 10.0] {
        let w = 2.0 * PI * hz;
        let h2 = f.b[(0, 0)].powi(2) / (f.a[(0, 0)].powi(2) + w * w);
        assert!((2.0 * h2 / road.temporal_psd(hz).unwrap() - 1.0).abs() < 1e-12);
    }
    // far above the cut-off it is the class PSD
    let pure = Iso8608::E.temporal_psd(speed, 50.0).unwrap();
    // (n_c V / f)² = 3.6e-5 below it
    assert!((road.temporal_psd(50.0).unwrap() / pure - 1.0).abs() < 4e-5);
    // exact sampling in space: the lag-one correlation is e^{-2π n_c dx}
    let dx = 0.5;
    let z = Profile::shaped_samples(Iso8608::E, cutoff, dx, 400_000, 5).unwrap();
    let var = z.iter().map(|v| v * v).sum::<f64>() / z.len() as f64;
    let lag = z.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / (z.len() - 1) as f64;
    assert!((lag / var - (-2.0 * PI * cutoff * dx).exp()).abs() < 0.01);
}

#[test]
fn events_reach_each_wheel_after_its_delay() {
    let speed = 5.0;
    let road = RoadEvents::new(speed)
        .wheel_at("front", 0.0)
        .wheel_at("rear", 0.6 * speed)
        .event(RoadEvent::HalfSine {
            height: 0.08,
            length: 1.0,
            start: 2.0,
        })
        .event(RoadEvent::Step {
            height: 0.02,
            start: 10.0,
        });
    // front at the crest (x = 2.5) at t = 0.5; rear 0.6 s later
    let z = road.event_displacements(&[0.5, 1.1, 2.1, 2.7]).unwrap();
    assert!((z[0][0] - 0.08).abs() < 1e-15 && (z[1][1] - 0.08).abs() < 1e-15);
    assert!(z[1][0].abs() < 1e-15 && z[0][1].abs() < 1e-15);
    assert!((z[0][2] - 0.02).abs() < 1e-15 && (z[1][2]).abs() < 1e-15);
    assert!((z[1][3] - 0.02).abs() < 1e-15);
    let cosine = RoadEvent::Cosine {
        height: 0.1,
        length: 4.0,
        start: 0.0,
    };
    assert!((cosine.height_at(1.0) - 0.05).abs() < 1e-15);
}

#[test]
fn bad_roads_are_typed_errors() {
    let bad_event = RoadEvents::new(5.0)
        .wheel_at("w", 0.0)
        .event(RoadEvent::Ramp {
            height: 0.1,
            length: 0.0,
            start: 0.0,
        });
    assert!(matches!(
        bad_event.event_displacements(&[0.0]),
        Err(Error::InvalidArgument { name: "event", .. })
    ));
    let ok = RoadEvents::new(5.0).wheel_at("w", 0.0);
    assert!(matches!(
        ok.event_displacements(&[f64::NAN]),
        Err(Error::InvalidArgument { name: "times", reason }) if reason.contains("NaN")
    ));
    assert!(
        RoadInput::iso8608(Iso8608::A, 5.0)
            .wheel_at("w", f64::INFINITY)
            .temporal_psd(1.0)
            .is_err()
    );
    assert!(
        RoadInput::iso8608(Iso8608::A, 5.0)
            .with_cutoff(-1.0)
            .wheel_at("w", 0.0)
            .temporal_psd(1.0)
            .is_err()
    );
    // an inverted band, and one of 4e8 grid frequencies (more than 1e7)
    for (n_min, n_max, dn) in [(1.0, 0.5, 0.1), (0.1, 0.5, 1e-9)] {
        assert!(matches!(
            Profile::sinusoids(Iso8608::A, n_min, n_max, dn, 0),
            Err(Error::InvalidArgument { name: "band", .. })
        ));
    }
    assert!(matches!(
        Profile::shaped_samples(Iso8608::A, 0.0, 0.1, 10, 0),
        Err(Error::InvalidArgument {
            name: "shaped profile",
            ..
        })
    ));
    assert!(matches!(
        Iso8608::A.shaping_filter(-2.0, 0.01),
        Err(Error::InvalidArgument { name: "speed", .. })
    ));
}

/// The reason of an `Error::Unsupported`, or a panic naming what came instead.
fn unsupported<T: std::fmt::Debug>(r: Result<T, Error>) -> String {
    match r {
        Err(Error::Unsupported { reason }) => reason,
        other => panic!("expected Error::Unsupported, got {other:?}"),
    }
}

#[test]
fn road_psds_are_finite_or_refused_by_name() {
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    // Gd(n) = Gd(n0) n0² / n²: 2.6e317 and 1.6e394 are beyond f64 (were Ok(inf))
    let reason = unsupported(Iso8608::H.psd(1e-160));
    assert!(
        reason.contains("Gd(n) at n = 1e-160 cycle/m overflows f64"),
        "{reason}"
    );
    let reason = unsupported(Iso8608::A.psd(1e-200));
    assert!(reason.contains("overflows f64"), "{reason}");
    // 1.6e-327 rounds to zero
    let reason = unsupported(Iso8608::A.psd(1e160));
    assert!(reason.contains("underflows f64"), "{reason}");
    // (n / n0)² = 1e-310 is subnormal, Gd(n) = 1.6e305 is not
    let g = Iso8608::A.psd(1e-156).unwrap();
    assert!(rel(g, 16e-6 * 0.01 / 1e-156 / 1e-156) < 1e-15, "{g:e}");
    // G(f) = Gd(n0) n0² V / f²: f / V = 1e-300 made Gd(f/V) overflow
    let g = Iso8608::C.temporal_psd(1e300, 1.0).unwrap();
    assert!(rel(g, 2.56e294) < 1e-15, "{g:e}");
    let reason = unsupported(Iso8608::C.temporal_psd(10.0, 1e-300));
    assert!(
        reason.contains("road PSD G(f) at f = 1e-300 Hz and 1e1 m/s overflows"),
        "{reason}"
    );
    // with a cut-off: (n_c V)² = 1e400 overflowed the denominator to a silent 0
    let road = RoadInput::iso8608(Iso8608::C, 1e200)
        .wheel_at("w", 0.0)
        .with_cutoff(1.0);
    for (f, exact) in [
        (0.0, 2.56e-206),
        (1e150, 2.56e-206),
        (1e250, 2.56e-6 * 1e200 / 1e250 / 1e250),
    ] {
        let g = road.temporal_psd(f).unwrap();
        assert!(rel(g, exact) < 1e-15, "{f:e}: {g:e} vs {exact:e}");
    }
    let plain = RoadInput::iso8608(Iso8608::C, 10.0).wheel_at("w", 0.0);
    assert!(unsupported(plain.temporal_psd(1e-300)).contains("overflows"));
}

#[test]
fn profiles_on_extreme_bands_are_finite_or_refused() {
    // A_k = n0 (2 Gd(n0) dn)^½ / n_k on n = 1e-200 .. 2e-200: Gd(n_k) overflowed
    // and the variance was inf
    let dn = 1e-201;
    let p = Profile::sinusoids(Iso8608::C, 1e-200, 2e-200, dn, 1).unwrap();
    let sum: f64 = (10..=20).map(|k| 1.0 / f64::from(k * k)).sum();
    let exact = 256e-6 * 0.01 / dn * sum;
    assert!(
        (p.variance() / exact - 1.0).abs() < 1e-14,
        "{:e}",
        p.variance()
    );
    for (n, a) in p.frequencies().iter().zip(p.amplitudes()) {
        let k = (n / dn).round();
        let exact = 0.1 * (2.0 * 256e-6_f64).sqrt() / (k * dn.sqrt());
        assert!((a / exact - 1.0).abs() < 1e-14, "{n:e}: {a:e}");
    }
    assert!(p.height(1e199).is_finite());
    // a variance of about 1e319 cannot be held: refused, naming it
    let reason = match Profile::sinusoids(Iso8608::H, 1e-320, 2e-320, 1e-321, 1) {
        Err(Error::Unsupported { reason }) => reason,
        other => panic!("{other:?}"),
    };
    assert!(reason.contains("variance overflows"), "{reason}");
    // n_min / dn = inf: the grid cannot be formed (was one frequency of
    // u64::MAX dn)
    assert!(matches!(
        Profile::sinusoids(Iso8608::C, 1e300, 1.000_000_1e300, 1e-300, 1),
        Err(Error::InvalidArgument { name: "band", .. })
    ));
    assert!(matches!(
        Profile::sinusoids(Iso8608::C, 1e17, 1e17 + 64.0, 1.0, 1),
        Err(Error::InvalidArgument { name: "band", .. })
    ));
}

#[test]
fn shaped_samples_at_extreme_cutoffs_are_finite() {
    // σ = (π Gd(n0) / 2)^½ n0 / n_c^½ = 6.4e158 at n_c = 1e-320 (σ² overflowed:
    // [-inf, NaN, NaN]); the same seed gives σ ξ0 for every n_c
    let c = 1e-320;
    let z = Profile::shaped_samples(Iso8608::H, c, 0.1, 3, 1).unwrap();
    let unit = Profile::shaped_samples(Iso8608::H, 1.0, 0.1, 3, 1).unwrap();
    assert!(z.iter().all(|v| v.is_finite()), "{z:?}");
    assert!((z[0] * c.sqrt() / unit[0] - 1.0).abs() < 1e-14, "{z:?}");
    // the steps (about 0.07) are below the last bit of 6e158
    assert!(z.iter().all(|v| (v / z[0] - 1.0).abs() < 1e-15));
    // n_c dx = 1e-20: 1 - e^{-2x} cancelled to 0 and the profile stood still;
    // the step gain is σ (2x)^½ ∝ dx^½, so a 4 times longer step is twice it
    let step = |dx: f64| {
        let z = Profile::shaped_samples(Iso8608::C, 1e-10, dx, 2, 5).unwrap();
        z[1] - (-2.0 * PI * 1e-10 * dx).exp() * z[0]
    };
    let (short, long) = (step(1e-10), step(4e-10));
    assert!(
        short != 0.0 && (long / short - 2.0).abs() < 1e-5,
        "{short:e} {long:e}"
    );
}

#[test]
fn overlapping_events_beyond_f64_are_refused() {
    let road = RoadEvents::new(10.0)
        .wheel_at("w", 0.0)
        .event(RoadEvent::Step {
            height: 1e308,
            start: 0.0,
        })
        .event(RoadEvent::Step {
            height: 1e308,
            start: 1.0,
        });
    // before the second step the sum is 1e308; after it, 2e308 (was Ok([[inf]]))
    let z = road.event_displacements(&[0.05]).unwrap();
    assert!((z[0][0] / 1e308 - 1.0).abs() < 1e-15);
    let reason = unsupported(road.event_displacements(&[0.05, 0.2]));
    assert!(
        reason.contains("under wheel `w` at t = 0.2 s add up beyond f64::MAX"),
        "{reason}"
    );
}

mod ride_psd_extremes {
    use super::unsupported;
    use lumped_model::comfort::{Weighting, ride_psd};
    use lumped_model::road::{Iso8608, RoadInput};
    use lumped_model::{OutputMap, SecondOrderSystem};
    use nalgebra::DMatrix;

    fn body() -> SecondOrderSystem {
        let mut z = OutputMap::zeros(1, 1, 1, 0);
        z.q[(0, 0)] = 1.0;
        SecondOrderSystem::new(
            DMatrix::from_element(1, 1, 400.0),
            DMatrix::from_element(1, 1, 1500.0),
            DMatrix::from_element(1, 1, 20_000.0),
        )
        .unwrap()
        .with_displacement_inputs(
            ["road"],
            DMatrix::from_element(1, 1, -20_000.0),
            DMatrix::from_element(1, 1, -1500.0),
        )
        .unwrap()
        .with_outputs(["z"], z)
        .unwrap()
    }

    #[test]
    fn ride_psds_are_finite_or_refused_by_name() {
        let body = body();
        let road = RoadInput::iso8608(Iso8608::C, 10.0).wheel_at("road", 0.0);
        // far below the body mode z follows the road: G(1e-300) = 2.56e595 (was Ok([inf]))
        let reason = unsupported(ride_psd(&body, &road, "z", None, &[1e-300]));
        assert!(reason.contains("1e-300"), "{reason}");
        // Wk-weighted at 1e-100 Hz: |W|² = 4e-399 underflowed and G = 2.56e195,
        // the product is 1e-203 (was Ok([0])). |H| = 1 to 1e-190 there.
        let f = 1e-100;
        let w = Weighting::Wk.response(f).norm();
        let exact = (w * (2.56e-6 * 10.0_f64).sqrt() / f).powi(2);
        let s = ride_psd(&body, &road, "z", Some(Weighting::Wk), &[f]).unwrap();
        assert!(
            exact > 0.0 && (s[0] / exact - 1.0).abs() < 1e-13,
            "{:e} vs {exact:e}",
            s[0]
        );
        // at 1e-200 Hz the weighted PSD (about 1e-403) is below f64: refused
        let reason = unsupported(ride_psd(&body, &road, "z", Some(Weighting::Wk), &[1e-200]));
        assert!(
            reason.contains("output PSD at f = 1e-200 Hz underflows f64"),
            "{reason}"
        );
    }
}

/// The phase `2π n x` of a profile's sinusoid is reduced to whole turns
/// exactly: a far distance or a frequency near `f64::MAX` gives the height
/// the sinusoid has there, never NaN (`2π n x` itself overflows).
#[test]
fn profile_heights_are_exact_at_far_distances_and_high_frequencies() {
    // one sinusoid at n = f64::MAX (the band [1, MAX] on a grid of MAX)
    let p = Profile::sinusoids(Iso8608::A, 1.0, f64::MAX, f64::MAX, 3).expect("one sinusoid");
    assert_eq!(p.frequencies(), [f64::MAX]);
    let (a, phase0) = (p.amplitudes()[0], p.height(0.0));
    // n x is a whole number of turns for every x >= 1 (n carries no fraction)
    for x in [1.0, 2.5, 1e10, 1e300] {
        assert_eq!(p.height(x).to_bits(), phase0.to_bits(), "x = {x}");
    }
    assert!(phase0.abs() <= a && phase0.is_finite());
    // n = 0.75 cycle/m: at x = 2^52, n x = 3 2^50 is whole; at
    // x = 2^51 + 0.5, n x = 3 2^49 + 0.375 needs 54 bits, so the rounded
    // product loses the fraction 0.375 that the exact reduction keeps
    // (cos(2π n x) in f64, a phase of 1e16 rad, keeps none of it)
    let q = Profile::sinusoids(Iso8608::C, 0.7, 0.8, 0.75, 5).expect("one sinusoid");
    assert_eq!(q.frequencies(), [0.75]);
    let a = q.amplitudes()[0];
    let phi = (q.height(0.0) / a).acos(); // the drawn phase, up to its sign
    assert!((q.height(2f64.powi(52)) - q.height(0.0)).abs() <= 1e-15 * a);
    let x = 2f64.powi(51) + 0.5;
    assert_ne!((0.75 * x).fract().to_bits(), 0.375f64.to_bits());
    let want = [
        a * (2.0 * PI * 0.375 + phi).cos(),
        a * (2.0 * PI * 0.375 - phi).cos(),
    ];
    let got = q.height(x);
    assert!(
        want.iter().any(|w| (got - w).abs() <= 1e-12 * a),
        "height {got:e}, want one of {want:?}"
    );
    assert!(q.height(f64::INFINITY).is_nan() && q.height(f64::NAN).is_nan());
}

#[test]
fn event_rates_are_the_time_derivative_of_the_heights() {
    let speed = 7.0;
    let road = RoadEvents::new(speed)
        .wheel_at("front", 0.0)
        .wheel_at("rear", 2.1)
        .event(RoadEvent::Cosine {
            height: 0.1,
            length: 3.0,
            start: 1.0,
        })
        .event(RoadEvent::HalfSine {
            height: 0.05,
            length: 2.0,
            start: 6.0,
        })
        .event(RoadEvent::Ramp {
            height: 0.04,
            length: 1.5,
            start: 10.0,
        });
    // central differences at 1 µs, away from the ends of the events
    let h = 1e-6;
    let times: Vec<f64> = (1..200).map(|k| k as f64 * 0.01 + 0.0013).collect();
    let rate = road.event_rates(&times).unwrap();
    let plus: Vec<f64> = times.iter().map(|t| t + h).collect();
    let minus: Vec<f64> = times.iter().map(|t| t - h).collect();
    let (zp, zm) = (
        road.event_displacements(&plus).unwrap(),
        road.event_displacements(&minus).unwrap(),
    );
    let mut largest = 0.0_f64;
    for w in 0..2 {
        for k in 0..times.len() {
            let numeric = (zp[w][k] - zm[w][k]) / (2.0 * h);
            assert!(
                (rate[w][k] - numeric).abs() < 1e-6,
                "wheel {w}, t = {}",
                times[k]
            );
            largest = largest.max(rate[w][k].abs());
        }
    }
    // the cosine's steepest rate: V h/2 2π/L
    assert!(
        (largest - speed * 0.05 * 2.0 * PI / 3.0).abs() < 1e-3,
        "{largest}"
    );
    // the rear wheel sees the front's rate 0.3 s later
    let shifted: Vec<f64> = times.iter().map(|t| t + 0.3).collect();
    let later = road.event_rates(&shifted).unwrap();
    for k in 0..times.len() {
        assert!((later[1][k] - rate[0][k]).abs() < 1e-9);
    }
}
