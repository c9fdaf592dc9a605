// Checkpoint files: the binary container learners save their full state in.
//
// Layout (little-endian): magic "CRWLCKPT" (8 bytes), format version (u32), payload size (u64),
// payload, FNV-1a 64 checksum of the payload (u64). Doubles are stored as their exact bit
// patterns, engines as their standard text state, so a restored learner continues bit for bit.
// Writes are atomic: the file is written to PATH.tmp, flushed and renamed over PATH, so a crash
// leaves either the old or the new checkpoint, never half of one.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "crawler/env/episode.hpp"
#include "crawler/policy/random.hpp"

namespace crawler::learn {

// A checkpoint that cannot be read: what() is one line naming the file and the problem.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// 2: GaConfig::estimator; 3: episode and fault counts (Learner and Record)
constexpr std::uint32_t kCheckpointVersion = 3;

class BinaryWriter {
 public:
  void u64(std::uint64_t v);
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v);
  void str(const std::string& s);
  void vec(const Eigen::VectorXd& v);
  void mat(const Eigen::MatrixXd& m);
  void rng(const policy::Rng& r);
  void episode(const env::Episode& e);
  const std::string& bytes() const { return buf_; }

 private:
  std::string buf_;
};

class BinaryReader {
 public:
  // `source` names the file in error messages.
  BinaryReader(std::string bytes, std::string source);
  std::uint64_t u64();
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  int i32();  // stored as i64, range-checked
  double f64();
  std::string str();
  Eigen::VectorXd vec();
  Eigen::MatrixXd mat();
  void rng(policy::Rng& r);
  env::Episode episode();
  bool atEnd() const { return pos_ == buf_.size(); }
  [[noreturn]] void fail(const std::string& what) const;

 private:
  void need(std::size_t n);
  std::string buf_, source_;
  std::size_t pos_ = 0;
};

std::uint64_t fnv1a64(const std::string& bytes);

// Wraps the payload (magic, version, size, checksum) and writes it atomically.
void writeCheckpointFile(const std::string& path, const std::string& payload);
// Reads and verifies a checkpoint; returns its payload. Throws CheckpointError.
std::string readCheckpointFile(const std::string& path);

}  // namespace crawler::learn
