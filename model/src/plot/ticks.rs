//! Tick labels and the thinning of long records.

/// Points `(x[i], scale * y[i])`, thinned to at most about `max` points;
/// the last point is always kept, so a curve reaches the end of its window.
///
/// # Examples
///
/// ```
/// use lumped_model::plot::points;
///
/// // metres to millimetres, every second sample, the last one kept
/// let p = points(&[0.0, 1.0, 2.0, 3.0, 4.0], &[0.001; 5], 1e3, 2);
/// assert_eq!(p, [(0.0, 1.0), (3.0, 1.0), (4.0, 1.0)]);
/// ```
pub fn points(x: &[f64], y: &[f64], scale: f64, max: usize) -> Vec<(f64, f64)> {
    let last = x.len().min(y.len());
    let stride = last.div_ceil(max.max(1)).max(1);
    let mut p: Vec<(f64, f64)> = x[..last]
        .iter()
        .zip(&y[..last])
        .step_by(stride)
        .map(|(&a, &b)| (a, scale * b))
        .collect();
    if last > 0 && !(last - 1).is_multiple_of(stride) {
        p.push((x[last - 1], scale * y[last - 1]));
    }
    p
}

/// A tick label with the decimals the tick step `step` needs, `"0"` for
/// anything that rounds to zero (never `"-0"` or `"-0.0"`).
///
/// # Examples
///
/// ```
/// use lumped_model::plot::tick;
///
/// assert_eq!(tick(-0.04, 0.1), "0");
/// assert_eq!(tick(-0.5, 0.1), "-0.5");
/// assert_eq!(tick(250.0, 50.0), "250");
/// ```
pub fn tick(v: f64, step: f64) -> String {
    let decimals = if step > 0.0 && step.is_finite() {
        (-step.log10().floor()).clamp(0.0, 17.0) as usize
    } else {
        0
    };
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".to_owned()
    } else {
        s
    }
}

/// A tick label on a logarithmic axis: plain digits from 1e-3 to 1e4
/// (`"0.2"`, `"5"`, `"100"`), the exponent form outside (`"2e-6"`).
///
/// # Examples
///
/// ```
/// use lumped_model::plot::log_tick;
///
/// assert_eq!(log_tick(0.2), "0.2");
/// assert_eq!(log_tick(100.0), "100");
/// assert_eq!(log_tick(2e-6), "2e-6");
/// ```
pub fn log_tick(v: f64) -> String {
    if v <= 0.0 || !v.is_finite() {
        return "0".to_owned();
    }
    let e = v.log10().floor();
    if (-3.0..=4.0).contains(&e) {
        let decimals = (-e).max(0.0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.0e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_never_read_minus_zero() {
        assert_eq!(tick(-1e-17, 0.1), "0");
        assert_eq!(tick(0.25, 0.05), "0.25");
        assert_eq!(tick(3.0, f64::NAN), "3");
        assert_eq!(log_tick(-1.0), "0");
        assert_eq!(log_tick(5e4), "50000");
        assert_eq!(log_tick(5e5), "5e5");
    }

    #[test]
    fn points_keep_the_last_sample_and_the_shorter_length() {
        let p = points(&[0.0, 1.0, 2.0], &[1.0, 2.0], 2.0, 10);
        assert_eq!(p, [(0.0, 2.0), (1.0, 4.0)]);
        assert!(points(&[], &[], 1.0, 0).is_empty());
        let p = points(&[0.0, 1.0, 2.0, 3.0], &[0.0; 4], 1.0, 3);
        assert_eq!(p, [(0.0, 0.0), (2.0, 0.0), (3.0, 0.0)]);
    }
}
