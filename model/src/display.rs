//! Number formatting shared by the `Display` impls of results: four
//! significant digits, fixed notation for magnitudes in `[1e-3, 1e5)` and
//! scientific notation outside, `∞` for infinities.

/// `x` with four significant digits: `1.234`, `0.01234`, `1.234e-5`, `∞`.
pub(crate) fn sig4(x: f64) -> String {
    if x.is_nan() {
        return "NaN".to_owned();
    }
    if x.is_infinite() {
        return if x > 0.0 { "∞" } else { "-∞" }.to_owned();
    }
    if x == 0.0 {
        return "0".to_owned();
    }
    // the exponent after rounding to four digits (0.0099999 is 1.000e-2)
    let scientific = format!("{x:.3e}");
    let exponent: i32 = scientific
        .rsplit('e')
        .next()
        .and_then(|e| e.parse().ok())
        .unwrap_or(0);
    if (-3..5).contains(&exponent) {
        let decimals = (3 - exponent).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        scientific
    }
}

/// `names` joined by `", "`, the first eight then `… (N in all)` when longer.
pub(crate) fn names(names: &[String]) -> String {
    const SHOWN: usize = 8;
    let head = names
        .iter()
        .take(SHOWN)
        .map(String::as_str)
        .collect::<Vec<_>>()
        .join(", ");
    if names.len() > SHOWN {
        format!("{head}, … ({} in all)", names.len())
    } else {
        head
    }
}

/// `"1 state"`, `"3 states"`: a count with its noun, `one` or `many`.
pub(crate) fn count(n: usize, one: &str, many: &str) -> String {
    if n == 1 {
        format!("1 {one}")
    } else {
        format!("{n} {many}")
    }
}

#[cfg(test)]
mod tests {
    use super::sig4;

    #[test]
    fn four_significant_digits() {
        assert_eq!(sig4(0.0), "0");
        assert_eq!(sig4(1.0), "1.000");
        assert_eq!(sig4(-12.3456), "-12.35");
        assert_eq!(sig4(0.0123456), "0.01235");
        assert_eq!(sig4(12345.6), "12346");
        assert_eq!(sig4(1.23456e-5), "1.235e-5");
        assert_eq!(sig4(f64::INFINITY), "∞");
        assert_eq!(sig4(0.00999999999), "0.01000");
        assert_eq!(sig4(99999.9), "1.000e5");
        assert_eq!(sig4(9.99996), "10.00");
    }
}
