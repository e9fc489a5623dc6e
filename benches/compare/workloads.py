"""Python side of the lumped comparison harness (python-control + SciPy).

Runs workloads W1-W5 (see docs/performance.md), times each with the same
protocol as the Rust side (benches/compare/main.rs) and prints one JSON
document on stdout: for every workload the median wall time per call and the
numbers that the report checks against the Rust side.

Run it through benches/compare/run.sh, which builds the virtual environment.
By hand:

    python3 -m venv .venv && .venv/bin/pip install numpy scipy control
    .venv/bin/python benches/compare/workloads.py > python.json

Which routine does what:

* W1  numpy matrices, scipy.linalg.eigh(K, M), numpy.linalg.eigvals(A)
* W2  control.c2d (ZOH), control.dlqr, control.forced_response (a Python loop
      over the 20,000 samples inside python-control)
* W3  scipy.linalg.solve_discrete_are
* W4  scipy.linalg.eigh(K, M) (LAPACK dsygvd through SciPy)
* W5  W1 + W2 + control.zeros + control.place (scipy.signal.place_poles)
* F1  control.frequency_response of the 9-DoF vehicle-crew model, one pair, 1,000 frequencies
* F2  the same for a 100-mass chain (200 states)
* F3  scipy.linalg.solve_continuous_lyapunov, n = 100
"""

import json
import statistics
import sys
import time

import numpy as np
import scipy
import scipy.linalg as sla
import control

import params

# ---------------------------------------------------------------- timing


def median_seconds(work, budget=params.TIME_BUDGET_S):
    """Median wall time of `work()` with the protocol shared with Rust.

    One warm-up call, then calls until `budget` seconds have been spent and at
    least MIN_REPS calls were made, or MAX_REPS calls were made.
    """
    work()
    samples = []
    spent = 0.0
    while len(samples) < params.MAX_REPS:
        t0 = time.perf_counter()
        work()
        dt = time.perf_counter() - t0
        samples.append(dt)
        spent += dt
        if spent >= budget and len(samples) >= params.MIN_REPS:
            break
    return statistics.median(samples), len(samples)


# ---------------------------------------------------------------- W1


def vehicle_crew_matrices(p=params.VEHICLE_CREW):
    """M, C, K of the 9-DoF vehicle-crew model, from its topology.

    Coordinates [y1, y2, y3, y4, y5, y, theta, ywr, ywf]; seat mount at
    y + xp*theta, rear station y + l1*theta, front station y - l2*theta.
    """
    n = 9
    m = np.diag([p["m1"], p["m2"], p["m3"], p["m4"], p["m5"], p["m6"], p["iy"], p["mwr"], p["mwf"]])
    k = np.zeros((n, n))
    c = np.zeros((n, n))

    def port(**coef):
        g = np.zeros(n)
        names = ["y1", "y2", "y3", "y4", "y5", "y", "theta", "ywr", "ywf"]
        for name, value in coef.items():
            g[names.index(name)] += value
        return g

    def element(kk, cc, g):
        k[:, :] += kk * np.outer(g, g)
        c[:, :] += cc * np.outer(g, g)

    element(p["k1"], p["c1"], port(y1=1.0, y2=-1.0))
    element(p["k2"], p["c2"], port(y2=1.0, y3=-1.0))
    element(p["k3"], p["c3"], port(y3=1.0, y4=-1.0))
    element(p["k4"], p["c4"], port(y4=1.0, y5=-1.0))
    element(p["k5"], p["c5"], port(y5=1.0, y=-1.0, theta=-p["xp"]))
    element(p["kr"], p["cr"], port(y=1.0, theta=p["l1"], ywr=-1.0))
    element(p["kf"], p["cf"], port(y=1.0, theta=-p["l2"], ywf=-1.0))
    element(p["kwr"], p["cwr"], port(ywr=1.0))  # tyre to the road input a1
    element(p["kwf"], p["cwf"], port(ywf=1.0))  # tyre to the road input a2
    return m, c, k


def first_order(m, c, k):
    """A = [0 I; -M^-1 K  -M^-1 C]."""
    n = m.shape[0]
    minv_k = np.linalg.solve(m, k)
    minv_c = np.linalg.solve(m, c)
    return np.block([[np.zeros((n, n)), np.eye(n)], [-minv_k, -minv_c]])


def w1():
    m, c, k = vehicle_crew_matrices()
    w2, shapes = sla.eigh(k, m)
    freqs = np.sqrt(np.maximum(w2, 0.0)) / (2 * np.pi)
    lam = np.linalg.eigvals(first_order(m, c, k))
    lam = lam[lam.imag >= 0.0]  # one entry per complex pair, as the Rust side reports modes
    wn = np.abs(lam)
    zeta = -lam.real / wn
    return freqs, shapes, lam, wn, zeta


