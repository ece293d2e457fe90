#!/usr/bin/python3
"""The demo's comparison table (tools/demo.sh): one row per run of the simulated drive.

Usage: demo_table.py RUNS.tsv [-o TABLE.md]
RUNS.tsv has one line per run: label <TAB> wall seconds <TAB> `slipguard evaluate` JSON.
Prints an aligned text table; -o also writes it as a Markdown table.
fix % and wrong-fix % are of the epochs the run output (a run that writes no epoch in the
tunnel is scored on fewer epochs: the epochs column says so); a wrong fix is a fixed epoch more
than evaluate's threshold from the truth; H / V RMS over every epoch output, fixed or not.
"in GNSS gaps": the IMU runs' IMU-only states in the tunnel and under the overpasses (Q 7, scored
apart by evaluate): how many, and their horizontal RMS.
"slips": slipguard's slips.csv against slips_truth.csv (evaluate --observed: the slips on carriers
the solve observed): detected / repaired to the exact integer / injected, false alarms; and the
re-acquisitions after the tunnel and the overpasses repaired exactly (RTKLIB writes no slip file).
"""
import argparse
import json


def length(m):
    """Millimetres below 0.1 m, else metres: the rows span mm (fixed) to m (float)."""
    return f"{m * 1e3:.1f} mm" if m < 0.1 else f"{m:.2f} m"


def gaps(s):
    n = s.get("imu_bridged_epochs", 0)
    return f"{n}, H RMS {length(s['imu_bridged_h_rms_m'])}" if n else "none"


def slips(s):
    if "injected" not in s:
        return "-"
    reacquired = sum(c["reacquired"] for c in s.get("by_outage", {}).values())
    exact = sum(c["repaired_exact"] for c in s.get("by_outage", {}).values())
    by_status = s.get("false_alarms_by_status", {})
    false = f"{s['false_alarms']} false"
    if by_status:  # every alarm that was no slip; the new arcs among them cost an ambiguity
        false += f" ({by_status['rejected']} rejected, {by_status['new_arc']} new arcs)"
    integers = ""
    if "ambiguities" in s:  # the fixed DDs against the simulator's true integers
        a = s["ambiguities"]
        integers = f"; fixed DDs {a['right']} / {a['fixed_dd']} right"
    return (f"{s['detected']} / {s['repaired_exact']} / {s['injected']}, {false}; "
            f"re-acq. {exact} / {reacquired}{integers}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs")
    parser.add_argument("-o", "--markdown")
    args = parser.parse_args()
    header = ["run", "epochs", "fix %", "wrong-fix %", "H RMS", "V RMS", "in GNSS gaps", "slips", "seconds"]
    rows = []
    with open(args.runs) as f:
        for line in f:
            if not line.strip():
                continue
            label, seconds, score = line.rstrip("\n").split("\t", 2)
            s = json.loads(score)
            rows.append([label, str(s["epochs"]), f"{100 * s['fix_rate']:.1f}", f"{100 * s['wrong_fix_rate']:.1f}",
                         length(s["h_rms_m"]), length(s["v_rms_m"]), gaps(s), slips(s), f"{float(seconds):.1f}"])
    widths = [max(len(r[i]) for r in [header] + rows) for i in range(len(header))]

    def text(r):
        return "  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(r, widths)))

    print(text(header))
    for r in rows:
        print(text(r))
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write("| " + " | ".join(header) + " |\n|" + "---|" * len(header) + "\n")
            for r in rows:
                f.write("| " + " | ".join(r) + " |\n")


if __name__ == "__main__":
    main()
