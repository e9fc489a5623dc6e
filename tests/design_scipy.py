#!/usr/bin/env python3
"""Reference optimum of the seat design problem of tests/design_ride.rs by
scipy.optimize SLSQP, and the time SLSQP takes on it.

The model is the 7-DoF truck of examples/ride.rs and tests/design_ride.rs
(bounce and pitch of the chassis, two wheels, a cab on mounts, a seat and a
driver), assembled here from the same elements. The problem is the one of
lumped::design with the same integral:

    minimise    a_w(ks, cs, cc)  (ISO 2631-1 Wk-weighted r.m.s. acceleration at the seat)
    subject to  sigma_travel <= 8 mm,  bounds on ks, cs, cc

on an ISO 8608 class-D road at 12 m/s, the rear wheel 2.9 m behind the
front, with the variances integrated on the composite Gauss-Legendre rule
of lumped::sensitivity::SpectralRule (ported below; level 2, 400 nodes,
checked against level 4 within 1e-9; the times on level 1, 208 nodes, the
level lumped::design picks), in x = ln p, f / f(start), c = 1 - G/L >= 0.

Several starts (the model's defaults and four log-uniform random points)
with exact gradients (the adjoint of Z = K - w^2 M + j w C, as
lumped::sensitivity); the best is written to
tests/fixtures/design_scipy.json with the multipliers (least squares on
the active set, in the user's units: objective decrease per unit of limit
or bound) and the times:

* `slsqp_fd_seconds`: SLSQP with its default finite-difference gradients
  (the plain numpy + scipy way), from the defaults, CPU time;
* `slsqp_exact_seconds`: SLSQP with the exact gradients, from the defaults.

Run: python3 tests/design_scipy.py
"""

import os
import sys
import time

import numpy as np
from scipy.optimize import minimize

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
from fixture_json import write_fixture  # noqa: E402  (the workspace's scripts/)

PARAMS = dict(
    mb=3000.0, jb=4000.0, a=1.3, b=1.6, e=1.0, mwf=200.0, mwr=250.0,
    kf=1.2e5, cf=8.0e3, kr=1.5e5, cr=9.0e3, ktf=9.0e5, ctf=500.0, ktr=1.1e6, ctr=600.0,
    mc=400.0, kc=6.0e4, cc=3.0e3, ms=25.0, ks=2.0e4, cs=600.0, md=60.0, kd=6.0e4, cd=1.2e3,
)
VARIED = [("ks", 5_000.0, 150_000.0), ("cs", 100.0, 10_000.0), ("cc", 500.0, 20_000.0)]
TRAVEL_LIMIT = 0.008
SPEED = 12.0
WHEELBASE = 2.9
GD_N0 = 1024e-6  # class D
N0 = 0.1

# coordinates y, theta, yf, yr, zc, zs, zd; inputs front, rear
N = 7


def e(i):
    v = np.zeros(N)
    v[i] = 1.0
    return v


def elements(p):
    """(stiffness, damping, g, h): deflection g.q + h.w."""
    zero = np.zeros(2)
    return [
        (p["kf"], p["cf"], e(0) - p["a"] * e(1) - e(2), zero),
        (p["kr"], p["cr"], e(0) + p["b"] * e(1) - e(3), zero),
        (p["ktf"], p["ctf"], e(2), np.array([-1.0, 0.0])),
        (p["ktr"], p["ctr"], e(3), np.array([0.0, -1.0])),
        (p["kc"], p["cc"], e(4) - e(0) + p["e"] * e(1), zero),
        (p["ks"], p["cs"], e(5) - e(4), zero),  # the seat
        (p["kd"], p["cd"], e(6) - e(5), zero),
    ]


SEAT = e(5) - e(4)
CAB = e(4) - e(0) + PARAMS["e"] * e(1)


def matrices(p):
    m = np.diag([p["mb"], p["jb"], p["mwf"], p["mwr"], p["mc"], p["ms"], p["md"]])
    k = np.zeros((N, N))
    c = np.zeros((N, N))
    kw = np.zeros((N, 2))
    cw = np.zeros((N, 2))
    for ke, ce, g, h in elements(p):
        k += ke * np.outer(g, g)
        c += ce * np.outer(g, g)
        kw += ke * np.outer(g, h)
        cw += ce * np.outer(g, h)
    return m, c, k, kw, cw


# --- lumped::sensitivity::SpectralRule, ported ---
GL_X = [0.1834346424956498, 0.525532409916329, 0.7966664774136267, 0.9602898564975363]
GL_W = [0.362683783378362, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763]


