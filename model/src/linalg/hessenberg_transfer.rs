//! The transfer matrix `C (sI - A)^-1 B + D` at many points `s`, from one
//! balancing and Hessenberg reduction of `A`: each evaluation is an `O(n^2)`
//! elimination of the Hessenberg matrix `sI - H` per input or output.
//! Used by the frequency response, the H-infinity norm and the margins.

use nalgebra::{Complex, DMatrix, Hessenberg};

use super::modulus::{exceeds_modulus, modulus};
use super::{balance, power_of_two_near};

/// A system with `A` in upper Hessenberg form, scaled by a power of two
/// `scale` when its entries are far from one: `G(s) = C~ (s/scale I - H)^-1
/// B~/scale + D`.
///
/// For a discrete system the form is that of `A - I` (formed exactly from
/// `A`), and the variable is `z - 1`: `zI - A = (z - 1) I - (A - I)`, so that
/// near `z = 1` (a fast sampling, `A = I + O(ts)`) neither `z` nor `A`
/// rounds away the digits the difference carries.
pub(crate) struct HessenbergForm {
    n: usize,
    /// `H` row-major, so that row operations run over contiguous memory.
    h: Vec<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
    scale: f64,
    /// `sum_j |H_ij|` of each row: with `|s|` the size of the terms of row
    /// `i` of `sI - H`, against which its pivot is judged.
    row_sums: Vec<f64>,
}

/// Scratch space of one solve, reused across frequencies. Real and
/// imaginary parts are kept apart, so that the row operations vectorize.
pub(crate) struct Workspace {
    /// Rows of `U` (row-major `n x n`, upper triangle); only the
    /// column-by-column solve stores them.
    u_re: Vec<f64>,
    u_im: Vec<f64>,
    /// The row being eliminated (it carries the fill of earlier steps).
    a_re: Vec<f64>,
    a_im: Vec<f64>,
    /// Right-hand side rows, then the solution (row-major `n x m`).
    x_re: Vec<f64>,
    x_im: Vec<f64>,
    /// The size of the terms of each row of `U` (the column solve), and of
    /// the row being eliminated (the last entry, both solves).
    u_scale: Vec<f64>,
    /// The right-hand side of the row being eliminated.
    r_re: Vec<f64>,
    r_im: Vec<f64>,
    /// Partial sums of the forward substitution `U^T w_i = c_i`, one row
    /// of length `n` per output (row-major `p x n`).
    acc_re: Vec<f64>,
    acc_im: Vec<f64>,
    /// `C~ (sI - H)^-1 B~` of the row-by-row solve (row-major `p x m`).
    y_re: Vec<f64>,
    y_im: Vec<f64>,
}

impl Workspace {
    /// For `n` states, `m` inputs and `p` outputs, solved by rows
    /// ([`HessenbergForm::solve_rows`]) or by columns.
    fn new(n: usize, m: usize, p: usize, rows: bool) -> Self {
        let (u, x, acc) = if rows {
            (0, 0, p * n)
        } else {
            (n * n, n * m, 0)
        };
        Self {
            u_re: vec![0.0; u],
            u_im: vec![0.0; u],
            a_re: vec![0.0; n],
            a_im: vec![0.0; n],
            x_re: vec![0.0; x],
            x_im: vec![0.0; x],
            u_scale: vec![0.0; n + 1],
            r_re: vec![0.0; m],
            r_im: vec![0.0; m],
            acc_re: vec![0.0; acc],
            acc_im: vec![0.0; acc],
            y_re: vec![0.0; p * m],
            y_im: vec![0.0; p * m],
        }
    }
}

/// The system the transfer forms work on (see [`scaled_and_balanced`]):
/// `C (sI - A)^-1 B` here is the transfer at `s / scale`.
pub(crate) struct Scaled {
    pub(crate) a: DMatrix<f64>,
    pub(crate) b: DMatrix<f64>,
    pub(crate) c: DMatrix<f64>,
    pub(crate) scale: f64,
}

