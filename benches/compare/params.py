"""Workload parameters of the comparison harness.

Kept in step with benches/common/params.rs (the Rust side); the report
(benches/compare/report.py) fails when the two sides' numbers disagree, so a
drift between the two files does not go unnoticed.
"""

# Timing protocol: one warm-up call, then calls until TIME_BUDGET_S seconds
# were spent and at least MIN_REPS calls made, or MAX_REPS calls made.
TIME_BUDGET_S = 1.0
MIN_REPS = 5
MAX_REPS = 2000

# 9-DoF vehicle-crew model: Table 2 (occupant) and Table 3 (vehicle) of the paper, as printed.
VEHICLE_CREW = {
    "m1": 5.31, "m2": 28.49, "m3": 8.62, "m4": 12.78, "m5": 10.0,
    "c1": 400.0, "c2": 200.0, "c3": 330.0, "c4": 909.1, "c5": 200.0,
    "k1": 310000.0, "k2": 183000.0, "k3": 162800.0, "k4": 90000.0, "k5": 18000.0,
    "m6": 18473.0, "iy": 1.94e5, "mwr": 2012.5, "mwf": 2012.5,
    "kr": 0.51905e5, "kf": 0.51905e5, "cr": 1.043658e6, "cf": 1.043658e6,
    "kwr": 15750000.0, "kwf": 15750000.0, "cwr": 20275.5, "cwf": 20275.5,
    "xp": 0.0, "l1": 2.5, "l2": 2.5,
}

# 2-DoF crew seat (PAPER-NOTES.md Part 2).
CREW_SEAT = {"ms": 61.0, "mus": 10.0, "ks": 49340.0, "kus": 90000.0, "cs": 2475.0, "cus": 400.0}
TS = 0.0005
# DLQR weights on the augmented states [X1, X1', Y1, Y1', x_i] and on u.
LQR_Q = [0.0, 0.0, 1.0e7, 0.0, 1.0e9]
LQR_R = 1.0e-8
# Closed-loop step: floor step of STEP_M metres, STEP_SAMPLES samples (20,000 steps, 10 s).
STEP_M = 0.01
STEP_SAMPLES = 20001
SETTLING_BAND = 0.02
# Pole placement of the paper: the plant zeros and these two.
EXTRA_POLES = [0.9992, 0.5]

# W3: DARE sizes and the LCG seed (the seed of size n is DARE_SEED + n).
DARE_SIZES = [5, 20, 100]
DARE_SEED = 20261213

# W4: chain of N equal masses (kg) and springs (N/m), fixed-free.
CHAIN_SIZES = [10, 100, 1000]
CHAIN_MASS = 1.0
CHAIN_K = 1.0e4

# F1-F3 (benches/frequency_domain/mod.rs): 1,000 log-spaced frequencies from 0.1 to
# 1000 rad/s; F2 chain length and Rayleigh damping C = ALPHA M + BETA K; F3 order and seed.
F_FREQUENCIES = 1000
F_CHAIN = 100
F_CHAIN_ALPHA = 0.1
F_CHAIN_BETA = 1e-4
F_LYAP_N = 100
F_LYAP_SEED = 20261216

# Design-loop family (benches/common/models.rs): seat-in-vehicle models of 2,
# 5, 9 and 18 DoF. Each is a list of coordinates (name, mass), of elements
# (k, c, first port, second port; a port is a coordinate or "w", the floor or
# road displacement), the actuator (first, second) and the output travel
# (first - second). Coordinates are in the order model! declares them.
FAMILY_TS = 1e-3
FAMILY_STEP_SAMPLES = 10001
FAMILY_Q_TRAVEL = 1.0e7
FAMILY_Q_INTEGRAL = 1.0e9
FAMILY_R = 1.0e-8

_OCC_M = [5.31, 28.49, 8.62, 12.78]
_OCC_K = [310000.0, 183000.0, 162800.0, 90000.0]
_OCC_C = [400.0, 200.0, 330.0, 909.1]


def _crew(prefix, seat, mount):
    """A four-mass occupant `prefix[0..3]` on the seat `seat` mounted on `mount`."""
    coords = [(f"{prefix}[{i}]", _OCC_M[i]) for i in range(4)] + [(seat, 10.0)]
    elements = [(_OCC_K[i], _OCC_C[i], f"{prefix}[{i}]", f"{prefix}[{i + 1}]") for i in range(3)]
    elements += [(_OCC_K[3], _OCC_C[3], f"{prefix}[3]", seat), (18000.0, 200.0, seat, mount)]
    return coords, elements


def _seat5():
    coords, elements = _crew("y", "seat", "w")
    return {"coords": coords, "elements": elements, "actuator": ("y[3]", "seat"), "travel": ("y[3]", "seat")}


def _seat9():
    coords, elements = _crew("y", "seat", "cab")
    coords += [("cab", 250.0), ("chassis", 9000.0), ("axle", 1000.0), ("pad", 100.0)]
    elements += [
        (400000.0, 4000.0, "cab", "chassis"),
        (1000000.0, 50000.0, "chassis", "axle"),
        (8000000.0, 20000.0, "axle", "pad"),
        (15750000.0, 20275.5, "pad", "w"),
    ]
    return {"coords": coords, "elements": elements, "actuator": ("seat", "cab"), "travel": ("seat", "cab")}