def w1_check(out):
    freqs, _, lam, wn, zeta = out
    order = np.lexsort((lam.imag, wn))
    return {
        "undamped_hz": freqs.tolist(),
        "damped_wn": sorted(wn.tolist()),
        "damped_zeta": [float(z) for z in zeta[order]],
    }


# ---------------------------------------------------------------- W2


def seat_plant(p=params.CREW_SEAT):
    """The paper's seat realization: states [X1, X1', Y1, Y1'], inputs [u, U], y = Y1."""
    m1, m2, k1, k2, b1, b2 = p["ms"], p["mus"], p["ks"], p["kus"], p["cs"], p["cus"]
    s = b1 / m1 + b1 / m2 + b2 / m2
    a = np.array(
        [
            [0.0, 1.0, 0.0, 0.0],
            [-b1 * b2 / (m1 * m2), 0.0, b1 / m1 * s - k1 / m1, -b1 / m1],
            [b2 / m2, 0.0, -s, 1.0],
            [k2 / m2, 0.0, -(k1 / m1 + k1 / m2 + k2 / m2), 0.0],
        ]
    )
    b = np.array(
        [
            [0.0, 0.0],
            [1.0 / m1, b1 * b2 / (m1 * m2)],
            [0.0, -b2 / m2],
            [1.0 / m1 + 1.0 / m2, -k2 / m2],
        ]
    )
    c = np.array([[0.0, 0.0, 1.0, 0.0]])
    d = np.zeros((1, 2))
    return a, b, c, d


def augment(ad, bd, c, ts):
    """Aa = [Ad 0; ts*C 1], Ba = [Bd; 0]: x_i[k+1] = x_i[k] + ts*y[k]."""
    n = ad.shape[0]
    aa = np.block([[ad, np.zeros((n, 1))], [ts * c, np.ones((1, 1))]])
    ba = np.vstack([bd, np.zeros((1, bd.shape[1]))])
    return aa, ba


def step_metrics(y, ts, amplitude, band):
    """Peak |y|, overshoot (% of the step amplitude), settling time (band * amplitude)."""
    mag = np.abs(y)
    k_peak = int(np.argmax(mag))
    outside = np.nonzero(mag > band * amplitude)[0]
    settling = 0.0 if outside.size == 0 else (outside[-1] + 1) * ts
    return {
        "peak": float(y[k_peak]),
        "peak_time": k_peak * ts,
        "overshoot_pct": 100.0 * mag[k_peak] / amplitude,
        "settling_time": settling,
    }


def closed_loop_step(aa, ba, c, k_gain, ts):
    """Response of y = Y1 to a floor step U of STEP_M metres under u = -K x_a."""
    acl = aa - ba[:, :1] @ k_gain
    ca = np.hstack([c, np.zeros((1, 1))])
    cl = control.ss(acl, ba[:, 1:2], ca, np.zeros((1, 1)), ts)
    n = params.STEP_SAMPLES
    u = np.full(n, params.STEP_M)
    resp = control.forced_response(cl, T=np.arange(n) * ts, U=u)
    y = np.asarray(resp.outputs).reshape(-1)
    return step_metrics(y, ts, params.STEP_M, params.SETTLING_BAND)


def seat_discrete():
    a, b, c, d = seat_plant()
    sysd = control.c2d(control.ss(a, b, c, d), params.TS, method="zoh")
    aa, ba = augment(sysd.A, sysd.B, c, params.TS)
    return sysd, c, aa, ba


def w2():
    _, c, aa, ba = seat_discrete()
    k_gain, _, poles = control.dlqr(aa, ba[:, :1], np.diag(params.LQR_Q), params.LQR_R)
    return k_gain, poles, closed_loop_step(aa, ba, c, k_gain, params.TS)


def w2_check(out):
    k_gain, _, metrics = out
    return {"gain": np.asarray(k_gain).reshape(-1).tolist(), **metrics}


# ---------------------------------------------------------------- W3


class Lcg:
    """64-bit LCG (Knuth's MMIX constants), identical to the Rust side."""

    MASK = (1 << 64) - 1

    def __init__(self, seed):
        self.state = seed & self.MASK

    def uniform(self):
        """Uniform in [-1, 1): the top 53 bits of the state."""
        self.state = (self.state * 6364136223846793005 + 1442695040888963407) & self.MASK
        return 2.0 * ((self.state >> 11) * 2.0**-53) - 1.0


