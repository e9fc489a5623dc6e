//! The sampled weighting's recursion, two samples a step, fed by the
//! interpolation-corrected record chunk by chunk.
//!
//! The block-diagonal realization is a sum of (at most four) independent
//! second-order blocks; each block is a lane of an array, so that one update
//! serves them all. A one-sample recursion is a chain of a product and two
//! sums per sample; stepping by `Φ²` halves that chain (the intermediate
//! sample is read off the state without feeding back), which is what bounds
//! the speed of a filter this small.

use nalgebra::DMatrix;

use crate::simulate::Sampled;

/// The most second-order blocks a weighting has (`Wk`, `Wb`, `Wf`); smaller
/// weightings leave the last lanes at zero, where they stay exactly.
pub(super) const LANES: usize = 4;

/// Samples corrected and filtered at a time (even: the recursion steps by
/// two; small enough for the corrected chunk to stay in the L1 cache).
const CHUNK: usize = 256;

/// The five taps `c[-2..=2]` of the interpolation correction.
const CORRECTION: [f64; 5] = [
    1.0 / 90.0,
    -23.0 / 180.0,
    37.0 / 30.0,
    -23.0 / 180.0,
    1.0 / 90.0,
];

/// The largest magnitude of the record and whether it is finite, gathered
/// while the record is read for the correction.
#[derive(Debug, Clone, Copy)]
pub(super) struct Scan {
    /// `max |x[k]|` (meaningful for a finite record).
    pub(super) peak: f64,
    /// Whether every sample is finite.
    pub(super) finite: bool,
}

/// The recursion of one weighting at one sampling rate, in the coordinates
/// of its output (see [`TwoStep::new`]).
#[derive(Debug, Clone)]
pub(super) struct TwoStep {
    /// The first rows of the blocks of `Φ'` (with `g[0]`, the output of the
    /// sample between two steps).
    p0: [f64; LANES],
    p1: [f64; LANES],
    /// The blocks of `Φ'²`, row-major.
    q: [[f64; LANES]; 4],
    /// The input of the first of the two samples, `Φ' g'`.
    h: [[f64; LANES]; 2],
    /// The input of the second sample, `g'`.
    g: [[f64; LANES]; 2],
    /// The direct term `C Γb` of the output.
    direct: f64,
    /// The state at rest before the record, per unit first corrected
    /// sample: `-T⁻¹ Γb`.
    start: [[f64; LANES]; 2],
}

