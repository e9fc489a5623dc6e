//! The seed paper's numbers, reproduced by `lumped::models::{paper_seat,
//! paper_vehicle}`.
//!
//! `examples/paper` prints what those modules compute, so what the example
//! prints is what is pinned here. Reference values were computed
//! independently from the same topology with numpy, scipy and
//! python-control 0.10.2 by `tests/paper_reference.py` (run it as its
//! docstring says); the printed values of the paper are quoted where compared.

use lumped::models::{
    CrewSeat, PAPER_BUMP_HEIGHT, PAPER_BUMP_LENGTH, PAPER_BUMP_SPEED, VehicleCrew, paper_bump,
    paper_seat as seat, paper_vehicle as vehicle,
};
use lumped::nalgebra::Complex;
use lumped::{Result, SecondOrderModel};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// Rounds to `digits` decimals, as a MATLAB printout does.
fn rounded(v: f64, digits: i32) -> f64 {
    let s = 10f64.powi(digits);
    (v * s).round() / s
}

// ------------------------------------------------------------------ seat

#[test]
fn zeros_match_fig5_to_four_decimals() -> Result<()> {
    let design = seat::paper_design(&CrewSeat::DEFAULT)?;
    let printed = [
        Complex::new(-0.9477, 0.0),
        Complex::new(0.9984, -0.0177),
        Complex::new(0.9984, 0.0177),
    ];
    for zeros in [&design.zeros, &design.zeros_generated] {
        assert_eq!(zeros.len(), 3);
        for (z, p) in zeros.iter().zip(printed) {
            assert!(
                close(rounded(z.re, 4), p.re, 1e-12) && close(rounded(z.im, 4), p.im, 1e-12),
                "{z} vs {p}"
            );
        }
    }
    // to the digits of the independent computation
    assert!(close(design.zeros[0].re, -0.947682, 5e-7));
    assert!(close(design.zeros[2].re, 0.998435, 5e-7) && close(design.zeros[2].im, 0.017720, 5e-7));
    Ok(())
}

#[test]
fn gain_matches_every_printed_digit() -> Result<()> {
    let design = seat::paper_design(&CrewSeat::DEFAULT)?;
    let printed = [0.1414, 0.0000, 2.5219, 0.0033, 5.7996]; // 1.0e+07 * [...]
    for (k, p) in design.gain_tutorial.iter().zip(printed) {
        assert!(close(rounded(k / 1e7, 4), p, 1e-12), "{k} vs {p}e7");
    }
    let reference: [f64; 5] = [1.413560e6, 3.563765e2, 2.521868e7, 3.340778e4, 5.799599e7];
    for (k, r) in design.gain_tutorial.iter().zip(reference) {
        assert!(close(*k, r, 1e-6 * r.abs()), "{k} vs {r}");
    }
    Ok(())
}

#[test]
fn physical_design_is_the_paper_design_moved_by_the_similarity() -> Result<()> {
    let design = seat::paper_design(&CrewSeat::DEFAULT)?;
    assert!(design.similarity_residual < 1e-8);
    let reference: [f64; 5] = [3.625615e7, -3.617890e7, 3.376416e4, -3.340778e4, 5.799599e7];
    for ((t, d), r) in design
        .gain_transformed
        .iter()
        .zip(design.gain_direct.iter())
        .zip(reference)
    {
        assert!(close(*t, *d, 1e-7 * r.abs()), "{t} vs {d}");
        assert!(close(*d, r, 1e-6 * r.abs()), "{d} vs {r}");
    }
    let mut requested = design.poles.clone();
    requested.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    for (p, r) in design.closed_loop.iter().zip(&requested) {
        assert!((p - r).norm() < 1e-9, "{p} vs {r}");
    }
    Ok(())
}

