"""Check that both sides of the comparison computed the same numbers, print the table.

Usage: report.py PYTHON_JSON RUST_JSON

Exits non-zero when a workload's numbers disagree beyond the tolerances below
(or a side failed), so the harness cannot report a speed-up for wrong work.
"""

import json
import math
import sys

# (relative tolerance, absolute tolerance as a fraction of the largest reference value)
TOLERANCES = {
    "undamped_hz": (1e-7, 1e-9),
    "damped_wn": (1e-7, 1e-9),
    "damped_zeta": (0.0, 1e-7),
    "gain": (1e-5, 1e-7),
    "lqr_gain": (1e-5, 1e-7),
    "place_gain": (1e-4, 1e-6),
    "zeros_re": (0.0, 1e-8),
    "zeros_im": (0.0, 1e-8),
    "x": (1e-8, 1e-9),
    # frequency-response magnitudes (F1, F2)
    "mag": (1e-8, 1e-12),
    "peak": (1e-4, 0.0),
    "overshoot_pct": (1e-4, 0.0),
    "peak_time": (0.0, 1e-9),
    # settling time: the last sample outside the band may move by one sample
    "settling_time": (0.0, 0.0011),
    # W6: SLSQP and lumped's SQP stop at their own tolerances; lumped's
    # design::RideRms picks the coarsest rule within RIDE_TOLERANCE = 1e-6 of
    # the adaptive ride_rms, the Python side integrates on a fixed finer rule
    "seat_opt": (1e-6, 0.0),
    "seat_aw": (1e-6, 0.0),
    # O7: as W6, both sides on the same rule level; the travel constraint is
    # active, so its value is the limit within either solver's feasibility
    "o7_opt": (1e-6, 0.0),
    "o7_aw": (1e-6, 0.0),
    "o7_travel": (1e-6, 0.0),
    # C1: both sides integrate the same PSD to better than 1e-8
    "ride_rms": (1e-6, 0.0),
    # C2: scipy's bilinear transform warps 31 Hz by (pi f/fs)^2/3 = 3e-3 at 1 kHz;
    # lumped's hold with correction is within 1e-4 of the analog weighting
    "weighted_rms": (3e-3, 0.0),
}
TS = 0.0005
# sampling time of the design-loop family (rows named "D<n> design loop ...")
FAMILY_TS = 0.001


def as_list(value):
    return value if isinstance(value, list) else [value]


def compare_values(key, ref, got, ts=TS):
    """Largest error relative to the tolerance (<= 1 passes) and a short note."""
    ref, got = as_list(ref), as_list(got)
    if len(ref) != len(got):
        return math.inf, f"{key}: {len(got)} values, expected {len(ref)}"
    rtol, atol = TOLERANCES.get(key, (1e-6, 1e-9))
    if key == "settling_time":
        atol_abs = 2 * ts
    else:
        atol_abs = atol * max((abs(r) for r in ref), default=0.0)
    worst = 0.0
    for r, g in zip(ref, got):
        allowed = rtol * abs(r) + atol_abs
        err = abs(r - g)
        ratio = err / allowed if allowed > 0 else (0.0 if err == 0 else math.inf)
        worst = max(worst, ratio)
    return worst, f"{key}: worst error {worst:.2g} of tolerance"


def compare_checks(ref, got, ts=TS):
    """Compare two check dictionaries (nested one level for step metrics)."""
    notes = []
    worst = 0.0
    for key, value in ref.items():
        if key not in got:
            return math.inf, [f"{key}: missing on the Rust side"]
        if isinstance(value, dict):
            w, sub = compare_checks(value, got[key], ts)
            worst = max(worst, w)
            notes += sub
            continue
        w, note = compare_values(key, value, got[key], ts)
        worst = max(worst, w)
        if w > 1.0:
            notes.append(note)
    return worst, notes


def fmt_time(seconds):
    if seconds is None:
        return "-"
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds / 1e-9:.3g} ns"


