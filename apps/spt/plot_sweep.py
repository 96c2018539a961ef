#!/usr/bin/python3
"""Figures of a parameter sweep from DIR/sweep_summary.json (written by `mcmotion-spt merge`).

figures/sweep_peak_forces.png   peak leading and trailing hand force against knee torque, one line per
                                subject group (each combination of the other axes' values); the healthy
                                scenario as a dashed level in the group's colour; not accepted: hollow.
figures/sweep_heatmap_<scenario>.png  a field (default: peak leading hand force) over two axes, one panel
                                per combination of the remaining axes (at most 12); not accepted: crossed.

Usage: plot_sweep.py DIR [--heatmap AXIS_A,AXIS_B] [--field NAME]. Needs Debian's python3-matplotlib.
Exit 2 with a message for a missing or malformed summary or an unknown axis or field.
"""
import itertools
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from atomic_write import write_with  # noqa: E402

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def fail(msg):
    print(f"plot_sweep.py: {msg}", file=sys.stderr)
    sys.exit(2)


def save_atomically(fig, path):
    try:
        write_with(path, lambda tmp: fig.savefig(tmp, dpi=110, format="png"), suffix=".tmp.png")
    finally:
        plt.close(fig)


def number(v):
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) else None


def label_of(v):
    return json.dumps(v) if isinstance(v, (list, dict)) else str(v)


def read_summary(folder):
    path = os.path.join(folder, "sweep_summary.json")
    try:
        with open(path, encoding="utf-8") as f:
            s = json.load(f)
        axes, entries, scenarios = s["axes"], s["cases"], s["scenarios"]
        for e in entries:
            e["values"], e["scenario"], e["success"]  # noqa: B018 (each entry has them)
        return axes, entries, scenarios
    except (OSError, ValueError, KeyError, TypeError) as e:
        fail(f"'{path}': not a sweep summary ({type(e).__name__}: {e})")


def group_key(entry, axes):
    return tuple(label_of(entry["values"][a["key"]]) for a in axes if a["key"] != "knee_torque")


def plot_peak_forces(axes, entries, out):
    groups = sorted({group_key(e, axes) for e in entries})
    names = [a["label"] for a in axes if a["key"] != "knee_torque"]
    fig, panels = plt.subplots(1, 2, figsize=(11, 4.4), sharey=True)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    drawn = False
    for g, key in enumerate(groups):
        colour = colours[g % len(colours)]
        text = ", ".join(f"{n} {v}" for n, v in zip(names, key)) or "all cases"
        mine = [e for e in entries if group_key(e, axes) == key]
        for panel, field in zip(panels, ("peak_force_leading_hand", "peak_force_trailing_hand")):
            pts = sorted((number(e.get("knee_torque")), number(e.get(field)), e["success"]) for e in mine
                         if number(e.get("knee_torque")) is not None and number(e.get(field)) is not None)
            if pts:
                panel.plot([p[0] for p in pts], [p[1] for p in pts], "-", color=colour, label=text)
                for x, y, ok in pts:
                    panel.plot(x, y, "o", color=colour, markerfacecolor=colour if ok else "none")
                drawn = True
            for e in mine:
                if e.get("knee_torque") is None and number(e.get(field)) is not None:
                    panel.axhline(number(e[field]), color=colour, ls="--", lw=1)
                    drawn = True
    for panel, title in zip(panels, ("leading (left) hand", "trailing (right) hand")):
        panel.set_title(f"peak force, {title}")
        panel.set_xlabel("knee torque (N·m)")
        panel.grid(alpha=0.3)
    panels[0].set_ylabel("N   (dashed: healthy; hollow: not accepted)")
    if len(groups) > 1 and drawn:
        panels[1].legend(fontsize=7, loc="best")
    fig.tight_layout()
    path = os.path.join(out, "sweep_peak_forces.png")
    if drawn:
        save_atomically(fig, path)
        print(f"wrote {path}")
    else:
        plt.close(fig)
        print("plot_sweep.py: no peak forces to draw yet")


