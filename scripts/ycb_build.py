#!/usr/bin/python3
"""The YCB mesh build of issue 12, timed, and a row-by-row comparison of two
experience databases.

    /usr/bin/python3 scripts/ycb_build.py run [--graspx build/cli/graspx]
        [--db /tmp/ycb.db] [--threads 2] [--grid AxBxC[xD]] [--objects mug,orange]
    /usr/bin/python3 scripts/ycb_build.py compare A.db B.db [--tolerance 0] [--summary]

`run` builds bench/ycb_manifest.csv (the eight YCB meshes of data/ycb x both
hands x every grasp type: 308,448 approaches on the default grids, volume_l1
for precision grasps) as one `graspx build --manifest`, from the repository
root, into a fresh database, and prints the wall time, the CPU time of the
build (user + system), the load average before and after (`os.getloadavg`)
and the build's own summary. `--grid` and `--objects` (names of data/ycb
folders) make a smaller reference subset from the same manifest.

`compare` checks that two databases hold the same outcomes: every grasp key
(object, model, hand, grasp, mode, grid indices) in both, with the same
status, force_closure, epsilon_l1, volume_l1, final pose, joint values and
contacts (link, point, normal, mu, in order). Reals must be bitwise equal,
or within --tolerance (absolute) when it is given. Exit status 0 when they
agree, 1 otherwise (the first differences are printed). `--summary` adds how
far apart they are: the rows whose status or force closure changed (listed),
and the largest differences of epsilon_l1, volume_l1, the final hand
position (m) and the joint values (rad).
"""
import argparse
import json
import math
import os
import resource
import sqlite3
import struct
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MANIFEST = os.path.join(ROOT, "bench", "ycb_manifest.csv")

KEY = "object, model, hand, grasp, mode, i_theta, i_phi, i_psi, i_retract"
OUTCOME = ("status, force_closure, epsilon_l1, volume_l1, px, py, pz, qw, qx, qy, qz, "
           "joint_values, n_contacts")
CONTACT = "link, px, py, pz, nx, ny, nz, mu"


def manifest_text(objects):
    """bench/ycb_manifest.csv, restricted to the data/ycb folders `objects`."""
    with open(MANIFEST) as f:
        lines = [ln for ln in f if ln.strip() and not ln.startswith("#")]
    if not objects:
        return "".join(lines)
    keep = [lines[0]] + [ln for ln in lines[1:] if ln.split("/")[2] in objects]
    if len(keep) == 1:
        sys.exit(f"ycb_build.py: none of {sorted(objects)} is in {MANIFEST}")
    return "".join(keep)