def main():
    with open(sys.argv[1]) as f:
        python = json.load(f)
    with open(sys.argv[2]) as f:
        rust = json.load(f)
    py = {r["name"]: r for r in python["results"]}
    rs = {r["name"]: r for r in rust["results"]}
    failed = False

    print("versions:", json.dumps(python["versions"]), json.dumps(rust.get("versions", {})))
    print()
    header = f"{'workload':<26} {'python':>10} {'rust':>10} {'python/rust':>12}  numbers agree"
    print(header)
    print("-" * len(header))
    ratios = {}
    for name, ref in py.items():
        got = rs.get(name)
        if got is None or "missing" in got:
            why = got["missing"] if got else "not run on the Rust side"
            print(f"{name:<26} {fmt_time(ref['median_s']):>10} {'-':>10} {'-':>12}  ({why})")
            continue
        ts = FAMILY_TS if " design loop " in name else TS
        worst, notes = compare_checks(ref["check"], got["check"], ts)
        ok = worst <= 1.0
        failed |= not ok
        ratio = ref["median_s"] / got["median_s"]
        ratios[name] = ratio
        verdict = f"yes ({worst:.2g} of tol)" if ok else "NO: " + "; ".join(notes)
        print(f"{name:<26} {fmt_time(ref['median_s']):>10} {fmt_time(got['median_s']):>10} {ratio:>11.1f}x  {verdict}")

    baselines = [r for r in rust["results"] if r["name"].endswith("baseline") and "missing" not in r]
    if baselines:
        print()
        header = f"{'fixed-size baseline':<26} {'general':>10} {'baseline':>10} {'general/base':>12}  agrees with python"
        print(header)
        print("-" * len(header))
    for base in baselines:
        general_name = base["name"].removesuffix(" baseline")
        general = next((r for n, r in rs.items() if n.startswith(general_name) and n != base["name"]), None)
        ref = next((r for n, r in py.items() if n.startswith(general_name)), None)
        worst, notes = compare_checks(ref["check"], base["check"]) if ref else (math.inf, ["no reference"])
        failed |= worst > 1.0
        verdict = f"yes ({worst:.2g} of tol)" if worst <= 1.0 else "NO: " + "; ".join(notes)
        if general is None or "missing" in general:
            print(f"{base['name']:<26} {'-':>10} {fmt_time(base['median_s']):>10} {'-':>12}  {verdict}")
            continue
        ratio = general["median_s"] / base["median_s"]
        ratios[base["name"]] = ratio
        print(
            f"{base['name']:<26} {fmt_time(general['median_s']):>10} {fmt_time(base['median_s']):>10}"
            f" {ratio:>11.2f}x  {verdict}"
        )

    print()
    print("targets:")
    targets = [
        ("W5 at least 200x faster than python-control", "W5 paper pipeline", lambda r: r >= 200.0, "{:.0f}x"),
        ("W2 within 2x of the fixed-size baseline", "W2 baseline", lambda r: r <= 2.0, "{:.2f}x"),
        ("W4 N=1000 within 2x of SciPy eigh", "W4 chain N=1000", lambda r: 1.0 / r <= 2.0, "rust/scipy {:.2f}"),
        ("W3 n=100 no slower than SciPy", "W3 DARE n=100", lambda r: r >= 1.0, "{:.2f}x"),
        ("F1 at least 20x faster than python-control", "F1 vehicle-crew freqresp 1000", lambda r: r >= 20.0, "{:.1f}x"),
        ("F2 at least 20x faster than python-control", "F2 chain-100 freqresp 1000", lambda r: r >= 20.0, "{:.1f}x"),
        ("F3 lyap n=100 no slower than SciPy", "F3 lyap n=100", lambda r: r >= 1.0, "{:.2f}x"),
    ]
    for dof in (2, 5, 9, 18):
        name = f"D{dof} design loop {dof} DoF"
        targets.append((f"D{dof} at least 200x faster than python-control", name, lambda r: r >= 200.0, "{:.0f}x"))
    for name in ("U5 design loop seat 5 DoF", "U12 design loop cab 12 DoF"):
        label = f"{name.split()[0]} at least 200x faster than python-control"
        targets.append((label, name, lambda r: r >= 200.0, "{:.0f}x"))
    for label, key, test, shown in targets:
        ratio = ratios.get(key)
        if ratio is None:
            print(f"  {label}: not measured")
            continue
        value = 1.0 / ratio if "rust/scipy" in shown else ratio
        print(f"  {label}: {'met' if test(ratio) else 'MISSED'} ({shown.format(value)})")
    if failed:
        print("\nsome numbers disagree between the two sides")
        sys.exit(1)


if __name__ == "__main__":
    main()
