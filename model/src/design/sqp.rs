//! A small dense SQP: quasi-Newton (damped BFGS) steps from a convex QP
//! solved by a primal-dual interior-point method, an l1 merit function with
//! a second-order correction, bounds kept by every trial point.

use nalgebra::{DMatrix, DVector};

use crate::Result;

/// The values at one point of the scaled problem: objective `f`, its
/// gradient, the constraints `c_i <= 0` and their gradients (rows).
#[derive(Debug, Clone)]
pub(crate) struct Point {
    pub x: Vec<f64>,
    pub f: f64,
    pub g: Vec<f64>,
    pub c: Vec<f64>,
    pub a: Vec<Vec<f64>>,
}

/// How the iteration ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Status {
    /// The KKT residual is below the tolerance.
    Converged,
    /// A point where the constraints' violation cannot be reduced.
    Infeasible,
    /// The iteration limit or a failed line search.
    Stalled,
}

/// The last point, its multipliers and the figures of the run.
#[derive(Debug, Clone)]
pub(crate) struct Solution {
    pub point: Point,
    /// Multipliers of the constraints (>= 0).
    pub lambda: Vec<f64>,
    /// Multipliers of the bounds: positive at an upper bound, negative at
    /// a lower one (the gradient of the bound term in the Lagrangian).
    pub bounds: Vec<f64>,
    pub kkt: f64,
    pub iterations: usize,
    pub evaluations: usize,
    pub status: Status,
}

/// Settings of the iteration.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Settings {
    pub tolerance: f64,
    pub max_iterations: usize,
}

/// Largest elastic penalty before a problem is declared infeasible.
const MAX_RHO: f64 = 1e8;
/// Violation a converged point may keep (scaled units).
const FEASIBLE: f64 = 1e-9;
/// The largest step (in `ln p`, a relative change) taken as no step: rounding.
const STEP_FLOOR: f64 = 1e-13;

/// `min ½ z'Hz + q'z  s.t.  G z <= h` by a Mehrotra predictor-corrector
/// interior-point method; `None` when it does not converge. Returns `z`
/// and the multipliers of the rows.
pub(crate) fn qp(
    h_mat: &DMatrix<f64>,
    q: &DVector<f64>,
    g: &DMatrix<f64>,
    h: &DVector<f64>,
) -> Option<(DVector<f64>, DVector<f64>)> {
    let (n, m) = (q.len(), h.len());
    let mut z = DVector::zeros(n);
    if m == 0 {
        let z = h_mat.clone().cholesky()?.solve(&(-q));
        return Some((z, DVector::zeros(0)));
    }
    let mut s = DVector::from_fn(m, |i, _| h[i].max(0.0) + 1.0);
    let mut l = DVector::from_element(m, 1.0);
    let scale = 1.0 + q.amax().max(h.amax());
    for _ in 0..200 {
        let rd = h_mat * &z + q + g.transpose() * &l;
        let rp = g * &z + &s - h;
        let mu = s.dot(&l) / m as f64;
        if rd.amax() <= 1e-12 * scale && rp.amax() <= 1e-12 * scale && mu <= 1e-15 * scale {
            return Some((z, l));
        }
        let d = DVector::from_fn(m, |i, _| l[i] / s[i]);
        let mut kmat = h_mat.clone();
        for i in 0..m {
            for a in 0..n {
                let ga = g[(i, a)] * d[i];
                if ga == 0.0 {
                    continue;
                }
                for b in 0..n {
                    kmat[(a, b)] += ga * g[(i, b)];
                }
            }
        }
        let chol = kmat.cholesky()?;
        let direction = |rc: &DVector<f64>| {
            // Δz from (H + G'DG) Δz = -rd - G'(D rp - rc/s)
            let t = DVector::from_fn(m, |i, _| d[i] * rp[i] - rc[i] / s[i]);
            let dz = chol.solve(&(-&rd - g.transpose() * t));
            let gdz = g * &dz;
            let dl = DVector::from_fn(m, |i, _| d[i] * (gdz[i] + rp[i]) - rc[i] / s[i]);
            let ds = DVector::from_fn(m, |i, _| -(rc[i] + s[i] * dl[i]) / l[i]);
            (dz, dl, ds)
        };
        let step = |ds: &DVector<f64>, dl: &DVector<f64>, fraction: f64| {
            let mut a: f64 = 1.0;
            for i in 0..m {
                if ds[i] < 0.0 {
                    a = a.min(-fraction * s[i] / ds[i]);
                }
                if dl[i] < 0.0 {
                    a = a.min(-fraction * l[i] / dl[i]);
                }
            }
            a
        };
        let rc = s.component_mul(&l);
        let (_, dl_a, ds_a) = direction(&rc);
        let a_aff = step(&ds_a, &dl_a, 1.0);
        let mu_aff = (&s + &ds_a * a_aff).dot(&(&l + &dl_a * a_aff)) / m as f64;
        // Mehrotra's centring, kept away from 0 and 1 (a safeguard against cycling)
        let sigma = (mu_aff / mu).powi(3).clamp(1e-3, 0.5);
        let corrector = if a_aff > 0.1 { 1.0 } else { 0.0 };
        let rc = DVector::from_fn(m, |i, _| {
            s[i] * l[i] + corrector * ds_a[i] * dl_a[i] - sigma * mu
        });
        let (dz, dl, ds) = direction(&rc);
        let a = step(&ds, &dl, 0.995);
        z += &dz * a;
        s += &ds * a;
        l += &dl * a;
        if !(z.iter().all(|v| v.is_finite()) && l.iter().all(|v| v.is_finite())) {
            return None;
        }
    }
    None
}

