#pragma once
// Bytes of chunks and chunk results for the messages between MPI ranks.
// Doubles travel as their 8 bytes (NaN and every bit kept), so the rows rank
// 0 writes are the rows the worker computed. Ranks must share the byte order
// (a homogeneous cluster).
#include <cstdint>
#include <string>
#include <vector>

#include "work_queue.h"

namespace graspx::experience::internal {

/// Appends values to a byte string.
class ByteWriter {
 public:
  void Int(std::int64_t v);
  void Double(double v);
  void String(const std::string& s);
  /// Appends what another writer wrote.
  void Append(const ByteWriter& other) { bytes_ += other.bytes_; }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

/// Reads what ByteWriter wrote. @throws std::runtime_error on truncated input.
class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  std::int64_t Int();
  double Double();
  std::string String();
  bool at_end() const { return pos_ == bytes_.size(); }

 private:
  void Need(std::size_t n) const;
  const std::string& bytes_;
  std::size_t pos_ = 0;
};

void WriteRecord(ByteWriter& w, const database::GraspRecord& r);
database::GraspRecord ReadRecord(ByteReader& r);

void WriteChunk(ByteWriter& w, const Chunk& c);
Chunk ReadChunk(ByteReader& r);

void WriteResult(ByteWriter& w, const ChunkResult& c);
ChunkResult ReadResult(ByteReader& r);

}  // namespace graspx::experience::internal
