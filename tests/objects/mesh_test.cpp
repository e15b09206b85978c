// Mesh loading (YCB data, bad input), saving and watertightness.
#include "graspx/objects/mesh.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "../test_util.h"
#include "graspx/geometry/shape.h"
#include "graspx/objects/mass_properties.h"

namespace graspx::objects {
namespace {

using namespace graspx::geometry;  // NOLINT: shapes and meshes

namespace fs = std::filesystem;
using graspx::test::ScratchDir;
using graspx::test::WriteFile;
using graspx::test::YcbDir;

struct Ycb {
  const char* file;
  double volume_cm3;  // README "Vol cm³" column
};
const Ycb kYcb[] = {
    {"mug/025_mug_google_16k_textured.obj", 138.1},
    {"mustard_bottle/006_mustard_bottle_google_16k_textured.obj", 612.0},
    {"bleach_cleanser/021_bleach_cleanser_google_16k_textured.obj", 972.3},
    {"cracker_box/003_cracker_box_google_16k_textured.obj", 2173.3},
    {"sugar_box/004_sugar_box_google_16k_textured.obj", 637.9},
    {"gelatin_box/009_gelatin_box_google_16k_textured.obj", 173.1},
    {"orange/017_orange_google_16k_textured.obj", 202.7},
    {"tennis_ball/056_tennis_ball_google_16k_textured.obj", 156.0},
};

/// Independent reference: parse the OBJ's `v` and `f` records (double
/// precision) and sum the divergence theorem; also count the faces.
double ObjVolume(const fs::path& path, std::size_t* faces) {
  std::ifstream in(path);
  std::string line;
  std::vector<Eigen::Vector3d> v;
  double v6 = 0;
  *faces = 0;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "v") {
      Eigen::Vector3d p;
      ss >> p.x() >> p.y() >> p.z();
      v.push_back(p);
    } else if (tag == "f") {
      int idx[3];
      for (int& i : idx) {
        std::string tok;
        ss >> tok;
        i = std::stoi(tok.substr(0, tok.find('/'))) - 1;
      }
      v6 += v[idx[0]].dot(v[idx[1]].cross(v[idx[2]]));
      ++*faces;
    }
  }
  return v6 / 6.0;
}

TEST(MeshTest, YcbMeshesLoadWatertightWithReadmeVolumes) {
  for (const Ycb& y : kYcb) {
    SCOPED_TRACE(y.file);
    const fs::path path = YcbDir() / y.file;
    MeshLoadReport report;
    const TriangleMesh mesh = LoadMesh(path, 1.0, &report);
    std::size_t faces = 0;
    const double ref = ObjVolume(path, &faces);
    // Every YCB face has three distinct `v` indices, so none is dropped: the
    // count is exactly the file's. (The mug, mustard bottle and gelatin box
    // have zero-area triangles on coincident `v` records; they are kept, as
    // the file's topology is, which keeps the surfaces closed.)
    EXPECT_EQ(faces, 16384u);
    EXPECT_EQ(report.dropped_degenerate, 0u);
    EXPECT_EQ(mesh.triangles.size(), 16384u);
    EXPECT_TRUE(report.index_preserving);
    EXPECT_TRUE(report.watertight);
    EXPECT_TRUE(IsWatertight(mesh));
    const double vol = SignedVolume(mesh);
    EXPECT_NEAR(vol, ref, 1e-5 * ref);  // assimp reads single precision
    EXPECT_NEAR(std::round(vol * 1e7) / 10.0, y.volume_cm3, 1e-9);
    EXPECT_NEAR(MeshMassProperties(mesh, 1.0).volume, vol, 1e-12);
  }
}

TEST(MeshTest, PositionWeldWouldBreakTheMugButNotTheOrange) {
  // README "Watertightness": welding coincident positions makes 3 meshes
  // non-manifold; LoadMesh keeps the file's indices instead.
  const TriangleMesh mug = LoadMesh(YcbDir() / "mug/025_mug_google_16k_textured.obj");
  TriangleMesh welded = WeldExactDuplicates(mug);
  EXPECT_LT(welded.vertices.size(), mug.vertices.size());
  const TriangleMesh orange = LoadMesh(YcbDir() / "orange/017_orange_google_16k_textured.obj");
  EXPECT_EQ(WeldExactDuplicates(orange).vertices.size(), orange.vertices.size());
}

TEST(MeshTest, ScaleAndBinaryStl) {
  const fs::path stl = YcbDir() / "mug/025_mug_google_16k_textured_vhacd.stl";
  MeshLoadReport report;
  const TriangleMesh m = LoadMesh(stl, 1.0, &report);
  EXPECT_EQ(report.input_triangles, 1436u);
  EXPECT_EQ(m.triangles.size() + report.dropped_degenerate, 1436u);
  EXPECT_FALSE(report.watertight);  // a union of overlapping hulls (README)
  const TriangleMesh mm = LoadMesh(stl, 1000.0);
  Eigen::Vector3d lo, hi, lo2, hi2;
  BoundingBox(m, &lo, &hi);
  BoundingBox(mm, &lo2, &hi2);
  EXPECT_NEAR((hi2 - lo2).x(), 1000 * (hi - lo).x(), 1e-6);
  EXPECT_NEAR((hi - lo).x(), 0.1142, 1e-4);  // README extents 114.2 mm
}

TriangleMesh Cube() { return Triangulate(Box(1, 2, 3)); }

