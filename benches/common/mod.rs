//! Workload definitions shared by the criterion benches, the comparison
//! harness and the fixed-size baseline.
//!
//! The numbers are kept in step with `benches/compare/params.py`; the
//! comparison report fails when the two sides disagree, so a drift between
//! the two files shows.

pub mod json;
pub mod models;

use nalgebra::DMatrix;

/// Sampling time of the seat controller (s).
pub const TS: f64 = 0.0005;
/// DLQR weights on the augmented states `[X1, X1', Y1, Y1', x_i]`.
pub const LQR_Q: [f64; 5] = [0.0, 0.0, 1.0e7, 0.0, 1.0e9];
/// DLQR weight on the control force.
pub const LQR_R: f64 = 1.0e-8;
/// Height of the floor step (m).
pub const STEP_M: f64 = 0.01;
/// Samples of the closed-loop step response: 20,000 steps over 10 s.
pub const STEP_SAMPLES: usize = 20_001;
/// Settling band as a fraction of the step height.
pub const SETTLING_BAND: f64 = 0.02;
/// The two closed-loop poles of the paper besides the plant zeros.
pub const EXTRA_POLES: [f64; 2] = [0.9992, 0.5];
/// DARE sizes of W3.
pub const DARE_SIZES: [usize; 3] = [5, 20, 100];
/// LCG seed of W3 (size n uses `DARE_SEED + n`).
pub const DARE_SEED: u64 = 20_261_213;
/// State counts of the simulation sweep (kept in step with `baseline::sweep::step_any`).
pub const SWEEP_SIZES: [usize; 22] = [
    2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 14, 16, 18, 20, 24, 28, 32, 40, 48, 56, 64,
];
/// Samples of each run of the simulation sweep (10 s at 1 kHz).
pub const SWEEP_SAMPLES: usize = 10_001;
/// Sampling time of the design-loop family (s): 1 kHz.
pub const FAMILY_TS: f64 = 1e-3;
/// Samples of the family's closed-loop step: 10 s at 1 kHz.
pub const FAMILY_STEP_SAMPLES: usize = 10_001;
/// DLQR weight of the family on the seat travel.
pub const FAMILY_Q_TRAVEL: f64 = 1.0e7;
/// DLQR weight of the family on the integral of the travel.
pub const FAMILY_Q_INTEGRAL: f64 = 1.0e9;
/// DLQR weight of the family on the actuator force.
pub const FAMILY_R: f64 = 1.0e-8;
/// Chain lengths of W4.
pub const CHAIN_SIZES: [usize; 3] = [10, 100, 1000];
/// Mass of each chain element (kg).
pub const CHAIN_MASS: f64 = 1.0;
/// Stiffness of each chain spring (N/m).
pub const CHAIN_K: f64 = 1.0e4;

/// Crew-seat parameters (PAPER-NOTES.md Part 2).
pub mod seat {
    /// Occupant (sprung) mass (kg).
    pub const MS: f64 = 61.0;
    /// Seat (unsprung) mass (kg).
    pub const MUS: f64 = 10.0;
    /// Occupant-seat stiffness (N/m).
    pub const KS: f64 = 49_340.0;
    /// Seat-floor stiffness (N/m).
    pub const KUS: f64 = 90_000.0;
    /// Occupant-seat damping (N s/m).
    pub const CS: f64 = 2_475.0;
    /// Seat-floor damping (N s/m).
    pub const CUS: f64 = 400.0;
}