/// `A` (`A - I` with `discrete`) and `B` divided by `scale`, a power of
/// two, when the entries of `A` lie beyond `2^+-500` (ordinary systems
/// keep every bit), then balanced: formed once for both transfer forms.
pub(crate) fn scaled_and_balanced(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
    discrete: bool,
) -> Scaled {
    let n = a.nrows();
    let mut a = a.clone();
    if discrete {
        for i in 0..n {
            a[(i, i)] -= 1.0;
        }
    }
    let amax = a.amax();
    let scale = if (2f64.powi(-500)..=2f64.powi(500)).contains(&amax) {
        1.0
    } else {
        power_of_two_near(amax)
    };
    let (mut a, mut b, mut c) = (a / scale, b / scale, c.clone());
    balance(&mut a, &mut b, &mut c);
    Scaled { a, b, c, scale }
}

impl HessenbergForm {
    /// Balances and reduces the checked system `(A, B, C, D)`; `discrete`
    /// takes the form of `A - I`.
    pub(crate) fn new(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        c: &DMatrix<f64>,
        d: &DMatrix<f64>,
        discrete: bool,
    ) -> Self {
        Self::from_scaled(scaled_and_balanced(a, b, c, discrete), d)
    }

    /// Reduces a system already scaled and balanced.
    pub(crate) fn from_scaled(scaled: Scaled, d: &DMatrix<f64>) -> Self {
        let Scaled { a, b, c, scale } = scaled;
        let n = a.nrows();
        let (h, b, c) = if n == 0 {
            (a, b, c)
        } else {
            let (q, h) = Hessenberg::new(a).unpack();
            (h, q.transpose() * b, c * q)
        };
        let mut row_major = vec![0.0; n * n];
        for i in 0..n {
            // below the subdiagonal H is zero (Householder leaves rounding-free zeros)
            for j in i.saturating_sub(1)..n {
                row_major[i * n + j] = h[(i, j)];
            }
        }
        let row_sums = (0..n)
            .map(|i| {
                row_major[i * n..(i + 1) * n]
                    .iter()
                    .map(|v| v.abs())
                    .sum::<f64>()
            })
            .collect();
        Self {
            n,
            row_sums,
            h: row_major,
            b,
            c,
            d: d.clone(),
            scale,
        }
    }

    /// Scratch space for [`transfer`](Self::transfer) on this system.
    pub(crate) fn workspace(&self) -> Workspace {
        let (m, p) = (self.b.ncols(), self.c.nrows());
        Workspace::new(self.n, m, p, p <= m)
    }

    /// `C~ (s/scale I - H)^-1 B~ + D`, or `None` when `sI - A` is singular to
    /// working precision; for a discrete system `s` is `z - 1` (see
    /// `z_minus_one` of the frequency response).
    ///
    /// With no more outputs than inputs the rows of `C~ (sI - H)^-1` are
    /// found in the same pass as the elimination ([`solve_rows`](Self::solve_rows),
    /// `U` never stored); otherwise the columns of `(sI - H)^-1 B~`
    /// ([`solve_columns`](Self::solve_columns)). Either costs `O(n^2)` per
    /// output or input, whichever are fewer.
    pub(crate) fn transfer(
        &self,
        s: Complex<f64>,
        work: &mut Workspace,
    ) -> Option<DMatrix<Complex<f64>>> {
        let (m, p) = (self.b.ncols(), self.c.nrows());
        let mut out = vec![Complex::new(0.0, 0.0); p * m];
        self.transfer_into(s, work, &mut out)
            .then(|| DMatrix::from_fn(p, m, |i, j| out[i * m + j]))
    }

