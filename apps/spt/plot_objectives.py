#!/usr/bin/python3
"""Peak hand force against knee torque for several studies of the same scenarios (docs/injury.md): e.g. the
paper's eq. 14, eq. 14 with the hands' integrated load, and the peak-hand-force epigraph. Reads each folder's
<scenario>_summary.json (written by mcmotion-spt); a scenario that was not accepted is drawn hollow.

Usage: plot_objectives.py OUT.png LABEL=STUDY_DIR [LABEL=STUDY_DIR ...]. Needs Debian's python3-matplotlib.
"""
import glob
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_spt import plt, save_atomically  # noqa: E402


def read_study(folder):
    """(knee torque or None, larger hand's peak in N, success, duration) per scenario of a study folder."""
    rows = []
    for path in sorted(glob.glob(os.path.join(folder, "*_summary.json"))):
        with open(path) as f:
            s = json.load(f)
        if "peak_force_leading_hand" not in s:  # the study's own summary, not a scenario's
            continue
        peak = max(s["peak_force_leading_hand"], s["peak_force_trailing_hand"])
        rows.append((s["knee_torque"], peak, bool(s["success"]), s["duration"], s["name"]))
    return rows


def main(argv):
    if len(argv) < 3 or any("=" not in a for a in argv[2:]):
        sys.stderr.write(__doc__)
        return 2
    out = argv[1]
    studies = []
    for arg in argv[2:]:
        name, folder = arg.split("=", 1)
        if not os.path.isdir(folder):
            sys.stderr.write("plot_objectives.py: '%s' is not a folder\n" % folder)
            return 2
        studies.append((name, read_study(folder)))
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4))
    for (name, rows), marker in zip(studies, "osd^v<>"):
        passive = sorted((r for r in rows if r[0] is not None), key=lambda r: r[0])
        healthy = [r for r in rows if r[0] is None]
        line = ax.plot([r[0] for r in passive], [r[1] for r in passive], marker=marker, label=name)[0]
        bx.plot([r[0] for r in passive], [r[3] for r in passive], marker=marker, color=line.get_color(), label=name)
        for r in passive:
            if not r[2]:
                ax.plot([r[0]], [r[1]], marker=marker, mfc="white", color=line.get_color())
        for r in healthy:
            ax.axhline(r[1], color=line.get_color(), ls=":", lw=1)
    ax.set_xlabel("FES knee torque (N·m)")
    ax.set_ylabel("peak hand force, larger hand (N)")
    ax.set_title("peak hand force (dotted: healthy)")
    ax.legend(fontsize=8)
    bx.set_xlabel("FES knee torque (N·m)")
    bx.set_ylabel("lift duration T_f (s)")
    bx.set_title("duration")
    fig.tight_layout()
    save_atomically(fig, out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