TEST(MeshTest, IsWatertight) {
  TriangleMesh cube = Cube();
  EXPECT_TRUE(IsWatertight(cube));
  EXPECT_FALSE(IsWatertight(TriangleMesh{}));
  TriangleMesh open = cube;
  open.triangles.pop_back();
  EXPECT_FALSE(IsWatertight(open));
  TriangleMesh flipped = cube;
  std::swap(flipped.triangles[3][1], flipped.triangles[3][2]);
  EXPECT_FALSE(IsWatertight(flipped));
  TriangleMesh doubled = cube;
  Append(cube, &doubled);
  doubled.vertices.resize(cube.vertices.size());  // re-use the same vertices
  for (std::size_t i = cube.triangles.size(); i < doubled.triangles.size(); ++i) {
    doubled.triangles[i] = cube.triangles[i - cube.triangles.size()];
  }
  EXPECT_FALSE(IsWatertight(doubled));  // every edge used four times
  // A triangle soup of a closed surface is watertight after welding.
  TriangleMesh soup;
  for (const auto& t : cube.triangles) {
    const int b = static_cast<int>(soup.vertices.size());
    for (int k = 0; k < 3; ++k) soup.vertices.push_back(cube.vertices[t[k]]);
    soup.triangles.emplace_back(b, b + 1, b + 2);
  }
  EXPECT_TRUE(IsWatertight(soup));
  EXPECT_EQ(WeldExactDuplicates(soup).vertices.size(), 8u);
}

TEST(MeshTest, SaveAndReload) {
  ScratchDir dir;
  const TriangleMesh m = Triangulate(Cone(0.03, 0.01, 0.05), 32);
  const double vol = SignedVolume(m);
  for (const char* name : {"c.obj", "c.ply", "c.stl", "c.glb", "c.gltf"}) {
    SCOPED_TRACE(name);
    SaveMesh(m, dir / name);
    MeshLoadReport report;
    const TriangleMesh back = LoadMesh(dir / name, 1.0, &report);
    EXPECT_EQ(back.triangles.size(), m.triangles.size());
    EXPECT_TRUE(report.watertight);
    EXPECT_NEAR(SignedVolume(back), vol, 1e-6 * vol);
  }
  EXPECT_THROW(SaveMesh(m, dir / "c.xyz"), std::invalid_argument);
  TriangleMesh bad = m;
  bad.triangles[0][0] = 1000;
  EXPECT_THROW(SaveMesh(bad, dir / "bad.obj"), std::invalid_argument);
}

/// Expects LoadMesh to throw std::invalid_argument naming the file.
void ExpectBad(const fs::path& path, const std::string& why) {
  SCOPED_TRACE(why);
  try {
    LoadMesh(path);
    ADD_FAILURE() << "no exception for " << path;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path.filename().string()), std::string::npos) << e.what();
  }
}

TEST(MeshTest, BadInputThrowsNamingTheFile) {
  ScratchDir dir;
  ExpectBad(dir / "missing.obj", "missing");
  WriteFile(dir / "empty.obj", "");
  ExpectBad(dir / "empty.obj", "empty");
  std::string garbage;
  for (int i = 0; i < 4000; ++i) garbage.push_back(static_cast<char>((i * 7919 + 13) % 251));
  WriteFile(dir / "garbage.obj", garbage);
  ExpectBad(dir / "garbage.obj", "garbage obj");
  WriteFile(dir / "garbage.stl", garbage);
  ExpectBad(dir / "garbage.stl", "garbage stl");
  WriteFile(dir / "garbage.ply", "ply\n" + garbage);
  ExpectBad(dir / "garbage.ply", "garbage ply");
  // Truncated binary STL: header says 1436 triangles, 3000 bytes present.
  const std::string stl =
      graspx::test::ReadFile(YcbDir() / "mug/025_mug_google_16k_textured_vhacd.stl");
  WriteFile(dir / "truncated.stl", stl.substr(0, 3000));
  ExpectBad(dir / "truncated.stl", "truncated stl");
  WriteFile(dir / "truncated.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2");
  ExpectBad(dir / "truncated.obj", "truncated obj");
  WriteFile(dir / "badindex.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
  ExpectBad(dir / "badindex.obj", "index out of range");
  WriteFile(dir / "nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  ExpectBad(dir / "nan.obj", "NaN vertex");
  WriteFile(dir / "inf.obj", "v 1e400 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  ExpectBad(dir / "inf.obj", "Inf vertex");
  WriteFile(dir / "nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  ExpectBad(dir / "nofaces.obj", "no triangles");
  WriteFile(dir / "lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n");
  ExpectBad(dir / "lines.obj", "lines only");
  WriteFile(dir / "degenerate.obj", "v 0 0 0\nv 1 0 0\nf 1 2 2\n");
  ExpectBad(dir / "degenerate.obj", "only degenerate triangles");
  fs::create_directory(dir / "adir.obj");
  ExpectBad(dir / "adir.obj", "directory");
  WriteFile(dir / "ok.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  EXPECT_THROW(LoadMesh(dir / "ok.obj", 0.0), std::invalid_argument);
  EXPECT_THROW(LoadMesh(dir / "ok.obj", NAN), std::invalid_argument);
  MeshLoadReport report;
  const TriangleMesh tet = LoadMesh(dir / "ok.obj", 2.0, &report);
  EXPECT_TRUE(report.watertight);
  EXPECT_NEAR(SignedVolume(tet), 8.0 / 6.0, 1e-12);
}

TEST(MeshTest, DegenerateTrianglesAreDroppedAndCounted) {
  ScratchDir dir;
  // A tetrahedron plus one triangle with a repeated vertex.
  WriteFile(dir / "t.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nf 1 1 2\n");
  MeshLoadReport report;
  const TriangleMesh m = LoadMesh(dir / "t.obj", 1.0, &report);
  EXPECT_EQ(report.input_triangles, 5u);
  EXPECT_EQ(report.dropped_degenerate, 1u);
  EXPECT_EQ(m.triangles.size(), 4u);
  EXPECT_TRUE(report.watertight);
}

}  // namespace
}  // namespace graspx::objects