impl TwoStep {
    /// The first-order-hold recursion `x[k+1] = Φ x[k] + Γa v[k] + Γb v[k+1]`,
    /// `y[k] = C x[k]` (`D = 0` for every weighting) of a block-diagonal
    /// `Φ` (`c` its output row), in the state `z[k] = x[k] - Γb v[k]`:
    /// `z[k+1] = Φ z[k] + (Φ Γb + Γa) v[k]`, `y[k] = C z[k] + C Γb v[k]`,
    /// which needs one input sample per step. Each block is turned by the
    /// scaled rotation `T_b = [c; c⊥]' / |c|²` of its output row `c`, whose
    /// condition number is 1, so that its output is its first state. `None`
    /// when the realization has more blocks than [`LANES`].
    pub(super) fn new(sampled: &Sampled, c: &DMatrix<f64>) -> Option<Self> {
        let n = sampled.phi.nrows();
        if !n.is_multiple_of(2) || n / 2 > LANES {
            return None;
        }
        let blocks = n / 2;
        let mut me = TwoStep {
            p0: [0.0; LANES],
            p1: [0.0; LANES],
            q: [[0.0; LANES]; 4],
            h: [[0.0; LANES]; 2],
            g: [[0.0; LANES]; 2],
            direct: 0.0,
            start: [[0.0; LANES]; 2],
        };
        for b in 0..blocks {
            let r = 2 * b;
            let phi = [
                sampled.phi[(r, r)],
                sampled.phi[(r, r + 1)],
                sampled.phi[(r + 1, r)],
                sampled.phi[(r + 1, r + 1)],
            ];
            let g0 = [sampled.b0[(r, 0)], sampled.b0[(r + 1, 0)]];
            let g1 = sampled
                .b1
                .as_ref()
                .map_or([0.0; 2], |m| [m[(r, 0)], m[(r + 1, 0)]]);
            let cb = [c[(0, r)], c[(0, r + 1)]];
            me.direct += cb[0] * g1[0] + cb[1] * g1[1];
            let s = cb[0] * cb[0] + cb[1] * cb[1];
            if s == 0.0 {
                continue; // a block the output does not see: it stays out
            }
            let input = [
                phi[0] * g1[0] + phi[1] * g1[1] + g0[0],
                phi[2] * g1[0] + phi[3] * g1[1] + g0[1],
            ];
            // in the coordinates w = T^-1 z, T^-1 = [[c0, c1], [-c1, c0]]:
            // Φ' = T^-1 Φ T, input' = T^-1 input, C' = [1, 0]
            let rotate = |u: [f64; 2]| [cb[0] * u[0] + cb[1] * u[1], cb[0] * u[1] - cb[1] * u[0]];
            // columns of Φ T = Φ [c0, c1]' / s and Φ [-c1, c0]' / s
            let t0 = [
                (phi[0] * cb[0] + phi[1] * cb[1]) / s,
                (phi[2] * cb[0] + phi[3] * cb[1]) / s,
            ];
            let t1 = [
                (phi[1] * cb[0] - phi[0] * cb[1]) / s,
                (phi[3] * cb[0] - phi[2] * cb[1]) / s,
            ];
            let (r0, r1) = (rotate(t0), rotate(t1));
            let p = [r0[0], r1[0], r0[1], r1[1]];
            let g = rotate(input);
            let start = rotate([-g1[0], -g1[1]]);
            me.p0[b] = p[0];
            me.p1[b] = p[1];
            me.q[0][b] = p[0] * p[0] + p[1] * p[2];
            me.q[1][b] = p[0] * p[1] + p[1] * p[3];
            me.q[2][b] = p[2] * p[0] + p[3] * p[2];
            me.q[3][b] = p[2] * p[1] + p[3] * p[3];
            me.h[0][b] = p[0] * g[0] + p[1] * g[1];
            me.h[1][b] = p[2] * g[0] + p[3] * g[1];
            me.g[0][b] = g[0];
            me.g[1][b] = g[1];
            me.start[0][b] = start[0];
            me.start[1][b] = start[1];
        }
        Some(me)
    }

    /// The weighted record `x` (non-empty), with the largest magnitude of
    /// `x` and whether it is finite; the correction is computed chunk by
    /// chunk as the recursion needs it, so the record is read once.
    pub(super) fn run(&self, x: &[f64]) -> (Vec<f64>, Scan) {
        let n = x.len();
        // filled chunk by chunk from the stack (no zeroing of the record)
        let mut out = Vec::with_capacity(n);
        let mut scan = Lanes::default();
        let (mut v, mut y) = ([0.0; CHUNK], [0.0; CHUNK]);
        let (mut z0, mut z1) = ([0.0; LANES], [0.0; LANES]);
        let mut start = 0;
        while start < n {
            let len = CHUNK.min(n - start);
            let (v, y) = (&mut v[..len], &mut y[..len]);
            corrected(x, start, v);
            scan.fold(&x[start..start + len]);
            if start == 0 {
                z0 = std::array::from_fn(|b| self.start[0][b] * v[0]);
                z1 = std::array::from_fn(|b| self.start[1][b] * v[0]);
            }
            let mut pairs = y.chunks_exact_mut(2);
            for (y, v) in (&mut pairs).zip(v.chunks_exact(2)) {
                [y[0], y[1]] = self.step(&mut z0, &mut z1, v[0], v[1]);
            }
            // only the last chunk can be odd: its last sample needs no update
            if let [y] = pairs.into_remainder() {
                *y = sum(&z0) + self.direct * v[len - 1];
            }
            out.extend_from_slice(y);
            start += len;
        }
        (out, scan.finish())
    }