def rule(level):
    band, low, high = (1e-4, 1e3), 0.1, 40.0
    scale = 0.5 ** level
    steps = (4.0 * scale, 0.64 * scale, 4.0 * scale)
    delays = [0.0, WHEELBASE / SPEED]
    max_width = 4.0 * scale / max(delays)
    f, w = [], []
    a = band[0]
    while a < band[1]:
        if a < low:
            b = min(a * np.exp(steps[0]), low)
        elif a < high:
            b = min(a + min(a * np.expm1(steps[1]), max_width), high)
        else:
            b = min(a * np.exp(steps[2]), band[1])
        mid, half = (a + b) / 2.0, (b - a) / 2.0
        for x, wq in zip(GL_X, GL_W):
            for fk in (mid - half * x, mid + half * x):
                n = fk / SPEED
                f.append(fk)
                w.append(wq * half * GD_N0 * (n / N0) ** -2 / SPEED)
        a = b
    f = np.array(f)
    omega = 2 * np.pi * f
    inputs = np.exp(-1j * np.outer(omega, delays))
    return f, omega, np.array(w), inputs


def wk2(f):
    """|Wk(j 2 pi f)|^2 as lumped::comfort::Weighting::Wk."""
    s = 2j * np.pi * f
    w = lambda x: 2 * np.pi * x
    w1, w2, w3, w4, w5, w6 = w(0.4), w(100.0), w(12.5), w(12.5), w(2.37), w(3.35)
    q4, q5, q6 = 0.63, 0.91, 0.91
    hp = s * s / (s * s + s * w1 * np.sqrt(2) + w1 * w1)
    lp = w2 * w2 / (s * s + s * w2 * np.sqrt(2) + w2 * w2)
    tr = (s * w4 * w4 / w3 + w4 * w4) / (s * s + s * w4 / q4 + w4 * w4)
    st = (s * s + s * w5 / q5 + w5 * w5) / (s * s + s * w6 / q6 + w6 * w6)
    return np.abs(hp * lp * tr * st) ** 2


class Ride:
    def __init__(self, level):
        self.f, self.omega, self.w, self.inputs = rule(level)
        self.wk = wk2(self.f)
        self.evaluations = 0

    def evaluate(self, values, gradient=True):
        """a_w, sigma_travel and their gradients by the varied parameters."""
        self.evaluations += 1
        p = dict(PARAMS)
        for (name, _, _), v in zip(VARIED, values):
            p[name] = v
        m, c, k, kw, cw = matrices(p)
        om = self.omega[:, None, None]
        z = k[None] - om**2 * m[None] + 1j * om * c[None]
        rhs = -np.einsum("kij,kj->ki", kw[None] + 1j * om * cw[None], self.inputs)
        x = np.linalg.solve(z, rhs[..., None])[..., 0]
        acc_row = -(self.omega**2)[:, None] * e(5)[None, :]
        h_acc = np.einsum("ki,ki->k", acc_row, x)
        h_trv = x @ SEAT
        j_acc = np.sum(self.w * self.wk * np.abs(h_acc) ** 2)
        j_trv = np.sum(self.w * np.abs(h_trv) ** 2)
        aw, st = np.sqrt(j_acc), np.sqrt(j_trv)
        if not gradient:
            return aw, st
        # adjoints psi = Z^-1 r' (Z complex symmetric)
        rows = np.stack([acc_row, np.broadcast_to(SEAT, acc_row.shape)], axis=2)
        psi = np.linalg.solve(z, rows.astype(complex))
        grads = []
        for o, (h, wt, rms) in enumerate([(h_acc, self.w * self.wk, aw), (h_trv, self.w, st)]):
            g = []
            for name, _, _ in VARIED:
                vec = SEAT if name in ("ks", "cs") else CAB
                factor = 1.0 if name.startswith("k") else 1j * self.omega
                dz_x = factor * (x @ vec)  # dZ x = factor g (g.x)
                dh = -(psi[:, :, o] @ vec) * dz_x
                dj = np.sum(wt * 2 * np.real(np.conj(h) * dh))
                g.append(dj / (2 * rms))
            grads.append(np.array(g))
        return aw, st, grads[0], grads[1]


def solve(ride, start, exact=True, ftol=1e-15):
    lo = np.log([v[1] for v in VARIED])
    hi = np.log([v[2] for v in VARIED])
    x0 = np.log(start)
    f0 = ride.evaluate(np.exp(x0), gradient=False)[0]
    cache = {}

    def at(x):
        key = tuple(x)
        if key not in cache:
            cache.clear()
            cache[key] = ride.evaluate(np.exp(x))
        return cache[key]

    def fun(x):
        return at(x)[0] / f0

    def jac(x):
        return at(x)[2] * np.exp(x) / f0

    def con(x):
        return np.array([1.0 - at(x)[1] / TRAVEL_LIMIT])

    def con_jac(x):
        return np.array([-at(x)[3] * np.exp(x) / TRAVEL_LIMIT])

    if exact:
        res = minimize(fun, x0, jac=jac, method="SLSQP", bounds=list(zip(lo, hi)),
                       constraints=[{"type": "ineq", "fun": con, "jac": con_jac}],
                       options={"ftol": ftol, "maxiter": 1000})
    else:
        plain = lambda x: ride.evaluate(np.exp(x), gradient=False)
        res = minimize(lambda x: plain(x)[0] / f0, x0, method="SLSQP", bounds=list(zip(lo, hi)),
                       constraints=[{"type": "ineq", "fun": lambda x: np.array([1.0 - plain(x)[1] / TRAVEL_LIMIT])}],
                       options={"ftol": 1e-10, "maxiter": 1000})
    return res, f0


