#!/usr/bin/env python3
"""Table of the resolution convergence study (bench/convergence/run.sh): for each velocity, the
critical diameter d_c found at each spacing (the geometric mean of the final bisection bracket,
with its half-width), the observed order p from the three finest spacings and the Richardson
estimate d_c(0) = d_c(h1) + (d_c(h1) - d_c(h2)) / ((h2 / h1)^p - 1). With three spacings of
unequal ratios p solves (d2 - d1) / (d3 - d2) = (h2^p - h1^p) / (h3^p - h2^p) by bisection on
p in [0.05, 8]; no root (non-monotonic d_c) prints "not monotonic" and no estimate.
Usage: summary.py OUT/  (OUT/<N>p/curve.csv for each N run)"""
import csv
import math
import os
import sys


def solve_order(h, d):
    """h1 < h2 < h3 (finest first) and their d_c: the observed order, or None."""
    num, den = d[1] - d[0], d[2] - d[1]
    if den == 0 or num / den <= 0:
        return None
    target = num / den

    def g(p):
        return (h[1] ** p - h[0] ** p) / (h[2] ** p - h[1] ** p) - target

    lo, hi = 0.05, 8.0
    if g(lo) * g(hi) > 0:
        return None
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if g(lo) * g(mid) <= 0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def main(out):
    rows = {}  # velocity -> list of (N, spacing, d_c, half-width, runs)
    for name in sorted(os.listdir(out)):
        if not name.endswith("p") or not name[:-1].isdigit():
            continue
        n = int(name[:-1])
        path = os.path.join(out, name, "curve.csv")
        if not os.path.exists(path):
            continue
        for r in csv.DictReader(open(path)):
            if not r["critical_diameter_m"]:
                continue
            lo, hi = float(r["lower_m"]), float(r["upper_m"])
            rows.setdefault(float(r["velocity_m_s"]), []).append(
                (n, 1.27e-3 / n, math.sqrt(lo * hi), 0.5 * (hi - lo), int(r["runs"]),
                 float(r["ble_diameter_m"])))
    for v in sorted(rows):
        pts = sorted(rows[v], key=lambda t: t[1])  # finest first
        print(f"v = {v / 1000:g} km/s (BLE d_c {pts[0][5] * 1e3:.3f} mm)")
        print("  N   spacing mm   d_c mm   +/- mm   runs")
        for n, h, d, w, runs, _ in sorted(pts, key=lambda t: t[0]):
            print(f"  {n:<3d} {h * 1e3:9.4f} {d * 1e3:9.3f} {w * 1e3:8.3f} {runs:6d}")
        if len(pts) >= 3:
            h = [p[1] for p in pts[:3]]
            d = [p[2] for p in pts[:3]]
            p = solve_order(h, d)
            if p is None:
                print("  observed order: not monotonic (no Richardson estimate)")
            else:
                est = d[0] + (d[0] - d[1]) / ((h[1] / h[0]) ** p - 1)
                print(f"  observed order {p:.2f}, Richardson d_c(0) = {est * 1e3:.3f} mm")
                for n, hh, dd, *_ in sorted(pts, key=lambda t: t[0]):
                    print(f"    N = {n}: {100 * (dd / est - 1):+.1f} % of the estimate")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
