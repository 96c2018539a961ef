#!/usr/bin/env python3
"""One sitting pivot transfer at a chosen FES knee torque, from Python: build the subject, solve the
scenario, plot the leading and trailing hand forces against the motion (docs/python.md).

    PYTHONPATH=build/python python3 examples/python/spt_knee_torque.py --knee-torque 30 --mass 70 --height 1.70
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")  # write a file; no display needed
import matplotlib.pyplot as plt
import numpy as np

import mcmotion


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--knee-torque", type=float, default=30.0, help="FES knee extension torque, N m")
    ap.add_argument("--mass", type=float, default=75.0, help="subject mass, kg")
    ap.add_argument("--height", type=float, default=1.75, help="subject height, m")
    ap.add_argument("--sex", choices=["male", "female"], default="male")
    ap.add_argument("--max-iterations", type=int, default=800, help="Ipopt iteration budget")
    ap.add_argument("--output", default="spt_python", help="folder for the figure (and the study's files)")
    args = ap.parse_args()

    cfg = mcmotion.spt.default_config()  # the paper's study (apps/spt/spt_paper.json)
    cfg["subject"].update(mass=args.mass, height=args.height, sex=args.sex)
    cfg["solver"]["max_iterations"] = args.max_iterations
    subject = mcmotion.human.build_model(args.mass, args.height, args.sex, lock_head=True)
    print(f"subject: {subject.model.nv} coordinates, {subject.model.total_mass():.1f} kg, "
          f"thigh {subject.segment_lengths['thigh']:.3f} m")

    def progress(scenario, info):
        if info["iteration"] % 10 == 0:
            print(f"  {scenario} iteration {info['iteration']:4d}  cost {info['cost']:10.4f}  "
                  f"infeasibility {info['infeasibility']:.1e}", flush=True)

    # Sc5 is a passive-knee scenario; knee_torque sets its FES torque
    r = mcmotion.spt.run_scenario(cfg, "Sc5", knee_torque=args.knee_torque, output=args.output, progress=progress)
    print(f"{r['status']}: T_f = {r['duration']:.3f} s, peak hand forces {r['peak_force_leading_hand']:.1f} N "
          f"(leading) / {r['peak_force_trailing_hand']:.1f} N (trailing), {r['iterations']} iterations")

    names = r["contact_names"]
    weight = r["body_weight"]
    fig, ax = plt.subplots(figsize=(7, 4))
    for contact, label in (("left_hand", "leading (left) hand"), ("right_hand", "trailing (right) hand")):
        force = np.linalg.norm(r["resultants"][:, names.index(contact)], axis=1)
        ax.plot(r["percent"], 100 * force / weight, label=label)
    ax.set_xlabel("motion (% of T_f)")
    ax.set_ylabel("hand force (% body weight)")
    ax.set_title(f"SPT, knees at {args.knee_torque:g} N m (FES), {args.mass:g} kg, {args.height:g} m")
    ax.legend()
    ax.grid(alpha=0.3)
    os.makedirs(args.output, exist_ok=True)
    path = os.path.join(args.output, "hand_forces.png")
    fig.savefig(path, dpi=120, bbox_inches="tight")
    print("figure:", path)
    return 0 if r["success"] else 1


if __name__ == "__main__":
    sys.exit(main())
