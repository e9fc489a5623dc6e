//! The frequency weightings of ISO 2631-1 and ISO 2631-4 as ISO 8041 defines
//! them: a product of second-order factors.

use std::f64::consts::FRAC_1_SQRT_2;

use nalgebra::{Complex, DMatrix};

use crate::StateSpace;
use crate::linalg::balance;
use crate::units::omega_of_hz;

/// A frequency weighting of ISO 2631-1:1997 (Annex A) or ISO 2631-4:2001
/// (`Wb`), with the parameters of ISO 8041:2005's table of frequency-weighting
/// parameters (the same values as ISO 2631-1:1997, Tables A.1 and A.2, and
/// ISO 2631-4:2001, Table A.1, except that ISO 8041 gives `Q1 = 1/√2`
/// exactly); frequencies in Hz:
///
/// | weighting | use | f1 | f2 | f3 | f4 | Q4 | f5 | Q5 | f6 | Q6 | K |
/// |---|---|---|---|---|---|---|---|---|---|---|---|
/// | `Wk` | vertical, seat, feet, recumbent (ISO 2631-1) | 0.4 | 100 | 12.5 | 12.5 | 0.63 | 2.37 | 0.91 | 3.35 | 0.91 | 1 |
/// | `Wd` | horizontal x, y (ISO 2631-1) | 0.4 | 100 | 2 | 2 | 0.63 | ∞ | – | ∞ | – | 1 |
/// | `Wf` | vertical, motion sickness (ISO 2631-1) | 0.08 | 0.63 | ∞ | 0.25 | 0.86 | 0.0625 | 0.80 | 0.10 | 0.80 | 1 |
/// | `Wb` | vertical, railway (ISO 2631-4) | 0.4 | 100 | 16 | 16 | 0.55 | 2.5 | 0.9 | 4 | 0.95 | 1.024 |
/// | `Wc` | seat back, x (ISO 2631-1) | 0.4 | 100 | 8 | 8 | 0.63 | ∞ | – | ∞ | – | 1 |
/// | `We` | rotation (ISO 2631-1) | 0.4 | 100 | 1 | 1 | 0.63 | ∞ | – | ∞ | – | 1 |
/// | `Wj` | vertical, head of a recumbent person (ISO 2631-1) | 0.4 | 100 | ∞ | ∞ | – | 3.75 | 0.91 | 5.32 | 0.91 | 1 |
///
/// With `ω_i = 2π f_i`, `Q1 = 1/√2` and `s = jω`, the weighting is
/// `W(s) = K Hh(s) Hl(s) Ht(s) Hs(s)` (ISO 8041:2005, 5.6; ISO 2631-1:1997,
/// A.2):
///
/// ```text
/// band limiting, high pass   Hh = s² / (s² + ω1 s/Q1 + ω1²)
/// band limiting, low pass    Hl = ω2² / (s² + ω2 s/Q1 + ω2²)
/// a-v transition             Ht = (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)
/// upward step                Hs = (1 + s/(Q5 ω5) + s²/ω5²) / (1 + s/(Q6 ω6) + s²/ω6²) · (ω5/ω6)²
/// ```
///
/// An infinite frequency drops its factor (`f3 = ∞`: numerator of `Ht` is 1;
/// `f4 = ∞`: no `Ht`; `f5 = f6 = ∞`: no `Hs`). The step is written in
/// ISO 8041's normalization, gain `(ω5/ω6)²` at 0 Hz and 1 at high
/// frequency. At the reference frequencies of ISO 8041:2005, Table 1, the
/// moduli are 0.8126 (`Wb`), 0.5145 (`Wc`), 0.1261 (`Wd`), 0.06287 (`We`),
/// 1.019 (`Wj`) at 100 rad/s, which the tests check.
///
/// # Examples
///
/// ```
/// use lumped_model::comfort::Weighting;
///
/// // ISO 8041:2005, Table 1: |Wd| = 0.1261 at the reference 100 rad/s
/// let w = Weighting::Wd.response(100.0 / (2.0 * std::f64::consts::PI));
/// assert!((w.norm() - 0.1261).abs() < 5e-5);
/// // the weighting is proportional to acceleration near its peak
/// assert!((Weighting::Wk.response(5.0).norm() - 1.0).abs() < 0.1);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Weighting {
    /// Vertical railway vibration, ISO 2631-4.
    Wb,
    /// Seat back, fore-and-aft (x), ISO 2631-1.
    Wc,
    /// Horizontal (x, y), ISO 2631-1.
    Wd,
    /// Rotational vibration, ISO 2631-1.
    We,
    /// Motion sickness, vertical, ISO 2631-1.
    Wf,
    /// Vertical at the head of a recumbent person, ISO 2631-1.
    Wj,
    /// Vertical (z), seat, feet and recumbent, ISO 2631-1.
    Wk,
}

