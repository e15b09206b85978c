"""graspx.build, export, query and robustness against the commands on
databases built by each, and the errors and GIL release of the module."""
import json
import threading
import time

import graspx
import pytest

from conftest import without

GRID = "3x5x3"
SCENE = {"table": {"height": 0.0},
         "objects": [{"name": "rice_box", "pose": [0.6, 0.0, 0.3]},
                     {"name": "mug", "pose": [0.6, 0.2, 0.0]}],
         "target": "rice_box", "hand": "barrett", "grasp": "wrap",
         "robot": {"base": [0.0, 0.0, 0.0], "reach": 0.9}}


@pytest.fixture(scope="module")
def dbs(tmp_path_factory, cli):
    """The same build by the module (py.db) and by the command (cli.db)."""
    d = tmp_path_factory.mktemp("db")
    py_db, cli_db = d / "py.db", d / "cli.db"
    doc = graspx.build(py_db, "rice_box", "barrett", "wrap", grid=GRID, threads=2)
    ref = cli.json("build", "--db", cli_db, "--object", "rice_box", "--hand", "barrett",
                   "--grasp", "wrap", "--grid", GRID, "--threads", 2, "--quiet")
    return d, py_db, cli_db, doc, ref


def test_build_is_the_cli_document(dbs):
    _, py_db, cli_db, doc, ref = dbs
    assert without(doc, "seconds", "db") == without(ref, "seconds", "db")
    assert doc["evaluated"] == 3 * 5 * 3 and doc["added"] == 45
    again = graspx.build(py_db, "rice_box", "barrett", "wrap", grid=GRID, threads=1)
    assert again["added"] == 0 and again["skipped_existing"] == 45


def test_export_is_the_cli_document_and_rows_agree(dbs, cli):
    _, py_db, cli_db, _, _ = dbs
    mine = graspx.export(py_db)
    assert mine == cli.json("export", "--db", py_db)
    theirs = graspx.export(cli_db)
    assert len(mine["grasps"]) == 45
    assert without(mine, "sim_seconds") == without(theirs, "sim_seconds")


def test_query_of_a_dict_or_a_file_is_the_cli_document(dbs, cli):
    d, py_db, _, _, _ = dbs
    scene_file = d / "scene.json"
    scene_file.write_text(json.dumps(SCENE))
    doc = graspx.query(py_db, SCENE, top=3)
    assert doc == graspx.query(py_db, scene_file, top=3)
    assert doc == graspx.query(py_db, str(scene_file), top=3)
    assert doc == cli.json("query", "--db", py_db, "--scene", scene_file, "--top", 3)
    assert doc["target"] == "rice_box" and len(doc["grasps"]) <= 3


def test_robustness_is_the_cli_document(dbs, cli):
    _, py_db, _, _, _ = dbs
    kw = dict(top=3, errors=[0.0, 0.02], trials=6, seed=3, threads=2, store=False)
    doc = graspx.robustness(py_db, "rice_box", "barrett", "wrap", **kw)
    ref = cli.json("robustness", "--db", py_db, "--object", "rice_box", "--hand", "barrett",
                   "--grasp", "wrap", "--top", 3, "--errors", "0,0.02", "--trials", 6,
                   "--seed", 3, "--threads", 2, "--no-store")
    assert without(doc, "seconds") == without(ref, "seconds")
    assert [lv["error"] for lv in doc["levels"]] == [0.0, 0.02]
    assert all(lv["trials"] == 6 for lv in doc["levels"])


@pytest.mark.parametrize("call,args", [
    (lambda: graspx.simulate("no_such_object", "barrett", "wrap", (0, 0, 0)),
     ["simulate", "--object", "no_such_object", "--hand", "barrett", "--grasp", "wrap",
      "--approach", "0,0,0"]),
    (lambda: graspx.simulate("mug", "barrett", "no_such_grasp", (0, 0, 0)),
     ["simulate", "--object", "mug", "--hand", "barrett", "--grasp", "no_such_grasp",
      "--approach", "0,0,0"]),
    (lambda: graspx.object_info("mug", units="inch"),
     ["object-info", "--object", "mug", "--units", "inch"]),
    (lambda: graspx.build("/nonexistent-dir/x.db", "mug", "barrett", "wrap", grid="3x3"),
     ["build", "--db", "/nonexistent-dir/x.db", "--object", "mug", "--hand", "barrett",
      "--grasp", "wrap", "--grid", "3x3"]),
    (lambda: graspx.query("/nonexistent.db", SCENE),
     None),
    (lambda: graspx.robustness("/nonexistent.db", "mug", "barrett", "wrap", threads=5000),
     ["robustness", "--db", "/nonexistent.db", "--object", "mug", "--hand", "barrett",
      "--grasp", "wrap", "--threads", "5000"]),
])
def test_errors_raise_value_error_with_the_cli_message(cli, call, args):
    with pytest.raises(ValueError) as e:
        call()
    if args is not None:
        assert str(e.value) == cli.error(*args)
    else:
        assert "/nonexistent.db" in str(e.value)


def test_argument_errors_name_the_keyword():
    with pytest.raises(ValueError, match="approach"):
        graspx.simulate("mug", "barrett", "wrap", (0, 0))
    with pytest.raises(ValueError, match="pose"):
        graspx.simulate("mug", "barrett", "wrap", (0, 0, 0), pose=(0, 0))
    with pytest.raises(ValueError, match="normals"):
        graspx.quality([[0, 0, 1]], [[0, 0, -1], [0, 0, 1]], 0.5, [0, 0, 0], 1.0)
    with pytest.raises(ValueError, match="mu"):
        graspx.quality([[0, 0, 1]], [[0, 0, -1]], [0.5, 0.5], [0, 0, 0], 1.0)
    with pytest.raises(ValueError, match="scene: objects"):
        graspx.query("/nonexistent.db", {"objects": 3, "target": "x"})


def test_long_calls_release_the_gil(tmp_path):
    """While a build runs in another thread, this thread keeps running: with
    the GIL held it would get no time slice until the build ended."""
    result = {}

    def work():
        result["doc"] = graspx.build(tmp_path / "gil.db", "mug", "barrett", "wrap",
                                     grid="9x17x9", threads=1)

    t = threading.Thread(target=work)
    t0 = time.monotonic()
    t.start()
    ticks = 0
    while t.is_alive():
        time.sleep(0.002)
        ticks += 1
    t.join()
    seconds = time.monotonic() - t0
    assert result["doc"]["evaluated"] == 9 * 17 * 9
    # At least a fifth of the possible 2 ms ticks of the build's duration.
    assert ticks >= max(5, 0.2 * seconds / 0.002), (ticks, seconds)
