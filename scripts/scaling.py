#!/usr/bin/python3
"""Scaling of `graspx build` over MPI ranks (issue 11, docs/cluster.md).

Builds the manifest of the five built-in objects (bottle, mug, orange,
rice_box, zip_disc_box) x two models (full, primitive) x (barrett wrap,
robonaut thumb_wrap), 20 sweeps of the default 9x17x9 grid (27,540 grasps),
once with 1 process x 1 thread and once with `mpirun -np 2` x 1 thread,
alternately, --repeats times. Prints the wall time of every run (the whole
command, MPI start-up included, and the build's own "seconds"), the best and
the spread of each configuration and the speed-up of the best runs; checks
that both configurations store the same rows in the same order.

    /usr/bin/python3 scripts/scaling.py [--graspx build/cli/graspx]
        [--repeats 3] [--mpirun-args "--bind-to none"] [--grid 9x17x9]

Exit status 0 when every run succeeded and the rows agree (the speed-up
itself is reported, not enforced: it depends on what else runs on the node).
"""
import argparse
import hashlib
import json
import os
import shlex
import sqlite3
import subprocess
import sys
import tempfile
import time

OBJECTS = ["bottle", "mug", "orange", "rice_box", "zip_disc_box"]
MODELS = ["full", "primitive"]
HANDS = [("barrett", "wrap"), ("robonaut", "thumb_wrap")]
OUTCOMES = ("SELECT object, model, hand, grasp, mode, i_theta, i_phi, i_psi, i_retract, status, "
            "force_closure, epsilon_l1, volume_l1, px, py, pz, qw, qx, qy, qz, joint_names, "
            "hex(joint_values), n_contacts "
            "FROM grasps ORDER BY id")


def rows_digest(db):
    con = sqlite3.connect(db)
    h = hashlib.sha256()
    n = 0
    for row in con.execute(OUTCOMES):
        h.update(repr(row).encode())
        n += 1
    con.close()
    return n, h.hexdigest()


def run(cmd, db):
    if os.path.exists(db):
        os.remove(db)
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if p.returncode != 0:
        sys.exit(f"scaling.py: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    return wall, json.loads(p.stdout)["seconds"]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--graspx", default=os.path.join(here, "..", "build", "cli", "graspx"))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--mpirun-args", default="",
                    help="extra mpirun options, e.g. '--bind-to none' (default: Open MPI's binding)")
    ap.add_argument("--grid", default="", help="grid of every sweep (default: 9x17x9)")
    a = ap.parse_args()
    graspx = os.path.abspath(a.graspx)
    with tempfile.TemporaryDirectory(prefix="graspx_scaling_") as tmp:
        manifest = os.path.join(tmp, "scale.csv")
        with open(manifest, "w") as f:
            f.write("object,model,hand,grasp\n")
            for o in OBJECTS:
                for m in MODELS:
                    for hand, grasp in HANDS:
                        f.write(f"{o},{m},{hand},{grasp}\n")
        build = ["build", "--manifest", manifest, "--threads", "1", "--quiet", "--json"]
        if a.grid:
            build += ["--grid", a.grid]
        mpirun = ["mpirun", "--allow-run-as-root", "--oversubscribe"] + shlex.split(a.mpirun_args)
        configs = {
            "1 rank x 1 thread": lambda db: [graspx] + build + ["--db", db],
            "2 ranks x 1 thread": lambda db: mpirun + ["-np", "2", graspx] + build + ["--db", db],
        }
        times = {name: [] for name in configs}
        digests = {}
        print(f"load average before: {os.getloadavg()}, cores: {os.cpu_count()}")
        for r in range(a.repeats):
            for name, cmd in configs.items():
                db = os.path.join(tmp, f"{len(digests)}.db")
                wall, seconds = run(cmd(db), db)
                digests.setdefault(name, rows_digest(db))
                if rows_digest(db) != digests[name]:
                    sys.exit(f"scaling.py: {name}: the rows differ between repeats")
                times[name].append((wall, seconds))
                print(f"run {r + 1} {name:20s} wall {wall:7.2f} s  build {seconds:7.2f} s  "
                      f"load {os.getloadavg()[0]:.1f}", flush=True)
        (n1, d1), (n2, d2) = digests.values()
        print(f"rows: {n1} and {n2}, {'identical' if (n1, d1) == (n2, d2) else 'DIFFERENT'}")
        best = {}
        for name, t in times.items():
            walls = sorted(w for w, _ in t)
            builds = sorted(s for _, s in t)
            best[name] = (walls[0], builds[0])
            print(f"{name:20s} wall best {walls[0]:.2f} s (spread {walls[0]:.2f}-{walls[-1]:.2f}), "
                  f"build best {builds[0]:.2f} s (spread {builds[0]:.2f}-{builds[-1]:.2f})")
        one, two = best.values()
        print(f"speed-up of the best runs: wall {one[0] / two[0]:.2f}x, build {one[1] / two[1]:.2f}x")
        print(f"load average after: {os.getloadavg()}")
        return 0 if (n1, d1) == (n2, d2) else 1


if __name__ == "__main__":
    sys.exit(main())
