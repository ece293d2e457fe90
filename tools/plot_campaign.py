#!/usr/bin/env python3
"""The campaign summary as a picture: per session, the fixed share, the RMS against truth (where
the manifest gives one) and the solve's wall time. Reads DIR/campaign_summary.csv (written by
`slipguard campaign`), writes DIR/campaign_summary.png."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(text):
    return float(text) if text not in ("", None) else None


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_campaign.py CAMPAIGN_DIR")
    folder = sys.argv[1]
    with open(folder + "/campaign_summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    names = [r["session"] for r in rows]
    x = range(len(rows))
    colours = ["tab:green" if r["status"] == "done" else "tab:red" for r in rows]
    fig, axes = plt.subplots(3, 1, figsize=(max(6, 0.9 * len(rows) + 2), 8), sharex=True)

    fixed = [number(r["fixed_pct"]) or 0.0 for r in rows]
    axes[0].bar(x, fixed, color=colours)
    axes[0].set_ylabel("fixed epochs (%)")
    axes[0].set_ylim(0, 105)
    for i, r in enumerate(rows):
        if r["status"] != "done":
            axes[0].text(i, 2, r["status"], ha="center", va="bottom", rotation=90, color="tab:red")

    h = [number(r["h_rms_m"]) for r in rows]
    v = [number(r["v_rms_m"]) for r in rows]
    width = 0.4
    scored = [i for i in x if h[i] is not None]
    axes[1].bar([i - width / 2 for i in scored], [1000 * h[i] for i in scored], width, label="horizontal")
    axes[1].bar([i + width / 2 for i in scored], [1000 * v[i] for i in scored], width, label="vertical")
    axes[1].set_ylabel("RMS vs truth (mm)")
    if scored:
        axes[1].set_yscale("log")
        axes[1].legend(loc="upper left", fontsize="small")
    for i in x:
        if h[i] is None and rows[i]["status"] == "done":
            axes[1].text(i, 0.5, "no truth", ha="center", va="bottom", rotation=90, fontsize="small",
                         transform=axes[1].get_xaxis_transform())

    axes[2].bar(x, [number(r["solve_s"]) or 0.0 for r in rows], color="tab:blue")
    axes[2].set_ylabel("solve wall time (s)")
    axes[2].set_xticks(list(x))
    axes[2].set_xticklabels(names, rotation=30, ha="right")
    fig.suptitle("slipguard campaign: %d sessions" % len(rows))
    fig.tight_layout()
    fig.savefig(folder + "/campaign_summary.png", dpi=100)


if __name__ == "__main__":
    main()
