// Build manifests: JSON and CSV forms, defaults, and every error naming the
// manifest and the entry, line or column.
#include "graspx/experience/manifest.h"

#include <gtest/gtest.h>

#include "../test_util.h"

namespace graspx::experience {
namespace {

using test::ScratchDir;
using test::WriteFile;

TEST(Manifest, JsonAndCsvGiveTheSameJobs) {
  ScratchDir dir;
  WriteFile(dir / "m.json", R"({"builds": [
      {"object": "mug", "hand": "barrett"},
      {"object": "cup.stl", "units": "mm", "model": "mesh", "hand": "robonaut", "grasp": "wrap",
       "grid": "3x4x2"}]})");
  WriteFile(dir / "m.csv",
            "# comment\nobject,hand,grasp,units,model,grid\n\nmug,barrett,all,m,full,\n"
            "cup.stl, robonaut ,wrap,mm,mesh,3x4x2\n");
  WriteFile(dir / "list.json", R"([{"object": "mug", "hand": "barrett"}])");
  for (const char* name : {"m.json", "m.csv"}) {
    SCOPED_TRACE(name);
    const std::vector<BuildJob> jobs = ReadManifest(dir / name, "m", "");
    ASSERT_EQ(jobs.size(), 2u);
    EXPECT_EQ(jobs[0].object, "mug");
    EXPECT_EQ(jobs[0].model, "full");
    EXPECT_EQ(jobs[0].grasp, "all");
    EXPECT_EQ(jobs[0].grid, "");
    EXPECT_EQ(jobs[1].object, "cup.stl");
    EXPECT_EQ(jobs[1].hand, "robonaut");
    EXPECT_EQ(jobs[1].units, "mm");
    EXPECT_EQ(jobs[1].model, "mesh");
    EXPECT_EQ(jobs[1].grid, "3x4x2");
  }
  // Defaults for units and grid come from the command line.
  const std::vector<BuildJob> list = ReadManifest(dir / "list.json", "mm", "2x2x2");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].units, "mm");
  EXPECT_EQ(list[0].grid, "2x2x2");
}

TEST(Manifest, ErrorsNameTheManifestAndTheCulprit) {
  ScratchDir dir;
  struct Case {
    const char* text;
    std::vector<std::string> message;
  };
  const std::vector<Case> cases = {
      {"", {"empty file"}},
      {"   \n", {"empty file"}},
      {"{not json", {"malformed JSON"}},
      {R"({"jobs": []})", {"builds: missing"}},
      {R"({"builds": {}})", {"builds: expected an array"}},
      {R"({"builds": [3]})", {"builds[0]: expected an object"}},
      {R"({"builds": [{"hand": "barrett"}]})", {"builds[0].object: missing"}},
      {R"({"builds": [{"object": "mug", "hand": 7}]})", {"builds[0].hand: expected a string"}},
      {R"({"builds": []})", {"lists no builds"}},
      {"object,colour\nmug,red\n", {"unknown CSV column 'colour'"}},
      {"object,model\nmug,full\n", {"CSV header lacks column 'hand'"}},
      {"object,hand\nmug,barrett,extra\n", {"line 2 has 3 cells, header has 2"}},
      {"object,hand\n", {"lists no builds"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    WriteFile(dir / "m.txt", c.text);
    std::vector<std::string> needles = c.message;
    needles.push_back("manifest '" + (dir / "m.txt").string() + "'");
    try {
      ReadManifest(dir / "m.txt", "m", "");
      ADD_FAILURE() << "no error";
    } catch (const core::InputError& e) {
      EXPECT_TRUE(test::MessageContains(e.what(), needles));
    }
  }
  EXPECT_INPUT_ERROR(ReadManifest(dir / "none.csv", "m", ""), "none.csv", "cannot open");
}

}  // namespace
}  // namespace graspx::experience