def plot_heatmaps(axes, entries, scenarios, out, pair, field):
    multi = [a for a in axes if len(a["values"]) > 1]
    if pair:
        keys = {a["key"]: a for a in axes}
        for k in pair:
            if k not in keys:
                fail(f"--heatmap: no axis '{k}' (axes: {', '.join(keys) or 'none'})")
        xa, ya = keys[pair[0]], keys[pair[1]]
    elif len(multi) >= 2:
        xa, ya = multi[0], multi[1]
    else:
        print("plot_sweep.py: fewer than two axes with several values: no heat map")
        return
    rest = [a for a in multi if a["key"] not in (xa["key"], ya["key"])]
    combos = list(itertools.product(*[a["values"] for a in rest]))[:12]
    for sc in scenarios:
        mine = [e for e in entries if e["scenario"] == sc]
        cols = min(len(combos), 4)
        rows = math.ceil(len(combos) / cols)
        fig, grid = plt.subplots(rows, cols, figsize=(4.6 * cols + 1, 3.8 * rows), squeeze=False)
        image = None
        for k, combo in enumerate(combos):
            ax = grid[k // cols][k % cols]
            cell = [[math.nan] * len(xa["values"]) for _ in ya["values"]]
            for e in mine:
                v = e["values"]
                if any(v[a["key"]] != c for a, c in zip(rest, combo)):
                    continue
                i, j = ya["values"].index(v[ya["key"]]), xa["values"].index(v[xa["key"]])
                y = number(e.get(field))
                cell[i][j] = y if y is not None else math.nan
                if not e["success"]:  # in the cell's corner, clear of its value
                    ax.plot(j + 0.35, i + 0.35, "x", color="red", ms=7, mew=2)
            image = ax.imshow(cell, origin="lower", aspect="auto", cmap="viridis")
            if len(xa["values"]) * len(ya["values"]) <= 225:
                for i, j in itertools.product(range(len(ya["values"])), range(len(xa["values"]))):
                    if not math.isnan(cell[i][j]):
                        ax.text(j, i, f"{cell[i][j]:.0f}", ha="center", va="center", fontsize=7, color="white")
            ax.set_xticks(range(len(xa["values"])), [label_of(x) for x in xa["values"]], fontsize=7, rotation=45)
            ax.set_yticks(range(len(ya["values"])), [label_of(y) for y in ya["values"]], fontsize=7)
            ax.set_xlabel(xa["key"])
            ax.set_ylabel(ya["key"])
            if rest:
                ax.set_title(", ".join(f"{a['label']} {label_of(c)}" for a, c in zip(rest, combo)), fontsize=8)
            fig.colorbar(image, ax=ax, label=field)
        for k in range(len(combos), rows * cols):
            grid[k // cols][k % cols].axis("off")
        fig.suptitle(f"{sc}: {field} (x: not accepted)")
        fig.tight_layout()
        path = os.path.join(out, f"sweep_heatmap_{sc}.png")
        save_atomically(fig, path)
        print(f"wrote {path}")


def main(argv):
    args = [a for a in argv[1:]]
    pair, field, folder = None, "peak_force_leading_hand", None
    while args:
        a = args.pop(0)
        if a == "--heatmap" and args:
            pair = args.pop(0).split(",")
            if len(pair) != 2:
                fail("--heatmap takes two axis keys: A,B")
        elif a == "--field" and args:
            field = args.pop(0)
        elif folder is None and not a.startswith("-"):
            folder = a
        else:
            fail(f"usage: plot_sweep.py DIR [--heatmap A,B] [--field NAME] (unexpected '{a}')")
    if folder is None:
        fail("usage: plot_sweep.py DIR [--heatmap A,B] [--field NAME]")
    axes, entries, scenarios = read_summary(folder)
    if entries and field not in entries[0]:
        fail(f"--field: no field '{field}' in the summary")
    out = os.path.join(folder, "figures")
    os.makedirs(out, exist_ok=True)
    plot_peak_forces(axes, entries, out)
    plot_heatmaps(axes, entries, scenarios, out, pair, field)


if __name__ == "__main__":
    main(sys.argv)
