#!/usr/bin/env python3
"""Residual diagnostics of a `slipguard solve` output folder, in one PNG:
  1. east/north/up of the solution (error against truth when given, else about the mean of the
     fixed epochs) with the fix status (green fix, orange float, red code only) over time;
  2. normalised carrier residuals per satellite (after the fix), with the +-4 sigma limit the
     smoother uses to accept a fixed epoch;
  3. the slip decisions of slips.csv over time, one row per satellite and signal: repaired
     (green, with the cycles), new arc (orange), rejected (grey), by detector's marker;
  4. every DD ambiguity's float value minus its fixed integer (or its nearest integer when it
     stayed float), with its 1-sigma bar;
  5. where the batch estimated the atmosphere (atmosphere.csv): each satellite's single-differenced
     slant ionosphere (m of L1 group delay) and the relative zenith wet delay, over time.
Usage: plot_solution.py OUTDIR [--truth truth.csv | --truth-ecef X Y Z] [-o solution.png]"""
import argparse
import csv
import math
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

A, F = 6378137.0, 1 / 298.257223563
E2 = F * (2 - F)


def geodetic(x, y, z):
    lon = math.atan2(y, x)
    p = math.hypot(x, y)
    lat = math.atan2(z, p * (1 - E2))
    for _ in range(6):
        n = A / math.sqrt(1 - E2 * math.sin(lat) ** 2)
        h = p / math.cos(lat) - n
        lat = math.atan2(z, p * (1 - E2 * n / (n + h)))
    return lat, lon


