//! Exact power-of-two scaling, for sums and products whose terms would
//! overflow or underflow `f64` although the result is representable.

/// `2^k` for `-1022 <= k <= 1023` (a normal number, exact).
fn pow2(k: i32) -> f64 {
    debug_assert!((-1022..=1023).contains(&k));
    f64::from_bits(((i64::from(k) + 1023) as u64) << 52)
}

/// `x · 2^k`, exact unless the result overflows (to ±∞) or falls below the
/// normal range (rounded as the hardware rounds a subnormal).
pub(crate) fn ldexp(mut x: f64, mut k: i32) -> f64 {
    while k > 1000 {
        x *= pow2(1000);
        k -= 1000;
    }
    while k < -1000 {
        x *= pow2(-1000);
        k += 1000;
    }
    x * pow2(k)
}

/// The exponent `e` with `2^e <= |x| < 2^(e+1)` for a finite nonzero `x`
/// (subnormals included); 0 for zero and non-finite values.
pub(crate) fn exponent(x: f64) -> i32 {
    if x == 0.0 || !x.is_finite() {
        return 0;
    }
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 {
        // subnormal: scale into the normal range first (exact)
        exponent(x * pow2(64)) - 64
    } else {
        biased - 1023
    }
}

/// The mantissa and exponent of a finite nonzero `x`: `x = m · 2^e` with
/// `1 <= |m| < 2`; `(x, 0)` for zero or a non-finite value.
pub(crate) fn frexp(x: f64) -> (f64, i32) {
    let e = exponent(x);
    (ldexp(x, -e), e)
}

/// The square root of `m · 2^e` as a double (0 or ∞ when out of range).
pub(crate) fn sqrt_scaled(m: f64, e: i32) -> f64 {
    ldexp((m * f64::from(1 + e.rem_euclid(2))).sqrt(), e.div_euclid(2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaling_is_exact_across_the_range() {
        for x in [
            1.0,
            3.0,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            1e-310,
            -7.5e200,
        ] {
            let e = exponent(x);
            let m = ldexp(x, -e);
            assert!((1.0..2.0).contains(&m.abs()), "{x}: {m}");
            assert_eq!(ldexp(m, e).to_bits(), x.to_bits());
        }
        assert_eq!(ldexp(1.0, 1024).to_bits(), f64::INFINITY.to_bits());
        assert_eq!(ldexp(1.0, -1074).to_bits(), 5e-324_f64.to_bits());
        assert_eq!(ldexp(1.0, -1076).to_bits(), 0.0_f64.to_bits());
        assert_eq!(exponent(0.0), 0);
        assert_eq!(frexp(-6.0), (-1.5, 2));
        assert!(
            (sqrt_scaled(1.5, 2001) / (1.5 * 2f64.powi(1001)).sqrt() / 2f64.powi(500) - 1.0).abs()
                < 1e-15
        );
        assert!((sqrt_scaled(3.0, -2000) / 3f64.sqrt() / 2f64.powi(-1000) - 1.0).abs() < 1e-15);
    }
}
