// Binary I/O: the little-endian byte format of checkpoints (and of anything else that must
// round-trip bit for bit). Doubles are stored as their exact bit patterns, random engines as
// their standard text state; every read is bounds-checked, so a truncated or corrupt buffer is
// a CorruptDataError naming its source, never a crash or a huge allocation.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "crawler/core/episode.hpp"
#include "crawler/core/random.hpp"

namespace crawler::core {

// Bytes that cannot be decoded: what() is one line naming the source and the problem.
class CorruptDataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class BinaryWriter {
 public:
  void u64(std::uint64_t v);
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v);
  void str(const std::string& s);
  void vec(const Eigen::VectorXd& v);
  void mat(const Eigen::MatrixXd& m);
  void rng(const Rng& r);
  void episode(const Episode& e);
  const std::string& bytes() const { return buf_; }

 private:
  std::string buf_;
};

class BinaryReader {
 public:
  // `source` names the file and `kind` what it holds in error messages: "FILE: corrupt KIND: ...".
  BinaryReader(std::string bytes, std::string source, std::string kind = "checkpoint");
  std::uint64_t u64();
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  int i32();  // stored as i64, range-checked
  double f64();
  std::string str();
  Eigen::VectorXd vec();
  Eigen::MatrixXd mat();
  void rng(Rng& r);
  Episode episode();
  bool atEnd() const { return pos_ == buf_.size(); }
  [[noreturn]] void fail(const std::string& what) const;

 private:
  void need(std::size_t n);
  std::string buf_, source_, kind_;
  std::size_t pos_ = 0;
};

// `bytes` (1..8) low bytes of v, little-endian, appended to `out`; and read back from `in` at
// `pos` (the caller checks that in holds pos + bytes).
void putLe(std::string& out, std::uint64_t v, int bytes);
std::uint64_t getLe(const std::string& in, std::size_t pos, int bytes);

// FNV-1a 64 of `bytes` (checksums of stored payloads).
std::uint64_t fnv1a64(const std::string& bytes);

}  // namespace crawler::core
