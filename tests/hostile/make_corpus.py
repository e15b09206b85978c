#!/usr/bin/python3
"""Writes the hostile-input corpus of tests/hostile/ and the fuzz seeds of
tests/fuzz/ (deterministic: run it again and git shows no change).

    /usr/bin/python3 tests/hostile/make_corpus.py

Every input it writes is listed, with what graspx must say about it, in
tests/hostile/expected.tsv (hostile_test.cpp fails for an input missing
there). Databases are made by the test itself (they need SQLite).
"""
import base64
import json
import os
import random
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MESH = os.path.join(HERE, "mesh")

# Collinear points (zero area) and a closed but flat square (every edge
# twice, opposite directions: zero volume).
LINE = [(0, 0, 0), (0.1, 0, 0), (0.2, 0, 0), (0.3, 0, 0)]
SQUARE = [(0, 0, 0), (0.1, 0, 0), (0.1, 0.1, 0), (0, 0.1, 0)]
FLAT_CLOSED = [(0, 1, 2), (0, 2, 3), (0, 2, 1), (0, 3, 2)]

# A 0.1 m box, outward-oriented triangles (1-based like OBJ in F1).
V = [(0, 0, 0), (0.1, 0, 0), (0.1, 0.1, 0), (0, 0.1, 0),
     (0, 0, 0.1), (0.1, 0, 0.1), (0.1, 0.1, 0.1), (0, 0.1, 0.1)]
F = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4),
     (1, 2, 6), (1, 6, 5), (2, 3, 7), (2, 7, 6), (3, 0, 4), (3, 4, 7)]


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(path, "wb") as f:
        f.write(data)


def fmt(x):
    return "%.9g" % x


# --- Writers of one mesh (vertices, faces) in each format -------------------
def obj(v, f):
    return "".join("v %s %s %s\n" % tuple(fmt(c) for c in p) for p in v) + "".join(
        "f %d %d %d\n" % (a + 1, b + 1, c + 1) for a, b, c in f)


def stl_ascii(v, f):
    out = "solid box\n"
    for t in f:
        out += " facet normal 0 0 0\n  outer loop\n"
        for i in t:
            out += "   vertex %s %s %s\n" % tuple(fmt(c) for c in v[i])
        out += "  endloop\n endfacet\n"
    return out + "endsolid box\n"


def stl_binary(v, f, count=None):
    out = b"binary box".ljust(80, b" ") + struct.pack("<I", len(f) if count is None else count)
    for t in f:
        out += struct.pack("<3f", 0, 0, 0)
        for i in t:
            out += struct.pack("<3f", *v[i])
        out += struct.pack("<H", 0)
    return out


def ply_ascii(v, f, nv=None):
    head = ("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
            "property float z\nelement face %d\nproperty list uchar int vertex_indices\n"
            "end_header\n") % (len(v) if nv is None else nv, len(f))
    return head + "".join("%s %s %s\n" % tuple(fmt(c) for c in p) for p in v) + "".join(
        "3 %d %d %d\n" % t for t in f)


def ply_binary(v, f, nv=None):
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\n"
            "property float y\nproperty float z\nelement face %d\n"
            "property list uchar int vertex_indices\nend_header\n") % (
                len(v) if nv is None else nv, len(f))
    body = b"".join(struct.pack("<3f", *p) for p in v) + b"".join(
        struct.pack("<B3i", 3, *t) for t in f)
    return head.encode() + body


def off(v, f, nv=None):
    return "OFF\n%d %d 0\n" % (len(v) if nv is None else nv, len(f)) + "".join(
        "%s %s %s\n" % tuple(fmt(c) for c in p) for p in v) + "".join(
            "3 %d %d %d\n" % t for t in f)


