#include "crawler/learn/checkpoint.hpp"

#include "crawler/core/output_file.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace crawler::learn {

namespace {
constexpr char kMagic[8] = {'C', 'R', 'W', 'L', 'C', 'K', 'P', 'T'};
constexpr std::uint64_t kMaxElements = std::uint64_t(1) << 32;

void putLe(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
std::uint64_t getLe(const std::string& in, std::size_t pos, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i)
    v |= std::uint64_t(static_cast<unsigned char>(in[pos + std::size_t(i)])) << (8 * i);
  return v;
}
}  // namespace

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
void BinaryWriter::rng(const policy::Rng& r) {
  std::ostringstream o;
  o << r;
  str(o.str());
}
void BinaryWriter::episode(const env::Episode& e) {
  mat(e.observations);
  mat(e.actions);
  vec(e.rewards);
  u64(e.faulted ? 1 : 0);
}

BinaryReader::BinaryReader(std::string bytes, std::string source)
    : buf_(std::move(bytes)), source_(std::move(source)) {}

void BinaryReader::fail(const std::string& what) const {
  throw CheckpointError(source_ + ": corrupt checkpoint: " + what);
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
void BinaryReader::rng(policy::Rng& r) {
  std::istringstream in(str());
  in >> r;
  if (!in) fail("bad random engine state");
}
env::Episode BinaryReader::episode() {
  env::Episode e;
  e.observations = mat();
  e.actions = mat();
  e.rewards = vec();
  e.faulted = u64() != 0;
  if (e.observations.cols() != e.rewards.size() || e.actions.cols() != e.rewards.size())
    fail("episode with inconsistent lengths");
  return e;
}

void writeCheckpointFile(const std::string& path, const std::string& payload) {
  std::string out(kMagic, sizeof kMagic);
  putLe(out, kCheckpointVersion, 4);
  putLe(out, payload.size(), 8);
  out += payload;
  putLe(out, fnv1a64(payload), 8);
  core::writeFileAtomic(path, out);
}

std::string readCheckpointFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw CheckpointError(path + ": cannot open checkpoint");
  std::ostringstream ss;
  ss << f.rdbuf();
  const std::string all = ss.str();
  const std::size_t header = sizeof kMagic + 4 + 8;
  if (all.size() < header + 8) throw CheckpointError(path + ": truncated checkpoint");
  if (std::memcmp(all.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError(path + ": not a crawler checkpoint (bad magic)");
  const std::uint64_t version = getLe(all, sizeof kMagic, 4);
  if (version != kCheckpointVersion)
    throw CheckpointError(path + ": checkpoint format version " + std::to_string(version) +
                          ", this program reads version " + std::to_string(kCheckpointVersion));
  const std::uint64_t size = getLe(all, sizeof kMagic + 4, 8);
  if (all.size() != header + size + 8)
    throw CheckpointError(path + ": truncated checkpoint (size does not match its header)");
  std::string payload = all.substr(header, std::size_t(size));
  if (getLe(all, header + std::size_t(size), 8) != fnv1a64(payload))
    throw CheckpointError(path + ": corrupt checkpoint (checksum mismatch)");
  return payload;
}

}  // namespace crawler::learn
