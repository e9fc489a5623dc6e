//! Argument checks shared by every public entry point: shapes and finiteness.

use nalgebra::DMatrix;

use crate::{Error, Result};

/// Whether every entry of `m` is finite (the test of iterates inside the
/// algorithms; entry points use [`finite`], which says where).
pub(crate) fn all_finite(m: &DMatrix<f64>) -> bool {
    all_finite_values(m.as_slice())
}

/// Whether every value is finite, in one pass without branches: `v * 0` is
/// zero for a finite `v` and NaN otherwise, and eight independent sums of it
/// vectorize (a simulation checks its whole record with it).
pub(crate) fn all_finite_values(values: &[f64]) -> bool {
    const LANES: usize = 8;
    let chunks = values.chunks_exact(LANES);
    let rest = chunks.remainder();
    let mut sums = [0.0_f64; LANES];
    for chunk in chunks {
        for (sum, v) in sums.iter_mut().zip(chunk) {
            *sum += v * 0.0;
        }
    }
    rest.iter().all(|v| v.is_finite()) && sums.iter().all(|s| *s == 0.0)
}

/// Fails with [`Error::NonFinite`] at the first NaN or infinity of `m`.
pub(crate) fn finite(what: &'static str, m: &DMatrix<f64>) -> Result<()> {
    // One vectorized pass over the column-major storage; the position is
    // only worked out on failure.
    if all_finite_values(m.as_slice()) {
        return Ok(());
    }
    match m.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::NonFinite {
            what,
            row: index % m.nrows().max(1),
            col: index / m.nrows().max(1),
        }),
    }
}

/// Fails with [`Error::Shape`] unless `m` is `rows x cols`.
pub(crate) fn shape(what: &'static str, m: &DMatrix<f64>, rows: usize, cols: usize) -> Result<()> {
    if m.nrows() == rows && m.ncols() == cols {
        Ok(())
    } else {
        Err(Error::Shape {
            what,
            expected: format!("{rows}x{cols}"),
            rows: m.nrows(),
            cols: m.ncols(),
        })
    }
}

/// Fails with [`Error::Shape`] unless `m` is square; returns its order.
pub(crate) fn square(what: &'static str, m: &DMatrix<f64>) -> Result<usize> {
    if m.is_square() {
        Ok(m.nrows())
    } else {
        Err(Error::Shape {
            what,
            expected: "square".to_owned(),
            rows: m.nrows(),
            cols: m.ncols(),
        })
    }
}

/// Fails with [`Error::NotSymmetric`] when `m` departs from symmetry by more
/// than a relative tolerance of `1e-10 * max|m|` (plus an absolute floor).
pub(crate) fn symmetric(what: &'static str, m: &DMatrix<f64>) -> Result<()> {
    square(what, m)?;
    let scale = m.amax().max(f64::MIN_POSITIVE);
    let mut asymmetry = 0.0_f64;
    for i in 0..m.nrows() {
        for j in 0..i {
            asymmetry = asymmetry.max((m[(i, j)] - m[(j, i)]).abs());
        }
    }
    if asymmetry <= 1e-10 * scale {
        Ok(())
    } else {
        Err(Error::NotSymmetric { what, asymmetry })
    }
}

/// Fails with [`Error::InvalidArgument`] naming `name` unless `v` is positive and finite.
pub(crate) fn positive(name: &'static str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidArgument {
            name,
            reason: format!("must be positive and finite, got {v}"),
        })
    }
}

/// Fails with [`Error::InvalidArgument`] unless `ts` is a positive finite sampling time.
pub(crate) fn sampling_time(ts: f64) -> Result<()> {
    if ts.is_finite() && ts > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidArgument {
            name: "ts",
            reason: format!("sampling time must be positive and finite, got {ts}"),
        })
    }
}

/// Fails with [`Error::InvalidArgument`] (`"omega"`) at the first frequency
/// that is negative or not finite.
pub(crate) fn frequencies(omega: &[f64]) -> Result<()> {
    match omega.iter().position(|w| !(w.is_finite() && *w >= 0.0)) {
        None => Ok(()),
        Some(k) => Err(Error::InvalidArgument {
            name: "omega",
            reason: format!(
                "omega[{k}] = {}: frequencies must be finite and non-negative (rad/s)",
                omega[k]
            ),
        }),
    }
}

/// Fails with [`Error::InvalidArgument`] at the first index `>= len`.
pub(crate) fn indices(name: &'static str, indices: &[usize], len: usize) -> Result<()> {
    match indices.iter().find(|&&i| i >= len) {
        Some(bad) => Err(Error::InvalidArgument {
            name,
            reason: format!("index {bad} out of range for {len} {name}"),
        }),
        None => Ok(()),
    }
}

/// `m`, or [`Error::Unsupported`] when some entry of the result `what` is
/// not finite: the last check of an entry point whose finite inputs can
/// still overflow (`C A^-1 B` with `‖B‖` near `f64::MAX`).
pub(crate) fn overflow(what: &str, m: DMatrix<f64>) -> Result<DMatrix<f64>> {
    if all_finite(&m) {
        Ok(m)
    } else {
        Err(Error::Unsupported {
            reason: format!("{what} overflows f64"),
        })
    }
}

/// Checks the data of a linear-quadratic problem: `A` square (`n x n`), `B`
/// `n x m` with `m >= 1`, `Q` `n x n` and `R` `m x m` symmetric, all finite;
/// returns `(n, m)`.
pub(crate) fn lq_problem(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<(usize, usize)> {
    let n = square("A", a)?;
    let m = b.ncols();
    if m == 0 {
        return Err(Error::Shape {
            what: "B",
            expected: format!("{n}xm with m >= 1"),
            rows: b.nrows(),
            cols: 0,
        });
    }
    shape("B", b, n, m)?;
    shape("Q", q, n, n)?;
    shape("R", r, m, m)?;
    for (what, mat) in [("A", a), ("B", b), ("Q", q), ("R", r)] {
        finite(what, mat)?;
    }
    symmetric("Q", q)?;
    symmetric("R", r)?;
    Ok((n, m))
}

/// Most bytes one record may take: a simulated response, a generated test
/// signal (4 GiB). A bound that does not depend on the machine, so that a
/// program that runs on one runs on another; it admits 10^7 samples of a
/// 50-state system.
pub(crate) const MAX_RECORD_BYTES: u128 = 1 << 32;

/// An empty vector with room for `len` values of the record `what`, or
/// [`Error::TooLarge`] if the allocator refuses it (callers check their
/// budget against [`MAX_RECORD_BYTES`] first, so only a machine short of
/// memory gets here).
pub(crate) fn reserved(what: &'static str, len: usize) -> Result<Vec<f64>> {
    let mut data = Vec::new();
    data.try_reserve_exact(len).map_err(|_| Error::TooLarge {
        what,
        bytes: len as u128 * 8,
        limit: MAX_RECORD_BYTES,
        reason: "the allocator refused the buffer".to_owned(),
    })?;
    Ok(data)
}
