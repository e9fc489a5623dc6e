//! W2 and the seat half of W5 at fixed size: ZOH of the paper's seat
//! realization, integral augmentation, DLQR, pole placement at the plant
//! zeros, and the 20,000-step closed-loop step response with its metrics
//! computed on the fly (no response buffer, no allocation at all).

use nalgebra::{Complex, SMatrix, SVector};

use super::{dare, expm::expm, vehicle};
use crate::common::{
    self, EXTRA_POLES, LQR_Q, LQR_R, Metrics, MetricsAcc, STEP_M, STEP_SAMPLES, TS,
};

/// Augmented state matrix `[Ad 0; ts*C 1]`.
pub type M5 = SMatrix<f64, 5, 5>;
/// State-feedback gain on the augmented state (`u = -K x_a`).
pub type Gain = SMatrix<f64, 1, 5>;

/// The sampled seat plant and its integral augmentation.
#[derive(Debug, Clone)]
pub struct Seat {
    /// ZOH state matrix.
    pub ad: SMatrix<f64, 4, 4>,
    /// ZOH input matrix, inputs `[u, U]`.
    pub bd: SMatrix<f64, 4, 2>,
    /// Output row `Y1`.
    pub c: SMatrix<f64, 1, 4>,
    /// Augmented state matrix.
    pub aa: M5,
    /// Augmented input matrix.
    pub ba: SMatrix<f64, 5, 2>,
}

/// A controller and its step response.
#[derive(Debug, Clone, Copy)]
pub struct Design {
    /// The gain.
    pub gain: Gain,
    /// Step metrics of `Y1` for the floor step.
    pub metrics: Metrics,
}

/// ZOH through `exp([[A, B], [0, 0]] ts)`, then the augmentation.
pub fn discretize() -> Option<Seat> {
    let (a, b, c) = common::seat_plant_rows();
    let mut block = SMatrix::<f64, 6, 6>::zeros();
    for i in 0..4 {
        for j in 0..4 {
            block[(i, j)] = a[4 * i + j] * TS;
        }
        for j in 0..2 {
            block[(i, 4 + j)] = b[2 * i + j] * TS;
        }
    }
    let e = expm(&block)?;
    let ad: SMatrix<f64, 4, 4> = e.fixed_view::<4, 4>(0, 0).into_owned();
    let bd: SMatrix<f64, 4, 2> = e.fixed_view::<4, 2>(0, 4).into_owned();
    let c = SMatrix::<f64, 1, 4>::from_row_slice(&c);
    let mut aa = M5::zeros();
    aa.fixed_view_mut::<4, 4>(0, 0).copy_from(&ad);
    aa.fixed_view_mut::<1, 4>(4, 0).copy_from(&(c * TS));
    aa[(4, 4)] = 1.0;
    let mut ba = SMatrix::<f64, 5, 2>::zeros();
    ba.fixed_view_mut::<4, 2>(0, 0).copy_from(&bd);
    Some(Seat { ad, bd, c, aa, ba })
}

/// Closed-loop response of `Y1` to the floor step, `STEP_SAMPLES` samples.
pub fn step(seat: &Seat, gain: &Gain) -> Metrics {
    let bu = seat.ba.column(0).into_owned();
    let bw = seat.ba.column(1) * STEP_M;
    let acl = seat.aa - bu * gain;
    let mut ca = SMatrix::<f64, 1, 5>::zeros();
    ca.fixed_view_mut::<1, 4>(0, 0).copy_from(&seat.c);
    let mut x = SVector::<f64, 5>::zeros();
    let mut acc = MetricsAcc::new();
    for _ in 0..STEP_SAMPLES {
        acc.push(ca.dot(&x.transpose()));
        x = acl * x + bw;
    }
    acc.finish()
}

/// W2: ZOH, augmentation, DLQR, step response and metrics.
pub fn w2() -> Option<Design> {
    let seat = discretize()?;
    lqr_design(&seat)
}

/// DLQR gain with the fixed weights.
pub fn lqr_gain(seat: &Seat) -> Option<Gain> {
    let q = M5::from_diagonal(&SVector::from(LQR_Q));
    let bu = seat.ba.fixed_view::<5, 1>(0, 0).into_owned();
    let (_, gain) = dare::dlqr(&seat.aa, &bu, &q, LQR_R)?;
    Some(gain)
}