def dare_system(n):
    """Fixed random (A, B, Q, R): A scaled to spectral radius about 1, Q = I, R = I."""
    m = max(1, n // 5)
    rng = Lcg(params.DARE_SEED + n)
    scale = np.sqrt(3.0 / n)
    a = np.array([[rng.uniform() * scale for _ in range(n)] for _ in range(n)])
    b = np.array([[rng.uniform() for _ in range(m)] for _ in range(n)])
    return a, b, np.eye(n), np.eye(m)


def w3_check(x):
    return {"x": x.reshape(-1).tolist()}


# ---------------------------------------------------------------- W4


def chain_matrices(n):
    """N equal masses in a fixed-free chain: ground - m - m - ... - m."""
    mass, k = params.CHAIN_MASS, params.CHAIN_K
    kk = np.diag(np.full(n, 2.0 * k)) - np.diag(np.full(n - 1, k), 1) - np.diag(np.full(n - 1, k), -1)
    kk[-1, -1] = k
    return np.diag(np.full(n, mass)), kk


def w4(m, k):
    w2, shapes = sla.eigh(k, m)
    return np.sqrt(np.maximum(w2, 0.0)) / (2 * np.pi), shapes


def w4_check(out):
    return {"undamped_hz": out[0].tolist()}


# ---------------------------------------------------------------- W5


def exact_pairs(z):
    """Real zeros made real and each complex pair made exactly conjugate.

    Without slycot, python-control computes zeros as generalized eigenvalues,
    whose pairs are conjugate only to rounding; place_poles insists on exact pairs.
    """
    tol = 1e-9 * np.abs(z)
    upper = z[z.imag > tol]
    return np.concatenate([z[np.abs(z.imag) <= tol].real, upper, upper.conj()])


def w5():
    modal = w1()
    sysd, c, aa, ba = seat_discrete()
    k_lqr, _, _ = control.dlqr(aa, ba[:, :1], np.diag(params.LQR_Q), params.LQR_R)
    lqr_step = closed_loop_step(aa, ba, c, k_lqr, params.TS)
    plant_u = control.ss(sysd.A, sysd.B[:, :1], c, np.zeros((1, 1)), params.TS)
    zeros = exact_pairs(control.zeros(plant_u))
    poles = np.concatenate([zeros, params.EXTRA_POLES])
    k_place = control.place(aa, ba[:, :1], poles)
    place_step = closed_loop_step(aa, ba, c, k_place, params.TS)
    return modal, k_lqr, lqr_step, zeros, k_place, place_step


def w5_check(out):
    modal, k_lqr, lqr_step, zeros, k_place, place_step = out
    zs = sorted(zeros.tolist(), key=lambda z: (z.real, z.imag))
    return {
        "undamped_hz": modal[0].tolist(),
        "lqr_gain": np.asarray(k_lqr).reshape(-1).tolist(),
        "lqr_step": lqr_step,
        "zeros_re": [z.real for z in zs],
        "zeros_im": [z.imag for z in zs],
        "place_gain": np.asarray(k_place).reshape(-1).tolist(),
        "place_step": place_step,
    }


# ---------------------------------------------------------------- W6
# Seat optimisation (lumped::design::Problem on the library side): minimise the Wk-weighted r.m.s.
# head acceleration of the 9-DoF model (Table 3 with Kf/Cf interchanged) on an
# ISO 8608 class-C road at 40 km/h over (ln k5, ln c5), r.m.s. seat travel
# <= 50/3 mm, k5 in [5e3, 2e5], c5 in [50, 2e4]: level 3 of lumped's SpectralRule,
# road PSD and Wk response as the Rust side, exact adjoint gradients in numpy,
# scipy.optimize SLSQP (bounds and the inequality natively).

SEAT_SPEED = 40.0 / 3.6
SEAT_GD_C = 256e-6  # Gd(n0) of class C, m^3
SEAT_LIMIT = 0.05 / 3.0
SEAT_BOUNDS = [(np.log(5e3), np.log(2e5)), (np.log(50.0), np.log(2e4))]
GL_X = np.array([0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363])
GL_W = np.array([0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763])


def seat_nodes(delay):
    """Frequencies (Hz) and weights of lumped's SpectralRule at level 3 (a fixed rule)."""
    band, low, high, steps, delay_step = (1e-4, 1e3), 0.1, 40.0, (0.5, 0.08, 0.5), 0.5
    max_width = delay_step / delay if delay > 0 else np.inf
    f, w = [], []
    a = band[0]
    while a < band[1]:
        if a < low:
            b = min(a * np.exp(steps[0]), low)
        elif a < high:
            b = min(a + min(a * np.expm1(steps[1]), max_width), high)
        else:
            b = min(a * np.exp(steps[2]), band[1])
        mid, half = (a + b) / 2, (b - a) / 2
        for x, wq in zip(GL_X, GL_W):
            f += [mid - half * x, mid + half * x]
            w += [wq * half, wq * half]
        a = b
    return np.array(f), np.array(w)


def wk_squared(f):
    """|Wk(j 2 pi f)|^2 by the sections of ISO 2631-1 (as lumped::comfort::Weighting::Wk)."""
    s = 2j * np.pi * f
    om = lambda hz: 2 * np.pi * hz
    w1, w2, w3, w4, w5, w6 = om(0.4), om(100.0), om(12.5), om(12.5), om(2.37), om(3.35)
    h = s**2 / (s**2 + w1 * np.sqrt(2) * s + w1**2)
    h *= w2**2 / (s**2 + w2 * np.sqrt(2) * s + w2**2)
    h *= (w4**2 / w3 * s + w4**2) / (s**2 + w4 / 0.63 * s + w4**2)
    h *= (s**2 + w5 / 0.91 * s + w5**2) / (s**2 + w6 / 0.91 * s + w6**2)
    return np.abs(h) ** 2


def seat_problem():
    p = dict(params.VEHICLE_CREW)
    p["kf"], p["cf"], p["kr"], p["cr"] = p["cf"], p["kf"], p["cr"], p["kr"]
    delay = (p["l1"] + p["l2"]) / SEAT_SPEED
    f, wq = seat_nodes(delay)
    omega = 2 * np.pi * f
    n0 = 0.1
    g = SEAT_GD_C * (f / (SEAT_SPEED * n0)) ** -2 / SEAT_SPEED
    p["k5"] = p["c5"] = 0.0
    m, c, k = vehicle_crew_matrices(p)  # without the seat suspension, added per design
    # road inputs: a1 under the front wheel ywf (index 8), a2 = a1 delayed under the rear ywr (7)
    b = np.zeros((len(f), 9), dtype=complex)
    b[:, 8] = -(p["kwf"] + 1j * omega * p["cwf"])
    b[:, 7] = -(p["kwr"] + 1j * omega * p["cwr"]) * np.exp(-1j * omega * delay)
    z0 = k[None, :, :] - omega[:, None, None] ** 2 * m[None] + 1j * omega[:, None, None] * c[None]
    return {"omega": omega, "w_head": wq * g * wk_squared(f), "w_travel": wq * g, "z0": z0, "b": b}


def seat_values(x, pr):
    """a_w, travel and their gradients in (ln k5, ln c5), adjoint per node."""
    k5, c5 = np.exp(x)
    om = pr["omega"]
    gvec = np.zeros(9)
    gvec[4], gvec[5] = 1.0, -1.0  # y5 - y (xp = 0)
    gg = np.outer(gvec, gvec)
    z = pr["z0"] + (k5 + 1j * om[:, None, None] * c5) * gg[None]
    r_head = np.zeros((len(om), 9), dtype=complex)
    r_head[:, 0] = -(om**2)
    r_travel = np.broadcast_to(gvec.astype(complex), (len(om), 9))
    rhs = np.stack([pr["b"], r_head, r_travel], axis=2)
    sol = np.linalg.solve(z, rhs)
    xs, psi_h, psi_t = sol[:, :, 0], sol[:, :, 1], sol[:, :, 2]
    gx = xs[:, 4] - xs[:, 5]
    out = []
    for r, psi, w in ((r_head, psi_h, pr["w_head"]), (r_travel, psi_t, pr["w_travel"])):
        h = np.einsum("ij,ij->i", r, xs)
        gpsi = psi[:, 4] - psi[:, 5]
        dh_dk = -gpsi * gx
        dh_dc = -1j * om * gpsi * gx
        j = np.sum(w * np.abs(h) ** 2)
        dj = [np.sum(w * 2 * np.real(np.conj(h) * d)) for d in (dh_dk, dh_dc)]
        rms = np.sqrt(j)
        out.append((rms, np.array([k5 * dj[0], c5 * dj[1]]) / (2 * rms)))
    return out


def w6(pr):
    import scipy.optimize as so

    x0 = np.log([params.VEHICLE_CREW["k5"], params.VEHICLE_CREW["c5"]])
    a0 = seat_values(x0, pr)[0][0]
    cache = {}

    def at(x):
        key = tuple(x)
        if key not in cache:
            cache.clear()
            cache[key] = seat_values(x, pr)
        return cache[key]

    res = so.minimize(
        lambda x: at(x)[0][0] / a0,
        x0,
        jac=lambda x: at(x)[0][1] / a0,
        method="SLSQP",
        bounds=SEAT_BOUNDS,
        constraints=[{
            "type": "ineq",
            "fun": lambda x: 1.0 - at(x)[1][0] / SEAT_LIMIT,
            "jac": lambda x: -at(x)[1][1] / SEAT_LIMIT,
        }],
        options={"ftol": 1e-14, "maxiter": 200},
    )
    return np.exp(res.x), at(res.x)[0][0]


def w6_check(out):
    seat, aw = out
    return {"seat_opt": [float(v) for v in seat], "seat_aw": float(aw)}

# ---------------------------------------------------------------- O7
# Design optimisation of a 7-DoF cab (benches/common/models.rs Cab7) as a user
# would write it in numpy/scipy: assemble M, C, K from the element list, the
# varied seat (ks, cs) and mount (kcab) added per design; the r.m.s. on
# lumped's SpectralRule nodes (level O7_RULE_LEVEL, one wheel: no delay
# panels) with exact adjoint gradients; SLSQP in ln p with the travel limit.


def o7_nodes(level):
    """Frequencies (Hz) and weights of lumped's SpectralRule at `level`, one wheel."""
    band, low, high = (1e-4, 1e3), 0.1, 40.0
    scale = 0.5**level
    steps = (4.0 * scale, 0.64 * scale, 4.0 * scale)
    f, w = [], []
    a = band[0]
    while a < band[1]:
        if a < low:
            b = min(a * np.exp(steps[0]), low)
        elif a < high:
            b = min(a + a * np.expm1(steps[1]), high)
        else:
            b = min(a * np.exp(steps[2]), band[1])
        mid, half = (a + b) / 2, (b - a) / 2
        for x, wq in zip(GL_X, GL_W):
            f += [mid - half * x, mid + half * x]
            w += [wq * half, wq * half]
        a = b
    return np.array(f), np.array(w)


def o7_problem():
    n = len(params.O7_MASSES)
    m, c, k = np.diag(params.O7_MASSES), np.zeros((n, n)), np.zeros((n, n))
    kw, cw = np.zeros(n), np.zeros(n)
    for kv, cv, a, b in params.O7_ELEMENTS:
        if b == "w":
            k[a, a] += kv
            c[a, a] += cv
            kw[a] -= kv
            cw[a] -= cv
            continue
        for mat, v in ((k, kv), (c, cv)):
            mat[a, a] += v
            mat[b, b] += v
            mat[a, b] -= v
            mat[b, a] -= v
    f, wq = o7_nodes(params.O7_RULE_LEVEL)
    omega = 2 * np.pi * f
    g = SEAT_GD_C * (f / (params.O7_SPEED * 0.1)) ** -2 / params.O7_SPEED
    seat, mount = np.zeros(n), np.zeros(n)
    seat[list(params.O7_SEAT)] = 1.0, -1.0
    mount[list(params.O7_MOUNT)] = 1.0, -1.0
    z0 = k[None] - omega[:, None, None] ** 2 * m[None] + 1j * omega[:, None, None] * c[None]
    b = -(kw[None, :] + 1j * omega[:, None] * cw[None, :])
    r_head = np.zeros((len(f), n), dtype=complex)
    r_head[:, 0] = -(omega**2)
    r_travel = np.broadcast_to(seat.astype(complex), (len(f), n))
    return {
        "omega": omega, "z0": z0, "b": b, "seat": seat, "mount": mount,
        "rows": (r_head, r_travel), "w": (wq * g * wk_squared(f), wq * g),
    }


def o7_values(x, pr):
    """a_w, travel and their gradients in (ln ks, ln cs, ln kcab), adjoint per node."""
    p = np.exp(x)
    om, gs, gm = pr["omega"], pr["seat"], pr["mount"]
    ss, mm = np.outer(gs, gs), np.outer(gm, gm)
    z = pr["z0"] + (p[0] + 1j * om[:, None, None] * p[1]) * ss[None] + p[2] * mm[None]
    rhs = np.stack([pr["b"], *pr["rows"]], axis=2)
    sol = np.linalg.solve(z, rhs)
    xs = sol[:, :, 0]
    sx, mx = xs @ gs, xs @ gm
    out = []
    for i, (r, w) in enumerate(zip(pr["rows"], pr["w"])):
        psi = sol[:, :, 1 + i]
        h = np.einsum("ij,ij->i", r, xs)
        sp, mp = psi @ gs, psi @ gm
        dh = (-sp * sx, -1j * om * sp * sx, -mp * mx)
        rms = np.sqrt(np.sum(w * np.abs(h) ** 2))
        dj = np.array([np.sum(w * 2 * np.real(np.conj(h) * d)) for d in dh])
        out.append((rms, p * dj / (2 * rms)))
    return out


def o7(pr):
    import scipy.optimize as so

    x0 = np.log([params.O7_START[k] for k in ("ks", "cs", "kcab")])
    a0 = o7_values(x0, pr)[0][0]
    cache = {}

    def at(x):
        key = tuple(x)
        if key not in cache:
            cache.clear()
            cache[key] = o7_values(x, pr)
        return cache[key]

    res = so.minimize(
        lambda x: at(x)[0][0] / a0,
        x0,
        jac=lambda x: at(x)[0][1] / a0,
        method="SLSQP",
        bounds=[(np.log(lo), np.log(hi)) for lo, hi in params.O7_BOUNDS],
        constraints=[{
            "type": "ineq",
            "fun": lambda x: 1.0 - at(x)[1][0] / params.O7_TRAVEL_LIMIT,
            "jac": lambda x: -at(x)[1][1] / params.O7_TRAVEL_LIMIT,
        }],
        options={"ftol": 1e-14, "maxiter": 200},
    )
    v = at(res.x)
    return np.exp(res.x), v[0][0], v[1][0]


def o7_check(out):
    p, aw, travel = out
    return {"o7_opt": [float(v) for v in p], "o7_aw": float(aw), "o7_travel": float(travel)}


# ---------------------------------------------------------------- comfort
# C1: ride r.m.s. of the 9-DoF crew's head, Wk weighted, class-C road at
# 10 m/s, wheels a1 (front) and a2 0.5 s behind: the PSD
# |sum_i H_i e^{-jw tau_i}|^2 G(f) |Wk|^2 integrated in ln f by composite
# 8-point Gauss-Legendre (700 panels, 1 mHz - 10 kHz), numpy batched solves.
# C2: Wk applied to 10 min of 1 kHz data with scipy.signal (bilinear
# transform of the analog weighting, second-order sections).

import scipy.signal as ssig


def wk_tf():
    w = lambda f: 2 * np.pi * f
    q1 = 1 / np.sqrt(2)
    num = np.polymul([1, 0, 0], [w(100) ** 2])
    den = np.polymul([1, w(0.4) / q1, w(0.4) ** 2], [1, w(100) / q1, w(100) ** 2])
    num = np.polymul(num, [w(12.5) ** 2 / w(12.5), w(12.5) ** 2])
    den = np.polymul(den, [1, w(12.5) / 0.63, w(12.5) ** 2])
    num = np.polymul(num, [1, w(2.37) / 0.91, w(2.37) ** 2])
    den = np.polymul(den, [1, w(3.35) / 0.91, w(3.35) ** 2])
    return num, den


def c1_setup(p=params.VEHICLE_CREW, speed=10.0):
    m, c, k = vehicle_crew_matrices(p)
    kw = np.zeros((9, 2))
    cw = np.zeros((9, 2))
    kw[8, 0], cw[8, 0] = -p["kwf"], -p["cwf"]  # a1 under the front wheel
    kw[7, 1], cw[7, 1] = -p["kwr"], -p["cwr"]  # a2 under the rear wheel
    x, wts = np.polynomial.legendre.leggauss(8)
    edges = np.linspace(np.log(1e-3), np.log(1e4), 701)
    mid, half = (edges[1:] + edges[:-1]) / 2, (edges[1:] - edges[:-1]) / 2
    u = (mid[:, None] + half[:, None] * x[None, :]).ravel()
    weights = (half[:, None] * wts[None, :]).ravel()
    delays = np.array([0.0, (p["l1"] + p["l2"]) / speed])
    return m, c, k, kw, cw, np.exp(u), weights, delays, speed


C1 = None


def c1():
    m, c, k, kw, cw, f, weights, delays, speed = C1
    om = 2 * np.pi * f
    z = k[None] - om[:, None, None] ** 2 * m[None] + 1j * om[:, None, None] * c[None]
    rhs = -(kw[None] + 1j * om[:, None, None] * cw[None])
    q = np.linalg.solve(z, rhs)
    h = -(om ** 2)[:, None] * q[:, 0, :]  # head acceleration per wheel
    total = (h * np.exp(-1j * om[:, None] * delays[None, :])).sum(axis=1)
    num, den = wk_tf()
    wk = np.polyval(num, 1j * om) / np.polyval(den, 1j * om)
    road = 256e-6 * 0.01 * speed / f ** 2
    g = np.abs(total) ** 2 * road * np.abs(wk) ** 2
    return float(np.sqrt(np.sum(g * f * weights)))


def c1_check(v):
    return {"ride_rms": v}


C2_SIGNAL = None
C2_SOS = None


def c2():
    return ssig.sosfilt(C2_SOS, C2_SIGNAL)


def c2_check(y):
    return {"weighted_rms": float(np.sqrt(np.mean(y * y)))}


def comfort_results():
    global C1, C2_SIGNAL, C2_SOS
    C1 = c1_setup()
    t = np.arange(600_000) / 1000.0
    C2_SIGNAL = np.sin(2 * np.pi * 4 * t) + 0.3 * np.sin(2 * np.pi * 31 * t)
    num, den = wk_tf()
    bz, az = ssig.bilinear(num, den, fs=1000.0)
    C2_SOS = ssig.tf2sos(bz, az)
    return [run("C1 ride rms 9-DoF head Wk", c1, c1_check), run("C2 Wk filter 10 min 1 kHz", c2, c2_check)]


# ---------------------------------------------------------------- F1-F3


def f_omega():
    return np.logspace(-1.0, 3.0, params.F_FREQUENCIES)


def f1_system():
    """Physical A of the vehicle-crew model, unit force on the chassis bounce y, output head y1."""
    m, c, k = vehicle_crew_matrices()
    a = first_order(m, c, k)
    n = m.shape[0]
    b = np.zeros((2 * n, 1))
    b[n + 5, 0] = 1.0 / m[5, 5]
    cc = np.zeros((1, 2 * n))
    cc[0, 0] = 1.0
    return control.ss(a, b, cc, np.zeros((1, 1)))


def f2_system():
    """Chain of F_CHAIN masses, Rayleigh damping, force on the last mass, displacement of the first."""
    m, k = chain_matrices(params.F_CHAIN)
    c = params.F_CHAIN_ALPHA * m + params.F_CHAIN_BETA * k
    n = m.shape[0]
    a = first_order(m, c, k)
    b = np.zeros((2 * n, 1))
    b[2 * n - 1, 0] = 1.0 / m[0, 0]
    cc = np.zeros((1, 2 * n))
    cc[0, 0] = 1.0
    return control.ss(a, b, cc, np.zeros((1, 1)))


def f_response(sys, omega):
    return control.frequency_response(sys, omega)


def f_check(resp):
    return {"mag": np.abs(np.asarray(resp.frdata).reshape(-1)).tolist()}


def f3_system():
    """A = R sqrt(3/n) - 3 I, R uniform from the LCG row by row; Q = I."""
    n = params.F_LYAP_N
    rng = Lcg(params.F_LYAP_SEED)
    scale = np.sqrt(3.0 / n)
    r = np.array([[rng.uniform() * scale for _ in range(n)] for _ in range(n)])
    return r - 3.0 * np.eye(n), np.eye(n)


def f_entries():
    omega = f_omega()
    s1, s2 = f1_system(), f2_system()
    a, q = f3_system()
    return [
        run("F1 vehicle-crew freqresp 1000", lambda: f_response(s1, omega), f_check),
        run("F2 chain-100 freqresp 1000", lambda: f_response(s2, omega), f_check),
        run(f"F3 lyap n={params.F_LYAP_N}", lambda: sla.solve_continuous_lyapunov(a, -q), w3_check),
    ]


# ---------------------------------------------------------------- design-loop family


def family_matrices(model):
    """M, C, K, Kw, Cw, Fu of a family model, element by element.

    A spring k between ports a and b (deflection d = g'q + h'w) adds k g g'
    to K and k g h' to Kw; a damper likewise to C and Cw; the actuator adds
    g_a - g_b to Fu. Equations: M q'' + C q' + K q = -Kw w - Cw w' + Fu u.
    """
    names = [name for name, _ in model["coords"]]
    n = len(names)
    m = np.diag([mass for _, mass in model["coords"]])
    k, c = np.zeros((n, n)), np.zeros((n, n))
    kw, cw = np.zeros((n, 1)), np.zeros((n, 1))

    def port(name):
        g, h = np.zeros(n), np.zeros(1)
        if name == "w":
            h[0] = 1.0
        else:
            g[names.index(name)] = 1.0
        return g, h

    for kk, cc, a, b in model["elements"]:
        ga, ha = port(a)
        gb, hb = port(b)
        g, h = ga - gb, ha - hb
        k += kk * np.outer(g, g)
        c += cc * np.outer(g, g)
        kw += kk * np.outer(g, h)
        cw += cc * np.outer(g, h)
    fu = (port(model["actuator"][0])[0] - port(model["actuator"][1])[0]).reshape(n, 1)
    travel = port(model["travel"][0])[0] - port(model["travel"][1])[0]
    return m, c, k, kw, cw, fu, travel


def family_design(model):
    """Modes, ZOH of the proper realization at 1 kHz, integrator, DLQR, 10 s step, metrics.

    Proper states x = [q; v], v = q' + M^-1 Cw w, inputs [w, u]:
    A = [0 I; -M^-1 K  -M^-1 C], Bw = [-M^-1 Cw; M^-1 (C M^-1 Cw - Kw)], Bu = [0; M^-1 Fu].
    """
    m, c, k, kw, cw, fu, travel = family_matrices(model)
    n = m.shape[0]
    w2, _ = sla.eigh(k, m)
    freqs = np.sqrt(np.maximum(w2, 0.0)) / (2 * np.pi)
    minv_k, minv_c = np.linalg.solve(m, k), np.linalg.solve(m, c)
    minv_cw, minv_fu = np.linalg.solve(m, cw), np.linalg.solve(m, fu)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv_k, -minv_c]])
    bw = np.vstack([-minv_cw, np.linalg.solve(m, c @ minv_cw - kw)])
    bu = np.vstack([np.zeros((n, 1)), minv_fu])
    cy = np.hstack([travel, np.zeros(n)]).reshape(1, 2 * n)
    ts = params.FAMILY_TS
    sysd = control.c2d(control.ss(a, np.hstack([bw, bu]), cy, np.zeros((1, 2))), ts, method="zoh")
    aa, ba = augment(sysd.A, sysd.B, cy, ts)
    ca = np.hstack([cy, np.zeros((1, 1))])
    q = params.FAMILY_Q_TRAVEL * ca.T @ ca
    q[-1, -1] += params.FAMILY_Q_INTEGRAL
    k_gain, _, _ = control.dlqr(aa, ba[:, 1:2], q, params.FAMILY_R)
    acl = aa - ba[:, 1:2] @ k_gain
    cl = control.ss(acl, ba[:, 0:1], ca, np.zeros((1, 1)), ts)
    samples = params.FAMILY_STEP_SAMPLES
    # python-control has no cheaper outputs-only path: for a discrete system
    # forced_response always runs scipy.signal.dlsim, which computes the
    # states; return_states=False only leaves them out of the result.
    resp = control.forced_response(cl, T=np.arange(samples) * ts, U=np.full(samples, params.STEP_M))
    y = np.asarray(resp.outputs).reshape(-1)
    return freqs, k_gain, step_metrics(y, ts, params.STEP_M, params.SETTLING_BAND)


