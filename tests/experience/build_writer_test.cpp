// The pieces of the build driver: chunking, the work queue, and the ordered
// writer that writes chunks arriving in any order in grid order.
#include "../../experience/src/build_writer.h"

#include <gtest/gtest.h>

#include "../../experience/src/build_metadata.h"
#include "../../experience/src/work_queue.h"
#include "../test_util.h"
#include "graspx/database/experience_db.h"

namespace graspx::experience::internal {
namespace {

TEST(WorkQueue, ChunksCoverEverySweepInOrder) {
  const std::vector<std::vector<int>> todo = {{0, 1, 2, 3, 4}, {}, {7, 9}};
  const std::vector<Chunk> chunks = MakeChunks(todo, 2);
  ASSERT_EQ(chunks.size(), 4u);
  const std::vector<std::pair<int, std::vector<int>>> expect = {
      {0, {0, 1}}, {0, {2, 3}}, {0, {4}}, {2, {7, 9}}};
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    EXPECT_EQ(chunks[i].id, static_cast<int>(i));
    EXPECT_EQ(chunks[i].sweep, expect[i].first);
    EXPECT_EQ(chunks[i].indices, expect[i].second);
  }
  EXPECT_EQ(MakeChunks(todo, 0).size(), 7u);  // at least one point per chunk
  WorkQueue q(chunks);
  EXPECT_EQ(q.Next()->id, 0);
  EXPECT_EQ(q.Next()->id, 1);
  q.Stop();
  EXPECT_FALSE(q.Next().has_value());
  EXPECT_EQ(q.handed_out(), 2);
}

TEST(WorkQueue, ChunkSizeKeepsEveryWorkerBusy) {
  // Table: grid points, workers -> chunk size (points / (8 workers), 1..64).
  const std::vector<std::tuple<long long, int, int>> cases = {
      {0, 1, 1}, {10, 4, 1}, {1377, 2, 64}, {1377, 16, 10}, {8262, 1, 64}, {100, 0, 12}};
  for (const auto& [points, workers, size] : cases) {
    EXPECT_EQ(ChooseChunkSize(points, workers), size) << points << " " << workers;
  }
}

TEST(OrderedWriter, WritesChunksInIdOrderWhateverTheArrivalOrder) {
  test::ScratchDir dir;
  BuildRequest request;
  request.jobs = {{"orange", "primitive", "m", "barrett", "wrap", "2x3x2"}};
  const BuildPlan plan = ResolvePlan(request, {});
  std::vector<int> all(12);
  for (int i = 0; i < 12; ++i) all[i] = i;
  const std::vector<std::vector<int>> todo = {all};
  const std::vector<Chunk> chunks = MakeChunks(todo, 3);  // 4 chunks
  database::ExperienceDb db =
      database::ExperienceDb::Open(dir / "w.db", database::OpenMode::kReadWrite);
  RecordSweep(db, plan, plan.sweeps[0]);
  OrderedWriter writer(db, plan, chunks, todo, 1, {});
  auto result = [&](int id) {
    ChunkResult r{id, {}};
    for (int i : chunks[id].indices)
      r.records.push_back(EvaluateGridPoint(plan, plan.sweeps[0], i));
    return r;
  };
  // Arrival 2, 1, 0, 3: nothing is written before chunk 0, then 0-2 at once.
  const std::vector<std::pair<int, long long>> steps = {{2, 0}, {1, 0}, {0, 9}, {3, 12}};
  for (const auto& [id, rows] : steps) {
    writer.Add(result(id));
    EXPECT_EQ(db.CountGrasps(), rows) << "after chunk " << id;
  }
  EXPECT_TRUE(writer.done());
  EXPECT_EQ(writer.evaluated(), 12);
  EXPECT_EQ(writer.added(), 12);
  EXPECT_EQ(db.FindBuild("orange", "primitive", "barrett", "wrap", "kinematic")->state, "complete");
}

}  // namespace
}  // namespace graspx::experience::internal