fn lqr_design(seat: &Seat) -> Option<Design> {
    let gain = lqr_gain(seat)?;
    Some(Design {
        gain,
        metrics: step(seat, &gain),
    })
}

/// Zeros of the sampled plant from `u` to `Y1`. The relative degree is one
/// (`C Bu != 0`), so they are the eigenvalues of the zero dynamics
/// `(I - Bu C / (C Bu)) Ad` other than the one at the origin.
pub fn zeros(seat: &Seat) -> Option<[Complex<f64>; 3]> {
    let bu = seat.bd.column(0);
    let cb = (seat.c * bu)[(0, 0)];
    if cb.abs() <= f64::MIN_POSITIVE {
        return None;
    }
    let p = SMatrix::<f64, 4, 4>::identity() - bu * seat.c / cb;
    let mut eig: [Complex<f64>; 4] = (p * seat.ad).complex_eigenvalues().into();
    eig.sort_unstable_by(|a, b| b.norm().total_cmp(&a.norm()));
    Some([eig[0], eig[1], eig[2]])
}

/// Single-input pole placement: `K (p I - A)^-1 b = -1` at every closed-loop
/// pole `p` (the characteristic polynomial of `A - b K` is
/// `det(zI - A) (1 + K (zI - A)^-1 b)`); a complex pair gives the real and
/// imaginary parts of one of them. No controllability matrix is formed.
pub fn place(a: &M5, b: &SVector<f64, 5>, poles: &[Complex<f64>; 5]) -> Option<Gain> {
    let ac = a.map(|x| Complex::new(x, 0.0));
    let bc = b.map(|x| Complex::new(x, 0.0));
    let mut rows = M5::zeros();
    let mut rhs = SVector::<f64, 5>::zeros();
    let mut filled = 0;
    let tiny = 1e-12;
    for p in poles {
        if p.im < -tiny {
            continue;
        }
        let shifted = SMatrix::<Complex<f64>, 5, 5>::identity() * *p - ac;
        let v = shifted.lu().solve(&bc)?;
        if filled == 5 {
            return None;
        }
        rows.set_row(filled, &v.map(|z| z.re).transpose());
        rhs[filled] = -1.0;
        filled += 1;
        if p.im > tiny {
            if filled == 5 {
                return None;
            }
            rows.set_row(filled, &v.map(|z| z.im).transpose());
            filled += 1;
        }
    }
    if filled != 5 {
        return None;
    }
    Some(rows.lu().solve(&rhs)?.transpose())
}

/// The paper's closed-loop poles: the plant zeros and 0.9992, 0.5.
pub fn paper_poles(zeros: &[Complex<f64>; 3]) -> [Complex<f64>; 5] {
    [
        zeros[0],
        zeros[1],
        zeros[2],
        Complex::new(EXTRA_POLES[0], 0.0),
        Complex::new(EXTRA_POLES[1], 0.0),
    ]
}

/// The whole W5 pipeline at fixed size.
#[derive(Debug, Clone)]
pub struct Pipeline {
    /// W1.
    pub modal: vehicle::Modal,
    /// DLQR design (W2).
    pub lqr: Design,
    /// Plant zeros from `u` to `Y1`.
    pub zeros: [Complex<f64>; 3],
    /// The paper's pole-placement design.
    pub place: Design,
}

/// W5: W1 + W2 + pole placement at the plant zeros and 0.9992, 0.5.
pub fn w5() -> Option<Pipeline> {
    let modal = vehicle::w1()?;
    let seat = discretize()?;
    let lqr = lqr_design(&seat)?;
    let zeros = zeros(&seat)?;
    let poles = paper_poles(&zeros);
    let bu = seat.ba.column(0).into_owned();
    let gain = place(&seat.aa, &bu, &poles)?;
    let place = Design {
        gain,
        metrics: step(&seat, &gain),
    };
    Some(Pipeline {
        modal,
        lqr,
        zeros,
        place,
    })
}