def family_design_two_outputs(model):
    """family_design on a model with two outputs: the same modes, ZOH,
    integrator of the travel (output 0) and DLQR; the closed loop
    u = -K x_a + v keeps the inputs [w, v] and both outputs, and its step on
    w is run as a two-input, two-output system; the metrics are the travel's.
    """
    travel_model = dict(model, travel=model["outputs"][0])
    m, c, k, kw, cw, fu, _ = family_matrices(travel_model)
    n = m.shape[0]
    names = [name for name, _ in model["coords"]]

    def deflection(first, second):
        g = np.zeros(2 * n)
        g[names.index(first)] += 1.0
        g[names.index(second)] -= 1.0
        return g

    w2, _ = sla.eigh(k, m)
    freqs = np.sqrt(np.maximum(w2, 0.0)) / (2 * np.pi)
    minv_k, minv_c = np.linalg.solve(m, k), np.linalg.solve(m, c)
    minv_cw, minv_fu = np.linalg.solve(m, cw), np.linalg.solve(m, fu)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv_k, -minv_c]])
    bw = np.vstack([-minv_cw, np.linalg.solve(m, c @ minv_cw - kw)])
    bu = np.vstack([np.zeros((n, 1)), minv_fu])
    cy = np.vstack([deflection(*pair) for pair in model["outputs"]])
    ts = params.FAMILY_TS
    sysd = control.c2d(control.ss(a, np.hstack([bw, bu]), cy, np.zeros((2, 2))), ts, method="zoh")
    aa, ba = augment(sysd.A, sysd.B, cy[0:1], ts)
    ca = np.hstack([cy, np.zeros((2, 1))])
    q = params.FAMILY_Q_TRAVEL * ca[0:1].T @ ca[0:1]
    q[-1, -1] += params.FAMILY_Q_INTEGRAL
    k_gain, _, _ = control.dlqr(aa, ba[:, 1:2], q, params.FAMILY_R)
    acl = aa - ba[:, 1:2] @ k_gain
    cl = control.ss(acl, ba, ca, np.zeros((2, 2)), ts)
    samples = params.FAMILY_STEP_SAMPLES
    u = np.zeros((2, samples))
    u[0] = params.STEP_M
    resp = control.forced_response(cl, T=np.arange(samples) * ts, U=u)
    y = np.asarray(resp.outputs)[0]
    return freqs, k_gain, step_metrics(y, ts, params.STEP_M, params.SETTLING_BAND)


