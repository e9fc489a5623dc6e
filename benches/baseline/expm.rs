//! Matrix exponential by scaling and squaring with a diagonal Padé
//! approximant of degree 6 (Moler and Van Loan, "Nineteen dubious ways",
//! method 3): scale so that `||M||_inf / 2^s <= 1/2`, then square `s` times.

use nalgebra::SMatrix;

/// The 6 x 6 block `[[A, B], [0, 0]] ts` of the seat ZOH.
pub type M6 = SMatrix<f64, 6, 6>;

/// `exp(m)`; `None` if the Padé denominator is singular.
pub fn expm(m: &M6) -> Option<M6> {
    const Q: i32 = 6;
    let norm = m
        .row_iter()
        .map(|r| r.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let s = if norm > 0.5 {
        (norm / 0.5).log2().ceil() as i32
    } else {
        0
    };
    let a = m * 2f64.powi(-s);
    let id = M6::identity();
    let mut c = 0.5;
    let mut x = a;
    let mut num = id + a * c;
    let mut den = id - a * c;
    for k in 2..=Q {
        c *= f64::from(Q - k + 1) / f64::from(k * (2 * Q - k + 1));
        x = a * x;
        num += x * c;
        if k % 2 == 0 {
            den += x * c;
        } else {
            den -= x * c;
        }
    }
    let mut e = den.lu().solve(&num)?;
    for _ in 0..s {
        e = e * e;
    }
    Some(e)
}
