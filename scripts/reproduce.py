#!/usr/bin/env python3
"""Reproduce the seed's evaluation (Figs. 13-17, Table II, the 342 / 171
count, primitive- vs full-trained) with graspx and write a report.

    python3 scripts/reproduce.py [--graspx build/cli/graspx] [--out docs]
                                 [--quick] [--threads N]

Writes OUT/reproduction.md and OUT/reproduction/*.svg. Every number comes from
graspx commands run here (build, robustness); the seed's numbers are quoted
from its text. --quick runs the same pipeline at a reduced size (coarse grids,
few trials: the CI stage) and writes into a scratch directory by default.
Exit code 0 when every step ran; a failed graspx command stops the script
with its message (exit 1).
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

OBJECTS = ["bottle", "mug", "orange", "rice_box", "zip_disc_box"]
GRASPS = [("barrett", "wrap"), ("barrett", "two_finger_thumb"), ("barrett", "precision_disc"),
          ("robonaut", "thumb_wrap"), ("robonaut", "wrap"), ("robonaut", "platform"),
          ("robonaut", "four_finger_thumb"), ("robonaut", "precision_disc")]
FIGURES = {"bottle": 13, "mug": 14, "orange": 15, "zip_disc_box": 16}
# Table II of the seed: rotation error tolerance (degrees).
TABLE2 = [("mug", "robonaut", "precision_disc", 4), ("mug", "robonaut", "thumb_wrap", 180),
          ("mug", "robonaut", "four_finger_thumb", 180),
          ("zip_disc_box", "robonaut", "thumb_wrap", 17), ("rice_box", "robonaut", "thumb_wrap", 2),
          ("zip_disc_box", "barrett", "wrap", 3), ("rice_box", "barrett", "wrap", 17),
          ("mug", "barrett", "wrap", 12), ("mug", "barrett", "precision_disc", 0),
          ("mug", "barrett", "two_finger_thumb", 6)]
COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"]


class Runner:
    def __init__(self, graspx, threads):
        self.graspx = graspx
        self.threads = threads

    def run(self, *args):
        cmd = [self.graspx] + [str(a) for a in args] + ["--json"]
        if self.threads:
            cmd += ["--threads", str(self.threads)]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit("reproduce: '%s' failed (exit %d): %s" % (" ".join(cmd), r.returncode,
                                                               r.stderr.strip()))
        return json.loads(r.stdout)


def svg_chart(path, title, errors_cm, curves, y_label="success rate"):
    """A line chart: curves = [(label, [rate per error])]."""
    w, h, left, right, top, bottom = 560, 340, 60, 190, 40, 50
    pw, ph = w - left - right, h - top - bottom
    xmax = max(errors_cm) if errors_cm else 1

    def x(v):
        return left + pw * v / (xmax or 1)

    def y(v):
        return top + ph * (1 - v)

    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" '
           'font-family="sans-serif" font-size="12">' % (w, h),
           '<rect width="100%" height="100%" fill="white"/>',
           '<text x="%d" y="20" font-size="14">%s</text>' % (left, title)]
    for i in range(6):
        v = i / 5
        out.append('<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="#ddd"/>' %
                   (left, y(v), left + pw, y(v)))
        out.append('<text x="%d" y="%.1f" text-anchor="end">%.1f</text>' % (left - 6, y(v) + 4, v))
    for e in errors_cm:
        out.append('<text x="%.1f" y="%d" text-anchor="middle">%g</text>' %
                   (x(e), top + ph + 18, e))
    out.append('<text x="%d" y="%d" text-anchor="middle">position error (cm)</text>' %
               (left + pw / 2, h - 10))
    out.append('<text x="14" y="%d" transform="rotate(-90 14 %d)" text-anchor="middle">%s</text>'
               % (top + ph / 2, top + ph / 2, y_label))
    out.append('<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="black"/>' %
               (left, top, pw, ph))
    for k, (label, rates) in enumerate(curves):
        c = COLOURS[k % len(COLOURS)]
        pts = " ".join("%.1f,%.1f" % (x(e), y(r)) for e, r in zip(errors_cm, rates) if r is not None)
        if pts:
            out.append('<polyline points="%s" fill="none" stroke="%s" stroke-width="2"/>' % (pts, c))
        ly = top + 14 + 18 * k
        out.append('<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="%s" stroke-width="2"/>' %
                   (left + pw + 10, ly - 4, left + pw + 30, ly - 4, c))
        out.append('<text x="%d" y="%d">%s</text>' % (left + pw + 36, ly, label))
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def rates(doc):
    return [lvl["success_rate"] for lvl in doc["levels"]]


# The full mug's tube (objects/models/mug.json): contacts farther from its
# axis than this are on the handle.
MUG_TUBE_OUTER_RADIUS = 0.040


def contact_links(obj, doc):
    """The links in contact, in order, marked "(handle)" where a mug contact lies on the handle."""
    links = []
    for c in doc["contacts"]:
        name = c["link"]
        if obj == "mug" and math.hypot(c["position"][0], c["position"][1]) > MUG_TUBE_OUTER_RADIUS + 1e-3:
            name += " (handle)"
        if name not in links:
            links.append(name)
    return links


def first_rotation_failure(g, obj, hand, grasp, doc, step):
    """Replays the best-ranked grasp at zero error and one step beyond its
    tolerance on the limiting side (`simulate --pose-error`): the signed
    angle (deg), the status there, and the links in contact at 0 and there."""
    best = doc["grasps"][0]
    pos, neg = best["rotation_tolerance_positive"], best["rotation_tolerance_negative"]
    if min(pos, neg) >= math.pi - 1e-9:
        return None
    yaw = pos + step if pos <= neg else -(neg + step)
    approach = ",".join(repr(best[k]) for k in ("theta", "phi", "psi", "retract"))
    at = {}
    for y in (0.0, yaw):
        at[y] = g.run("simulate", "--object", obj, "--hand", hand, "--grasp", grasp, "--approach",
                      approach, "--pose-error", "0,0,%r" % y)
    # The yaw error turns the hand by -yaw about the object's axis; on the
    # mug, whose tube is symmetric about that axis, a grasp unaffected by the
    # handle ends at the zero-error palm position turned by -yaw.
    p0 = at[0.0]["hand_pose"]["position"]
    c, s = math.cos(-yaw), math.sin(-yaw)
    turned = (c * p0[0] - s * p0[1], s * p0[0] + c * p0[1], p0[2])
    offset = math.dist(turned, at[yaw]["hand_pose"]["position"])
    return {"angle": math.degrees(yaw), "status": at[yaw]["status"],
            "at_zero": contact_links(obj, at[0.0]), "at_failure": contact_links(obj, at[yaw]),
            "palm_offset": offset if obj == "mug" else None}


def fmt_failure(w):
    if w is None:
        return "none up to 180"
    lost = [l for l in w["at_zero"] if l not in w["at_failure"]]
    gained = [l for l in w["at_failure"] if l not in w["at_zero"]]
    parts = ["%+.0f: %s" % (w["angle"], w["status"])]
    if lost:
        parts.append("lost " + ", ".join(lost))
    if gained:
        parts.append("gained " + ", ".join(gained))
    handle = [l for l in w["at_zero"] if l.endswith("(handle)")]
    if handle and not lost and not gained:
        parts.append("same links, handle contact moved")
    if w["palm_offset"] is not None:
        parts.append("palm %.1f mm off the turned grasp" % (1e3 * w["palm_offset"]))
    return "; ".join(parts) + " (at 0: " + ", ".join(w["at_zero"]) + ")"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--graspx", default=os.path.join(here, "..", "build", "cli", "graspx"))
    ap.add_argument("--out", default=None, help="report directory (default docs/, --quick: a temp dir)")
    ap.add_argument("--quick", action="store_true", help="reduced size (CI)")
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--precision-grid", default=None,
                    help="precision grid AxBxCxD (default the seed's 9x17x9x6; --quick 5x9x5x3)")
    ap.add_argument("--keep-db", action="store_true", help="keep the experience database and print its path")
    a = ap.parse_args()
    out_dir = a.out or (tempfile.mkdtemp(prefix="graspx_repro_") if a.quick
                        else os.path.join(here, "..", "docs"))
    fig_dir = os.path.join(out_dir, "reproduction")
    os.makedirs(fig_dir, exist_ok=True)
    work = tempfile.mkdtemp(prefix="graspx_repro_db_")
    db = os.path.join(work, "experience.db")
    g = Runner(a.graspx, a.threads)
    precision_grid = a.precision_grid or ("5x9x5x3" if a.quick else "9x17x9x6")
    # graspx build reads a four-part grid as the first three parts for power
    # grasps, so one spec serves every grasp type.
    power_grid = precision_grid.rsplit("x", 1)[0]
    trials, top = (10, 10) if a.quick else (50, 50)
    errors = [0.0, 0.01, 0.02, 0.03, 0.04]
    err_arg = ",".join(str(e) for e in errors)
    errors_cm = [100 * e for e in errors]
    rot_step = math.radians(5 if a.quick else 1)
    t0 = time.time()
    report = []

    # 1. The kinematic experience: every object, both models, every grasp type.
    builds = {}
    for obj in OBJECTS:
        for model in ("full", "primitive"):
            for hand, grasp in GRASPS:
                doc = g.run("build", "--db", db, "--object", obj, "--model", model, "--hand", hand,
                            "--grasp", grasp, "--grid", precision_grid, "--quiet")
                builds[(obj, model, hand, grasp)] = doc["status"]

    # 2. Figs. 13-16 (and the rice box): success rate against position error.
    robust = {}
    for obj in OBJECTS:
        curves = []
        for hand, grasp in GRASPS:
            st = builds[(obj, "full", hand, grasp)]
            if st["force_closure"] == 0:
                robust[(obj, hand, grasp)] = None
                curves.append(("%s %s (no FC)" % (hand, grasp), [None] * len(errors)))
                continue
            # Rotation tolerance only where Table II has a row (the search
            # runs every tested grasp to its first failure on both signs).
            rot = ["--rotations", "--rotation-step", rot_step] if any(
                (obj, hand, grasp) == row[:3] for row in TABLE2) else []
            doc = g.run("robustness", "--db", db, "--object", obj, "--hand", hand, "--grasp", grasp,
                        "--top", top, "--errors", err_arg, "--trials", trials, "--no-store", *rot)
            robust[(obj, hand, grasp)] = doc
            curves.append(("%s %s" % (hand, grasp), rates(doc)))
        name = "fig%d_%s.svg" % (FIGURES[obj], obj) if obj in FIGURES else "rice_box.svg"
        svg_chart(os.path.join(fig_dir, name), "Grasping the %s (kinematic)" % obj.replace("_", " "),
                  errors_cm, curves)

    # Table II: replay the best-ranked grasp at the first angle its rotation
    # search failed (one step beyond its tolerance, on the limiting side).
    why = {}
    for obj, hand, grasp, _ in TABLE2:
        d = robust.get((obj, hand, grasp))
        if d is not None:
            why[(obj, hand, grasp)] = first_rotation_failure(g, obj, hand, grasp, d, rot_step)

    # 3. Fig. 17: kinematic vs dynamic, rice box, Barrett wrap.
    dyn_trials = 6 if a.quick else 50
    kin17 = g.run("robustness", "--db", db, "--object", "rice_box", "--hand", "barrett", "--grasp",
                  "wrap", "--top", top, "--errors", err_arg, "--trials", dyn_trials, "--no-store")
    dyn17 = g.run("robustness", "--db", db, "--object", "rice_box", "--hand", "barrett", "--grasp",
                  "wrap", "--top", top, "--errors", err_arg, "--trials", dyn_trials, "--no-store",
                  "--dynamic")
    svg_chart(os.path.join(fig_dir, "fig17_rice_box_barrett_wrap.svg"),
              "Rice box, Barrett wrap: kinematic vs dynamic", errors_cm,
              [("kinematic", rates(kin17)), ("dynamic (tactile controller)", rates(dyn17))])

    # 4. The 342 / 171 count: a dynamic build of the rice box (Barrett wrap).
    dyn_build = g.run("build", "--db", db, "--object", "rice_box", "--hand", "barrett", "--grasp",
                      "wrap", "--grid", power_grid, "--dynamic", "--quiet")

    # 5. Primitive- vs full-trained, bottle and mug: plan on the primitive,
    # execute on the full model.
    prim = {}
    for obj in ("bottle", "mug"):
        for hand, grasp in GRASPS:
            if builds[(obj, "primitive", hand, grasp)]["force_closure"] == 0 or \
                    builds[(obj, "full", hand, grasp)]["force_closure"] == 0:
                continue
            p = g.run("robustness", "--db", db, "--object", obj, "--model", "primitive",
                      "--execute-model", "full", "--hand", hand, "--grasp", grasp, "--top", top,
                      "--errors", err_arg, "--trials", trials, "--no-store")
            prim[(obj, hand, grasp)] = (rates(robust[(obj, hand, grasp)]), rates(p))

    write_report(os.path.join(out_dir, "reproduction.md"), a, builds, robust, why, kin17, dyn17,
                 dyn_build, prim, errors_cm, power_grid, precision_grid, trials, top,
                 time.time() - t0)
    print("reproduce: wrote %s (%.0f s)" % (os.path.join(out_dir, "reproduction.md"),
                                           time.time() - t0))
    if a.keep_db:
        print("reproduce: experience database %s" % db)
    else:
        shutil.rmtree(work)


def fmt_rates(r):
    return " / ".join("%.2f" % v for v in r)


def write_report(path, a, builds, robust, why, kin17, dyn17, dyn_build, prim, errors_cm, power_grid,
                 precision_grid, trials, top, seconds):
    L = []
    L.append("# Reproducing the seed's evaluation\n")
    L.append("Generated by `python3 scripts/reproduce.py%s` in %.0f s (grids %s power, %s precision;"
             " %d trials per error level over the %d best force-closure grasps; errors %s cm)."
             " Do not edit by hand: rerun the script. The seed's numbers are quoted from its"
             " section VII.\n" % ((" --quick" if a.quick else "") +
                                  (" --precision-grid " + a.precision_grid if a.precision_grid else ""),
                                  seconds, power_grid,
                                  precision_grid, trials, top,
                                  ", ".join("%g" % e for e in errors_cm)))
    L.append("## Kinematic experience (full models)\n")
    L.append("| object | hand | grasp | force closure | no FC | table | no contact | unreachable |")
    L.append("|---|---|---|---|---|---|---|---|")
    for obj in OBJECTS:
        for hand, grasp in GRASPS:
            s = builds[(obj, "full", hand, grasp)]
            L.append("| %s | %s | %s | %d | %d | %d | %d | %d |" % (
                obj, hand, grasp, s["force_closure"], s["no_force_closure"], s["table_collision"],
                s["no_contact"], s["unreachable"]))
    L.append("")
    L.append("## Figs. 13-16: success rate against position error (kinematic)\n")
    L.append("Per object, one curve per grasp type (`reproduction/fig13_bottle.svg`,"
             " `fig14_mug.svg`, `fig15_orange.svg`, `fig16_zip_disc_box.svg`,"
             " `rice_box.svg`). Success rates at %s cm:\n" % ", ".join("%g" % e for e in errors_cm))
    L.append("| object | hand | grasp | success rate |")
    L.append("|---|---|---|---|")
    for obj in OBJECTS:
        for hand, grasp in GRASPS:
            d = robust[(obj, hand, grasp)]
            L.append("| %s | %s | %s | %s |" % (obj, hand, grasp,
                                                fmt_rates(rates(d)) if d else "no force closure"))
    L.append("")
    for obj in OBJECTS:
        name = "fig%d_%s.svg" % (FIGURES[obj], obj) if obj in FIGURES else "rice_box.svg"
        L.append("![%s](reproduction/%s)\n" % (obj, name))
    L.append("## Fig. 17: kinematic vs dynamic, rice box, Barrett wrap\n")
    L.append("| | %s |" % " | ".join("%g cm" % e for e in errors_cm))
    L.append("|---|%s" % ("---|" * len(errors_cm)))
    L.append("| kinematic | %s |" % " | ".join("%.2f" % v for v in rates(kin17)))
    L.append("| dynamic | %s |" % " | ".join("%.2f" % v for v in rates(dyn17)))
    L.append("\nThe seed: \"the dynamic simulation and the controller previously outlined yields"
             " significantly better results than that from purely kinematic simulation\".\n")
    L.append("![fig17](reproduction/fig17_rice_box_barrett_wrap.svg)\n")
    L.append("## Table II: rotation error tolerance (degrees)\n")
    L.append("Tolerance of the best-ranked grasp (the one the robot would execute) and the largest"
             " among the tested grasps. The last column replays the best-ranked grasp one step"
             " beyond its tolerance on its limiting side (`graspx simulate --pose-error"
             " 0,0,YAW`): the status there and the hand links whose contact the rotation took"
             " away or added; \"(handle)\" marks a contact on the mug's handle.\n")
    L.append("| object, grasp | seed | graspx (best-ranked) | graspx (most tolerant) |"
             " first failure of the best-ranked grasp (deg) |")
    L.append("|---|---|---|---|---|")
    for obj, hand, grasp, seed in TABLE2:
        d = robust[(obj, hand, grasp)]
        if d is None:
            L.append("| %s, %s %s | %d | no force closure | | |" % (obj, hand, grasp, seed))
            continue
        L.append("| %s, %s %s | %d | %.0f | %.0f | %s |" % (
            obj, hand, grasp, seed, math.degrees(d["rotation_tolerance"]),
            math.degrees(d["rotation_tolerance_max"]), fmt_failure(why[(obj, hand, grasp)])))
    L.append("")
    s = dyn_build["status"]
    evaluated = s["force_closure"] + s["no_force_closure"]
    L.append("## The 342 / 171 count: dynamic build of the rice box, Barrett wrap\n")
    L.append("| | worlds | discarded (table, unreachable, no contact) | evaluated | force closure |")
    L.append("|---|---|---|---|---|")
    L.append("| seed | 1377 | 1035 | 342 | 171 |")
    L.append("| graspx (%s) | %d | %d | %d | %d |\n" % (
        power_grid, sum(s.values()), sum(s.values()) - evaluated, evaluated, s["force_closure"]))
    L.append("## Primitive-trained vs full-trained (bottle, mug)\n")
    L.append("Grasps planned on the primitive model and executed on the full model, against"
             " grasps planned on the full model (success rate at %s cm):\n" %
             ", ".join("%g" % e for e in errors_cm))
    L.append("| object | hand | grasp | full-trained | primitive-trained |")
    L.append("|---|---|---|---|---|")
    for (obj, hand, grasp), (full, p) in sorted(prim.items()):
        L.append("| %s | %s | %s | %s | %s |" % (obj, hand, grasp, fmt_rates(full), fmt_rates(p)))
    L.append("")
    # The hand-written explanation of every difference from the seed.
    discussion = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs",
                              "reproduction-discussion.md")
    if os.path.exists(discussion):
        with open(discussion) as f:
            L.append(f.read())
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")


if __name__ == "__main__":
    main()