    /// [`transfer`](Self::transfer) into `out` (row-major `p x m`), without
    /// allocating; `false` when `sI - A` is singular to working precision.
    pub(crate) fn transfer_into(
        &self,
        s: Complex<f64>,
        work: &mut Workspace,
        out: &mut [Complex<f64>],
    ) -> bool {
        let (m, p) = (self.b.ncols(), self.c.nrows());
        if p <= m {
            if self.solve_rows(s / self.scale, work).is_none() {
                return false;
            }
        } else {
            if self.solve_columns(s / self.scale, work).is_none() {
                return false;
            }
            self.output_of_columns(work);
        }
        let (y_re, y_im) = (&work.y_re, &work.y_im);
        for i in 0..p {
            for j in 0..m {
                out[i * m + j] = Complex::new(self.d[(i, j)] + y_re[i * m + j], y_im[i * m + j]);
            }
        }
        true
    }

    /// `Y = C~ X` from the columns `X` of [`solve_columns`](Self::solve_columns).
    fn output_of_columns(&self, work: &mut Workspace) {
        let (n, m, p) = (self.n, self.b.ncols(), self.c.nrows());
        for i in 0..p {
            for j in 0..m {
                let (mut re, mut im) = (0.0, 0.0);
                for k in 0..n {
                    let c = self.c[(i, k)];
                    re += c * work.x_re[k * m + j];
                    im += c * work.x_im[k * m + j];
                }
                (work.y_re[i * m + j], work.y_im[i * m + j]) = (re, im);
            }
        }
    }

    /// The row being eliminated starts as row 0 of `sI - H`, its right-hand
    /// side as row 0 of `B~` (`n > 0`).
    fn start_elimination(&self, s: Complex<f64>, w: &mut Workspace) {
        for (a, &v) in w.a_re.iter_mut().zip(&self.h[..self.n]) {
            *a = -v;
        }
        w.a_im.fill(0.0);
        w.a_re[0] += s.re;
        w.a_im[0] += s.im;
        for r in 0..self.b.ncols() {
            w.r_re[r] = self.b[(0, r)];
            w.r_im[r] = 0.0;
        }
    }

