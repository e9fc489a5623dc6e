//! Matrix arithmetic usable in `const fn` on column-major arrays
//! `[[f64; R]; C]` (nalgebra's `ArrayStorage` layout). Loops are `while`
//! because `for` is not allowed in `const fn`.

use nalgebra::{ArrayStorage, SMatrix};

/// Column-major `R x C` array: `m[column][row]`.
pub(crate) type Cols<const R: usize, const C: usize> = [[f64; R]; C];

/// The array wrapped as an nalgebra matrix.
pub(crate) const fn mat<const R: usize, const C: usize>(a: Cols<R, C>) -> SMatrix<f64, R, C> {
    SMatrix::from_array_storage(ArrayStorage(a))
}

/// `R x C` zeros.
pub(crate) const fn zeros<const R: usize, const C: usize>() -> Cols<R, C> {
    [[0.0; R]; C]
}

/// The `N x N` identity.
pub(crate) const fn identity<const N: usize>() -> Cols<N, N> {
    let mut a = [[0.0; N]; N];
    let mut i = 0;
    while i < N {
        a[i][i] = 1.0;
        i += 1;
    }
    a
}

/// `A B`.
pub(crate) const fn mul<const R: usize, const I: usize, const C: usize>(
    a: &Cols<R, I>,
    b: &Cols<I, C>,
) -> Cols<R, C> {
    let mut out = [[0.0; R]; C];
    let mut c = 0;
    while c < C {
        let mut k = 0;
        while k < I {
            let f = b[c][k];
            let mut r = 0;
            while r < R {
                out[c][r] += a[k][r] * f;
                r += 1;
            }
            k += 1;
        }
        c += 1;
    }
    out
}

/// `A' B`.
pub(crate) const fn tmul<const I: usize, const R: usize, const C: usize>(
    a: &Cols<I, R>,
    b: &Cols<I, C>,
) -> Cols<R, C> {
    let mut out = [[0.0; R]; C];
    let mut c = 0;
    while c < C {
        let mut r = 0;
        while r < R {
            let mut s = 0.0;
            let mut k = 0;
            while k < I {
                s += a[r][k] * b[c][k];
                k += 1;
            }
            out[c][r] = s;
            r += 1;
        }
        c += 1;
    }
    out
}

/// `A'`.
pub(crate) const fn transpose<const R: usize, const C: usize>(a: &Cols<R, C>) -> Cols<C, R> {
    let mut out = [[0.0; C]; R];
    let mut c = 0;
    while c < C {
        let mut r = 0;
        while r < R {
            out[r][c] = a[c][r];
            r += 1;
        }
        c += 1;
    }
    out
}

/// `alpha A + beta B`.
pub(crate) const fn axpby<const R: usize, const C: usize>(
    alpha: f64,
    a: &Cols<R, C>,
    beta: f64,
    b: &Cols<R, C>,
) -> Cols<R, C> {
    let mut out = [[0.0; R]; C];
    let mut c = 0;
    while c < C {
        let mut r = 0;
        while r < R {
            out[c][r] = alpha * a[c][r] + beta * b[c][r];
            r += 1;
        }
        c += 1;
    }
    out
}

/// `A + B`.
pub(crate) const fn add<const R: usize, const C: usize>(
    a: &Cols<R, C>,
    b: &Cols<R, C>,
) -> Cols<R, C> {
    axpby(1.0, a, 1.0, b)
}

/// `A - B`.
pub(crate) const fn sub<const R: usize, const C: usize>(
    a: &Cols<R, C>,
    b: &Cols<R, C>,
) -> Cols<R, C> {
    axpby(1.0, a, -1.0, b)
}

/// `s A`.
pub(crate) const fn scale<const R: usize, const C: usize>(s: f64, a: &Cols<R, C>) -> Cols<R, C> {
    let mut out = *a;
    let mut c = 0;
    while c < C {
        let mut r = 0;
        while r < R {
            out[c][r] *= s;
            r += 1;
        }
        c += 1;
    }
    out
}

/// `|A|` entrywise.
pub(crate) const fn abs<const R: usize, const C: usize>(a: &Cols<R, C>) -> Cols<R, C> {
    let mut out = *a;
    let mut c = 0;
    while c < C {
        let mut r = 0;
        while r < R {
            out[c][r] = out[c][r].abs();
            r += 1;
        }
        c += 1;
    }
    out
}

