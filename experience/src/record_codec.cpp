#include "record_codec.h"

#include <cstring>
#include <stdexcept>

namespace graspx::experience::internal {
namespace {

void WritePose(ByteWriter& w, const Eigen::Isometry3d& X) {
  for (int i = 0; i < 16; ++i) w.Double(X.matrix().data()[i]);
}

Eigen::Isometry3d ReadPose(ByteReader& r) {
  Eigen::Isometry3d X;
  for (int i = 0; i < 16; ++i) X.matrix().data()[i] = r.Double();
  return X;
}

void WriteVec3(ByteWriter& w, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) w.Double(v[i]);
}

Eigen::Vector3d ReadVec3(ByteReader& r) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = r.Double();
  return v;
}

}  // namespace

void ByteWriter::Int(std::int64_t v) { bytes_.append(reinterpret_cast<const char*>(&v), sizeof v); }

void ByteWriter::Double(double v) { bytes_.append(reinterpret_cast<const char*>(&v), sizeof v); }

void ByteWriter::String(const std::string& s) {
  Int(static_cast<std::int64_t>(s.size()));
  bytes_ += s;
}

void ByteReader::Need(std::size_t n) const {
  if (bytes_.size() - pos_ < n) throw std::runtime_error("build message truncated");
}

std::int64_t ByteReader::Int() {
  Need(sizeof(std::int64_t));
  std::int64_t v;
  std::memcpy(&v, bytes_.data() + pos_, sizeof v);
  pos_ += sizeof v;
  return v;
}

double ByteReader::Double() {
  Need(sizeof(double));
  double v;
  std::memcpy(&v, bytes_.data() + pos_, sizeof v);
  pos_ += sizeof v;
  return v;
}

std::string ByteReader::String() {
  const std::int64_t n = Int();
  if (n < 0) throw std::runtime_error("build message corrupt");
  Need(static_cast<std::size_t>(n));
  std::string s = bytes_.substr(pos_, static_cast<std::size_t>(n));
  pos_ += static_cast<std::size_t>(n);
  return s;
}

void WriteRecord(ByteWriter& w, const database::GraspRecord& r) {
  for (const std::string* s : {&r.key.object, &r.key.model, &r.key.hand, &r.key.grasp, &r.key.mode})
    w.String(*s);
  for (int i : {r.key.i_theta, r.key.i_phi, r.key.i_psi, r.key.i_retract}) w.Int(i);
  for (double v : {r.theta, r.phi, r.psi, r.retract}) w.Double(v);
  w.String(r.status);
  w.Int(r.force_closure ? 1 : 0);
  w.Double(r.epsilon_l1);
  w.Double(r.volume_l1);
  WritePose(w, r.X_OH);
  WritePose(w, r.X_OH_pregrasp);
  w.Int(static_cast<std::int64_t>(r.joints.size()));
  for (const auto& [name, value] : r.joints) {
    w.String(name);
    w.Double(value);
  }
  w.Int(static_cast<std::int64_t>(r.contacts.size()));
  for (const auto& c : r.contacts) {
    w.String(c.link);
    WriteVec3(w, c.p_OC);
    WriteVec3(w, c.n_OC);
    w.Double(c.mu);
  }
  w.Double(r.sim_seconds);
  w.Int(r.robustness ? 1 : 0);
  w.Double(r.robustness.value_or(0.0));
  w.String(r.extra_json);
}

database::GraspRecord ReadRecord(ByteReader& b) {
  database::GraspRecord r;
  for (std::string* s : {&r.key.object, &r.key.model, &r.key.hand, &r.key.grasp, &r.key.mode})
    *s = b.String();
  for (int* i : {&r.key.i_theta, &r.key.i_phi, &r.key.i_psi, &r.key.i_retract})
    *i = static_cast<int>(b.Int());
  for (double* v : {&r.theta, &r.phi, &r.psi, &r.retract}) *v = b.Double();
  r.status = b.String();
  r.force_closure = b.Int() != 0;
  r.epsilon_l1 = b.Double();
  r.volume_l1 = b.Double();
  r.X_OH = ReadPose(b);
  r.X_OH_pregrasp = ReadPose(b);
  for (std::int64_t n = b.Int(), i = 0; i < n; ++i) {
    std::string name = b.String();
    r.joints.emplace_back(std::move(name), b.Double());
  }
  for (std::int64_t n = b.Int(), i = 0; i < n; ++i) {
    database::ContactRecord c;
    c.link = b.String();
    c.p_OC = ReadVec3(b);
    c.n_OC = ReadVec3(b);
    c.mu = b.Double();
    r.contacts.push_back(std::move(c));
  }
  r.sim_seconds = b.Double();
  const bool has_robustness = b.Int() != 0;
  const double robustness = b.Double();
  if (has_robustness) r.robustness = robustness;
  r.extra_json = b.String();
  return r;
}

void WriteChunk(ByteWriter& w, const Chunk& c) {
  w.Int(c.id);
  w.Int(c.sweep);
  w.Int(static_cast<std::int64_t>(c.indices.size()));
  for (int i : c.indices) w.Int(i);
}

Chunk ReadChunk(ByteReader& r) {
  Chunk c;
  c.id = static_cast<int>(r.Int());
  c.sweep = static_cast<int>(r.Int());
  for (std::int64_t n = r.Int(), i = 0; i < n; ++i) c.indices.push_back(static_cast<int>(r.Int()));
  return c;
}

void WriteResult(ByteWriter& w, const ChunkResult& c) {
  w.Int(c.id);
  w.Int(static_cast<std::int64_t>(c.records.size()));
  for (const auto& r : c.records) WriteRecord(w, r);
}

ChunkResult ReadResult(ByteReader& r) {
  ChunkResult c;
  c.id = static_cast<int>(r.Int());
  for (std::int64_t n = r.Int(), i = 0; i < n; ++i) c.records.push_back(ReadRecord(r));
  return c;
}

}  // namespace graspx::experience::internal
