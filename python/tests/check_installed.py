"""The installed Python module (run by scripts/ci/30-package.sh, not by
pytest): from a moved prefix, with only PYTHONPATH pointing into it,

  PYTHONPATH=P/lib/python3.X/site-packages GRASPX_EXE=P/bin/graspx \\
      /usr/bin/python3 check_installed.py PROBE_OBJECT

checks that the module loads from the prefix, uses the prefix's models (it
lists PROBE_OBJECT, a model the stage added there), agrees with the installed
graspx simulate --json, and raises ValueError with the command's message."""
import json
import os
import subprocess
import sys

import graspx

exe = os.environ["GRASPX_EXE"]
prefix = os.path.dirname(os.path.dirname(os.path.abspath(exe)))
assert os.path.abspath(graspx.__file__).startswith(prefix + os.sep), (graspx.__file__, prefix)
assert "python" in os.path.relpath(graspx.__file__, prefix), graspx.__file__

names = [o["name"] for o in graspx.objects()["objects"]]
assert sys.argv[1] in names, names

approach = (1.5707963267948966, 1.5707963267948966, 0.0)
doc = graspx.simulate("rice_box", "barrett", "wrap", approach)
ref = json.loads(subprocess.run(
    [exe, "simulate", "--object", "rice_box", "--hand", "barrett", "--grasp", "wrap",
     "--approach", ",".join(repr(v) for v in approach), "--json"],
    check=True, capture_output=True, text=True).stdout)
doc.pop("wall_time")
ref.pop("wall_time")
assert doc == ref, (doc, ref)

try:
    graspx.object_info("no_such_object")
    sys.exit("object_info('no_such_object') raised nothing")
except ValueError as e:
    r = subprocess.run([exe, "object-info", "--object", "no_such_object"], capture_output=True,
                       text=True)
    assert r.returncode == 2 and r.stderr.strip() == "graspx: error: " + str(e), (r.stderr, e)
print("installed module", graspx.__file__, "agrees with", exe, "status", doc["status"])
