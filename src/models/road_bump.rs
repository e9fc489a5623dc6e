//! The deterministic road bump of Section 3, as library road events.

use crate::road::{RoadEvent, RoadEvents};

/// Bump height `A` of Section 3 (m); the profile rises from 0 to `A`.
pub const PAPER_BUMP_HEIGHT: f64 = 0.15;
/// Bump length `lambda` of Section 3 (m), one period of the cosine.
pub const PAPER_BUMP_LENGTH: f64 = 4.0;
/// Vehicle speed `V` of Section 3 (m/s), 40 km/h.
pub const PAPER_BUMP_SPEED: f64 = 11.11;

/// The road bump of Section 3 under the front wheel `a1` and the rear wheel
/// `a2`, `wheelbase` metres behind it: the raised cosine `a(t) = A/2 (1 -
/// cos(omega t))`, `omega = 2 pi V / lambda`, over the printed window
/// `0 <= t <= 2 lambda / V`, that is two [`RoadEvent::Cosine`] bumps of
/// length `lambda` one after the other (8 m of road). The rear wheel meets
/// it `wheelbase / V` later (the paper's `alpha`, 0.45 s).
///
/// # Examples
///
/// ```
/// use lumped::models::{paper_bump, PAPER_BUMP_HEIGHT};
///
/// let road = paper_bump(2.5 + 2.5);
/// assert!((road.delay(&road.wheels()[1]) - 0.45).abs() < 1e-3); // paper: 0.45 s
/// let window = 2.0 * 4.0 / 11.11;
/// let z = road.event_displacements(&[window / 4.0, 1.0])?;
/// assert!((z[0][0] - PAPER_BUMP_HEIGHT).abs() < 1e-12);
/// assert_eq!(z[0][1], 0.0);
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn paper_bump(wheelbase: f64) -> RoadEvents {
    let bump = |start| RoadEvent::Cosine {
        height: PAPER_BUMP_HEIGHT,
        length: PAPER_BUMP_LENGTH,
        start,
    };
    RoadEvents::new(PAPER_BUMP_SPEED)
        .wheel_at("a1", 0.0)
        .wheel_at("a2", wheelbase)
        .event(bump(0.0))
        .event(bump(PAPER_BUMP_LENGTH))
}
