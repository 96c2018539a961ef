#!/usr/bin/python3
"""Figures of the SPT study from the results folder written by mcmotion-spt.

fig3_arm_torques.png   shoulder flexion/extension, shoulder adduction/abduction and elbow flexion/extension
                       moments of the leading (left) and trailing (right) arms vs % of T_f, one curve per
                       scenario (paper Fig. 3; flexion and adduction positive, as in the paper), in the ISB
                       joint coordinate systems (the isb_* columns; results without them: the Euler-coordinate
                       torques).
fig4_peak_hand_forces.png  peak resultant force under the leading and the trailing hand per scenario (Fig. 4).
<Sc>_animation.gif     a stick figure of each motion with the seats, hands and feet.

Usage: plot_spt.py RESULTS_DIR [--no-animation]. Needs Debian's python3-matplotlib (and python3-pil for GIFs).
"""
import csv
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from atomic_write import write_with  # noqa: E402

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import animation  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) if r[k] not in ("", "nan") else float("nan") for r in rows] for k in rows[0]}


def save_atomically(fig, path, **kw):
    write_with(path, lambda tmp: fig.savefig(tmp, format="png", **kw), suffix=".tmp.png")


def label(sc):
    return sc["name"] + (" healthy" if sc["knee_torque"] is None else " %g Nm" % sc["knee_torque"]) + ("" if sc.get("success") else " (not accepted)")


def fig3(results, scenarios, out="fig3_arm_torques.png", what="during the lift phase", xlabel="% of T_f"):
    # Panels: rows = elbow, shoulder flexion, shoulder adduction; columns = leading (left), trailing (right).
    # ISB joint moments (anatomical signs); the Euler-coordinate torques for results written before them.
    quantities = [(("isb_", "elbow_flexion", 1.0), ("tau_", "elbow", 1.0), "elbow flexion(+)/extension(-)"),
                  (("isb_", "shoulder_flexion", 1.0), ("tau_", "shoulder_flexion", 1.0),
                   "shoulder flexion(+)/extension(-)"),
                  (("isb_", "shoulder_adduction", 1.0), ("tau_", "shoulder_abduction", -1.0),
                   "shoulder adduction(+)/abduction(-)")]
    isb = True
    fig, axes = plt.subplots(3, 2, figsize=(11, 10), sharex=True)
    cmap = plt.get_cmap("viridis")
    for k, sc in enumerate(scenarios):
        path = os.path.join(results, sc["name"] + "_trajectory.csv")
        if not os.path.exists(path):
            continue
        t = read_csv(path)
        style = dict(color="k", lw=2.2, ls="--") if sc["knee_torque"] is None else dict(color=cmap(k / max(1, len(scenarios) - 1)), lw=1.4)
        if not sc.get("success"):
            style.update(ls=":", lw=1.0)
        for row, (new, old, _) in enumerate(quantities):
            for col, side in enumerate(("l_", "r_")):
                pre, q, sign = new if new[0] + side + new[1] in t else old
                isb = isb and pre == "isb_"
                axes[row, col].plot(t["percent"], [sign * v for v in t[pre + side + q]], label=label(sc), **style)
    for row, (_, _, name) in enumerate(quantities):
        for col, arm in enumerate(("leading (left) arm", "trailing (right) arm")):
            ax = axes[row, col]
            ax.set_title("%s: %s" % (arm, name), fontsize=10)
            ax.axhline(0, color="0.6", lw=0.6)
            ax.set_ylabel("moment (N m)")
            ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel(xlabel)
    axes[0, 0].legend(fontsize=8, ncol=2)
    fig.suptitle("Arm joint moments %s (cf. paper Fig. 3)" % what
                 + (", ISB joint coordinate systems" if isb else ", Euler-coordinate torques"))
    fig.tight_layout()
    save_atomically(fig, os.path.join(results, out), dpi=120)
    plt.close(fig)


def fig4(results, scenarios, out="fig4_peak_hand_forces.png", summary="study_summary"):
    names = [s["name"] for s in scenarios]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, key, title in ((axes[0], "peak_force_leading_hand", "(a) leading (left) hand"),
                           (axes[1], "peak_force_trailing_hand", "(b) trailing (right) hand")):
        vals = [s[key] for s in scenarios]
        colors = ["0.3" if s["knee_torque"] is None else "tab:blue" for s in scenarios]
        bars = ax.bar(names, vals, color=colors)
        for b, s in zip(bars, scenarios):
            if not s.get("success"):  # not accepted: drawn hollow, value marked with *
                b.set_facecolor("none"), b.set_edgecolor("tab:red"), b.set_hatch("//")
            ax.text(b.get_x() + b.get_width() / 2, b.get_height(), "%.0f%s" % (s[key], "" if s.get("success") else "*"),
                    ha="center", va="bottom", fontsize=8)
        ax.set_title(title)
        ax.set_xticks(range(len(names)))
        ax.set_xticklabels([label(s).replace(" (not accepted)", "").replace(" ", "\n", 1) for s in scenarios], fontsize=8)
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("peak resultant hand force (N)")
    fig.suptitle("Maximal forces under the hands (cf. paper Fig. 4); * hatched: not accepted (see %s)" % summary)
    fig.tight_layout()
    save_atomically(fig, os.path.join(results, out), dpi=120)
    plt.close(fig)


