//! The modulus of a complex number held as two reals, for hot loops.
//!
//! libm's `hypot` is correctly rounded and guards every range, at 20-40 ns
//! a call; the eliminations call it once a row per frequency, where it was
//! a third of a ride integral. Here the common range squares directly and
//! only the extremes are scaled, and a comparison with a modulus needs no
//! square root at all.

/// `|re + j im|` within 2 ulp, without overflow or underflow: squared
/// directly while the larger part lies in `[1e-140, 1e140]` (the smaller
/// part's square is then either exact or below `1e-28` of the sum), scaled
/// by the larger part otherwise.
#[inline]
pub(crate) fn modulus(re: f64, im: f64) -> f64 {
    let (a, b) = (re.abs(), im.abs());
    let (big, small) = if a >= b { (a, b) } else { (b, a) };
    if (1e-140..=1e140).contains(&big) {
        (a * a + b * b).sqrt()
    } else if big == 0.0 || !big.is_finite() || small.is_nan() {
        // 0, inf or NaN, as hypot gives them
        if big.is_infinite() { big } else { big + small }
    } else {
        let r = small / big;
        big * (1.0 + r * r).sqrt()
    }
}

/// Whether `x > |re + j im|` for `x >= 0`, with a square root only when
/// `x` lies within a factor `sqrt 2` of the larger part.
#[inline]
pub(crate) fn exceeds_modulus(x: f64, re: f64, im: f64) -> bool {
    let big = re.abs().max(im.abs());
    if x <= big {
        false
    } else if x > big * std::f64::consts::SQRT_2 {
        !(re.is_nan() || im.is_nan())
    } else {
        x > modulus(re, im)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modulus_agrees_with_hypot_over_the_whole_range() {
        let mut next = crate::linalg::test_uniform(7);
        for _ in 0..20_000 {
            // exponents over the whole range, the two parts often far apart
            let (e1, e2) = (next() * 2800.0, next() * 2800.0);
            let re = next() * 2f64.powf(e1.clamp(-1074.0, 1023.0));
            let im = next() * 2f64.powf(e2.clamp(-1074.0, 1023.0));
            let (got, want) = (modulus(re, im), re.hypot(im));
            assert!(
                (got - want).abs() <= 4.0 * f64::EPSILON * want + f64::from_bits(2),
                "{re:e} {im:e}: {got:e} against {want:e}"
            );
            if want > 1e-300 && want < 1e300 {
                let x = want * (1.0 + next() * 1e-6);
                assert_eq!(exceeds_modulus(x, re, im), x > want, "{x:e} {re:e} {im:e}");
            }
        }
    }

    #[test]
    fn special_values_are_those_of_hypot() {
        for (re, im) in [
            (0.0, 0.0),
            (f64::INFINITY, 1.0),
            (1.0, f64::NEG_INFINITY),
            (f64::MAX, f64::MAX),
            (5e-324, 5e-324),
            (3.0, -4.0),
        ] {
            assert_eq!(
                modulus(re, im).to_bits(),
                re.hypot(im).to_bits(),
                "{re:e} {im:e}"
            );
        }
        assert!(modulus(f64::NAN, 1.0).is_nan());
        assert!(!exceeds_modulus(1.0, f64::NAN, 0.0));
        assert!(!exceeds_modulus(1.0, 0.0, 1.0));
        assert!(exceeds_modulus(1.0, 0.5, 0.5));
    }
}