def _seat18():
    coords, elements = [], []
    for prefix, seat in (("a", "sa"), ("b", "sb"), ("d", "sd")):
        c, e = _crew(prefix, seat, "cab")
        coords += c
        elements += e
    coords += [("cab", 400.0), ("chassis", 9000.0), ("axle", 1000.0)]
    elements += [
        (600000.0, 6000.0, "cab", "chassis"),
        (1000000.0, 50000.0, "chassis", "axle"),
        (15750000.0, 20275.5, "axle", "w"),
    ]
    return {"coords": coords, "elements": elements, "actuator": ("sa", "cab"), "travel": ("sa", "cab")}


FAMILY = {
    "D2 design loop 2 DoF": {
        "coords": [("occupant", 75.0), ("seat", 12.0)],
        "elements": [(60000.0, 1500.0, "occupant", "seat"), (80000.0, 500.0, "seat", "w")],
        "actuator": ("occupant", "seat"),
        "travel": ("occupant", "seat"),
    },
    "D5 design loop 5 DoF": _seat5(),
    "D9 design loop 9 DoF": _seat9(),
    "D18 design loop 18 DoF": _seat18(),
}

# Two models outside the family (benches/common/models.rs, SeatU5 and
# CabU12), for the rows "U5" and "U12": inputs [w, u] and two outputs, each
# a deflection (first - second); the first is the seat travel, which the
# design loop integrates, weights and measures. The closed loop keeps both
# inputs (the floor w and a force v added to the feedback) and both outputs.
_U_M = [4.2, 31.0, 15.5]
_U_K = [220000.0, 150000.0, 75000.0]
_U_C = [420.0, 780.0, 1100.0]


def _occupant_u(seat):
    """A three-mass occupant y[0..2] on the cushion of `seat` (14 kg)."""
    coords = [(f"y[{i}]", _U_M[i]) for i in range(3)] + [(seat, 14.0)]
    elements = [(_U_K[i], _U_C[i], f"y[{i}]", f"y[{i + 1}]") for i in range(2)]
    elements.append((_U_K[2], _U_C[2], "y[2]", seat))
    return coords, elements


def _seat_u5():
    coords, elements = _occupant_u("seat")
    coords.append(("base", 22.0))
    elements += [(22000.0, 350.0, "seat", "base"), (2400000.0, 3500.0, "base", "w")]
    return {
        "coords": coords,
        "elements": elements,
        "actuator": ("seat", "base"),
        "outputs": [("seat", "base"), ("y[0]", "seat")],
    }


def _cab_u12():
    coords, elements = _occupant_u("seat")
    coords += [("cab", 620.0), ("engine", 780.0), ("load", 2500.0), ("chassis", 4200.0)]
    coords += [("axle[0]", 520.0), ("axle[1]", 880.0), ("tyre[0]", 60.0), ("tyre[1]", 90.0)]
    elements += [
        (22000.0, 350.0, "seat", "cab"),
        (350000.0, 5200.0, "cab", "chassis"),
        (1200000.0, 6000.0, "engine", "chassis"),
        (3000000.0, 9000.0, "load", "chassis"),
    ]
    for i, (ksus, csus, kty, cty, kroad, croad) in enumerate(
        [(480000.0, 18000.0, 2200000.0, 1500.0, 8000000.0, 3000.0),
         (900000.0, 26000.0, 4000000.0, 2500.0, 12000000.0, 4500.0)]
    ):
        elements += [
            (ksus, csus, "chassis", f"axle[{i}]"),
            (kty, cty, f"axle[{i}]", f"tyre[{i}]"),
            (kroad, croad, f"tyre[{i}]", "w"),
        ]
    return {
        "coords": coords,
        "elements": elements,
        "actuator": ("seat", "cab"),
        "outputs": [("seat", "cab"), ("cab", "chassis")],
    }


UNSEEN = {
    "U5 design loop seat 5 DoF": _seat_u5(),
    "U12 design loop cab 12 DoF": _cab_u12(),
}


# O7 (benches/common/models.rs Cab7, benches/common/mod.rs O7_*): an occupant
# (head, torso, pelvis) on a seat in a cab on mounts on a frame on a wheel
# (7 DoF), class-C road at O7_SPEED m/s under the wheel; vary ks, cs, kcab
# within O7_BOUNDS, minimise the Wk-weighted head a_w subject to r.m.s. seat
# travel <= O7_TRAVEL_LIMIT. Masses in coordinate order; elements (k, c,
# first, second), a port a coordinate index or "w"; the varied elements last.
O7_MASSES = [5.3, 30.0, 35.0, 15.0, 300.0, 600.0, 60.0]
O7_ELEMENTS = [
    (310000.0, 400.0, 0, 1),
    (120000.0, 700.0, 1, 2),
    (90000.0, 1200.0, 2, 3),
    (0.0, 2000.0, 4, 5),  # cab mount damping (its stiffness kcab varied)
    (60000.0, 4000.0, 5, 6),
    (200000.0, 100.0, 6, "w"),
]
O7_START = {"ks": 25000.0, "cs": 500.0, "kcab": 150000.0}
O7_SEAT = (3, 4)  # seat - cab: the seat's elements and the travel
O7_MOUNT = (4, 5)  # cab - frame
O7_SPEED = 15.0
O7_BOUNDS = [(5.0e3, 2.0e5), (50.0, 1.0e4), (2.0e4, 1.0e6)]
O7_TRAVEL_LIMIT = 0.005
O7_RULE_LEVEL = 1  # the level lumped's SpectralRule::for_ride picks at the start (200 nodes)