    /// Solves for `Y = C~ (s I - H)^-1 B~` into `work.y_re`, `work.y_im`
    /// (row-major `p x m`) in one pass of the elimination of
    /// [`solve_columns`](Self::solve_columns), `L^-1 (sI - H) = U`.
    ///
    /// `Y = W^T Z` with `Z = L^-1 B~` and `U^T W = C~^T`. Row `k` of `U` and
    /// of `Z` are final at step `k` of the elimination, and so is the `k`-th
    /// entry of each `w_i` in the forward substitution `U^T w_i = c_i`; the
    /// substitution's partial sums are updated with row `k` while it is in
    /// cache, and `U` is never stored or read back. The same pivots and the
    /// same singularity test as the column solve.
    fn solve_rows(&self, s: Complex<f64>, work: &mut Workspace) -> Option<()> {
        let (n, m, p) = (self.n, self.b.ncols(), self.c.nrows());
        let w = work;
        w.y_re.fill(0.0);
        w.y_im.fill(0.0);
        if n == 0 {
            return Some(());
        }
        let h = &self.h;
        let (floor, size_s) = (n as f64 * f64::EPSILON, s.re.abs() + s.im.abs());
        let row = |i: usize| self.row_sums[i] + size_s;
        // the size of the terms of the row being eliminated
        let mut scale = row(0);
        self.start_elimination(s, w);
        w.acc_re.fill(0.0);
        w.acc_im.fill(0.0);
        for k in 0..n {
            let (ak_re, ak_im) = (w.a_re[k], w.a_im[k]);
            let next = if k + 1 < n {
                Some(&h[(k + 1) * n..(k + 2) * n])
            } else {
                None
            };
            let sub = next.map_or(0.0, |next| -next[k]);
            if let Some(next) = next.filter(|_| exceeds_modulus(sub.abs(), ak_re, ak_im)) {
                // the next row of sI - H is row k of U: -H[k + 1, j], plus s
                // at j = k + 1; its right-hand side is B~[k + 1, :]
                if sub.abs() <= floor * row(k + 1) || sub.is_nan() {
                    return None;
                }
                for i in 0..p {
                    let acc_re = &mut w.acc_re[i * n..(i + 1) * n];
                    let acc_im = &mut w.acc_im[i * n..(i + 1) * n];
                    let (wk_re, wk_im) = ((self.c[(i, k)] - acc_re[k]) / sub, -acc_im[k] / sub);
                    for ((ar, ai), &v) in acc_re[k + 1..]
                        .iter_mut()
                        .zip(&mut acc_im[k + 1..])
                        .zip(&next[k + 1..])
                    {
                        *ar -= v * wk_re;
                        *ai -= v * wk_im;
                    }
                    acc_re[k + 1] += s.re * wk_re - s.im * wk_im;
                    acc_im[k + 1] += s.re * wk_im + s.im * wk_re;
                    for r in 0..m {
                        let z = self.b[(k + 1, r)];
                        w.y_re[i * m + r] += wk_re * z;
                        w.y_im[i * m + r] += wk_im * z;
                    }
                }
                // the row being eliminated loses l = a_k / sub of it
                let (l_re, l_im) = (ak_re / sub, ak_im / sub);
                scale = scale.max(modulus(l_re, l_im) * row(k + 1));
                for ((ar, ai), &v) in w.a_re[k + 1..]
                    .iter_mut()
                    .zip(&mut w.a_im[k + 1..])
                    .zip(&next[k + 1..])
                {
                    *ar += l_re * v;
                    *ai += l_im * v;
                }
                w.a_re[k + 1] -= l_re * s.re - l_im * s.im;
                w.a_im[k + 1] -= l_re * s.im + l_im * s.re;
                for r in 0..m {
                    let z = self.b[(k + 1, r)];
                    w.r_re[r] -= l_re * z;
                    w.r_im[r] -= l_im * z;
                }
            } else {
                // the row being eliminated is row k of U, its right-hand side
                // is r; the next row, less l = sub / a_k of it, is eliminated next
                let size = ak_re.abs() + ak_im.abs();
                if size <= floor * scale || size.is_nan() {
                    return None;
                }
                for i in 0..p {
                    let acc_re = &mut w.acc_re[i * n..(i + 1) * n];
                    let acc_im = &mut w.acc_im[i * n..(i + 1) * n];
                    let (wk_re, wk_im) =
                        divide(self.c[(i, k)] - acc_re[k], -acc_im[k], ak_re, ak_im);
                    for (((cr, ci), &ur), &ui) in acc_re[k + 1..]
                        .iter_mut()
                        .zip(&mut acc_im[k + 1..])
                        .zip(&w.a_re[k + 1..])
                        .zip(&w.a_im[k + 1..])
                    {
                        *cr += ur * wk_re - ui * wk_im;
                        *ci += ur * wk_im + ui * wk_re;
                    }
                    for r in 0..m {
                        let (zr, zi) = (w.r_re[r], w.r_im[r]);
                        w.y_re[i * m + r] += wk_re * zr - wk_im * zi;
                        w.y_im[i * m + r] += wk_re * zi + wk_im * zr;
                    }
                }
                let Some(next) = next else { break };
                let (l_re, l_im) = divide(sub, 0.0, ak_re, ak_im);
                scale = row(k + 1).max(modulus(l_re, l_im) * scale);
                for ((ar, ai), &v) in w.a_re[k + 1..]
                    .iter_mut()
                    .zip(&mut w.a_im[k + 1..])
                    .zip(&next[k + 1..])
                {
                    let (ur, ui) = (*ar, *ai);
                    *ar = -v - (l_re * ur - l_im * ui);
                    *ai = -(l_re * ui + l_im * ur);
                }
                w.a_re[k + 1] += s.re;
                w.a_im[k + 1] += s.im;
                for r in 0..m {
                    let (zr, zi) = (w.r_re[r], w.r_im[r]);
                    w.r_re[r] = self.b[(k + 1, r)] - (l_re * zr - l_im * zi);
                    w.r_im[r] = -(l_re * zi + l_im * zr);
                }
            }
        }
        let finite = w.y_re.iter().chain(&w.y_im).all(|v| v.is_finite());
        finite.then_some(())
    }

