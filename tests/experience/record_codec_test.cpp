// Records, chunks and results survive the bytes between MPI ranks bit for
// bit (NaN metrics, optional robustness, contacts, extra JSON).
#include "../../experience/src/record_codec.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

namespace graspx::experience::internal {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

database::GraspRecord Sample(int i) {
  database::GraspRecord r;
  r.key = {"bottle", "full", "barrett", "wrap", "kinematic", i, 2, 3, 0};
  r.theta = 0.1 * i;
  r.phi = 1.0 / 3.0;
  r.psi = -0.0;
  r.retract = 0.005;
  r.status = "force_closure";
  r.force_closure = true;
  r.epsilon_l1 = 0.123456789012345678;
  r.volume_l1 = std::numeric_limits<double>::quiet_NaN();
  r.X_OH.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  r.X_OH.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  r.X_OH_pregrasp.translation() = Eigen::Vector3d(1e-300, 2, 3);
  r.joints = {{"f1", 0.5}, {"spread", -1.25}};
  r.contacts = {{"link_a", {1, 2, 3}, {0, 0, 1}, 0.5}, {"link_b", {4, 5, 6}, {1, 0, 0}, 0.7}};
  r.sim_seconds = 1.5e-3;
  if (i % 2) r.robustness = 0.75;
  r.extra_json = i % 2 ? R"({"final_grasp_force": 4.9})" : "";
  return r;
}

void ExpectSame(const database::GraspRecord& a, const database::GraspRecord& b) {
  EXPECT_EQ(a.key, b.key);
  for (auto [x, y] : {std::pair{a.theta, b.theta},
                      {a.phi, b.phi},
                      {a.psi, b.psi},
                      {a.retract, b.retract},
                      {a.epsilon_l1, b.epsilon_l1},
                      {a.volume_l1, b.volume_l1},
                      {a.sim_seconds, b.sim_seconds}}) {
    EXPECT_TRUE(SameBits(x, y)) << x << " vs " << y;
  }
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.force_closure, b.force_closure);
  EXPECT_EQ(std::memcmp(a.X_OH.matrix().data(), b.X_OH.matrix().data(), 16 * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.X_OH_pregrasp.matrix().data(), b.X_OH_pregrasp.matrix().data(),
                        16 * sizeof(double)),
            0);
  EXPECT_EQ(a.joints, b.joints);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t c = 0; c < a.contacts.size(); ++c) {
    EXPECT_EQ(a.contacts[c].link, b.contacts[c].link);
    EXPECT_EQ(a.contacts[c].p_OC, b.contacts[c].p_OC);
    EXPECT_EQ(a.contacts[c].n_OC, b.contacts[c].n_OC);
    EXPECT_EQ(a.contacts[c].mu, b.contacts[c].mu);
  }
  EXPECT_EQ(a.robustness, b.robustness);
  EXPECT_EQ(a.extra_json, b.extra_json);
}

TEST(RecordCodec, ResultsRoundTripBitForBit) {
  ChunkResult in{7, {Sample(0), Sample(1), Sample(2)}};
  ByteWriter w;
  WriteResult(w, in);
  WriteResult(w, ChunkResult{8, {}});
  ByteReader r(w.bytes());
  const ChunkResult out = ReadResult(r);
  const ChunkResult empty = ReadResult(r);
  EXPECT_TRUE(r.at_end());
  EXPECT_EQ(out.id, 7);
  ASSERT_EQ(out.records.size(), 3u);
  for (int i = 0; i < 3; ++i) ExpectSame(in.records[i], out.records[i]);
  EXPECT_EQ(empty.id, 8);
  EXPECT_TRUE(empty.records.empty());
}

TEST(RecordCodec, ChunksRoundTripAndTruncationIsAnError) {
  ByteWriter w;
  WriteChunk(w, Chunk{3, 1, {4, 5, 9}});
  ByteReader r(w.bytes());
  const Chunk c = ReadChunk(r);
  EXPECT_EQ(c.id, 3);
  EXPECT_EQ(c.sweep, 1);
  EXPECT_EQ(c.indices, (std::vector<int>{4, 5, 9}));
  const std::string cut = w.bytes().substr(0, w.bytes().size() - 3);
  ByteReader bad(cut);
  EXPECT_THROW(ReadChunk(bad), std::runtime_error);
}

}  // namespace
}  // namespace graspx::experience::internal