/// Vehicle-crew parameters: Tables 2 and 3 of the paper, as printed.
pub mod vehicle {
    /// Head, upper torso, lower torso, thigh + pelvis, seat masses (kg).
    pub const M: [f64; 5] = [5.31, 28.49, 8.62, 12.78, 10.0];
    /// Occupant and seat dampers c1..c5 (N s/m).
    pub const C: [f64; 5] = [400.0, 200.0, 330.0, 909.1, 200.0];
    /// Occupant and seat springs k1..k5 (N/m).
    pub const K: [f64; 5] = [310_000.0, 183_000.0, 162_800.0, 90_000.0, 18_000.0];
    /// Chassis sprung mass m6 (kg).
    pub const M6: f64 = 18_473.0;
    /// Chassis pitch inertia (kg m^2).
    pub const IY: f64 = 1.94e5;
    /// Virtual road-wheel mass, front = rear (kg).
    pub const MW: f64 = 2_012.5;
    /// Virtual suspension stiffness, front = rear (N/m).
    pub const KSUSP: f64 = 0.51905e5;
    /// Virtual suspension damping, front = rear (N s/m).
    pub const CSUSP: f64 = 1.043658e6;
    /// Road-wheel (track pad) stiffness (N/m).
    pub const KW: f64 = 15_750_000.0;
    /// Road-wheel (track pad) damping (N s/m).
    pub const CW: f64 = 20_275.5;
    /// Seat position from the chassis centre of gravity (m).
    pub const XP: f64 = 0.0;
    /// Rear and front stations from the centre of gravity (m).
    pub const L1: f64 = 2.5;
    /// Front station from the centre of gravity (m).
    pub const L2: f64 = 2.5;
}

/// The paper's seat realization as row-major arrays: states
/// `[X1, X1', Y1, Y1']`, inputs `[u, U]`, output `Y1 = X1 - X2`.
pub fn seat_plant_rows() -> ([f64; 16], [f64; 8], [f64; 4]) {
    use seat::*;
    let (m1, m2, k1, k2, b1, b2) = (MS, MUS, KS, KUS, CS, CUS);
    let s = b1 / m1 + b1 / m2 + b2 / m2;
    #[rustfmt::skip]
    let a = [
        0.0, 1.0, 0.0, 0.0,
        -b1 * b2 / (m1 * m2), 0.0, b1 / m1 * s - k1 / m1, -b1 / m1,
        b2 / m2, 0.0, -s, 1.0,
        k2 / m2, 0.0, -(k1 / m1 + k1 / m2 + k2 / m2), 0.0,
    ];
    #[rustfmt::skip]
    let b = [
        0.0, 0.0,
        1.0 / m1, b1 * b2 / (m1 * m2),
        0.0, -b2 / m2,
        1.0 / m1 + 1.0 / m2, -k2 / m2,
    ];
    (a, b, [0.0, 0.0, 1.0, 0.0])
}

/// 64-bit LCG (Knuth's MMIX constants), bit-for-bit the same as the Python side.
pub struct Lcg(u64);

impl Lcg {
    /// A generator started at `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// Uniform in `[-1, 1)`: the top 53 bits of the state.
    pub fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        2.0 * ((self.0 >> 11) as f64 * 2f64.powi(-53)) - 1.0
    }
}

/// The fixed random DARE problem of size `n`: `(A, B, Q, R)`, `A` scaled to
/// spectral radius about 1, `m = max(1, n/5)` inputs, `Q = I`, `R = I`.
pub fn dare_system(n: usize) -> [DMatrix<f64>; 4] {
    let m = (n / 5).max(1);
    let mut rng = Lcg::new(DARE_SEED + n as u64);
    let scale = (3.0 / n as f64).sqrt();
    let a = DMatrix::from_row_iterator(
        n,
        n,
        (0..n * n)
            .map(|_| rng.uniform() * scale)
            .collect::<Vec<_>>(),
    );
    let b = DMatrix::from_row_iterator(n, m, (0..n * m).map(|_| rng.uniform()).collect::<Vec<_>>());
    [a, b, DMatrix::identity(n, n), DMatrix::identity(m, m)]
}

/// Mass and stiffness matrices of a fixed-free chain of `n` equal masses.
pub fn chain_matrices(n: usize) -> (DMatrix<f64>, DMatrix<f64>) {
    let m = DMatrix::from_diagonal_element(n, n, CHAIN_MASS);
    let k = DMatrix::from_fn(n, n, |i, j| match (i == j, i.abs_diff(j) == 1) {
        (true, _) if i + 1 == n => CHAIN_K,
        (true, _) => 2.0 * CHAIN_K,
        (false, true) => -CHAIN_K,
        _ => 0.0,
    });
    (m, k)
}

/// Step metrics of a disturbance response, relative to the step height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// Signed value of the largest `|y|`.
    pub peak: f64,
    /// Time of the peak (s).
    pub peak_time: f64,
    /// Peak `|y|` as a percentage of the step height.
    pub overshoot_pct: f64,
    /// First time after which `|y|` stays within the band (s).
    pub settling_time: f64,
}