/// The parameters of one weighting (frequencies in Hz, `None` for ∞).
#[derive(Debug, Clone, Copy)]
struct Parameters {
    f1: f64,
    f2: f64,
    f3: Option<f64>,
    transition: Option<(f64, f64)>,
    step: Option<((f64, f64), (f64, f64))>,
    k: f64,
}

/// One second-order factor `(b2 s² + b1 s + b0) / (s² + a1 s + a0)`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Section {
    pub(super) num: [f64; 3],
    pub(super) den: [f64; 2],
}

/// Above this `|s|` (rad/s) a factor is evaluated in `1/s`: `s²` would
/// overflow beyond about `1e154`, and the two forms agree to rounding here.
const LARGE_S: f64 = 1e50;

impl Section {
    fn at(&self, s: Complex<f64>) -> Complex<f64> {
        let [b2, b1, b0] = self.num;
        let [a1, a0] = self.den;
        if s.norm() <= LARGE_S {
            (s * s * b2 + s * b1 + b0) / (s * s + s * a1 + a0)
        } else {
            // numerator and denominator divided by s² (r² may underflow to 0,
            // where it is negligible)
            // 1/s = conj(s) / |s|², without forming |s|² (inv() does)
            let n = s.norm();
            let r = s.conj().unscale(n).unscale(n);
            (r * r * b0 + r * b1 + b2) / (r * r * a0 + r * a1 + 1.0)
        }
    }
}

impl Weighting {
    /// Every weighting, in the order of the enum.
    pub const ALL: [Weighting; 7] = [
        Weighting::Wb,
        Weighting::Wc,
        Weighting::Wd,
        Weighting::We,
        Weighting::Wf,
        Weighting::Wj,
        Weighting::Wk,
    ];

    fn parameters(self) -> Parameters {
        let band = |f3: Option<f64>, transition, step, k| Parameters {
            f1: 0.4,
            f2: 100.0,
            f3,
            transition,
            step,
            k,
        };
        match self {
            Weighting::Wk => band(
                Some(12.5),
                Some((12.5, 0.63)),
                Some(((2.37, 0.91), (3.35, 0.91))),
                1.0,
            ),
            Weighting::Wd => band(Some(2.0), Some((2.0, 0.63)), None, 1.0),
            Weighting::Wb => band(
                Some(16.0),
                Some((16.0, 0.55)),
                Some(((2.5, 0.9), (4.0, 0.95))),
                1.024,
            ),
            Weighting::Wc => band(Some(8.0), Some((8.0, 0.63)), None, 1.0),
            Weighting::We => band(Some(1.0), Some((1.0, 0.63)), None, 1.0),
            Weighting::Wj => band(None, None, Some(((3.75, 0.91), (5.32, 0.91))), 1.0),
            Weighting::Wf => Parameters {
                f1: 0.08,
                f2: 0.63,
                f3: None,
                transition: Some((0.25, 0.86)),
                step: Some(((0.0625, 0.80), (0.10, 0.80))),
                k: 1.0,
            },
        }
    }

    /// The second-order factors of the weighting and its gain `K`.
    pub(super) fn sections(self) -> (Vec<Section>, f64) {
        let p = self.parameters();
        let (w1, w2) = (omega_of_hz(p.f1), omega_of_hz(p.f2));
        let mut sections = vec![
            Section {
                num: [1.0, 0.0, 0.0],
                den: [w1 / FRAC_1_SQRT_2, w1 * w1],
            },
            Section {
                num: [0.0, 0.0, w2 * w2],
                den: [w2 / FRAC_1_SQRT_2, w2 * w2],
            },
        ];
        if let Some((f4, q4)) = p.transition {
            let w4 = omega_of_hz(f4);
            // (1 + s/ω3) ω4² / (s² + ω4 s/Q4 + ω4²)
            let b1 = p.f3.map_or(0.0, |f3| w4 * w4 / omega_of_hz(f3));
            sections.push(Section {
                num: [0.0, b1, w4 * w4],
                den: [w4 / q4, w4 * w4],
            });
        }
        if let Some(((f5, q5), (f6, q6))) = p.step {
            let (w5, w6) = (omega_of_hz(f5), omega_of_hz(f6));
            // (s² + ω5 s/Q5 + ω5²) / (s² + ω6 s/Q6 + ω6²)
            sections.push(Section {
                num: [1.0, w5 / q5, w5 * w5],
                den: [w6 / q6, w6 * w6],
            });
        }
        (sections, p.k)
    }

    /// The upper band-limiting frequency `f2` (Hz).
    pub(super) fn f2(self) -> f64 {
        self.parameters().f2
    }