def dae(v, f, count=None):
    pos = " ".join(fmt(c) for p in v for c in p)
    idx = " ".join("%d" % i for t in f for i in t)
    n = 3 * len(v) if count is None else count
    return """<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="1" name="meter"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="box" name="box"><mesh>
      <source id="box-pos">
        <float_array id="box-pos-array" count="%d">%s</float_array>
        <technique_common><accessor source="#box-pos-array" count="%d" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common>
      </source>
      <vertices id="box-vtx"><input semantic="POSITION" source="#box-pos"/></vertices>
      <triangles count="%d"><input semantic="VERTEX" source="#box-vtx" offset="0"/><p>%s</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="scene">
    <node id="node"><instance_geometry url="#box"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
""" % (n, pos, n // 3, len(f), idx)


def gltf_parts(v, f, count=None):
    """(json document, binary buffer) of a glTF 2.0 mesh."""
    pos = b"".join(struct.pack("<3f", *p) for p in v)
    ind = b"".join(struct.pack("<3I", *t) for t in f)
    buf = pos + ind
    finite = [p for p in v if all(c == c and abs(c) != float("inf") for c in p)] or [(0, 0, 0)]
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 4}]}],
        "buffers": [{"byteLength": len(buf)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos), "target": 34962},
                        {"buffer": 0, "byteOffset": len(pos), "byteLength": len(ind),
                         "target": 34963}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "type": "VEC3",
             "count": len(v) if count is None else count,
             "min": [min(p[i] for p in finite) for i in range(3)],
             "max": [max(p[i] for p in finite) for i in range(3)]},
            {"bufferView": 1, "componentType": 5125, "type": "SCALAR", "count": 3 * len(f)}],
    }
    return doc, buf


def gltf(v, f, count=None):
    doc, buf = gltf_parts(v, f, count)
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(
        buf).decode()
    return json.dumps(doc, indent=1)


def glb(v, f, count=None, json_length=None):
    doc, buf = gltf_parts(v, f, count)
    j = json.dumps(doc).encode()
    j += b" " * (-len(j) % 4)
    buf += b"\0" * (-len(buf) % 4)
    chunks = struct.pack("<I4s", len(j) if json_length is None else json_length, b"JSON") + j
    chunks += struct.pack("<I4s", len(buf), b"BIN\0") + buf
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


WRITERS = {
    "obj": obj, "stl": stl_ascii, "binary.stl": stl_binary, "ply": ply_ascii,
    "binary.ply": ply_binary, "off": off, "dae": dae, "gltf": gltf, "glb": glb,
}
MAGIC = {"obj": b"v ", "stl": b"solid ", "binary.stl": b"", "ply": b"ply\nformat ascii 1.0\n",
         "binary.ply": b"ply\nformat binary_little_endian 1.0\n", "off": b"OFF\n",
         "dae": b"<?xml version=\"1.0\"?><COLLADA ", "gltf": b"{\"asset\": ",
         "glb": struct.pack("<4sII", b"glTF", 2, 600)}


def changed(base, changes):
    """A deep copy of the document `base` with `changes` (None removes a key)."""
    doc = json.loads(json.dumps(base))
    for k, v in changes.items():
        if v is None:
            doc.pop(k, None)
        else:
            doc[k] = v
    return doc


def ext_of(kind):
    return kind.split(".")[-1]


def name(stem, kind):
    """File name: binary variants keep the real extension (box.binary.stl)."""
    return "%s.%s" % (stem, kind)