impl Metrics {
    /// The metrics as a JSON object.
    pub fn to_json(self) -> String {
        json::object(&[
            ("peak", json::num(self.peak)),
            ("peak_time", json::num(self.peak_time)),
            ("overshoot_pct", json::num(self.overshoot_pct)),
            ("settling_time", json::num(self.settling_time)),
        ])
    }
}

/// Streaming step metrics: feed samples in order with [`MetricsAcc::push`].
#[derive(Debug, Clone, Copy)]
pub struct MetricsAcc {
    k: usize,
    peak: f64,
    k_peak: usize,
    last_outside: Option<usize>,
}

impl MetricsAcc {
    /// No samples yet.
    pub fn new() -> Self {
        Self {
            k: 0,
            peak: 0.0,
            k_peak: 0,
            last_outside: None,
        }
    }

    /// Add the next sample.
    #[inline]
    pub fn push(&mut self, y: f64) {
        if y.abs() > self.peak.abs() {
            self.peak = y;
            self.k_peak = self.k;
        }
        if y.abs() > SETTLING_BAND * STEP_M {
            self.last_outside = Some(self.k);
        }
        self.k += 1;
    }

    /// The metrics of the samples so far.
    pub fn finish(self) -> Metrics {
        Metrics {
            peak: self.peak,
            peak_time: self.k_peak as f64 * TS,
            overshoot_pct: 100.0 * self.peak.abs() / STEP_M,
            settling_time: self.last_outside.map_or(0.0, |k| (k + 1) as f64 * TS),
        }
    }
}

impl Default for MetricsAcc {
    fn default() -> Self {
        Self::new()
    }
}

/// A discrete system of the simulation sweep: `n` states, one input and one
/// output ([`sweep_system`]) or two of each ([`sweep_system_two`]).
pub struct SweepSystem {
    /// State matrix, spectral radius below one.
    pub a: DMatrix<f64>,
    /// Input columns.
    pub b: DMatrix<f64>,
    /// Output rows.
    pub c: DMatrix<f64>,
}

/// The fixed random system of the sweep at size `n`: `A` uniform scaled by
/// `0.5 / sqrt(n)` (spectral radius about 0.5), `b`, `c` uniform.
pub fn sweep_system(n: usize) -> SweepSystem {
    let mut rng = Lcg::new(DARE_SEED + 1000 + n as u64);
    let scale = 0.5 / (n as f64).sqrt();
    let a = DMatrix::from_fn(n, n, |_, _| rng.uniform() * scale);
    let b = DMatrix::from_fn(n, 1, |_, _| rng.uniform());
    let c = DMatrix::from_fn(1, n, |_, _| rng.uniform());
    SweepSystem { a, b, c }
}

/// The system of the sweep at size `n` with two inputs and two outputs: the
/// same `A` as [`sweep_system`], `B` (`n x 2`) and `C` (`2 x n`) uniform.
/// The sweep steps its first input and records both outputs, the shape of
/// the design loop's closed loops on the two-output models (`U5`, `U12`).
pub fn sweep_system_two(n: usize) -> SweepSystem {
    let SweepSystem { a, .. } = sweep_system(n);
    let mut rng = Lcg::new(DARE_SEED + 2000 + n as u64);
    let b = DMatrix::from_fn(n, 2, |_, _| rng.uniform());
    let c = DMatrix::from_fn(2, n, |_, _| rng.uniform());
    SweepSystem { a, b, c }
}

/// O7 (`models::Cab7`): road class C at this speed (m/s), one wheel.
pub const O7_SPEED: f64 = 15.0;
/// O7: bounds of the seat stiffness `ks` (N/m), seat damping `cs` (N s/m)
/// and cab-mount stiffness `kcab` (N/m), varied in this order.
pub const O7_BOUNDS: [(&str, f64, f64); 3] = [
    ("ks", 5.0e3, 2.0e5),
    ("cs", 50.0, 1.0e4),
    ("kcab", 2.0e4, 1.0e6),
];
/// O7: the limit of the r.m.s. seat travel (m).
pub const O7_TRAVEL_LIMIT: f64 = 0.005;