#[test]
fn paper_design_meets_the_requirements_and_the_passive_seat_does_not() -> Result<()> {
    let seat = CrewSeat::DEFAULT;
    let design = seat::paper_design(&seat)?;
    let paper = seat::floor_step(&seat, Some(&design.gain_direct))?;
    assert!(seat::meets_requirements(&paper));
    assert!(close(paper.info.overshoot_percent(), 3.8710, 1e-3));
    assert!(
        paper
            .info
            .settling_time()
            .is_some_and(|t| close(t, 0.4185, 1e-9))
    );
    assert!(close(paper.peak_force(), 6390.7, 0.1));
    let passive = seat::floor_step(&seat, None)?;
    assert!(!seat::meets_requirements(&passive));
    assert!(close(passive.info.overshoot_percent(), 38.555, 1e-2));
    Ok(())
}

#[test]
fn dlqr_meets_the_requirements_with_less_force() -> Result<()> {
    let seat = CrewSeat::DEFAULT;
    let lqr = seat::lqr_design(&seat, &seat::BRYSON)?;
    assert!(lqr.residual < 1e-9);
    assert!(lqr.closed_loop.iter().all(|p| p.norm() < 1.0));
    // scipy.linalg.solve_discrete_are on the same augmented plant and weights
    let reference: [f64; 5] = [
        1.5177697e7,
        -1.5100340e7,
        1.4236844e4,
        -1.3863880e4,
        2.9643917e8,
    ];
    for (k, r) in lqr.gain.iter().zip(reference) {
        assert!(close(*k, r, 1e-6 * r.abs()), "{k} vs {r}");
    }
    let optimal = seat::floor_step(&seat, Some(&lqr.gain))?;
    let paper = seat::floor_step(&seat, Some(&seat::paper_design(&seat)?.gain_direct))?;
    assert!(seat::meets_requirements(&optimal));
    assert!(close(optimal.info.overshoot_percent(), 4.37, 0.01));
    assert!(close(optimal.peak_force(), 2691.0, 1.0));
    assert!(optimal.peak_force() < 0.5 * paper.peak_force());
    assert!(optimal.info.settling_time() < paper.info.settling_time());
    Ok(())
}

// ------------------------------------------------------------------ vehicle

#[test]
fn undamped_modes_of_table3_as_printed() -> Result<()> {
    let rows = vehicle::undamped_modes(&VehicleCrew::DEFAULT)?;
    let reference = [
        0.2906, 0.3760, 2.3924, 12.2043, 14.1029, 14.1029, 21.9732, 35.5342, 42.5176,
    ];
    assert_eq!(rows.len(), 9);
    for (r, f) in rows.iter().zip(reference) {
        assert!(close(r.hz, f, 1e-4), "{} vs {f}", r.hz);
    }
    assert_eq!(
        (rows[0].dominant.as_str(), rows[1].dominant.as_str()),
        ("theta", "y")
    );
    assert_eq!(rows[8].dominant, "y1");
    Ok(())
}

#[test]
fn chassis_modes_of_table3_as_printed_are_far_from_the_reported_ones() -> Result<()> {
    let c = vehicle::chassis_modes(&VehicleCrew::DEFAULT)?;
    assert!(close(c.bounce_hz, 0.375986, 1e-6));
    assert!(close(c.pitch_hz, 0.290579, 1e-6));
    // the damper locks the suspension: the chassis rides on the tyres
    let (Some(b), Some(p)) = (c.bounce_damped, c.pitch_damped) else {
        panic!("the chassis has oscillatory modes on the tyres");
    };
    assert!(close(b.wn_hz, 5.9650, 1e-4) && close(b.zeta, 0.160, 1e-3));
    assert!(close(p.wn_hz, 4.7808, 1e-4) && close(p.zeta, 0.217, 1e-3));
    assert!(close(c.frf_peak_hz, 5.81, 0.01));
    Ok(())
}