    /// Outputs `y[k]`, `y[k+1]` of the corrected samples `v0 = v[k]`,
    /// `v1 = v[k+1]`, and the state from `z[k]` to `z[k+2]`.
    #[inline(always)]
    fn step(&self, z0: &mut [f64; LANES], z1: &mut [f64; LANES], v0: f64, v1: f64) -> [f64; 2] {
        let (w0, w1) = (*z0, *z1);
        let (q, h, g) = (&self.q, &self.h, &self.g);
        // the first state of z[k+1]: its output, off the chain
        let mid: [f64; LANES] =
            std::array::from_fn(|b| self.p0[b] * w0[b] + self.p1[b] * w1[b] + g[0][b] * v0);
        // the inputs are summed first, off the chain
        *z0 = std::array::from_fn(|b| {
            q[0][b] * w0[b] + (q[1][b] * w1[b] + (h[0][b] * v0 + g[0][b] * v1))
        });
        *z1 = std::array::from_fn(|b| {
            q[3][b] * w1[b] + (q[2][b] * w0[b] + (h[1][b] * v0 + g[1][b] * v1))
        });
        [sum(&w0) + self.direct * v0, sum(&mid) + self.direct * v1]
    }
}

/// The sum of the lanes, pairwise (two lanes to an SSE register).
#[inline(always)]
fn sum(w: &[f64; LANES]) -> f64 {
    (w[0] + w[2]) + (w[1] + w[3])
}

/// The five-tap correction of the samples `w` (`w[2]` the centre).
fn tap(w: [f64; 5]) -> f64 {
    CORRECTION[0] * (w[0] + w[4]) + CORRECTION[1] * (w[1] + w[3]) + CORRECTION[2] * w[2]
}

/// `out[i] = v[start + i]`, the corrected record `v` of the non-empty `x`:
/// the taps applied to `x` with two zeros before it (at rest) and its
/// linear continuation after it.
pub(super) fn corrected(x: &[f64], start: usize, out: &mut [f64]) {
    let n = x.len();
    let last = x[n - 1];
    let slope = if n > 1 { last - x[n - 2] } else { 0.0 };
    let padded = |i: usize| match i {
        0 | 1 => 0.0,
        i if i < n + 2 => x[i - 2],
        i => last + slope * (i - n - 1) as f64,
    };
    let edge = |k: usize| tap(std::array::from_fn(|j| padded(k + j)));
    let end = start + out.len();
    // the windows of the record itself need no padding: centres 2..n-2
    let lo = start.max(2).min(end);
    let hi = end.min(n.saturating_sub(2)).max(lo);
    for k in start..lo {
        out[k - start] = edge(k);
    }
    if hi > lo {
        let windows = x[lo - 2..hi + 2].windows(5);
        for (o, w) in out[lo - start..hi - start].iter_mut().zip(windows) {
            *o = tap([w[0], w[1], w[2], w[3], w[4]]);
        }
    }
    for k in hi..end {
        out[k - start] = edge(k);
    }
}

/// [`Scan`] in four independent lanes.
#[derive(Debug, Default)]
struct Lanes {
    peak: [f64; 4],
    /// `x * 0` is 0 for a finite `x` and NaN otherwise: the sum stays 0
    /// exactly for a finite record.
    finite: [f64; 4],
}

impl Lanes {
    fn fold(&mut self, x: &[f64]) {
        let mut chunks = x.chunks_exact(4);
        for chunk in &mut chunks {
            for (lane, &v) in chunk.iter().enumerate() {
                self.take(lane, v);
            }
        }
        for (lane, &v) in chunks.remainder().iter().enumerate() {
            self.take(lane, v);
        }
    }

    #[inline(always)]
    fn take(&mut self, lane: usize, v: f64) {
        // NaN is ignored here and caught by `finite`
        if v.abs() > self.peak[lane] {
            self.peak[lane] = v.abs();
        }
        self.finite[lane] += v * 0.0;
    }

    fn finish(&self) -> Scan {
        Scan {
            peak: self.peak.into_iter().fold(0.0, f64::max),
            finite: self.finite.iter().all(|&s| s == 0.0),
        }
    }
}