    /// Solves `(s I - H) X = B~` into `work.x_re`, `work.x_im` (row-major
    /// `n x m`): Gaussian elimination with partial pivoting between the row
    /// being eliminated and the next row of `sI - H` (only those two have an
    /// entry in the pivot column), then back substitution.
    fn solve_columns(&self, s: Complex<f64>, work: &mut Workspace) -> Option<()> {
        let (n, m) = (self.n, self.b.ncols());
        if n == 0 {
            return Some(());
        }
        let h = &self.h;
        let w = work;
        let size_s = s.re.abs() + s.im.abs();
        let row_size = |i: usize| self.row_sums[i] + size_s;
        // the size of the terms of the row being eliminated. The pivot is the
        // entry of larger modulus, so every multiplier has |l| <= 1 and the
        // bound does not grow along the elimination (with |re| + |im| in
        // place of the modulus it could grow by up to 2 a step: 4e15 after
        // 190 steps of a 200-state chain, where the rows are 5e2).
        let mut scale = row_size(0);
        self.start_elimination(s, w);
        for k in 0..n - 1 {
            // row k + 1 of sI - H: real, but for s on its diagonal; its entry
            // in column k is the subdiagonal of H
            let next = &h[(k + 1) * n..(k + 2) * n];
            let sub = -next[k];
            let (ak_re, ak_im) = (w.a_re[k], w.a_im[k]);
            let row = k * n;
            if exceeds_modulus(sub.abs(), ak_re, ak_im) {
                // pivot on the next row: it becomes row k of U, and the row
                // being eliminated loses l = a_k / sub of it
                let (l_re, l_im) = (ak_re / sub, ak_im / sub);
                w.u_scale[k] = row_size(k + 1);
                scale = scale.max(modulus(l_re, l_im) * row_size(k + 1));
                for (u, &v) in w.u_re[row + k..row + n].iter_mut().zip(&next[k..]) {
                    *u = -v;
                }
                w.u_im[row + k..row + n].fill(0.0);
                w.u_re[row + k + 1] += s.re;
                w.u_im[row + k + 1] += s.im;
                let (u_re, u_im) = (&w.u_re[row..row + n], &w.u_im[row..row + n]);
                for j in (k + 1)..n {
                    let (ur, ui) = (u_re[j], u_im[j]);
                    w.a_re[j] -= l_re * ur - l_im * ui;
                    w.a_im[j] -= l_re * ui + l_im * ur;
                }
                for r in 0..m {
                    let (br, bi) = (self.b[(k + 1, r)], 0.0);
                    w.x_re[k * m + r] = br;
                    w.x_im[k * m + r] = bi;
                    w.r_re[r] -= l_re * br;
                    w.r_im[r] -= l_im * br;
                }
            } else {
                // pivot on the row being eliminated: it becomes row k of U,
                // and the next row, less l = sub / a_k of it, is eliminated next
                let (l_re, l_im) = if ak_re != 0.0 || ak_im != 0.0 {
                    divide(sub, 0.0, ak_re, ak_im)
                } else {
                    (0.0, 0.0) // both zero: singular, reported below
                };
                w.u_scale[k] = scale;
                scale = row_size(k + 1).max(modulus(l_re, l_im) * scale);
                w.u_re[row + k..row + n].copy_from_slice(&w.a_re[k..n]);
                w.u_im[row + k..row + n].copy_from_slice(&w.a_im[k..n]);
                let (u_re, u_im) = (&w.u_re[row..row + n], &w.u_im[row..row + n]);
                for j in (k + 1)..n {
                    let (ur, ui) = (u_re[j], u_im[j]);
                    w.a_re[j] = -next[j] - (l_re * ur - l_im * ui);
                    w.a_im[j] = -(l_re * ui + l_im * ur);
                }
                w.a_re[k + 1] += s.re;
                w.a_im[k + 1] += s.im;
                for r in 0..m {
                    let (pr, pi) = (w.r_re[r], w.r_im[r]);
                    w.x_re[k * m + r] = pr;
                    w.x_im[k * m + r] = pi;
                    w.r_re[r] = self.b[(k + 1, r)] - (l_re * pr - l_im * pi);
                    w.r_im[r] = -(l_re * pi + l_im * pr);
                }
            }
        }
        let last = (n - 1) * n;
        w.u_scale[n - 1] = scale;
        w.u_re[last + n - 1] = w.a_re[n - 1];
        w.u_im[last + n - 1] = w.a_im[n - 1];
        for r in 0..m {
            w.x_re[(n - 1) * m + r] = w.r_re[r];
            w.x_im[(n - 1) * m + r] = w.r_im[r];
        }
        // A pivot not above n eps times the size of its row's terms means
        // singular to working precision.
        let floor = n as f64 * f64::EPSILON;
        for i in (0..n).rev() {
            let (p_re, p_im) = (w.u_re[i * n + i], w.u_im[i * n + i]);
            let size = p_re.abs() + p_im.abs();
            if size.is_nan() || size <= floor * w.u_scale[i] {
                return None;
            }
            let (u_re, u_im) = (
                &w.u_re[i * n + i + 1..(i + 1) * n],
                &w.u_im[i * n + i + 1..(i + 1) * n],
            );
            for r in 0..m {
                let (dot_re, dot_im) = if m == 1 {
                    dot(u_re, u_im, &w.x_re[i + 1..n], &w.x_im[i + 1..n])
                } else {
                    (i + 1..n).fold((0.0, 0.0), |(re, im), j| {
                        let (ur, ui, xr, xi) = (
                            u_re[j - i - 1],
                            u_im[j - i - 1],
                            w.x_re[j * m + r],
                            w.x_im[j * m + r],
                        );
                        (re + ur * xr - ui * xi, im + ur * xi + ui * xr)
                    })
                };
                let (acc_re, acc_im) = (w.x_re[i * m + r] - dot_re, w.x_im[i * m + r] - dot_im);
                (w.x_re[i * m + r], w.x_im[i * m + r]) = divide(acc_re, acc_im, p_re, p_im);
            }
        }
        let finite = w.x_re.iter().chain(&w.x_im).all(|v| v.is_finite());
        finite.then_some(())
    }
}