def main():
    ride = Ride(2)  # 400 nodes, within 1e-10 of the adaptive integral
    fine = Ride(4)
    start = np.array([PARAMS[n] for n, _, _ in VARIED])
    a0, s0 = ride.evaluate(start, gradient=False)
    a2, s2 = fine.evaluate(start, gradient=False)
    assert abs(a0 / a2 - 1) < 1e-9 and abs(s0 / s2 - 1) < 1e-9, (a0, a2, s0, s2)
    rng = np.random.default_rng(8608)
    lo = np.log([v[1] for v in VARIED])
    hi = np.log([v[2] for v in VARIED])
    starts = [start] + [np.exp(lo + (hi - lo) * rng.uniform(0.05, 0.95, 3)) for _ in range(4)]
    results = []
    for s in starts:
        res, f0 = solve(ride, s)
        aw, st = ride.evaluate(np.exp(res.x), gradient=False)
        results.append((aw, res, s))
        print(f"start {s} -> {np.exp(res.x)} a_w {aw:.12f} travel {st:.12f} ({res.message})")
    aw, res, _ = min(results, key=lambda r: r[0])
    p = np.exp(res.x)
    spread = max(np.max(np.abs(np.exp(r[1].x) / p - 1)) for r in results)
    aw, st, ga, gt = ride.evaluate(p)
    # multipliers: grad a_w + mu_c grad travel + sum over active bounds = 0 (user units)
    at_lower = [bool(res.x[j] - lo[j] < 1e-7) for j in range(3)]
    at_upper = [bool(hi[j] - res.x[j] < 1e-7) for j in range(3)]
    active_c = abs(st / TRAVEL_LIMIT - 1) < 1e-7
    cols, names = [], []
    if active_c:
        cols.append(gt)
        names.append("travel")
    for j, (name, _, _) in enumerate(VARIED):
        if at_lower[j]:
            cols.append(-e(j)[:3])
            names.append(name + " lower")
        if at_upper[j]:
            cols.append(e(j)[:3])
            names.append(name + " upper")
    a = np.array(cols).T
    mult, *_ = np.linalg.lstsq(a, -ga, rcond=None)
    residual = np.max(np.abs(ga + a @ mult) * p / aw)
    multipliers = dict(zip(names, mult.tolist()))
    print(f"optimum {p}, a_w {aw:.12f}, travel {st:.12f}, multipliers {multipliers}, "
          f"stationarity (scaled) {residual:.2e}, spread over starts {spread:.1e}")

    # times from the defaults: exact gradients, and finite differences (the plain way)
    times = {}
    for label, exact in (("slsqp_exact_seconds", True), ("slsqp_fd_seconds", False)):
        best = np.inf
        for _ in range(5):
            r = Ride(1)  # the level lumped::design picks at the start (tolerance 1e-6)
            t = time.process_time()
            res_t, _ = solve(r, start, exact=exact, ftol=1e-12)
            best = min(best, time.process_time() - t)
        times[label] = best
        times[label.replace("seconds", "evaluations")] = r.evaluations
        print(f"{label}: {best:.4f} s CPU, {r.evaluations} evaluations, x = {np.exp(res_t.x)}")

    out = dict(
        model="Truck of tests/design_ride.rs",
        road=dict(class_="D", speed=SPEED, wheelbase=WHEELBASE),
        travel_limit=TRAVEL_LIMIT,
        varied={n: [lo_, hi_] for n, lo_, hi_ in VARIED},
        start_objective=a0,
        values={n: v for (n, _, _), v in zip(VARIED, p.tolist())},
        objective=aw,
        travel=st,
        active_lower=[n for (n, _, _), a_ in zip(VARIED, at_lower) if a_],
        active_upper=[n for (n, _, _), a_ in zip(VARIED, at_upper) if a_],
        constraint_active=bool(active_c),
        multipliers=multipliers,
        stationarity=residual,
        starts=len(starts),
        spread_over_starts=spread,
        nodes=len(ride.f),
        **times,
    )
    path = write_fixture(__file__, "fixtures/design_scipy.json", out)
    print("wrote", path)


if __name__ == "__main__":
    main()
