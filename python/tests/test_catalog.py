"""graspx.objects, hands, object_info, map: the documents of the commands."""
import graspx
import pytest


def test_objects_is_the_cli_document(cli):
    doc = graspx.objects()
    assert doc == cli.json("objects")
    names = {o["name"] for o in doc["objects"]}
    assert {"bottle", "mug", "rice_box", "zip_disc_box", "orange"} <= names


def test_hands_is_the_cli_document(cli):
    assert graspx.hands() == cli.json("hands")
    barrett = graspx.hands("barrett")
    assert barrett == cli.json("hands", "--hand", "barrett")
    assert [h["name"] for h in barrett["hands"]] == ["barrett"]


@pytest.mark.parametrize("model", ["full", "primitive"])
def test_object_info_is_the_cli_document(cli, model):
    doc = graspx.object_info("mug", model=model)
    assert doc == cli.json("object-info", "--object", "mug", "--model", model)
    assert doc["volume"] > 0 and doc["max_radius"] > 0


def test_map_is_the_cli_document(cli):
    assert graspx.map("Power Sphere", "barrett") == cli.json(
        "map", "--human", "Power Sphere", "--hand", "barrett")
    assert graspx.map() == cli.json("map")


def test_version():
    assert isinstance(graspx.__version__, str) and graspx.__version__.count(".") == 2
