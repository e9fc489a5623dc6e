"""Reference frequency responses of the seed paper's models (tests/frequency_response.rs).

Builds the 9-DoF vehicle-crew model and the 2-DoF crew seat from their
topology with numpy (the vehicle through `vehicle()` of paper_reference.py),
forms the proper realization (states [q; q' + M^-1 Cw w], inputs [w; u]) from
the formulas of ARCHITECTURE.md with every declared output, and evaluates it
with python-control's `frequency_response` (0.10.2) on 61 log-spaced
frequencies from 0.1 to 1000 rad/s plus each model's lightly damped
resonances. Writes tests/fixtures/freq_seed_models.json: per model the
frequencies, output and input names and the response as [re, im] pairs,
indexed [output][input][frequency].

Run:  python -m venv .venv && .venv/bin/pip install numpy scipy control
      .venv/bin/python tests/make_freq_fixtures.py
"""
import os
import sys

import control as ct
import numpy as np

from paper_reference import TABLE, vehicle

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
from fixture_json import write_fixture  # noqa: E402  (the workspace's scripts/)

HERE = os.path.dirname(os.path.abspath(__file__))


def proper(M, C, K, Kw, Cw, Fu, Cq, Cv, Ca):
    """A, B, C, D of the proper realization (all displacement outputs have Dw = Dwd = 0 here)."""
    n = M.shape[0]
    Mi = np.linalg.inv(M)
    G = Mi @ Cw
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ K, -Mi @ C]])
    Bw = np.vstack([-G, Mi @ (C @ G - Kw)])
    Bu = np.vstack([np.zeros((n, Fu.shape[1])), Mi @ Fu])
    Cs = np.hstack([Cq - Ca @ Mi @ K, Cv - Ca @ Mi @ C])
    assert np.allclose(Ca @ G, 0), "an output needs w' (not proper)"
    D = np.hstack([-Cv @ G + Ca @ Bw[n:], Ca @ Mi @ Fu])
    return A, np.hstack([Bw, Bu]), Cs, D


def vehicle_case():
    M, C, K, Kw, Cw = vehicle(TABLE)
    n = 9
    names = ["head", "upper_torso", "lower_torso", "pelvis", "seat", "chassis", "pitch"]
    p = 2 * len(names) + 1
    Cq, Cv, Ca = np.zeros((p, n)), np.zeros((p, n)), np.zeros((p, n))
    for i in range(7):
        Cq[i, i] = 1.0
        Ca[7 + i, i] = 1.0
    Cq[14, 4], Cq[14, 5], Cq[14, 6] = 1.0, -1.0, -TABLE["xp"]  # seat_travel = y5 - y - xp theta
    outputs = names + [f"{x}_acc" for x in names] + ["seat_travel"]
    return "VehicleCrew", (M, C, K, Kw, Cw, np.zeros((n, 0)), Cq, Cv, Ca), outputs, ["a1", "a2"]


def seat_case():
    ms, mus, ks, kus, cs, cus = 61.0, 10.0, 49340.0, 90000.0, 2475.0, 400.0
    M = np.diag([ms, mus])
    K = np.array([[ks, -ks], [-ks, ks + kus]])
    C = np.array([[cs, -cs], [-cs, cs + cus]])
    Kw, Cw = np.array([[0.0], [-kus]]), np.array([[0.0], [-cus]])
    Fu = np.array([[1.0], [-1.0]])
    Cq = np.array([[1.0, -1.0], [0.0, 0.0]])
    Ca = np.array([[0.0, 0.0], [1.0, 0.0]])
    return "CrewSeat", (M, C, K, Kw, Cw, Fu, Cq, np.zeros((2, 2)), Ca), ["travel", "occupant_acc"], ["w", "u"]


def case(name, mats, outputs, inputs):
    A, B, Cs, D = proper(*mats)
    sys = ct.ss(A, B, Cs, D)
    poles = np.linalg.eigvals(A)
    resonances = sorted(abs(s.imag) for s in poles if s.imag > 0 and -s.real / abs(s) < 0.2)
    omega = np.unique(np.concatenate([np.logspace(-1, 3, 61), resonances]))
    g = ct.frequency_response(sys, omega).fresp  # (outputs, inputs, frequencies)
    return {
        "model": name,
        "omega": omega.tolist(),
        "outputs": outputs,
        "inputs": inputs,
        "response": [[[[z.real, z.imag] for z in g[i, j]] for j in range(g.shape[1])]
                     for i in range(g.shape[0])],
    }


if __name__ == "__main__":
    cases = [case(*vehicle_case()), case(*seat_case())]
    write_fixture(__file__, "fixtures/freq_seed_models.json", {"cases": cases})