def run(args):
    if os.path.exists(args.db):
        os.remove(args.db)
    objects = set(args.objects.split(",")) if args.objects else set()
    with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
        f.write(manifest_text(objects))
        manifest = f.name
    cmd = [args.graspx, "build", "--manifest", manifest, "--db", args.db, "--threads",
           str(args.threads), "--quiet", "--json"]
    if args.grid:
        cmd += ["--grid", args.grid]
    load_before = os.getloadavg()
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    wall = time.monotonic() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    load_after = os.getloadavg()
    os.remove(manifest)
    if p.returncode != 0:
        sys.exit(f"ycb_build.py: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    summary = json.loads(p.stdout)
    user = r1.ru_utime - r0.ru_utime
    system = r1.ru_stime - r0.ru_stime
    print(f"command: {' '.join(cmd)}")
    print(f"wall {wall:.2f} s, CPU {user + system:.2f} s (user {user:.2f}, system {system:.2f}), "
          f"threads {args.threads}")
    print("load average before: %.2f %.2f %.2f, after: %.2f %.2f %.2f" %
          (load_before + load_after))
    print("summary:", json.dumps({k: summary[k] for k in summary if k != "builds"}))


def real_equal(a, b, tolerance):
    if a is None or b is None:
        return a is None and b is None
    if tolerance == 0:
        return struct.pack("<d", a) == struct.pack("<d", b)
    return a == b or abs(a - b) <= tolerance or (math.isnan(a) and math.isnan(b))


def joints_equal(a, b, tolerance):
    if a is None or b is None or len(a) != len(b) or len(a) % 8:
        return a == b
    va = struct.unpack(f"<{len(a) // 8}d", a)
    vb = struct.unpack(f"<{len(b) // 8}d", b)
    return all(real_equal(x, y, tolerance) for x, y in zip(va, vb))


def outcomes(con):
    rows = {}
    for row in con.execute(f"SELECT id, {KEY}, {OUTCOME} FROM grasps"):
        rows[row[1:10]] = (row[0], row[10:])
    return rows


def contacts(con, grasp_id):
    return con.execute(f"SELECT {CONTACT} FROM contacts WHERE grasp_id = ? ORDER BY idx",
                       (grasp_id,)).fetchall()


def values_equal(a, b, tolerance):
    for x, y in zip(a, b):
        if isinstance(x, float) or isinstance(y, float):
            if not real_equal(x, y, tolerance):
                return False
        elif isinstance(x, bytes) or isinstance(y, bytes):
            if not joints_equal(x, y, tolerance):
                return False
        elif x != y:
            return False
    return len(a) == len(b)


def summary(ra, rb):
    """How far apart the outcomes of the grasps in both databases are."""
    changed = []
    worst = {"epsilon_l1": 0.0, "volume_l1": 0.0, "hand position (m)": 0.0, "joint (rad)": 0.0}
    for key in sorted(set(ra) & set(rb)):
        oa, ob = ra[key][1], rb[key][1]
        if oa[0] != ob[0] or oa[1] != ob[1]:
            changed.append(f"{key}: {oa[0]} (fc {oa[1]}, eps {oa[2]}) -> {ob[0]} (fc {ob[1]}, eps {ob[2]})")
        for name, i in (("epsilon_l1", 2), ("volume_l1", 3)):
            if oa[i] is not None and ob[i] is not None:
                worst[name] = max(worst[name], abs(oa[i] - ob[i]))
        worst["hand position (m)"] = max(worst["hand position (m)"], math.dist(oa[4:7], ob[4:7]))
        ja, jb = oa[11], ob[11]
        if ja and jb and len(ja) == len(jb) and len(ja) % 8 == 0:
            va = struct.unpack(f"<{len(ja) // 8}d", ja)
            vb = struct.unpack(f"<{len(jb) // 8}d", jb)
            worst["joint (rad)"] = max([worst["joint (rad)"]] + [abs(x - y) for x, y in zip(va, vb)])
    print(f"status or force closure changed: {len(changed)} rows")
    for c in changed:
        print("  " + c)
    print("largest differences: " + ", ".join(f"{k} {v:.3g}" for k, v in worst.items()))


def compare(args):
    ca, cb = sqlite3.connect(args.a), sqlite3.connect(args.b)
    ra, rb = outcomes(ca), outcomes(cb)
    problems = []
    for key in sorted(set(ra) ^ set(rb)):
        problems.append(f"{key}: only in {args.a if key in ra else args.b}")
    n_contacts = 0
    for key in sorted(set(ra) & set(rb)):
        (ia, oa), (ib, ob) = ra[key], rb[key]
        if not values_equal(oa, ob, args.tolerance):
            problems.append(f"{key}: {oa} != {ob}")
            continue
        ka, kb = contacts(ca, ia), contacts(cb, ib)
        n_contacts += len(ka)
        if len(ka) != len(kb) or not all(
                values_equal(x, y, args.tolerance) for x, y in zip(ka, kb)):
            problems.append(f"{key}: contacts {ka} != {kb}")
    print(f"{len(ra)} and {len(rb)} grasps, {n_contacts} contacts compared, "
          f"{len(problems)} differences (tolerance {args.tolerance})")
    for p in problems[:20]:
        print("  " + p)
    if args.summary:
        summary(ra, rb)
    return 1 if problems else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run")
    r.add_argument("--graspx", default=os.path.join(ROOT, "build", "cli", "graspx"))
    r.add_argument("--db", default=os.path.join(tempfile.gettempdir(), "ycb.db"))
    r.add_argument("--threads", type=int, default=2)
    r.add_argument("--grid", default="")
    r.add_argument("--objects", default="", help="comma-separated data/ycb folder names")
    c = sub.add_parser("compare")
    c.add_argument("a")
    c.add_argument("b")
    c.add_argument("--tolerance", type=float, default=0.0)
    c.add_argument("--summary", action="store_true",
                   help="also list status/force-closure changes and the largest differences")
    args = ap.parse_args()
    if args.command == "run":
        args.db = os.path.abspath(args.db)
        run(args)
        return 0
    return compare(args)


if __name__ == "__main__":
    sys.exit(main())