/// One QP subproblem at `p`: the step `d` in `x`, the constraints'
/// multipliers, the bounds' (signed as [`Solution::bounds`]) and the
/// elastic relaxation `t` of the linearized constraints.
struct Step {
    d: Vec<f64>,
    lambda: Vec<f64>,
    bounds: Vec<f64>,
    t: f64,
}

fn subproblem(
    p: &Point,
    c: &[f64],
    b: &DMatrix<f64>,
    lower: &[f64],
    upper: &[f64],
    rho: f64,
) -> Option<Step> {
    let n = p.x.len();
    let nc = c.len();
    let elastic = nc > 0;
    let nz = n + usize::from(elastic);
    let rows = nc + usize::from(elastic) + 2 * n;
    let mut hm = DMatrix::zeros(nz, nz);
    hm.view_mut((0, 0), (n, n)).copy_from(b);
    let mut q = DVector::zeros(nz);
    for j in 0..n {
        q[j] = p.g[j];
    }
    if elastic {
        hm[(n, n)] = 1e-10;
        q[n] = rho;
    }
    let mut g = DMatrix::zeros(rows, nz);
    let mut h = DVector::zeros(rows);
    for i in 0..nc {
        for j in 0..n {
            g[(i, j)] = p.a[i][j];
        }
        g[(i, n)] = -1.0;
        h[i] = -c[i];
    }
    let mut r = nc;
    if elastic {
        g[(r, n)] = -1.0;
        r += 1;
    }
    for j in 0..n {
        g[(r + 2 * j, j)] = 1.0;
        h[r + 2 * j] = upper[j] - p.x[j];
        g[(r + 2 * j + 1, j)] = -1.0;
        h[r + 2 * j + 1] = p.x[j] - lower[j];
    }
    let (z, l) = qp(&hm, &q, &g, &h)?;
    Some(Step {
        d: (0..n)
            .map(|j| z[j].clamp(lower[j] - p.x[j], upper[j] - p.x[j]))
            .collect(),
        lambda: (0..nc).map(|i| l[i].max(0.0)).collect(),
        bounds: (0..n).map(|j| l[r + 2 * j] - l[r + 2 * j + 1]).collect(),
        t: if elastic { z[n].max(0.0) } else { 0.0 },
    })
}

fn violation(c: &[f64]) -> f64 {
    c.iter().map(|v| v.max(0.0)).sum()
}

/// The KKT residual of `p` with the multipliers `lambda` and `bounds`:
/// the largest of the stationarity `|∇f + Σ λ_i ∇c_i + ν|_∞`, the
/// violation `max c_i⁺` and the complementarity `max |λ_i c_i|`,
/// `|ν_j (x_j - bound)|`.
pub(crate) fn kkt(p: &Point, lambda: &[f64], bounds: &[f64], lower: &[f64], upper: &[f64]) -> f64 {
    let n = p.x.len();
    let mut worst: f64 = 0.0;
    for j in 0..n {
        let mut s = p.g[j] + bounds[j];
        for (i, l) in lambda.iter().enumerate() {
            s += l * p.a[i][j];
        }
        worst = worst.max(s.abs());
        let gap = if bounds[j] > 0.0 {
            upper[j] - p.x[j]
        } else {
            p.x[j] - lower[j]
        };
        worst = worst.max((bounds[j] * gap).abs());
    }
    for (c, l) in p.c.iter().zip(lambda) {
        worst = worst.max(c.max(0.0)).max((l * c).abs());
    }
    worst
}