def family_check(out):
    freqs, k_gain, metrics = out
    return {"undamped_hz": freqs.tolist(), "gain": np.asarray(k_gain).reshape(-1).tolist(), "step": metrics}


# ---------------------------------------------------------------- driver


# An argument selects workloads by substring, as on the Rust side.
FILTER = sys.argv[1] if len(sys.argv) > 1 else None


def run(name, work, check):
    """Times `work` and records its check, or None for a workload the filter leaves out."""
    if FILTER is not None and FILTER not in name:
        return None
    seconds, reps = median_seconds(work)
    return {"name": name, "median_s": seconds, "reps": reps, "check": check(work())}


def main():
    results = [run("W1 vehicle-crew modal", w1, w1_check), run("W2 seat ZOH+DLQR+step", w2, w2_check)]
    for n in params.DARE_SIZES:
        a, b, q, r = dare_system(n)
        results.append(run(f"W3 DARE n={n}", lambda: sla.solve_discrete_are(a, b, q, r), w3_check))
    for n in params.CHAIN_SIZES:
        m, k = chain_matrices(n)
        results.append(run(f"W4 chain N={n}", lambda: w4(m, k), w4_check))
    results.append(run("W5 paper pipeline", w5, w5_check))
    seat = seat_problem()
    results.append(run("W6 seat optimisation", lambda: w6(seat), w6_check))
    cab = o7_problem()
    results.append(run("O7 design optimisation 7 DoF", lambda: o7(cab), o7_check))
    results.extend(comfort_results())
    results += f_entries()
    for name, model in params.FAMILY.items():
        results.append(run(name, lambda model=model: family_design(model), family_check))
    for name, model in params.UNSEEN.items():
        results.append(run(name, lambda model=model: family_design_two_outputs(model), family_check))
    results = [r for r in results if r is not None]
    versions = {
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "control": control.__version__,
    }
    json.dump({"side": "python", "versions": versions, "results": results}, sys.stdout)
    print()


if __name__ == "__main__":
    main()
