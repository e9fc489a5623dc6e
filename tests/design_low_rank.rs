//! The design engine's Woodbury updates on the paper's 9-DoF model: values
//! and gradients (as elasticities) at designs away from the base against the
//! plain `spectral_gradients` evaluation, on the rule `design::RideRms` uses.

use lumped::SecondOrderModel;
use lumped::comfort::Weighting;
use lumped::models::VehicleCrew;
use lumped::road::{Iso8608, RoadInput};
use lumped::sensitivity::{LowRankSpectral, SpectralOutput, SpectralRule, spectral_gradients};

#[test]
fn updates_match_the_plain_evaluation_on_the_paper_model() {
    let model = VehicleCrew::DEFAULT.with_suspension_values_swapped();
    let road = RoadInput::iso8608(Iso8608::C, 40.0 / 3.6)
        .wheel_at("a1", 0.0)
        .wheel_at("a2", model.l1 + model.l2);
    let rule = SpectralRule::for_ride(
        &model,
        &road,
        &[("head_acc", Some(Weighting::Wk)), ("seat_travel", None)],
        1e-6,
    )
    .unwrap();
    let wk = rule.weights(Some(Weighting::Wk));
    let outputs = [
        SpectralOutput {
            name: "head_acc",
            weights: wk.as_deref(),
        },
        SpectralOutput {
            name: "seat_travel",
            weights: None,
        },
    ];
    let parameters = ["k5", "c5"];
    let mut updates = LowRankSpectral::new();
    // the base, then designs up to a decade away (the W6 bounds' span)
    let designs = [
        (18_000.0, 200.0),
        (5_000.0, 200.0),
        (5_000.0, 302.37),
        (60_000.0, 2_000.0),
        (150_000.0, 60.0),
        (5_000.0, 302.38),
    ];
    for (k5, c5) in designs {
        let m = model
            .with_parameter("k5", k5)
            .and_then(|m| m.with_parameter("c5", c5))
            .unwrap();
        let fast = updates
            .evaluate(&m, &outputs, rule.nodes(), &parameters)
            .unwrap();
        let plain = spectral_gradients(&m, &outputs, rule.nodes(), &parameters).unwrap();
        for (f, p) in fast.iter().zip(&plain) {
            assert!(
                (f.value() / p.value() - 1.0).abs() < 1e-10,
                "{k5} {c5}: {} vs {}",
                f.value(),
                p.value()
            );
            // elasticities p dJ/dp relative to J: the scaled gradients the
            // design's SQP steps on (a raw entry may be a sum that cancels)
            for ((a, b), v) in f.gradient().iter().zip(p.gradient()).zip([k5, c5]) {
                let e = v * (a - b) / p.value();
                assert!(e.abs() < 1e-10, "{k5} {c5}: {a} vs {b} ({e:e})");
            }
        }
    }
    let counts = updates.counts();
    assert_eq!((counts.plain, counts.updated), (1, 5), "{counts:?}");
}