def enu_rotation(lat, lon):
    sl, cl, so, co = math.sin(lat), math.cos(lat), math.sin(lon), math.cos(lon)
    return np.array([[-so, co, 0], [-sl * co, -sl * so, cl], [cl * co, cl * so, sl]])


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def truth_positions(path, times):
    rows = read_csv(path)
    t = np.array([float(r["gpst"]) for r in rows])
    xyz = np.array([[float(r["x"]), float(r["y"]), float(r["z"])] for r in rows])
    return np.column_stack([np.interp(times, t, xyz[:, i]) for i in range(3)])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("outdir")
    ap.add_argument("--truth")
    ap.add_argument("--truth-ecef", nargs=3, type=float)
    ap.add_argument("-o", "--output")
    a = ap.parse_args()
    states = read_csv(os.path.join(a.outdir, "states.csv"))
    t = np.array([float(r["gpst"]) for r in states])
    xyz = np.array([[float(r["x"]), float(r["y"]), float(r["z"])] for r in states])
    q = np.array([int(r["q"]) for r in states])
    if a.truth:
        ref = truth_positions(a.truth, t)
        label = "error vs truth"
    elif a.truth_ecef:
        ref = np.tile(np.array(a.truth_ecef), (len(t), 1))
        label = "error vs reference point"
    else:
        fixed = xyz[q == 1] if (q == 1).any() else xyz
        ref = np.tile(fixed.mean(axis=0), (len(t), 1))
        label = "about the mean fixed position"
    R = enu_rotation(*geodetic(*xyz.mean(axis=0)))
    enu = (xyz - ref) @ R.T
    t0 = t[0]

    atmosphere_path = os.path.join(a.outdir, "atmosphere.csv")
    atmosphere = read_csv(atmosphere_path) if os.path.exists(atmosphere_path) else []
    panels = 5 if atmosphere else 4
    fig, axes = plt.subplots(panels, 1, figsize=(12, 4 * panels))
    ax = axes[0]
    for i, name in enumerate("ENU"):
        ax.plot(t - t0, enu[:, i], lw=0.8, label=name)
    colours = {1: "tab:green", 2: "tab:orange", 4: "tab:red", 7: "tab:purple"}
    lim = max(0.02, min(5.0, np.percentile(np.abs(enu), 99) * 1.2))
    for k, c in colours.items():
        sel = q == k
        ax.scatter(t[sel] - t0, np.full(sel.sum(), -lim * 0.95), s=6, c=c,
                   label={1: "fix", 2: "float", 4: "code only", 7: "IMU only (GNSS gap)"}[k])
    ax.set_ylim(-lim, lim)
    ax.set_ylabel("m")
    gnss = q != 7
    fix_rate = 100.0 * (q[gnss] == 1).mean() if gnss.any() else 0.0
    bridged = f", {int((~gnss).sum())} IMU-only" if (~gnss).any() else ""
    ax.set_title(f"position {label}; fixed {fix_rate:.1f} % of {int(gnss.sum())} GNSS epochs{bridged}")
    ax.legend(ncol=6, fontsize=8)
    ax.grid(alpha=0.3)

    ax = axes[1]
    res = read_csv(os.path.join(a.outdir, "residuals.csv"))
    by_sat = {}
    for r in res:
        if r["factor"] != "carrier":
            continue
        by_sat.setdefault(r["sat"] + " " + r["signal"], ([], []))
        by_sat[r["sat"] + " " + r["signal"]][0].append(float(r["gpst"]) - t0)
        # Clipped to the plot's range so a slipped stretch (hundreds of sigma) stays visible.
        by_sat[r["sat"] + " " + r["signal"]][1].append(max(-9.8, min(9.8, float(r["normalized"]))))
    for key, (tt, v) in sorted(by_sat.items()):
        ax.plot(tt, v, ".", ms=2, label=key)
    ax.axhline(4, c="k", lw=0.6, ls="--")
    ax.axhline(-4, c="k", lw=0.6, ls="--")
    ax.set_ylim(-10, 10)
    ax.set_ylabel("carrier residual / sigma")
    ax.set_xlabel("s since " + str(t0))
    ax.set_title("normalised DD carrier residuals per satellite and signal (clipped at +-10)")
    if len(by_sat) <= 40:
        ax.legend(ncol=8, fontsize=6)
    ax.grid(alpha=0.3)

    ax = axes[2]
    slips_path = os.path.join(a.outdir, "slips.csv")
    slips = read_csv(slips_path) if os.path.exists(slips_path) else []
    rows = sorted({r["sat"] + " " + r["signal"] for r in slips})
    row_of = {k: i for i, k in enumerate(rows)}
    status_colour = {"repaired": "tab:green", "new_arc": "tab:orange", "rejected": "tab:gray"}
    markers = {"residual_step": "o", "imu_innovation": "D", "lli": "s", "gap": "^", "receiver_wide": "v"}
    for r in slips:
        y = row_of[r["sat"] + " " + r["signal"]]
        ax.scatter(float(r["gpst"]) - t0, y, s=18, c=status_colour.get(r["status"], "k"),
                   marker=markers.get(r["detector"], "P"))
        if r["status"] == "repaired" and abs(float(r["repaired_cycles"])) < 1000:
            ax.annotate(r["repaired_cycles"], (float(r["gpst"]) - t0, y), fontsize=6, xytext=(3, 2),
                        textcoords="offset points")
    counts = {s: sum(r["status"] == s for r in slips) for s in status_colour}
    for s, c in status_colour.items():
        ax.scatter([], [], c=c, s=18, label=f"{s} ({counts[s]})")
    for d, m in list(markers.items()) + [("pre-screen", "P")]:
        ax.scatter([], [], c="k", s=18, marker=m, label=d)
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels(rows, fontsize=5 if len(rows) > 40 else 7)
    ax.set_xlim(axes[0].get_xlim())
    ax.set_xlabel("s since " + str(t0))
    ax.set_title(f"slip decisions (slips.csv): {len(slips)}; repaired cycles beside the green ones")
    ax.legend(ncol=9, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.12))
    ax.grid(alpha=0.3)

    ax = axes[3]
    amb = [r for r in read_csv(os.path.join(a.outdir, "ambiguities.csv"))
           if r["arc"] != r["ref_arc"] and r["float_dd_cycles"] != ""]  # (GLONASS: no DD in cycles)
    x = np.arange(len(amb))
    fl = np.array([float(r["float_dd_cycles"]) for r in amb])
    sg = np.array([float(r["sigma_cycles"]) for r in amb])
    fixed = np.array([r["fixed_dd_cycles"] != "" for r in amb], dtype=bool)
    ints = np.array([float(r["fixed_dd_cycles"]) if r["fixed_dd_cycles"] else round(float(r["float_dd_cycles"]))
                     for r in amb])
    d = fl - ints
    if len(amb):
        ax.errorbar(x[fixed], d[fixed], yerr=np.minimum(sg[fixed], 1), fmt="o", ms=3, c="tab:green", label="fixed")
        ax.errorbar(x[~fixed], d[~fixed], yerr=np.minimum(sg[~fixed], 1), fmt="o", ms=3, c="tab:orange",
                    label="float (minus nearest integer)")
    ax.set_ylim(-1, 1)
    ax.set_xlabel("DD ambiguity (arc order)")
    ax.set_ylabel("float - integer (cycles)")
    ax.set_title(f"{fixed.sum()} of {len(amb)} DD ambiguities fixed")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)

    if atmosphere:
        ax = axes[4]
        series = {}
        for r in atmosphere:
            series.setdefault(r["sat"], ([], []))
            series[r["sat"]][0].append(float(r["gpst"]) - t0)
            series[r["sat"]][1].append(float(r["value_m"]))
        for key, (tt, v) in sorted(series.items()):
            if key != "ZWD":
                ax.plot(tt, v, lw=0.8, label=key)
        if "ZWD" in series:
            ax.plot(*series["ZWD"], lw=2.0, c="k", label="relative zenith wet delay")
        ax.set_xlim(axes[0].get_xlim())
        ax.set_xlabel("s since " + str(t0))
        ax.set_ylabel("m")
        ax.set_title("estimated atmosphere (atmosphere.csv): SD slant ionosphere per satellite (L1), "
                     "relative zenith wet delay (rover - base)")
        ax.legend(ncol=10, fontsize=6)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    out = a.output or os.path.join(a.outdir, "solution.png")
    fig.savefig(out, dpi=90)


if __name__ == "__main__":
    main()