/// `(A + A') / 2`.
pub(crate) const fn symmetrize<const N: usize>(a: &Cols<N, N>) -> Cols<N, N> {
    let mut out = *a;
    let mut c = 0;
    while c < N {
        let mut r = c + 1;
        while r < N {
            let v = 0.5 * (a[c][r] + a[r][c]);
            out[c][r] = v;
            out[r][c] = v;
            r += 1;
        }
        c += 1;
    }
    out
}

/// The 1-norm (largest column sum of absolute values).
pub(crate) const fn norm1<const R: usize, const C: usize>(a: &Cols<R, C>) -> f64 {
    let mut best = 0.0;
    let mut c = 0;
    while c < C {
        let mut s = 0.0;
        let mut r = 0;
        while r < R {
            s += a[c][r].abs();
            r += 1;
        }
        if s > best || s.is_nan() {
            best = s;
        }
        c += 1;
    }
    best
}

/// Whether every entry is finite.
pub(crate) const fn all_finite<const R: usize, const C: usize>(a: &Cols<R, C>) -> bool {
    let mut c = 0;
    while c < C {
        let mut r = 0;
        while r < R {
            if !a[c][r].is_finite() {
                return false;
            }
            r += 1;
        }
        c += 1;
    }
    true
}

/// `M^-1 B` by Gaussian elimination with partial pivoting (the pivoting of
/// nalgebra's and LAPACK's LU); `None` when a pivot is zero or not finite.
pub(crate) const fn solve<const N: usize, const K: usize>(
    m: &Cols<N, N>,
    b: &Cols<N, K>,
) -> Option<Cols<N, K>> {
    let mut a = *m;
    let mut x = *b;
    let mut col = 0;
    while col < N {
        let mut best = col;
        let mut row = col + 1;
        while row < N {
            if a[col][row].abs() > a[col][best].abs() {
                best = row;
            }
            row += 1;
        }
        let pivot = a[col][best];
        if !pivot.is_finite() || pivot == 0.0 {
            return None;
        }
        if best != col {
            let mut j = 0;
            while j < N {
                let t = a[j][col];
                a[j][col] = a[j][best];
                a[j][best] = t;
                j += 1;
            }
            j = 0;
            while j < K {
                let t = x[j][col];
                x[j][col] = x[j][best];
                x[j][best] = t;
                j += 1;
            }
        }
        let mut r = col + 1;
        while r < N {
            let f = a[col][r] / pivot;
            if f != 0.0 {
                let mut j = col;
                while j < N {
                    a[j][r] -= f * a[j][col];
                    j += 1;
                }
                j = 0;
                while j < K {
                    x[j][r] -= f * x[j][col];
                    j += 1;
                }
            }
            r += 1;
        }
        col += 1;
    }
    let mut j = 0;
    while j < K {
        let mut i = N;
        while i > 0 {
            i -= 1;
            let mut s = x[j][i];
            let mut c = i + 1;
            while c < N {
                s -= a[c][i] * x[j][c];
                c += 1;
            }
            x[j][i] = s / a[i][i];
        }
        j += 1;
    }
    if all_finite(&x) { Some(x) } else { None }
}

/// The smallest pivot `d_i` of the `L D L'` factorization (no pivoting) of
/// the symmetric matrix `S` (absolute: callers state their own margin);
/// `-inf` when a pivot is not positive (the factorization stops there) or
/// not finite.
pub(crate) const fn ldlt_min_pivot<const N: usize>(s: &Cols<N, N>) -> f64 {
    // l[j][i] = L_ij for i > j; d[j] = D_jj
    let mut l = [[0.0; N]; N];
    let mut d = [0.0; N];
    let mut smallest = f64::INFINITY;
    let mut j = 0;
    while j < N {
        let mut dj = s[j][j];
        let mut k = 0;
        while k < j {
            dj -= l[k][j] * l[k][j] * d[k];
            k += 1;
        }
        if !dj.is_finite() || dj <= 0.0 {
            return f64::NEG_INFINITY;
        }
        d[j] = dj;
        if dj < smallest {
            smallest = dj;
        }
        let mut i = j + 1;
        while i < N {
            let mut v = s[j][i];
            let mut k = 0;
            while k < j {
                v -= l[k][i] * l[k][j] * d[k];
                k += 1;
            }
            l[j][i] = v / dj;
            i += 1;
        }
        j += 1;
    }
    smallest
}
