"""graspx.simulate and graspx.quality against the commands, and quality
recomputing a simulated grasp's metrics from its contacts (interface.md)."""
import json
import math

import graspx
import numpy as np
import pytest

from conftest import without

# (object, grasp, approach): a Barrett power grasp and a precision grasp.
CASES = [("bottle", "wrap", (1.2, 0.0, 0.0)), ("mug", "wrap", (0.4, 1.2, 0.0)),
         ("rice_box", "two_finger_thumb", (1.2, 0.6, 0.3, 0.02))]


def approach_flag(a):
    return ",".join(repr(float(v)) for v in a)


@pytest.mark.parametrize("obj,grasp,approach", CASES)
def test_simulate_is_the_cli_document(cli, obj, grasp, approach):
    doc = graspx.simulate(obj, "barrett", grasp, approach, pose=(0.1, -0.2, 0.5))
    ref = cli.json("simulate", "--object", obj, "--hand", "barrett", "--grasp", grasp,
                   "--approach", approach_flag(approach), "--pose", "0.1,-0.2,0.5")
    assert without(doc, "wall_time") == without(ref, "wall_time")
    assert doc["status"] in {"force_closure", "no_force_closure", "no_contact",
                             "table_collision", "unreachable", "initial_collision"}
    q = doc["hand_pose"]["quaternion"]
    assert math.isclose(sum(v * v for v in q), 1.0, rel_tol=1e-9)


def test_simulate_accepts_numpy_and_primitive_model(cli):
    a = np.array([0.4, 1.2, 0.0])
    doc = graspx.simulate("mug", "barrett", "wrap", a, model="primitive")
    ref = cli.json("simulate", "--object", "mug", "--model", "primitive", "--hand", "barrett",
                   "--grasp", "wrap", "--approach", approach_flag(a))
    assert without(doc, "wall_time") == without(ref, "wall_time")


def test_simulate_with_a_pose_error_is_the_cli_document(cli):
    doc = graspx.simulate("rice_box", "barrett", "wrap", (1.2, 0.6, 0.3), pose_error=(0.01, 0, 0.2))
    ref = cli.json("simulate", "--object", "rice_box", "--hand", "barrett", "--grasp", "wrap",
                   "--approach", "1.2,0.6,0.3", "--pose-error", "0.01,0,0.2")
    assert without(doc, "wall_time") == without(ref, "wall_time")
    assert doc["pose_error"] == {"dx": 0.01, "dy": 0.0, "yaw": 0.2}
    planned = graspx.simulate("rice_box", "barrett", "wrap", (1.2, 0.6, 0.3))
    assert planned["pose_error"] == {"dx": 0.0, "dy": 0.0, "yaw": 0.0}
    assert planned["hand_pose"] != doc["hand_pose"]


def test_simulate_dynamic_step_is_the_cli_document(cli):
    # GraspIt!'s 2.5 ms step: the same execution as the command's, another
    # than the default 1 ms step's.
    a = (1.5707963, 3.69599135716446, 0.0)
    doc = graspx.simulate("rice_box", "barrett", "wrap", a, dynamic=True, step=0.0025)
    ref = cli.json("simulate", "--object", "rice_box", "--hand", "barrett", "--grasp", "wrap",
                   "--approach", approach_flag(a), "--dynamic", "--step", "0.0025")
    assert without(doc, "wall_time") == without(ref, "wall_time")
    default = graspx.simulate("rice_box", "barrett", "wrap", a, dynamic=True)
    assert without(default, "wall_time") != without(doc, "wall_time")
    with pytest.raises(ValueError) as e:
        graspx.simulate("rice_box", "barrett", "wrap", a, dynamic=True, step=0.5)
    assert "--step 0.5: must be in [0.0001, 0.01] s" in str(e.value)


def contact_grasp():
    """A force-closure grasp of the bottle."""
    doc = graspx.simulate("bottle", "barrett", "wrap", (1.2, 0.0, 0.0))
    assert doc["status"] == "force_closure" and len(doc["contacts"]) >= 2, doc
    return doc


def test_quality_recomputes_the_simulated_metrics(tmp_path, cli):
    sim = contact_grasp()
    info = graspx.object_info("bottle")
    positions = np.array([c["position"] for c in sim["contacts"]])
    normals = np.array([c["normal"] for c in sim["contacts"]])
    mu = [c["mu"] for c in sim["contacts"]]
    doc = graspx.quality(positions, normals, mu, info["center_of_mass"], info["max_radius"])
    assert doc["force_closure"] == sim["force_closure"]
    assert math.isclose(doc["epsilon_l1"], sim["epsilon_l1"], rel_tol=1e-9, abs_tol=1e-12)
    # The same set through `graspx quality --input FILE`.
    set_file = tmp_path / "set.json"
    set_file.write_text(json.dumps({
        "cone_edges": 8, "center": info["center_of_mass"], "torque_scale": info["max_radius"],
        "contacts": [{"position": list(p), "normal": list(n), "mu": m}
                     for p, n, m in zip(positions.tolist(), normals.tolist(), mu)]}))
    assert doc == cli.json("quality", "--input", set_file)


def test_quality_of_a_known_set():
    # Six frictionless-enough contacts on the faces of a unit cube: force closure.
    p = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]
    n = [[-v for v in row] for row in p]
    doc = graspx.quality(p, n, 0.5, [0, 0, 0], 1.0, metrics="epsilon_l1")
    assert doc["force_closure"] is True
    assert doc["epsilon_l1"] > 0 and "volume_l1" not in doc
    two = graspx.quality(p[:2], n[:2], 0.0, [0, 0, 0], 1.0)
    assert two["force_closure"] is False