/// `(a_re + j a_im) / (b_re + j b_im)` by Smith's algorithm, which does not
/// square `b` (no overflow or underflow for entries beyond `1e154`).
fn divide(a_re: f64, a_im: f64, b_re: f64, b_im: f64) -> (f64, f64) {
    if b_re.abs() >= b_im.abs() {
        let r = b_im / b_re;
        let d = b_re + b_im * r;
        ((a_re + a_im * r) / d, (a_im - a_re * r) / d)
    } else {
        let r = b_re / b_im;
        let d = b_re * r + b_im;
        ((a_re * r + a_im) / d, (a_im * r - a_re) / d)
    }
}

/// `sum_j u_j x_j` of complex vectors held as real and imaginary parts, in
/// four independent lanes so that it vectorizes.
fn dot(u_re: &[f64], u_im: &[f64], x_re: &[f64], x_im: &[f64]) -> (f64, f64) {
    let mut re = [0.0; 4];
    let mut im = [0.0; 4];
    let chunks = u_re.len() / 4 * 4;
    for c in (0..chunks).step_by(4) {
        for l in 0..4 {
            let (ur, ui, xr, xi) = (u_re[c + l], u_im[c + l], x_re[c + l], x_im[c + l]);
            re[l] += ur * xr - ui * xi;
            im[l] += ur * xi + ui * xr;
        }
    }
    let mut total = (re.iter().sum::<f64>(), im.iter().sum::<f64>());
    for j in chunks..u_re.len() {
        total.0 += u_re[j] * x_re[j] - u_im[j] * x_im[j];
        total.1 += u_re[j] * x_im[j] + u_im[j] * x_re[j];
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::StateSpace;

    type Solution = Option<DMatrix<Complex<f64>>>;

    /// `C~ (sI - H)^-1 B~` by rows and by columns, or `None` for either.
    fn both_ways(form: &HessenbergForm, s: Complex<f64>) -> (Solution, Solution) {
        let (n, m, p) = (form.n, form.b.ncols(), form.c.nrows());
        let y = |w: &Workspace| {
            DMatrix::from_fn(p, m, |i, j| {
                Complex::new(w.y_re[i * m + j], w.y_im[i * m + j])
            })
        };
        let mut rows = Workspace::new(n, m, p, true);
        let by_rows = form.solve_rows(s, &mut rows).map(|()| y(&rows));
        let mut columns = Workspace::new(n, m, p, false);
        let by_columns = form.solve_columns(s, &mut columns).map(|()| {
            form.output_of_columns(&mut columns);
            y(&columns)
        });
        (by_rows, by_columns)
    }

    proptest::proptest! {
        #![proptest_config(proptest::test_runner::Config {
            cases: 256,
            rng_seed: proptest::test_runner::RngSeed::Fixed(0xf2e9),
            failure_persistence: None,
            ..proptest::test_runner::Config::default()
        })]

        /// The one-pass row solve equals the column solve on random systems
        /// (reduced to Hessenberg form), at shifts a relative distance
        /// `10^-9 .. 10^-1` from an eigenvalue: the agreement degrades only as
        /// the distance to the pole, `|Y| / delta`, allows.
        #[test]
        fn rows_equal_columns_near_the_poles(
            (n, m, p) in (1usize..=8, 1usize..=3, 1usize..=3),
            entries in proptest::collection::vec(-1.0..1.0f64, 8 * 8 + 2 * 8 * 3),
            (pick, exponent, angle) in (0usize..8, -9.0..-1.0f64, 0.0..std::f64::consts::TAU),
        ) {
            let a = DMatrix::from_fn(n, n, |i, j| entries[i * 8 + j] * 3.0);
            let b = DMatrix::from_fn(n, m, |i, j| entries[64 + i * 3 + j]);
            let c = DMatrix::from_fn(p, n, |i, j| entries[88 + j * 3 + i]);
            let sys = StateSpace::new(a, b, c, DMatrix::zeros(p, m))?;
            let form = sys.hessenberg_form();
            let poles = crate::linalg::eigenvalues(&sys.a, crate::linalg::Order::AscendingReal)?;
            let pole = poles[pick % n];
            let delta = 10f64.powf(exponent) * (1.0 + pole.norm());
            let s = pole + Complex::from_polar(delta, angle);
            let (by_rows, by_columns) = both_ways(&form, s);
            let (Some(by_rows), Some(by_columns)) = (by_rows, by_columns) else {
                proptest::prop_assert!(false, "singular at a relative distance {delta}");
                unreachable!()
            };
            let size = by_columns.iter().fold(0.0f64, |big, z| big.max(z.norm()));
            let gap = (&by_rows - &by_columns).iter().fold(0.0f64, |big, z| big.max(z.norm()));
            proptest::prop_assert!(gap <= 1e-14 * size * (1.0 + pole.norm()) / delta, "{gap:e} of {size:e}");
        }
    }

    #[test]
    fn rows_and_columns_both_refuse_an_exact_pole() {
        // H = [[0, 1], [0, -1]] is singular at s = 0; the shift s = -1 is the other pole
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, -1.0]);
        for (m, p) in [(1, 1), (1, 2), (2, 1)] {
            let sys = StateSpace::new(
                a.clone(),
                DMatrix::from_element(2, m, 1.0),
                DMatrix::from_element(p, 2, 1.0),
                DMatrix::zeros(p, m),
            )
            .expect("valid");
            let form = sys.hessenberg_form();
            for s in [Complex::new(0.0, 0.0), Complex::new(-1.0, 0.0)] {
                let (by_rows, by_columns) = both_ways(&form, s);
                assert!(by_rows.is_none() && by_columns.is_none(), "{s}");
            }
            assert!(sys.frequency_response(&[0.0]).is_err());
        }
    }
}