/// Minimises from `x0` (inside the bounds) the problem `evaluate` gives.
pub(crate) fn solve(
    evaluate: &mut dyn FnMut(&[f64]) -> Result<Point>,
    x0: &[f64],
    lower: &[f64],
    upper: &[f64],
    settings: Settings,
) -> Result<Solution> {
    let n = x0.len();
    let mut p = evaluate(x0)?;
    let mut evaluations = 1;
    let mut b = DMatrix::<f64>::identity(n, n);
    let mut nu: f64 = 1.0;
    let mut rho: f64 = 1e3;
    let mut first = true;
    let mut last_lambda = vec![0.0; p.c.len()];
    let mut last_bounds = vec![0.0; n];
    let finish = |p: Point, lambda, bounds, kkt, iterations, evaluations, status| Solution {
        point: p,
        lambda,
        bounds,
        kkt,
        iterations,
        evaluations,
        status,
    };
    for iteration in 0..settings.max_iterations {
        let Some(step) = subproblem(&p, &p.c, &b, lower, upper, rho) else {
            let r = kkt(&p, &last_lambda, &last_bounds, lower, upper);
            return Ok(finish(
                p,
                last_lambda,
                last_bounds,
                r,
                iteration,
                evaluations,
                Status::Stalled,
            ));
        };
        let r = kkt(&p, &step.lambda, &step.bounds, lower, upper);
        if r <= settings.tolerance {
            return Ok(finish(
                p,
                step.lambda,
                step.bounds,
                r,
                iteration,
                evaluations,
                Status::Converged,
            ));
        }
        let dnorm = step.d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let viol = violation(&p.c);
        if step.t > 1e-9 && dnorm < 1e-12 {
            if rho < MAX_RHO {
                rho *= 100.0;
                continue;
            }
            return Ok(finish(
                p,
                step.lambda,
                step.bounds,
                r,
                iteration,
                evaluations,
                Status::Infeasible,
            ));
        }
        let lmax = step.lambda.iter().fold(0.0f64, |m, v| m.max(*v));
        nu = nu.max(1.5 * lmax + 1e-3);
        let merit = |q: &Point| q.f + nu * violation(&q.c);
        let phi0 = merit(&p);
        let linear: Vec<f64> =
            p.c.iter()
                .zip(&p.a)
                .map(|(c, a)| c + a.iter().zip(&step.d).map(|(x, y)| x * y).sum::<f64>())
                .collect();
        let gd: f64 = p.g.iter().zip(&step.d).map(|(x, y)| x * y).sum();
        let slope = gd - nu * (viol - violation(&linear));
        let trial_x = |d: &[f64], alpha: f64| -> Vec<f64> {
            (0..n)
                .map(|j| (p.x[j] + alpha * d[j]).clamp(lower[j], upper[j]))
                .collect()
        };
        let mut accepted: Option<Point> = None;
        // full step
        let full = trial_x(&step.d, 1.0);
        let trial = evaluate(&full);
        evaluations += 1;
        let mut full_point = None;
        if let Ok(q) = trial {
            if merit(&q) <= phi0 + 1e-4 * slope.min(0.0) {
                accepted = Some(q);
            } else {
                full_point = Some(q);
            }
        }
        // second-order correction against the Maratos effect
        if accepted.is_none()
            && let Some(q) = &full_point
            && !p.c.is_empty()
        {
            let shifted: Vec<f64> =
                q.c.iter()
                    .zip(&p.a)
                    .map(|(c, a)| c - a.iter().zip(&step.d).map(|(x, y)| x * y).sum::<f64>())
                    .collect();
            if let Some(soc) = subproblem(&p, &shifted, &b, lower, upper, rho) {
                let xs = trial_x(&soc.d, 1.0);
                evaluations += 1;
                if let Ok(qs) = evaluate(&xs)
                    && merit(&qs) <= phi0 + 1e-4 * slope.min(0.0)
                {
                    accepted = Some(qs);
                }
            }
        }
        let mut alpha = 0.5;
        while accepted.is_none() && alpha > 1e-10 {
            let x = trial_x(&step.d, alpha);
            evaluations += 1;
            if let Ok(q) = evaluate(&x)
                && merit(&q) <= phi0 + 1e-4 * alpha * slope.min(0.0)
            {
                accepted = Some(q);
            }
            alpha *= 0.5;
        }
        let Some(next) = accepted else {
            if viol > FEASIBLE && rho < MAX_RHO {
                rho *= 100.0;
                continue;
            }
            let status = if viol > FEASIBLE {
                Status::Infeasible
            } else {
                Status::Stalled
            };
            return Ok(finish(
                p,
                step.lambda,
                step.bounds,
                r,
                iteration,
                evaluations,
                status,
            ));
        };
        // damped BFGS on the Lagrangian's gradient
        let s: Vec<f64> = (0..n).map(|j| next.x[j] - p.x[j]).collect();
        let y: Vec<f64> = (0..n)
            .map(|j| {
                let mut v = next.g[j] - p.g[j];
                for (i, l) in step.lambda.iter().enumerate() {
                    v += l * (next.a[i][j] - p.a[i][j]);
                }
                v
            })
            .collect();
        let s = DVector::from_vec(s);
        // a step below working precision in ln p: the line search accepts
        // rounding noise and would repeat it until MAX_ITERATIONS (on the
        // 9-DoF seat problem at 40 km/h, 200 iterations of ~24 evaluations
        // with the residual at 1.2e-9)
        if s.amax() <= STEP_FLOOR {
            let r = kkt(&next, &step.lambda, &step.bounds, lower, upper);
            return Ok(finish(
                next,
                step.lambda,
                step.bounds,
                r,
                iteration + 1,
                evaluations,
                Status::Stalled,
            ));
        }
        let mut y = DVector::from_vec(y);
        let sy = s.dot(&y);
        if first && sy > 0.0 {
            b = DMatrix::identity(n, n) * (y.dot(&y) / sy);
            first = false;
        }
        let bs = &b * &s;
        let sbs = s.dot(&bs);
        if sbs > 1e-300 {
            if sy < 0.2 * sbs {
                let theta = 0.8 * sbs / (sbs - sy);
                y = &y * theta + &bs * (1.0 - theta);
            }
            let sr = s.dot(&y);
            if sr > 1e-300 {
                b += &y * y.transpose() / sr - &bs * bs.transpose() / sbs;
            }
        }
        last_lambda = step.lambda;
        last_bounds = step.bounds;
        p = next;
    }
    let r = kkt(&p, &last_lambda, &last_bounds, lower, upper);
    Ok(finish(
        p,
        last_lambda,
        last_bounds,
        r,
        settings.max_iterations,
        evaluations,
        Status::Stalled,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock in a box with a disc constraint: the optimum known.
    #[test]
    fn rosenbrock_on_a_disc() {
        let mut eval = |x: &[f64]| -> Result<Point> {
            let (a, b) = (x[0], x[1]);
            Ok(Point {
                x: x.to_vec(),
                f: (1.0 - a).powi(2) + 100.0 * (b - a * a).powi(2),
                g: vec![
                    -2.0 * (1.0 - a) - 400.0 * a * (b - a * a),
                    200.0 * (b - a * a),
                ],
                c: vec![a * a + b * b - 1.5],
                a: vec![vec![2.0 * a, 2.0 * b]],
            })
        };
        let s = solve(
            &mut eval,
            &[-1.0, 0.5],
            &[-2.0, -2.0],
            &[2.0, 2.0],
            Settings {
                tolerance: 1e-10,
                max_iterations: 200,
            },
        )
        .unwrap();
        assert_eq!(s.status, Status::Converged, "{s:?}");
        // on the circle r² = 1.5 (the unconstrained optimum (1, 1) is outside)
        let (a, b) = (s.point.x[0], s.point.x[1]);
        assert!((a * a + b * b - 1.5).abs() < 1e-9);
        assert!(s.lambda[0] > 0.0);
        // a bound that decides: x0 <= 0.5
        let s = solve(
            &mut eval,
            &[-1.0, 0.5],
            &[-2.0, -2.0],
            &[0.5, 2.0],
            Settings {
                tolerance: 1e-10,
                max_iterations: 200,
            },
        )
        .unwrap();
        assert_eq!(s.status, Status::Converged);
        assert!((s.point.x[0] - 0.5).abs() < 1e-12);
        assert!((s.point.x[1] - 0.25).abs() < 1e-9);
        // ∂f/∂x0 at (0.5, 0.25) = -1: the bound multiplier
        assert!((s.bounds[0] - 1.0).abs() < 1e-8, "{}", s.bounds[0]);
    }

    #[test]
    fn qp_with_an_active_row() {
        // min ½|z|² - z0 - z1  s.t.  z0 + z1 <= 1: z = (½, ½), λ = ½
        let h = DMatrix::identity(2, 2);
        let q = DVector::from_vec(vec![-1.0, -1.0]);
        let g = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
        let hv = DVector::from_vec(vec![1.0]);
        let (z, l) = qp(&h, &q, &g, &hv).unwrap();
        assert!((z[0] - 0.5).abs() < 1e-12 && (z[1] - 0.5).abs() < 1e-12);
        assert!((l[0] - 0.5).abs() < 1e-12);
    }
}
