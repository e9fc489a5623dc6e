"""Reference response of the 9-DoF vehicle-crew model with end-stops on the
seat mount over the paper's bump (tests/endstops_vehicle.rs).

Builds the vehicle from its topology with numpy (`vehicle()` of
paper_reference.py, the physical reading of Table 3: the suspension
stiffness and damping values interchanged), adds the seat stop of
`VehicleCrewWithStops` (travel y5 - y - xp*theta free within +-0.05 m,
k = 2e5 N/m, c = 500 N s/m beyond) and integrates the piecewise-linear
equations of motion with SciPy's solve_ivp (DOP853, rtol 1e-12, atol
1e-14) one input sample at a time (the input is linear between samples),
with terminal events for every switch, restarted at each event in the new
regime (the switching rules of model/tests/fixtures/make_endstop_fixtures.py).
The input: the paper's bump (0.15 m, 4 m, 11.11 m/s, two periods as
printed) under the front wheel (a1) from t = 0 and under the rear one (a2)
(l1 + l2)/V later, sampled at 2 kHz for 2 s.

Writes tests/fixtures/endstop_vehicle.json: the seat travel and the head
displacement at every sample and the events.

Run:  python3 tests/make_endstop_fixtures.py
"""
import os
import sys

import numpy as np
from scipy.integrate import solve_ivp

from paper_reference import COORDS, TABLE, vehicle

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
from fixture_json import write_fixture  # noqa: E402  (the workspace's scripts/)

HERE = os.path.dirname(os.path.abspath(__file__))

p = dict(TABLE, kf=1.043658e6, cf=0.51905e5)
M, C, K, Kw, Cw = vehicle(p)
n = 9
minv = np.linalg.inv(M)
g = np.zeros(n)
g[COORDS.index("y5")] = 1.0
g[COORDS.index("y")] = -1.0
g[COORDS.index("theta")] = -p["xp"]
k_stop, c_stop, gap = 2.0e5, 500.0, 0.05

fs = 2000.0
ts = 1.0 / fs
N = 4001
t = np.arange(N) * ts
A_, lam, V = 0.15, 4.0, 11.11
omega, delay = 2 * np.pi * V / lam, (p["l1"] + p["l2"]) / V


def bump(tt):
    inside = (tt >= 0) & (tt <= 2 * lam / V)
    return np.where(inside, 0.5 * A_ * (1 - np.cos(omega * tt)), 0.0)


w = np.vstack([bump(t), bump(t - delay)])  # [a1; a2]


def kin(side, x):
    d = g @ x[:n]
    dv = g @ x[n:]
    return side * d - gap, side * dv


def accel(x, wv, wd, state):
    q, v = x[:n], x[n:]
    rhs = -K @ q - C @ v - Kw @ wv - Cw @ wd
    if state[0] == "contact":
        side = state[1]
        pp, pv = kin(side, x)
        rhs = rhs - side * g * (k_stop * pp + c_stop * pv)
    return minv @ rhs


def watches(state):
    if state[0] == "open":
        return [("pen", 1), ("pen", -1)]
    if state[0] == "inside":
        return [("force", state[1]), ("clear", state[1])]
    return [("release", state[1])]


def switching(watch, x):
    kind, side = watch
    pp, pv = kin(side, x)
    if kind == "pen":
        return pp
    if kind == "clear":
        return -pp
    f = k_stop * pp + c_stop * pv
    return f if kind == "force" else -f


state = ("open", 0)
x = np.zeros(2 * n)
xs = [x.copy()]
events = []
for k in range(N - 1):
    t0, t1 = t[k], t[k + 1]
    wd = (w[:, k + 1] - w[:, k]) / ts
    tc = t0
    while True:
        def f(tt, xx):
            return np.concatenate([xx[n:], accel(xx, w[:, k] + wd * (tt - t0), wd, state)])

        evs = []
        for watch in watches(state):
            def ev(tt, xx, watch=watch):
                return switching(watch, xx)
            ev.terminal = True
            ev.direction = 1
            evs.append((watch, ev))
        sol = solve_ivp(f, (tc, t1), x, method="DOP853", rtol=1e-12, atol=1e-14,
                        events=[e[1] for e in evs])
        hit = None
        for (watch, _), te, ye in zip(evs, sol.t_events, sol.y_events):
            for tt, yy in zip(te, ye):
                if tt > tc + 1e-13 and (hit is None or tt < hit[1]):
                    hit = (watch, tt, yy)
        if hit is None or sol.status == 0:
            assert sol.t[-1] == t1, (sol.t[-1], t1)
            x = sol.y[:, -1]
            break
        (kind, side), te, xe = hit
        if kind in ("pen", "force"):
            state = ("contact", side)
            events.append({"time": float(te), "kind": "contact", "side": side})
        elif kind == "clear":
            state = ("open", 0)
        else:
            pp, _ = kin(side, xe)
            state = ("inside", side) if pp > 0 else ("open", 0)
            events.append({"time": float(te), "kind": "release", "side": side})
        x = xe
        tc = te
    xs.append(x.copy())
xs = np.array(xs).T
travel = g @ xs[:n]
print(f"{len(events)} events; peak travel {np.abs(travel).max():.4f} m")
for e in events:
    print(e)
write_fixture(__file__, "fixtures/endstop_vehicle.json", {"ts": ts, "inputs": w.tolist(), "travel": travel.tolist(),
                                                         "head": xs[0].tolist(), "events": events})