def main():
    rng = random.Random(13)
    # Fuzz seeds: the valid box in every format (tests/fuzz/mesh_<ext>/).
    for kind, w in WRITERS.items():
        write(os.path.join(ROOT, "tests", "fuzz", "mesh_" + ext_of(kind), name("seed_box", kind)),
              w(V, F))
    nan, inf = float("nan"), float("inf")
    for kind, w in WRITERS.items():
        good = w(V, F)
        good = good.encode() if isinstance(good, str) else good
        write(os.path.join(MESH, name("truncated", kind)), good[:len(good) * 6 // 10])
        write(os.path.join(MESH, name("garbage", kind)),
              MAGIC[kind] + bytes(rng.randrange(256) for _ in range(700)))
        write(os.path.join(MESH, name("nan", kind)), w([(nan, 0, 0)] + V[1:], F))
        write(os.path.join(MESH, name("inf", kind)), w(V[:6] + [(0.1, inf, 0.1)] + V[7:], F))
        write(os.path.join(MESH, name("empty_after_header", kind)), w([], []))
        # Geometry that parses, in every format (some overridden below).
        write(os.path.join(MESH, name("enormous", kind)),
              w([tuple(1e30 * c for c in p) for p in V], F))
        write(os.path.join(MESH, name("zero_area", kind)), w(LINE, [(0, 1, 2), (1, 2, 3)]))
        write(os.path.join(MESH, name("zero_volume", kind)), w(SQUARE, FLAT_CLOSED))
        write(os.path.join(MESH, name("open_box", kind)), w(V, F[:2] + F[4:]))
        write(os.path.join(MESH, name("non_manifold", kind)),
              w(V + [(0.05, -0.1, 0.05)], F + [(0, 1, 8)]))
    # Lying counts: headers that promise more than the file holds.
    write(os.path.join(MESH, "lying_count.binary.stl"), stl_binary(V, F, count=50000000))
    write(os.path.join(MESH, "lying_count.ply"), ply_ascii(V, F, nv=100000000))
    write(os.path.join(MESH, "lying_count.binary.ply"), ply_binary(V, F, nv=400000000))
    write(os.path.join(MESH, "lying_count.off"), off(V, F, nv=100000000))
    write(os.path.join(MESH, "lying_count.dae"), dae(V, F, count=300000000))
    write(os.path.join(MESH, "lying_count.gltf"), gltf(V, F, count=100000000))
    write(os.path.join(MESH, "lying_count.glb"), glb(V, F, json_length=1 << 30))
    write(os.path.join(MESH, "index_out_of_range.obj"), obj(V, F) + "f 1 2 99\n")
    write(os.path.join(MESH, "index_out_of_range.off"), off(V, F[:-1] + [(0, 1, 80)]))
    write(os.path.join(MESH, "index_out_of_range.ply"), ply_ascii(V, F[:-1] + [(0, 1, 80)]))
    write(os.path.join(MESH, "index_out_of_range.gltf"), gltf(V, F[:-1] + [(0, 1, 80)]))
    # Geometry that parses but cannot be an object.
    big = [tuple(1e30 * c for c in p) for p in V]
    write(os.path.join(MESH, "enormous.obj"), obj(big, F))
    write(os.path.join(MESH, "enormous.binary.stl"),
          stl_binary([tuple(3e39 * c for c in p) for p in V], F))
    write(os.path.join(MESH, "overflow.stl"), stl_ascii([tuple(1e300 * c for c in p) for p in V], F))
    write(os.path.join(MESH, "tiny.obj"), obj([tuple(1e-30 * c for c in p) for p in V], F))
    line = [(0, 0, 0), (0.1, 0, 0), (0.2, 0, 0), (0.3, 0, 0)]
    write(os.path.join(MESH, "zero_area.obj"), obj(line, [(0, 1, 2), (1, 2, 3), (0, 2, 3)]))
    write(os.path.join(MESH, "zero_area.binary.stl"), stl_binary(line, [(0, 1, 2), (1, 2, 3)]))
    # Closed (every edge twice, opposite directions) but flat: zero volume.
    sq = [(0, 0, 0), (0.1, 0, 0), (0.1, 0.1, 0), (0, 0.1, 0)]
    write(os.path.join(MESH, "zero_volume.obj"),
          obj(sq, [(0, 1, 2), (0, 2, 3), (0, 2, 1), (0, 3, 2)]))
    write(os.path.join(MESH, "zero_volume.ply"),
          ply_ascii(sq, [(0, 1, 2), (0, 2, 3), (0, 2, 1), (0, 3, 2)]))
    write(os.path.join(MESH, "flat_open.stl"), stl_ascii(sq, [(0, 1, 2), (0, 2, 3)]))
    write(os.path.join(MESH, "single_point.off"), off([(0, 0, 0)] * 3, [(0, 1, 2)]))
    write(os.path.join(MESH, "degenerate_only.obj"), obj(V, [(0, 0, 1), (2, 2, 2)]))
    # Usable with a warning: open (a box without its lid) and non-manifold
    # (a fin glued to an edge of the box: three triangles on one edge).
    write(os.path.join(MESH, "open_box.obj"), obj(V, F[:2] + F[4:]))
    write(os.path.join(MESH, "non_manifold.obj"),
          obj(V + [(0.05, -0.1, 0.05)], F + [(0, 1, 8)]))
    write(os.path.join(MESH, "inside_out.obj"), obj(V, [(a, c, b) for a, b, c in F]))
    # Two disjoint boxes, one far away: valid, but a 1 km object.
    far = [(x + 1000.0, y, z) for x, y, z in V]
    write(os.path.join(MESH, "far_apart.obj"),
          obj(V + far, F + [(a + 8, b + 8, c + 8) for a, b, c in F]))
    write(os.path.join(MESH, "empty.obj"), b"")
    write(os.path.join(MESH, "comments_only.obj"), "# nothing but a comment\n")
    write(os.path.join(MESH, "unknown_format.xyz"), "0 0 0\n1 0 0\n0 1 0\n")
    seeds()
    descriptions()
    hands()
    scenes()
    manifests()
    quality()


def seeds():
    """Valid inputs to start the fuzzers from (tests/fuzz/<target>/seed_*)."""
    fuzz = os.path.join(ROOT, "tests", "fuzz")
    for name in sorted(os.listdir(os.path.join(ROOT, "objects", "models"))):
        with open(os.path.join(ROOT, "objects", "models", name)) as f:
            write(os.path.join(fuzz, "object", "seed_" + name), f.read())
    write(os.path.join(fuzz, "object", "seed_mesh.json"),
          json.dumps({"name": "box", "mesh": "box.obj", "density": 500, "material": "wood"}))
    for hand in ("barrett", "robonaut"):
        src = os.path.join(ROOT, "hands", "models", hand)
        with open(os.path.join(src, hand + ".hand.json")) as f:
            write(os.path.join(fuzz, "hand_json", "seed_%s.hand.json" % hand), f.read())
        with open(os.path.join(src, hand + ".urdf")) as f:
            write(os.path.join(fuzz, "urdf", "seed_%s.urdf" % hand), f.read())
    with open(os.path.join(ROOT, "docs", "examples", "scene.json")) as f:
        write(os.path.join(fuzz, "scene", "seed_example.scene.json"), f.read())
    write(os.path.join(fuzz, "scene", "seed_mesh.scene.json"), json.dumps(
        {"objects": [{"name": "orange", "pose": [0.6, 0, 0]},
                     {"name": "box", "file": "box.obj", "pose": [0.5, 0.2, 0.3]}],
         "target": "orange", "hand": "barrett", "grasp": "wrap",
         "obstacles": [{"box": [0.05, 0.6, 0.4], "position": [0.8, 0, 0.2], "yaw": 0.1}],
         "robot": {"base": [0, 0, 0], "reach": 0.9}}))
    write(os.path.join(fuzz, "manifest", "seed_builds.manifest.csv"),
          "# object x hand x grasp sweeps\nobject,model,units,hand,grasp,grid\n"
          "orange,full,m,barrett,wrap,9x17x9\nmug,primitive,mm,robonaut,all,\n"
          "box.obj,full,m,barrett,two_finger_thumb,9x17x9x6\n")
    write(os.path.join(fuzz, "manifest", "seed_builds.manifest.json"), json.dumps(
        {"builds": [{"object": "orange", "hand": "barrett", "grasp": "wrap", "grid": "5x5x5"},
                    {"object": "box.obj", "model": "full", "units": "mm", "hand": "robonaut",
                     "grasp": "all", "grid": "3x3x3x3"}]}))
    write(os.path.join(fuzz, "manifest", "seed_list.manifest.json"), json.dumps(
        [{"object": "rice_box", "hand": "barrett"}]))
    c = [{"position": [0.03, 0, 0], "normal": [-1, 0, 0], "mu": 0.5, "link": "f1"},
         {"position": [-0.03, 0, 0], "normal": [1, 0, 0]},
         {"position": [0, 0.03, 0], "normal": [0, -1, 0]},
         {"position": [0, -0.03, 0.01], "normal": [0, 1, 0]}]
    write(os.path.join(fuzz, "quality", "seed_contacts.quality.json"), json.dumps(
        {"mu": 0.5, "center": [0, 0, 0], "torque_scale": 0.03, "cone_edges": 6, "contacts": c}))
    write(os.path.join(fuzz, "quality", "seed_sets.quality.json"), json.dumps(
        {"sets": [{"mu": 0.3, "contacts": c},
                  {"wrenches": [[1, 0, 0, 0, 0, 0], [-1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 1],
                                [0, -1, 0, 0, 0, -1], [0, 0, 1, 1, 0, 0], [0, 0, -1, 0, 1, 0]]}]}))


def dump(path, doc):
    write(path, json.dumps(doc, indent=1, allow_nan=True) if not isinstance(doc, str) else doc)


def descriptions():
    d = os.path.join(HERE, "object")
    sphere = {"type": "sphere", "radius": 0.03, "position": [0, 0, 0.03]}
    base = {"name": "ball", "primitives": [sphere]}
    cases = {
        "not_json": "{\"name\": \"ball\", \"primitives\": [",
        "top_level_array": [base],
        "name_not_string": dict(base, name=7),
        "density_string": dict(base, density="heavy"),
        "density_negative": dict(base, density=-1000),
        "density_zero": dict(base, density=0),
        "density_overflow": '{"name": "ball", "density": 1e400, "primitives": [%s]}' % json.dumps(sphere),
        "mass_negative": dict(base, mass=-0.1),
        "radius_zero": dict(base, primitives=[dict(sphere, radius=0)]),
        "radius_negative": dict(base, primitives=[dict(sphere, radius=-0.03)]),
        "radius_enormous": dict(base, primitives=[dict(sphere, radius=1e200)]),
        "radius_null": dict(base, primitives=[dict(sphere, radius=None)]),
        "position_short": dict(base, primitives=[dict(sphere, position=[0, 0])]),
        "position_strings": dict(base, primitives=[dict(sphere, position=["0", "0", "0"])]),
        "unknown_primitive": dict(base, primitives=[{"type": "torus", "radius": 0.1}]),
        "type_missing": dict(base, primitives=[{"radius": 0.1}]),
        "primitives_empty": dict(base, primitives=[]),
        "primitives_object": dict(base, primitives={"a": sphere}),
        "box_size_negative": dict(base, primitives=[{"type": "box", "size": [0.1, -0.1, 0.1]}]),
        "box_size_two": dict(base, primitives=[{"type": "box", "size": [0.1, 0.1]}]),
        "units_furlong": dict(base, units="furlong"),
        "both_mesh_and_primitives": dict(base, mesh="../mesh/open_box.obj"),
        "neither_mesh_nor_primitives": {"name": "ball"},
        "mesh_missing_file": {"name": "m", "mesh": "no_such_mesh.obj"},
        "mesh_is_directory": {"name": "m", "mesh": "."},
        "mesh_nan": {"name": "m", "mesh": "../mesh/nan.obj"},
        "mesh_zero_volume": {"name": "m", "mesh": "../mesh/zero_volume.obj"},
        "models_not_object": dict(base, models=[1, 2]),
        "model_not_object": {"name": "ball", "models": {"full": 3}},
        "recentre_string": dict(base, recentre="yes"),
        "rpy_nan_string": dict(base, primitives=[dict(sphere, rpy=["nan", 0, 0])]),
    }
    for stem, doc in cases.items():
        dump(os.path.join(d, stem + ".object.json"), doc)


def barrett():
    with open(os.path.join(ROOT, "hands", "models", "barrett", "barrett.hand.json")) as f:
        return json.load(f)


def barrett_urdf():
    with open(os.path.join(ROOT, "hands", "models", "barrett", "barrett.urdf")) as f:
        return f.read()


def hands():
    d = os.path.join(HERE, "hand")
    urdf = "../../../hands/models/barrett/barrett.urdf"

    def hand(**changes):
        doc = barrett()
        doc["urdf"] = urdf
        return changed(doc, changes)

    def dof(i, **changes):
        doc = hand()
        doc["dofs"][i].update(changes)
        return doc

    def grasp(i, **changes):
        doc = hand()
        doc["grasp_types"][i].update(changes)
        return doc

    cases = {
        "not_json": "{\"name\": ",
        "top_level_string": "\"barrett\"",
        "name_missing": hand(name=None),
        "name_number": hand(name=3),
        "urdf_missing_file": hand(urdf="no_such.urdf"),
        "urdf_is_directory": hand(urdf="."),
        "urdf_number": hand(urdf=1),
        "dofs_not_array": hand(dofs={"spread": 1}),
        "dof_unknown_joint": dof(0, joints=[{"joint": "no_such_joint"}]),
        "dof_ratio_zero": dof(1, joints=[{"joint": "f1_prox", "ratio": 0},
                                         {"joint": "f1_dist", "ratio": 0.3}]),
        "dof_ratio_string": dof(1, joints=[{"joint": "f1_prox", "ratio": "1"},
                                           {"joint": "f1_dist", "ratio": 0.3}]),
        "dof_limits_inverted": dof(1, lower=2.0, upper=1.0),
        "dof_limit_overflow": json.dumps(dof(1, lower=0.0)).replace('"lower": 0.0', '"lower": -1e999'),
        "joint_driven_twice": dof(0, joints=[{"joint": "f1_spread"}, {"joint": "f1_prox"}]),
        "joint_driven_by_none": dof(3, joints=[{"joint": "f3_prox"}], breakaway=False),
        "breakaway_torque_negative": dof(1, breakaway_torque=-1.0),
        "preshape_short": grasp(0, preshape=[0.0, 0.0]),
        "preshape_unknown_dof": grasp(0, preshape={"spread": 0, "f1": 0, "f2": 0, "f3": 0,
                                                   "f4": 0}),
        "preshape_out_of_range": grasp(0, preshape={"spread": 0, "f1": 99.0, "f2": 0, "f3": 0}),
        "grasp_kind_unknown": grasp(0, kind="gentle"),
        "grasp_types_empty": hand(grasp_types=[]),
        "capsule_radius_negative": json.loads(json.dumps(hand())),
        "capsule_unknown_link": json.loads(json.dumps(hand())),
        "palm_frame_missing": hand(palm_frame=None),
        "palm_frame_xyz_short": hand(palm_frame={"xyz": [0, 0]}),
        "human_grasp_unknown_type": hand(human_grasps={"Large Diameter": "no_such_grasp"}),
    }
    cases["capsule_radius_negative"]["collision_capsules"][0]["radius"] = -0.01
    cases["capsule_unknown_link"]["collision_capsules"][0]["link"] = "no_such_link"
    for stem, doc in cases.items():
        dump(os.path.join(d, stem + ".hand.json"), doc)

    # URDFs: each with a description that points at it.
    u = barrett_urdf()
    f3_dist_joint = u[u.index('<joint name="f3_dist"'):]
    f3_dist_joint = f3_dist_joint[:f3_dist_joint.index("</joint>") + len("</joint>")]
    urdfs = {
        "urdf_not_xml": "<robot name=\"barrett\"><link name=\"palm\">",
        "urdf_empty_robot": "<robot name=\"barrett\"/>",
        "urdf_missing_link": u.replace('<child link="f1_knuckle"/>', '<child link="no_such_link"/>'),
        "urdf_missing_parent": u.replace('<parent link="f1_knuckle"/>', '<parent link="nowhere"/>'),
        "urdf_cycle": u.replace("</robot>", """  <joint name="loop" type="revolute">
    <parent link="f1_distal"/>
    <child link="palm"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>"""),
        "urdf_two_roots": u.replace("</robot>", '  <link name="floating"/>\n</robot>'),
        "urdf_duplicate_link": u.replace("</robot>", '  <link name="palm"/>\n</robot>'),
        "urdf_limits_inverted": u.replace('<limit lower="0" upper="2.4435"', '<limit lower="3" upper="1"', 1),
        "urdf_limit_nan": u.replace('<limit lower="0" upper="2.4435"', '<limit lower="nan" upper="2.4435"', 1),
        "urdf_zero_axis": u.replace('<axis xyz="1 0 0"/>', '<axis xyz="0 0 0"/>', 1),
        "urdf_axis_garbage": u.replace('<axis xyz="1 0 0"/>', '<axis xyz="one 0 0"/>', 1),
        "urdf_negative_mass": u.replace('<mass value="0.50573"/>', '<mass value="-1"/>'),
        "urdf_negative_box": u.replace('<box size="0.025 0.03 0.025"/>', '<box size="0.025 -0.03 0.025"/>', 1),
        "urdf_prismatic": u.replace('name="f1_spread" type="revolute"', 'name="f1_spread" type="prismatic"'),
        "urdf_mimic_unknown": u.replace(f3_dist_joint, f3_dist_joint.replace(
            "</joint>", '  <mimic joint="no_such_joint" multiplier="0.33"/>\n  </joint>')),
        "urdf_mimic_self": u.replace(f3_dist_joint, f3_dist_joint.replace(
            "</joint>", '  <mimic joint="f3_dist" multiplier="1"/>\n  </joint>')),
        "urdf_mimic_cycle": u.replace(f3_dist_joint, f3_dist_joint.replace(
            "</joint>", '  <mimic joint="f3_prox" multiplier="0.33"/>\n  </joint>')).replace(
            '<joint name="f3_prox" type="revolute">',
            '<joint name="f3_prox" type="revolute">\n    <mimic joint="f3_dist" multiplier="3"/>'),
        "urdf_mimic_zero_multiplier": u.replace(f3_dist_joint, f3_dist_joint.replace(
            "</joint>", '  <mimic joint="f3_prox" multiplier="0"/>\n  </joint>')),
    }
    for stem, text in urdfs.items():
        write(os.path.join(d, stem + ".urdf"), text)
        doc = barrett()
        doc["urdf"] = stem + ".urdf"
        if stem.startswith("urdf_mimic"):  # f3_dist left to its <mimic>
            doc["dofs"][3]["joints"] = [{"joint": "f3_prox"}] if stem != "urdf_mimic_cycle" else []
            doc["dofs"][3]["breakaway"] = False
            if stem == "urdf_mimic_cycle":
                del doc["dofs"][3]
                for g in doc["grasp_types"]:
                    for k in ("preshape", "closing_speed"):
                        g[k].pop("f3")
        dump(os.path.join(d, stem + ".hand.json"), doc)


def scenes():
    d = os.path.join(HERE, "scene")
    base = {"table": {"height": 0.0},
            "objects": [{"name": "orange", "pose": [0.6, 0.0, 0.0]}],
            "target": "orange", "hand": "barrett", "grasp": "wrap"}

    def scene(**changes):
        return changed(base, changes)

    def obj(**changes):
        o = {"name": "orange", "pose": [0.6, 0.0, 0.0]}
        o.update(changes)
        return scene(objects=[{k: v for k, v in o.items() if v is not None}])

    cases = {
        "not_json": "{\"objects\": [",
        "empty": "",
        "top_level_array": [base],
        "objects_missing": scene(objects=None),
        "objects_empty": scene(objects=[]),
        "objects_not_list": scene(objects={"orange": [0, 0, 0]}),
        "unknown_object": obj(name="teapot"),
        "unknown_model": obj(model="wireframe"),
        "object_file_missing": obj(name="cup", file="no_such_cup.stl"),
        "object_file_nan": obj(name="cup", file="../mesh/nan.stl"),
        "object_file_truncated": obj(name="cup", file="../mesh/truncated.binary.stl"),
        "object_file_garbage_glb": obj(name="cup", file="../mesh/garbage.glb"),
        "duplicate_names": scene(objects=[{"name": "orange", "pose": [0.6, 0, 0]},
                                          {"name": "orange", "pose": [0.5, 0, 0]}]),
        "pose_missing": obj(pose=None),
        "pose_two_numbers": obj(pose=[0.6, 0.0]),
        "pose_strings": obj(pose=["0.6", "0", "0"]),
        "pose_null": obj(pose=[None, 0, 0]),
        "pose_overflow": json.dumps(obj(pose=[0.6, 0.0, 0.0])).replace("[0.6, 0.0, 0.0]", "[1e999, 0, 0]"),
        "pose_object": obj(pose={"x": 0.6, "y": 0, "yaw": 0}),
        "units_inches": obj(units="in"),
        "target_missing": scene(target=None),
        "target_unknown": scene(target="mug"),
        "target_number": scene(target=1),
        "hand_unknown": scene(hand="shadow"),
        "grasp_unknown": scene(grasp="pinch"),
        "table_height_string": scene(table={"height": "low"}),
        "table_not_object": scene(table=0.0),
        "obstacle_negative_box": scene(obstacles=[{"box": [0.1, -0.1, 0.1], "position": [1, 0, 0]}]),
        "obstacle_no_position": scene(obstacles=[{"box": [0.1, 0.1, 0.1]}]),
        "obstacles_not_list": scene(obstacles={"box": [0.1, 0.1, 0.1]}),
        "robot_reach_negative": scene(robot={"base": [0, 0, 0], "reach": -1}),
        "robot_reach_missing": scene(robot={"base": [0, 0, 0]}),
        "robot_base_short": scene(robot={"base": [0, 0], "reach": 0.9}),
    }
    for stem, doc in cases.items():
        dump(os.path.join(d, stem + ".scene.json"), doc)


def manifests():
    d = os.path.join(HERE, "manifest")
    csv = {
        "cells_missing": "object,hand,grasp,grid\norange,barrett,wrap\n",
        "cells_extra": "object,hand,grasp,grid\norange,barrett,wrap,1x1x1,extra\n",
        "header_no_hand": "object,grasp\norange,wrap\n",
        "unknown_column": "object,hand,colour\norange,barrett,red\n",
        "header_only": "object,hand,grasp\n",
        "unknown_object": "object,hand,grasp,grid\nteapot,barrett,wrap,1x1x1\n",
        "unknown_hand": "object,hand,grasp,grid\norange,shadow,wrap,1x1x1\n",
        "unknown_grasp": "object,hand,grasp,grid\norange,barrett,pinch,1x1x1\n",
        "bad_grid": "object,hand,grasp,grid\norange,barrett,wrap,0x1x1\n",
        "grid_not_numbers": "object,hand,grasp,grid\norange,barrett,wrap,axbxc\n",
        "grid_overflow": "object,hand,grasp,grid\norange,barrett,wrap,99999999999x1x1\n",
        "grid_millions": "object,hand,grasp,grid\norange,barrett,wrap,100000x100000x100000\n",
        "grid_billion": "object,hand,grasp,grid\norange,barrett,wrap,1000x1000x1000\n",
        "grid_int_overflow": ("object,hand,grasp,grid\n"
                              "orange,barrett,two_finger_thumb,1000x1000x1000x1000\n"),
        "units_inches": "object,hand,grasp,grid,units\norange,barrett,wrap,1x1x1,in\n",
        "bad_second_row": ("object,hand,grasp,grid\norange,barrett,wrap,1x1x1\n"
                           "mug,barrett,wrap,1x1x1,9\n"),
        "binary_garbage": bytes(random.Random(7).randrange(256) for _ in range(300)),
    }
    for stem, text in csv.items():
        write(os.path.join(d, stem + ".manifest.csv"), text)
    js = {
        "not_json": "{\"builds\": [",
        "builds_missing": {"jobs": []},
        "builds_not_list": {"builds": {"object": "orange"}},
        "builds_empty": {"builds": []},
        "row_not_object": {"builds": ["orange"]},
        "object_missing": {"builds": [{"hand": "barrett"}]},
        "object_number": {"builds": [{"object": 3, "hand": "barrett"}]},
        "grid_number": {"builds": [{"object": "orange", "hand": "barrett", "grasp": "wrap",
                                    "grid": 111}]},
        "unknown_hand": {"builds": [{"object": "orange", "hand": "shadow"}]},
        "mesh_nan": {"builds": [{"object": "../mesh/nan.obj", "hand": "barrett",
                                 "grasp": "wrap", "grid": "1x1x1"}]},
    }
    for stem, doc in js.items():
        dump(os.path.join(d, stem + ".manifest.json"), doc)


def quality():
    d = os.path.join(HERE, "quality")
    c = [{"position": [0.03, 0, 0], "normal": [-1, 0, 0]},
         {"position": [-0.03, 0, 0], "normal": [1, 0, 0]},
         {"position": [0, 0.03, 0], "normal": [0, -1, 0]}]
    base = {"mu": 0.5, "center": [0, 0, 0], "torque_scale": 0.03, "contacts": c}

    def q(**changes):
        return changed(base, changes)

    cases = {
        "not_json": "{\"contacts\": [",
        "empty": "",
        "top_level_number": "3",
        "neither_contacts_nor_wrenches": q(contacts=None),
        "contacts_not_list": q(contacts={"a": 1}),
        "contact_position_short": q(contacts=[{"position": [0, 0], "normal": [1, 0, 0]}] + c),
        "contact_normal_zero": q(contacts=[{"position": [0, 0, 0], "normal": [0, 0, 0]}] + c),
        "contact_normal_missing": q(contacts=[{"position": [0, 0, 0]}] + c),
        "contact_strings": q(contacts=[{"position": ["0", 0, 0], "normal": [1, 0, 0]}] + c),
        "mu_missing": q(mu=None),
        "mu_negative": q(mu=-0.5),
        "mu_string": q(mu="high"),
        "mu_overflow": json.dumps(base).replace('"mu": 0.5', '"mu": 1e999'),
        "cone_edges_two": q(cone_edges=2),
        "cone_edges_fraction": q(cone_edges=7.5),
        "cone_edges_huge": q(cone_edges=10 ** 9),
        "torque_scale_zero": q(torque_scale=0),
        "center_short": q(center=[0, 0]),
        "position_enormous": q(contacts=[{"position": [1e300, 0, 0], "normal": [1, 0, 0]}] + c),
        "wrenches_short": {"wrenches": [[1, 0, 0, 0, 0]]},
        "wrenches_not_list": {"wrenches": 6},
        "wrench_null": {"wrenches": [[1, 0, 0, 0, 0, None]]},
        "sets_not_list": {"sets": {"a": base}},
        "set_bad": {"sets": [base, q(mu=-1)]},
    }
    for stem, doc in cases.items():
        dump(os.path.join(d, stem + ".quality.json"), doc)


if __name__ == "__main__":
    main()