def segments():
    chain = []
    for s in ("l_", "r_"):
        chain += [(s + "shoulder_center", s + "elbow_center"), (s + "elbow_center", s + "wrist_center"), (s + "wrist_center", s + "palm"),
                  ("pelvis", s + "hip_center"), (s + "hip_center", s + "knee_center"), (s + "knee_center", s + "ankle_center"),
                  (s + "sole_heel_lateral", s + "sole_heel_medial"), (s + "sole_heel_medial", s + "sole_toe_medial"),
                  (s + "sole_toe_medial", s + "sole_toe_lateral"), (s + "sole_toe_lateral", s + "sole_heel_lateral"),
                  (s + "ankle_center", s + "sole_heel_lateral"), (s + "ankle_center", s + "sole_toe_medial")]
    chain += [("pelvis", "torso"), ("torso", "neck"), ("neck", "l_shoulder_center"), ("neck", "r_shoulder_center"), ("neck", "head_top")]
    return chain


def animate(results, sc, config):
    path = os.path.join(results, sc["name"] + "_skeleton.csv")
    if not os.path.exists(path):
        return
    k = read_csv(path)
    n = len(k["time"])

    def point(name, i):
        if name == "neck":
            return [(k["l_shoulder_center_" + a][i] + k["r_shoulder_center_" + a][i]) / 2 for a in "xyz"]
        return [k[name + "_" + a][i] for a in "xyz"]

    # Two views: from the front-left, where the clinician stands, and from above, where the pivot shows.
    import math
    fig = plt.figure(figsize=(10, 5.2))
    views = [("front-left", 15, 35), ("from above", 89, -90)]
    contacts = config["contacts"]
    all_lines, axes = [], []
    for v, (name, elev, azim) in enumerate(views):
        ax = fig.add_subplot(1, 2, v + 1, projection="3d")
        axes.append(ax)
        all_lines.append([ax.plot([], [], [], color="tab:blue", lw=2)[0] for _ in segments()])
        for key in ("initial_back", "final_back"):  # seats: 0.4 m squares behind the back points, rotated by their yaw
            p, yaw = contacts[key]["position"], math.radians(contacts[key]["yaw_deg"])
            c, s = math.cos(yaw), math.sin(yaw)
            corners = [(0.1, -0.2), (0.1, 0.2), (-0.35, 0.2), (-0.35, -0.2), (0.1, -0.2)]
            ax.plot([p[0] + c * u - s * v for u, v in corners], [p[1] + s * u + c * v for u, v in corners], [p[2]] * 5, color="0.5")
        for key in ("left_hand", "right_hand", "left_foot", "right_foot"):
            p = contacts[key]["position"]
            ax.scatter([p[0]], [p[1]], [p[2]], color="tab:red", s=20)
        ax.set_xlim(-0.8, 0.4), ax.set_ylim(-0.6, 0.6), ax.set_zlim(0, 1.3)
        ax.set_box_aspect((1.2, 1.2, 1.3))
        ax.set_xlabel("x forward (m)"), ax.set_ylabel("y left (m)"), ax.set_zlabel("z (m)")
        ax.view_init(elev=elev, azim=azim)
        ax.set_title(name, fontsize=9)
    title = fig.suptitle("")

    def frame(i):
        for lines in all_lines:
            for line, (a, b) in zip(lines, segments()):
                pa, pb = point(a, i), point(b, i)
                line.set_data([pa[0], pb[0]], [pa[1], pb[1]])
                line.set_3d_properties([pa[2], pb[2]])
        title.set_text("%s  t = %.2f s (%.0f %% of T_f)" % (label(sc), k["time"][i], k["percent"][i]))
        return [l for lines in all_lines for l in lines]

    anim = animation.FuncAnimation(fig, frame, frames=range(0, n, max(1, (n - 1) // 50)), interval=80)
    out = os.path.join(results, sc["name"] + "_animation.gif")
    write_with(out, lambda tmp: anim.save(tmp, writer=animation.PillowWriter(fps=12)), suffix=".tmp.gif")
    plt.close(fig)


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    results = sys.argv[1]
    with open(os.path.join(results, "study_summary.json")) as f:
        study = json.load(f)
    scenarios = study["scenarios"]
    fig3(results, scenarios)
    fig4(results, scenarios)
    if "--no-animation" not in sys.argv:
        for sc in scenarios:
            if sc.get("success"):
                animate(results, sc, study["config"])
    print("figures written to %s/" % results)
    return 0


if __name__ == "__main__":
    sys.exit(main())
