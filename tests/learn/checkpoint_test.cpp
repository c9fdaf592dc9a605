#include "crawler/learn/checkpoint.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace crawler::learn {
namespace {

std::string readAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}
void writeAll(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << bytes;
}

TEST(Checkpoint, RoundTripIsBitExact) {
  BinaryWriter w;
  w.u64(0xDEADBEEFCAFEull);
  w.i64(-5);
  w.f64(std::numeric_limits<double>::quiet_NaN());
  w.f64(-0.0);
  w.f64(0.1);
  w.str("hello");
  Eigen::VectorXd v(3);
  v << 1e-300, -2.5, std::numeric_limits<double>::infinity();
  w.vec(v);
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  w.mat(m);
  core::Rng rng(77);
  rng.discard(13);
  w.rng(rng);
  core::Episode e;
  e.observations = Eigen::MatrixXd::Random(3, 4);
  e.actions = Eigen::MatrixXd::Random(2, 4);
  e.rewards = Eigen::VectorXd::Random(4);
  e.faulted = true;
  w.episode(e);

  const std::string path = testing::tempPath("roundtrip.ckpt");
  writeCheckpointFile(path, w.bytes());
  BinaryReader r(readCheckpointFile(path), path);
  EXPECT_EQ(r.u64(), 0xDEADBEEFCAFEull);
  EXPECT_EQ(r.i64(), -5);
  EXPECT_TRUE(std::isnan(r.f64()));
  EXPECT_TRUE(std::signbit(r.f64()));
  EXPECT_EQ(r.f64(), 0.1);
  EXPECT_EQ(r.str(), "hello");
  EXPECT_EQ(r.vec(), v);
  EXPECT_EQ(r.mat(), m);
  core::Rng back;
  r.rng(back);
  EXPECT_EQ(back(), rng());
  const core::Episode e2 = r.episode();
  EXPECT_EQ(e2.observations, e.observations);
  EXPECT_EQ(e2.actions, e.actions);
  EXPECT_EQ(e2.rewards, e.rewards);
  EXPECT_TRUE(e2.faulted);
  EXPECT_TRUE(r.atEnd());
  EXPECT_THROW(r.u64(), CheckpointError);
  std::ifstream tmp(path + ".tmp");
  EXPECT_FALSE(tmp.good()) << "the temporary file must be renamed away";
}

void expectErrorNamingFile(const std::string& path, const std::string& fragment) {
  try {
    readCheckpointFile(path);
    FAIL() << "no error for " << fragment;
  } catch (const CheckpointError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line";
  }
}

TEST(Checkpoint, CorruptTruncatedAndForeignFilesAreClearErrors) {
  const std::string path = testing::tempPath("corrupt.ckpt");
  writeCheckpointFile(path, std::string(1000, 'x'));
  const std::string good = readAll(path);

  std::string flipped = good;
  flipped[500] = 'y';
  writeAll(path, flipped);
  expectErrorNamingFile(path, "checksum");

  writeAll(path, good.substr(0, good.size() - 100));
  expectErrorNamingFile(path, "truncated");

  writeAll(path, good.substr(0, 10));
  expectErrorNamingFile(path, "truncated");

  std::string foreign = good;
  foreign[0] = 'Z';
  writeAll(path, foreign);
  expectErrorNamingFile(path, "magic");

  expectErrorNamingFile(testing::tempPath("does_not_exist.ckpt"), "cannot open");
}

// A checkpoint of an older format (version 5: its episodes drew their seeds as they ran) would
// resume with other semantics: refused, saying so, not continued differently. The oldest
// version read is read, and says which it was.
TEST(Checkpoint, AnOlderVersionIsRefusedSayingWhy) {
  const std::string path = testing::tempPath("old_version.ckpt");
  writeCheckpointFile(path, std::string(100, 'x'));
  std::string bytes = readAll(path);
  ASSERT_EQ(std::uint8_t(bytes[8]), kCheckpointVersion);
  bytes[8] = char(kOldestCheckpointVersion);
  writeAll(path, bytes);
  std::uint32_t version = 0;
  EXPECT_EQ(readCheckpointFile(path, &version), std::string(100, 'x'));
  EXPECT_EQ(version, kOldestCheckpointVersion);
  bytes[8] = char(kOldestCheckpointVersion - 1);
  writeAll(path, bytes);
  expectErrorNamingFile(path, "version " + std::to_string(kOldestCheckpointVersion - 1) +
                                  " was written by an older program");
  expectErrorNamingFile(path, "start the run again");
  bytes[8] = char(kCheckpointVersion + 1);
  writeAll(path, bytes);
  expectErrorNamingFile(path, "this program reads version " + std::to_string(kCheckpointVersion));
}

TEST(Checkpoint, ReaderRejectsOversizedLengths) {
  BinaryWriter w;
  w.u64(std::uint64_t(1) << 40);  // a vector "length" far beyond the payload
  BinaryReader r(w.bytes(), "mem");
  EXPECT_THROW(r.vec(), CheckpointError);
}

}  // namespace
}  // namespace crawler::learn
