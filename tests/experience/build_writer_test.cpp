// The pieces of the build driver: chunking, the work queue, and the ordered
// writer that writes chunks arriving in any order in grid order.
#include "../../experience/src/build_writer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "../../experience/src/build_metadata.h"
#include "../../experience/src/chunk_worker.h"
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

TEST(WorkQueue, GuidedChunksShrinkTowardsTheEndAndCoverTheGridInOrder) {
  std::vector<int> big(1000), small(30);
  for (int i = 0; i < 1000; ++i) big[i] = i;
  for (int i = 0; i < 30; ++i) small[i] = 2 * i;
  const std::vector<std::vector<int>> todo = {big, small};
  const std::vector<Chunk> chunks = MakeChunks(todo, 64, 2);
  std::size_t left = 1030;
  std::vector<std::size_t> sweep_left = {1000, 30};
  std::vector<std::vector<int>> covered(2);
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    const Chunk& c = chunks[i];
    EXPECT_EQ(c.id, static_cast<int>(i));
    // An eighth of what is left (2 workers), 1..64, cut at the sweep's end.
    EXPECT_EQ(c.indices.size(),
              std::min(std::clamp<std::size_t>(left / 8, 1, 64), sweep_left[c.sweep]))
        << "chunk " << i << ", " << left << " left";
    left -= c.indices.size();
    sweep_left[c.sweep] -= c.indices.size();
    covered[c.sweep].insert(covered[c.sweep].end(), c.indices.begin(), c.indices.end());
  }
  EXPECT_EQ(left, 0u);
  EXPECT_EQ(covered, todo);
  EXPECT_EQ(chunks.front().indices.size(), 64u);
  EXPECT_EQ(chunks.back().indices.size(), 1u);
  // Without guiding, every chunk but a sweep's last has the size asked for.
  EXPECT_EQ(MakeChunks(todo, 64).size(), 16u + 1u);
}

TEST(WorkQueue, AnOpenQueueWaitsForChunksUntilClosedOrStopped) {
  WorkQueue q;
  std::optional<Chunk> got;
  std::thread worker([&] { got = q.Next(); });  // waits: open and empty
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(q.outstanding(), 0);
  q.Push({{4, 0, {1, 2}}, {5, 0, {3}}});
  worker.join();
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->id, 4);
  EXPECT_EQ(q.active(), 1);
  EXPECT_EQ(q.outstanding(), 2);  // one taken, one waiting
  EXPECT_FALSE(q.drained());
  q.Finish();
  EXPECT_EQ(q.outstanding(), 1);
  EXPECT_EQ(q.TryTake()->id, 5);  // rank 0's hand-out to another rank: not active
  EXPECT_EQ(q.active(), 0);
  EXPECT_TRUE(q.drained());
  std::thread closed([&] { got = q.Next(); });
  q.Close();
  closed.join();
  EXPECT_FALSE(got.has_value());
  WorkQueue stopped;
  std::thread waiting([&] { got = stopped.Next(); });
  stopped.Stop();
  waiting.join();
  EXPECT_FALSE(got.has_value());
  EXPECT_TRUE(stopped.stopped());
  EXPECT_EQ(q.handed_out(), 2);
}

TEST(WorkQueue, ChunkSizeKeepsEveryWorkerBusy) {
  // Table: grid points, workers -> chunk size (points / (32 workers), 1..64).
  const std::vector<std::tuple<long long, int, int>> cases = {
      {0, 1, 1},      {10, 4, 1},    {1377, 2, 21}, {1377, 16, 2},
      {27540, 2, 64}, {8262, 1, 64}, {100, 0, 3}};
  for (const auto& [points, workers, size] : cases) {
    EXPECT_EQ(ChooseChunkSize(points, workers), size) << points << " " << workers;
  }
}

TEST(EvaluateChunk, GivesARecordPerPointOrNothingOnceTheQueueStops) {
  BuildRequest request;
  request.jobs = {{"orange", "primitive", "m", "barrett", "wrap", "2x3x2"}};
  const BuildPlan plan = ResolvePlan(request, {});
  const Chunk chunk{0, 0, {1, 4, 7}};
  WorkQueue queue(std::vector<Chunk>{chunk});
  const std::optional<ChunkResult> r = EvaluateChunk(plan, chunk, queue);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->id, 0);
  ASSERT_EQ(r->records.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const planner::Approach a = plan.sweeps[0].grid.at(chunk.indices[i]);
    EXPECT_EQ(r->records[i].key.i_phi, a.i_phi);
    EXPECT_EQ(r->records[i].key.i_psi, a.i_psi);
    EXPECT_EQ(r->records[i].status,
              EvaluateGridPoint(plan, plan.sweeps[0], chunk.indices[i]).status);
  }
  queue.Stop();
  EXPECT_FALSE(EvaluateChunk(plan, chunk, queue).has_value());
}

// A precision direction's retract variants (here 2 of its 3, not adjacent)
// share one approach and give EvaluateGridPoint's outcomes; points of two
// directions are refused.
TEST(EvaluateDirection, SharesTheApproachOfOneDirectionOnly) {
  BuildRequest request;
  request.jobs = {{"bottle", "primitive", "m", "barrett", "precision_disc", "3x4x2x3"}};
  const BuildPlan plan = ResolvePlan(request, {});
  const Sweep& sweep = plan.sweeps[0];
  for (int direction = 0; direction < sweep.grid.size() / 3; ++direction) {
    const std::vector<int> points = {3 * direction, 3 * direction + 2};
    const std::vector<database::GraspRecord> shared = EvaluateDirection(plan, sweep, points);
    ASSERT_EQ(shared.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
      const database::GraspRecord one = EvaluateGridPoint(plan, sweep, points[i]);
      EXPECT_EQ(shared[i].key, one.key);
      EXPECT_EQ(shared[i].status, one.status);
      EXPECT_TRUE(shared[i].epsilon_l1 == one.epsilon_l1 ||
                  (std::isnan(shared[i].epsilon_l1) && std::isnan(one.epsilon_l1)));
      EXPECT_TRUE(shared[i].X_OH.matrix() == one.X_OH.matrix());
      EXPECT_EQ(shared[i].joints, one.joints);
    }
  }
  EXPECT_THROW(EvaluateDirection(plan, sweep, {2, 3}), std::invalid_argument);
  EXPECT_TRUE(EvaluateDirection(plan, sweep, {}).empty());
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
