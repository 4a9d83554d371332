#!/usr/bin/env python3
"""Draws critical-diameter curves (the curve.csv files of sphield-study) against the BLE's.

    python3 bench/convergence/plot_curves.py OUT.png LABEL=DIR/curve.csv [LABEL=DIR/curve.csv ...]

Each curve is drawn with its final bracket (lower_m - upper_m) as error bars; the BLE column of
the first file is drawn as a line. Needs matplotlib.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    rows = list(csv.DictReader(open(path)))
    v = [float(r["velocity_m_s"]) / 1e3 for r in rows]
    d = [float(r["critical_diameter_m"]) * 1e3 if r["critical_diameter_m"] else float("nan")
         for r in rows]
    lo = [float(r["lower_m"]) * 1e3 if r["lower_m"] else float("nan") for r in rows]
    hi = [float(r["upper_m"]) * 1e3 if r["upper_m"] else float("nan") for r in rows]
    ble = [float(r["ble_diameter_m"]) * 1e3 if r["ble_diameter_m"] else float("nan")
           for r in rows]
    return v, d, lo, hi, ble


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out = sys.argv[1]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ble_drawn = False
    for spec in sys.argv[2:]:
        label, path = spec.split("=", 1)
        v, d, lo, hi, ble = read(path)
        err = [[di - l for di, l in zip(d, lo)], [h - di for di, h in zip(d, hi)]]
        ax.errorbar(v, d, yerr=err, marker="o", capsize=3, label=label)
        if not ble_drawn:
            ax.plot(v, ble, "k--", label="Christiansen BLE")
            ble_drawn = True
    ax.set_xlabel("impact velocity (km/s)")
    ax.set_ylabel("critical diameter (mm)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