#[test]
fn swapped_suspension_values_bring_the_chassis_near_the_reported_frequencies() -> Result<()> {
    let c = vehicle::chassis_modes(&VehicleCrew::DEFAULT.with_suspension_values_swapped())?;
    assert!(close(c.bounce_hz, 1.6323, 1e-4));
    assert!(close(c.pitch_hz, 1.2636, 1e-4));
    let (Some(b), Some(p)) = (c.bounce_damped, c.pitch_damped) else {
        panic!("the swapped reading has oscillatory chassis modes");
    };
    assert!(close(b.wn_hz, 1.6459, 1e-4) && close(b.zeta, 0.240, 1e-3));
    assert!(close(p.wn_hz, 1.2693, 1e-4) && close(p.wd_hz, 1.2471, 1e-4));
    assert!((b.wn_hz - 1.6731).abs() / 1.6731 < 0.02); // within 2 % of the paper
    assert!((p.wd_hz - 1.2449).abs() / 1.2449 < 0.002); // within 0.2 % of the earlier study
    assert!(close(c.frf_peak_hz, 1.5691, 1e-3));
    Ok(())
}

#[test]
fn stiffness_follows_the_topology_not_the_printed_pitch_equation() {
    let v = VehicleCrew::DEFAULT;
    let k = v.k();
    assert!((&k - k.transpose()).abs().max() <= 0.0); // exactly symmetric
    let (theta, ywf) = (6, 8);
    assert!(close(
        k[(theta, theta)],
        v.kr * v.l1 * v.l1 + v.kf * v.l2 * v.l2,
        1e-6
    )); // 648812.5
    assert!(close(k[(theta, ywf)], v.kf * v.l2, 1e-9)); // printed (7): -l2 Kf
}

#[test]
fn road_bump_constants_match_the_paper() {
    let v = VehicleCrew::DEFAULT;
    let bump = paper_bump(v.l1 + v.l2);
    let omega = 2.0 * std::f64::consts::PI * PAPER_BUMP_SPEED / PAPER_BUMP_LENGTH;
    assert!(close(omega, 17.45, 5e-3));
    assert!(close(bump.delay(&bump.wheels()[1]), 0.45, 5e-3));
    // two bumps: the front wheel's road is A/2 (1 - cos omega t) up to 4 pi / omega
    let times: Vec<f64> = (0..=100).map(|k| k as f64 * 0.01).collect();
    let z = bump.event_displacements(&times).unwrap();
    let rate = bump.event_rates(&times).unwrap();
    for (k, &t) in times.iter().enumerate() {
        let inside = omega * t <= 4.0 * std::f64::consts::PI;
        let (za, ra) = if inside {
            (
                PAPER_BUMP_HEIGHT / 2.0 * (1.0 - (omega * t).cos()),
                PAPER_BUMP_HEIGHT / 2.0 * omega * (omega * t).sin(),
            )
        } else {
            (0.0, 0.0)
        };
        assert!(
            (z[0][k] - za).abs() < 1e-12 && (rate[0][k] - ra).abs() < 1e-11,
            "{t}"
        );
    }
}

#[test]
fn bump_responses_are_largest_at_the_body_parts() -> Result<()> {
    let record = vehicle::bump_response(
        &VehicleCrew::DEFAULT,
        &paper_bump(VehicleCrew::DEFAULT.l1 + VehicleCrew::DEFAULT.l2),
        10.0,
        1e-3,
    )?;
    let stats = vehicle::peak_rms(
        &record,
        &[
            "head",
            "upper_torso",
            "lower_torso",
            "pelvis",
            "seat",
            "chassis",
        ],
    );
    let chassis = &stats[5];
    assert!(close(chassis.peak_disp, 0.14221, 2e-4));
    assert!(close(stats[0].peak_disp, 0.31465, 2e-4)); // head
    assert!(close(stats[0].peak_acc, 67.35, 0.05));
    for s in &stats[..5] {
        assert!(
            s.peak_disp > chassis.peak_disp && s.peak_acc > chassis.peak_acc,
            "{}",
            s.name
        );
    }
    Ok(())
}