    /// The complex value of the analog weighting at `f_hz` (`W(j 2π f)`,
    /// dimensionless, acceleration in and weighted acceleration out).
    ///
    /// A non-finite `f_hz` gives a non-finite value; every finite one a
    /// finite value (far above the band, the factors are evaluated in
    /// `1/s`, so `s²` does not overflow; a modulus below `f64`'s range is 0).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::comfort::Weighting;
    ///
    /// // the high pass removes a constant acceleration
    /// assert_eq!(Weighting::Wk.response(0.0).norm(), 0.0);
    /// // and a negative frequency gives the conjugate
    /// let (p, m) = (Weighting::Wf.response(0.2), Weighting::Wf.response(-0.2));
    /// assert!((p - m.conj()).norm() < 1e-15);
    /// ```
    pub fn response(self, f_hz: f64) -> Complex<f64> {
        let s = Complex::new(0.0, omega_of_hz(f_hz));
        let (sections, k) = self.sections();
        sections
            .iter()
            .fold(Complex::new(k, 0.0), |acc, section| acc * section.at(s))
    }

    /// A continuous state-space realization of the weighting, one input
    /// (acceleration) named `in` and one output (weighted acceleration)
    /// named as the weighting (`Wk`, `Wd`, ...), states `Wk.x0, Wk.x1, ...`,
    /// `D = 0`: it can be [`connect`](crate::connect)ed after a loop's
    /// output, or discretized into a sampled-data loop.
    ///
    /// The factors are realized in series (high pass, low pass, transition,
    /// step), each in controllable form, and the states are then balanced by
    /// an exact power-of-two diagonal similarity (Parlett–Reinsch with `B`
    /// and `C`, as SLICOT's TB01ID), which brings entries of sizes from
    /// `ω2² ≈ 4e5` down to comparable norms. Order 6 (`Wc`, `Wd`, `We`, `Wj`)
    /// or 8 (`Wb`, `Wf`, `Wk`).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::comfort::Weighting;
    ///
    /// let sys = Weighting::Wk.state_space();
    /// assert_eq!((sys.n_states(), sys.n_inputs(), sys.n_outputs()), (8, 1, 1));
    /// assert!(sys.poles()?.iter().all(|p| p.re < 0.0));
    /// assert_eq!((sys.input_names(), sys.output_names()), (&["in".to_owned()][..], &["Wk".to_owned()][..]));
    /// assert_eq!(sys.state_names()[7], "Wk.x7");
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn state_space(self) -> StateSpace {
        let (sections, k) = self.sections();
        let n = 2 * sections.len();
        let mut a = DMatrix::zeros(n, n);
        let mut b = DMatrix::zeros(n, 1);
        // The input of section i is the output of section i-1: `c_prev x_prev`
        // (every section but the first has a strictly proper predecessor,
        // since only the high pass has b2 != 0 and the step comes last).
        let mut upstream = DMatrix::<f64>::zeros(1, n);
        let mut feedthrough = k;
        for (i, section) in sections.iter().enumerate() {
            let r = 2 * i;
            let [b2, b1, b0] = section.num;
            let [a1, a0] = section.den;
            a[(r, r + 1)] = 1.0;
            a[(r + 1, r)] = -a0;
            a[(r + 1, r + 1)] = -a1;
            // x' = A_i x + e2 u_i with u_i = upstream x + feedthrough u
            for j in 0..n {
                a[(r + 1, j)] += upstream[(0, j)];
            }
            b[(r + 1, 0)] = feedthrough;
            // y_i = (b0 - b2 a0) x1 + (b1 - b2 a1) x2 + b2 u_i
            let mut out = upstream.scale(b2);
            out[(0, r)] += b0 - b2 * a0;
            out[(0, r + 1)] += b1 - b2 * a1;
            upstream = out;
            feedthrough *= b2;
        }
        let mut c = upstream;
        balance(&mut a, &mut b, &mut c);
        let sys = StateSpace::unchecked(a, b, c, DMatrix::from_element(1, 1, feedthrough));
        let name = format!("{self:?}");
        let states: Vec<String> = (0..n).map(|i| format!("{name}.x{i}")).collect();
        // the names are unique and of the right counts: this cannot fail
        sys.clone()
            .with_names(states, ["in"], [name.as_str()])
            .unwrap_or(sys)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_realization_has_the_product_response() {
        for w in Weighting::ALL {
            let sys = w.state_space();
            let n = sys.n_states();
            for f in [0.01, 0.1, 0.5, 1.0, 4.0, 16.0, 80.0, 400.0] {
                let s = Complex::new(0.0, omega_of_hz(f));
                let a = sys.a.map(|v| Complex::new(v, 0.0));
                let b = sys.b.map(|v| Complex::new(v, 0.0));
                let lhs = DMatrix::<Complex<f64>>::identity(n, n) * s - a;
                let x = lhs.lu().solve(&b).expect("no pole on the imaginary axis");
                let h = (sys.c.map(|v| Complex::new(v, 0.0)) * x)[(0, 0)] + sys.d[(0, 0)];
                let exact = w.response(f);
                assert!(
                    (h - exact).norm() <= 1e-12 * exact.norm(),
                    "{w:?} at {f} Hz"
                );
            }
        }
    }
}
