#include "crawler/core/binary_io.hpp"

#include <cstring>
#include <sstream>

namespace crawler::core {

namespace {
constexpr std::uint64_t kMaxElements = std::uint64_t(1) << 32;
}  // namespace

void putLe(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
std::uint64_t getLe(const std::string& in, std::size_t pos, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i)
    v |= std::uint64_t(static_cast<unsigned char>(in[pos + std::size_t(i)])) << (8 * i);
  return v;
}

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

void BinaryWriter::u64(std::uint64_t v) {
  putLe(buf_, v, 8);
}
void BinaryWriter::f64(double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  u64(bits);
}
void BinaryWriter::str(const std::string& s) {
  u64(s.size());
  buf_ += s;
}
void BinaryWriter::vec(const Eigen::VectorXd& v) {
  u64(std::uint64_t(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) f64(v(i));
}
void BinaryWriter::mat(const Eigen::MatrixXd& m) {
  u64(std::uint64_t(m.rows()));
  u64(std::uint64_t(m.cols()));
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) f64(m(i, j));
}
void BinaryWriter::rng(const Rng& r) {
  std::ostringstream o;
  o << r;
  str(o.str());
}
void BinaryWriter::episode(const Episode& e) {
  mat(e.observations);
  mat(e.actions);
  vec(e.rewards);
  // flags: bit 0 faulted, bit 1 fell (a file of before the fall rule holds 0 or 1)
  u64((e.faulted ? 1u : 0u) | (e.fell ? 2u : 0u));
}

BinaryReader::BinaryReader(std::string bytes, std::string source, std::string kind)
    : buf_(std::move(bytes)), source_(std::move(source)), kind_(std::move(kind)) {}

void BinaryReader::fail(const std::string& what) const {
  throw CorruptDataError(source_ + ": corrupt " + kind_ + ": " + what);
}
void BinaryReader::need(std::size_t n) {
  if (buf_.size() - pos_ < n) fail("payload ends early");
}
std::uint64_t BinaryReader::u64() {
  need(8);
  const std::uint64_t v = getLe(buf_, pos_, 8);
  pos_ += 8;
  return v;
}
int BinaryReader::i32() {
  const std::int64_t v = i64();
  if (v < INT32_MIN || v > INT32_MAX) fail("integer out of range");
  return static_cast<int>(v);
}
double BinaryReader::f64() {
  const std::uint64_t bits = u64();
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}
std::string BinaryReader::str() {
  const std::uint64_t n = u64();
  if (n > buf_.size() - pos_) fail("string longer than the file");
  std::string s = buf_.substr(pos_, std::size_t(n));
  pos_ += std::size_t(n);
  return s;
}
Eigen::VectorXd BinaryReader::vec() {
  const std::uint64_t n = u64();
  if (n > kMaxElements || n * 8 > buf_.size() - pos_) fail("vector longer than the file");
  Eigen::VectorXd v(static_cast<Eigen::Index>(n));
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = f64();
  return v;
}
Eigen::MatrixXd BinaryReader::mat() {
  const std::uint64_t r = u64(), c = u64();
  if (r > kMaxElements || c > kMaxElements || (c != 0 && r > (buf_.size() - pos_) / 8 / c))
    fail("matrix larger than the file");
  Eigen::MatrixXd m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) m(i, j) = f64();
  return m;
}
void BinaryReader::rng(Rng& r) {
  std::istringstream in(str());
  in >> r;
  if (!in) fail("bad random engine state");
}
Episode BinaryReader::episode() {
  Episode e;
  e.observations = mat();
  e.actions = mat();
  e.rewards = vec();
  const std::uint64_t flags = u64();
  if (flags > 3) fail("episode with unknown flags");
  e.faulted = (flags & 1u) != 0;
  e.fell = (flags & 2u) != 0;
  if (e.observations.cols() != e.rewards.size() || e.actions.cols() != e.rewards.size())
    fail("episode with inconsistent lengths");
  return e;
}

}  // namespace crawler::core
