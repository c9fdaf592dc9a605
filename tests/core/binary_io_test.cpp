// core/binary_io: the checkpoint byte format. Every type round-trips bit for bit, the bytes are
// the documented little-endian layout, and a truncated or corrupt buffer is a CorruptDataError
// naming its source (never a crash or a huge allocation).
#include "crawler/core/binary_io.hpp"

#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

namespace crawler::core {
namespace {

std::uint64_t bitsOf(double d) {
  std::uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}
double fromBits(std::uint64_t b) {
  double d;
  std::memcpy(&d, &b, sizeof d);
  return d;
}

// The message of the CorruptDataError `f` throws ("" and a test failure when it throws none).
template <class F>
std::string corruptMessage(F&& f) {
  try {
    f();
  } catch (const CorruptDataError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no CorruptDataError";
  return "";
}

BinaryReader readerOf(const BinaryWriter& w, const std::string& source = "test.bin") {
  return BinaryReader(w.bytes(), source);
}

// A little-endian u64 as 8 bytes, written out by hand.
std::string le(std::uint64_t v) {
  std::string s;
  for (int i = 0; i < 8; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  return s;
}

TEST(BinaryIo, U64IsEightLittleEndianBytesAndRoundTrips) {
  BinaryWriter w;
  w.u64(0x0123456789ABCDEFULL);
  EXPECT_EQ(w.bytes(), std::string("\xEF\xCD\xAB\x89\x67\x45\x23\x01", 8));
  const std::vector<std::uint64_t> values = {0, 1, 0xFF, 0x100, 0x8000000000000000ULL,
                                             std::numeric_limits<std::uint64_t>::max()};
  BinaryWriter all;
  for (std::uint64_t v : values) all.u64(v);
  EXPECT_EQ(all.bytes().size(), 8 * values.size());
  BinaryReader r = readerOf(all);
  for (std::uint64_t v : values) EXPECT_EQ(r.u64(), v);
  EXPECT_TRUE(r.atEnd());
}

TEST(BinaryIo, I64IsTwosComplementAndRoundTrips) {
  BinaryWriter w;
  w.i64(-1);
  EXPECT_EQ(w.bytes(), std::string(8, '\xFF'));
  const std::vector<std::int64_t> values = {0, -1, 1, -2, std::numeric_limits<std::int64_t>::min(),
                                            std::numeric_limits<std::int64_t>::max()};
  BinaryWriter all;
  for (std::int64_t v : values) all.i64(v);
  BinaryReader r = readerOf(all);
  for (std::int64_t v : values) EXPECT_EQ(r.i64(), v);
  EXPECT_TRUE(r.atEnd());
}

TEST(BinaryIo, F64StoresTheExactBitPattern) {
  BinaryWriter one;
  one.f64(1.0);
  EXPECT_EQ(one.bytes(), le(0x3FF0000000000000ULL));
  // patterns an arithmetic round trip (text, a cast through float) would lose
  const std::vector<std::uint64_t> patterns = {
      0x0000000000000000ULL,  // +0.0
      0x8000000000000000ULL,  // -0.0
      0x7FF0000000000000ULL,  // +inf
      0xFFF0000000000000ULL,  // -inf
      0x7FF8000000000000ULL,  // the default quiet NaN
      0x7FF800000000BEEFULL,  // quiet NaN with a payload
      0xFFF8000000000001ULL,  // negative quiet NaN with a payload
      0x7FF4000000000000ULL,  // signalling NaN
      0x0000000000000001ULL,  // smallest denormal
      0x000FFFFFFFFFFFFFULL,  // largest denormal
      0x800FFFFFFFFFFFFFULL,  // negative denormal
      0x0010000000000000ULL,  // smallest normal
      0x7FEFFFFFFFFFFFFFULL,  // largest finite
      bitsOf(0.1), bitsOf(-1.0 / 3.0)};
  BinaryWriter w;
  for (std::uint64_t p : patterns) w.f64(fromBits(p));
  EXPECT_EQ(w.bytes().size(), 8 * patterns.size());
  BinaryReader r = readerOf(w);
  for (std::uint64_t p : patterns) EXPECT_EQ(bitsOf(r.f64()), p) << std::hex << p;
  EXPECT_TRUE(r.atEnd());
  // the stored bytes are the pattern itself
  for (std::size_t k = 0; k < patterns.size(); ++k)
    EXPECT_EQ(w.bytes().substr(8 * k, 8), le(patterns[k]));
}

TEST(BinaryIo, StringsAreLengthPrefixedAndKeepEveryByte) {
  BinaryWriter w;
  w.str("ab");
  EXPECT_EQ(w.bytes(), le(2) + "ab");
  std::string every_byte;
  for (int c = 0; c < 256; ++c) every_byte.push_back(static_cast<char>(c));
  const std::vector<std::string> values = {"", std::string("\0", 1), std::string("a\0b\0", 4),
                                           every_byte, std::string(100000, 'x')};
  BinaryWriter all;
  for (const std::string& s : values) all.str(s);
  BinaryReader r = readerOf(all);
  for (const std::string& s : values) {
    const std::string back = r.str();
    EXPECT_EQ(back.size(), s.size());
    EXPECT_EQ(back, s);
  }
  EXPECT_TRUE(r.atEnd());
}

TEST(BinaryIo, VectorsRoundTripBitForBit) {
  Eigen::VectorXd v(5);
  v << 0.5, -0.0, std::numeric_limits<double>::infinity(), fromBits(0x7FF800000000BEEFULL),
      std::numeric_limits<double>::denorm_min();
  BinaryWriter w;
  w.vec(v);
  w.vec(Eigen::VectorXd());
  EXPECT_EQ(w.bytes().size(), 8u + 5 * 8 + 8);
  EXPECT_EQ(w.bytes().substr(0, 16), le(5) + le(bitsOf(0.5)));
  BinaryReader r = readerOf(w);
  const Eigen::VectorXd back = r.vec();
  ASSERT_EQ(back.size(), 5);
  for (Eigen::Index i = 0; i < 5; ++i) EXPECT_EQ(bitsOf(back(i)), bitsOf(v(i))) << i;
  EXPECT_EQ(r.vec().size(), 0);
  EXPECT_TRUE(r.atEnd());
}

TEST(BinaryIo, MatricesAreRowsColsThenColumnMajorAndRoundTrip) {
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  BinaryWriter w;
  w.mat(m);
  std::string expected = le(2) + le(3);
  for (double x : {1.0, 4.0, 2.0, 5.0, 3.0, 6.0}) expected += le(bitsOf(x));  // column-major
  EXPECT_EQ(w.bytes(), expected);
  // shapes with a zero side keep their other side
  w.mat(Eigen::MatrixXd(0, 7));
  w.mat(Eigen::MatrixXd(4, 0));
  Eigen::MatrixXd special(1, 2);
  special << -0.0, fromBits(0xFFF8000000000001ULL);
  w.mat(special);
  BinaryReader r = readerOf(w);
  EXPECT_EQ(r.mat(), m);
  const Eigen::MatrixXd a = r.mat(), b = r.mat(), s = r.mat();
  EXPECT_EQ(a.rows(), 0);
  EXPECT_EQ(a.cols(), 7);
  EXPECT_EQ(b.rows(), 4);
  EXPECT_EQ(b.cols(), 0);
  ASSERT_EQ(s.size(), 2);
  EXPECT_EQ(bitsOf(s(0, 0)), 0x8000000000000000ULL);
  EXPECT_EQ(bitsOf(s(0, 1)), 0xFFF8000000000001ULL);
  EXPECT_TRUE(r.atEnd());
}

TEST(BinaryIo, RngStateContinuesTheSameStream) {
  Rng original(12345);
  original.discard(1000);  // mid-stream, not a fresh seed
  BinaryWriter w;
  w.rng(original);
  Rng restored(0);  // a different state, overwritten by the read
  BinaryReader r = readerOf(w);
  r.rng(restored);
  EXPECT_TRUE(r.atEnd());
  EXPECT_TRUE(restored == original);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(restored(), original()) << "draw " << i;
  // and a state written later holds the later position
  BinaryWriter w2;
  w2.rng(original);
  Rng again(0);
  BinaryReader r2 = readerOf(w2);
  r2.rng(again);
  EXPECT_EQ(again(), original());
}

TEST(BinaryIo, EpisodesRoundTrip) {
  Episode e;
  e.observations.resize(3, 4);
  e.actions.resize(2, 4);
  e.rewards.resize(4);
  for (Eigen::Index k = 0; k < e.observations.size(); ++k) e.observations(k) = 0.1 * double(k);
  for (Eigen::Index k = 0; k < e.actions.size(); ++k) e.actions(k) = -0.25 * double(k);
  e.rewards << 1.5, -0.0, 2.25, fromBits(0x0000000000000003ULL);
  e.faulted = true;
  Episode empty;
  BinaryWriter w;
  w.episode(e);
  w.episode(empty);
  BinaryReader r = readerOf(w);
  const Episode back = r.episode();
  EXPECT_EQ(back.observations, e.observations);
  EXPECT_EQ(back.actions, e.actions);
  ASSERT_EQ(back.rewards.size(), 4);
  for (Eigen::Index i = 0; i < 4; ++i) EXPECT_EQ(bitsOf(back.rewards(i)), bitsOf(e.rewards(i)));
  EXPECT_TRUE(back.faulted);
  EXPECT_FALSE(back.fell);
  const Episode back_empty = r.episode();
  EXPECT_EQ(back_empty.length(), 0);
  EXPECT_FALSE(back_empty.faulted);
  EXPECT_FALSE(back_empty.fell);
  EXPECT_TRUE(r.atEnd());
}

// The flags word: bit 0 faulted (all a file of before the fall rule holds: 0 or 1), bit 1 fell.
TEST(BinaryIo, AnEpisodesFallIsBitOneOfItsFlagsAndAnUnknownFlagIsCorrupt) {
  Episode fell;
  fell.fell = true;
  BinaryWriter w;
  w.episode(fell);
  const std::string bytes = w.bytes();
  {
    BinaryReader r(bytes, "fell.bin");
    const Episode back = r.episode();
    EXPECT_TRUE(back.fell);
    EXPECT_FALSE(back.faulted);
  }
  ASSERT_EQ(bytes[bytes.size() - 8], char(2)) << "the flags are the episode's last u64, LE";
  std::string bad = bytes;
  bad[bad.size() - 8] = char(4);
  BinaryReader r(bad, "flags.bin");
  try {
    r.episode();
    ADD_FAILURE() << "flag 4 was read";
  } catch (const CorruptDataError& e) {
    EXPECT_NE(std::string(e.what()).find("flags.bin: corrupt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unknown flags"), std::string::npos) << e.what();
  }
}

// One of everything, in one buffer.
BinaryWriter everything() {
  BinaryWriter w;
  w.u64(7);
  w.i64(-3);
  w.f64(0.5);
  w.str(std::string("x\0y", 3));
  w.vec(Eigen::Vector3d(1, 2, 3));
  w.mat(Eigen::Matrix2d::Identity());
  Rng rng(9);
  w.rng(rng);
  Episode e;
  e.observations = Eigen::MatrixXd::Ones(2, 3);
  e.actions = Eigen::MatrixXd::Zero(1, 3);
  e.rewards = Eigen::Vector3d(1, 0, 1);
  w.episode(e);
  return w;
}
void readEverything(BinaryReader& r) {
  r.u64();
  r.i64();
  r.f64();
  r.str();
  r.vec();
  r.mat();
  Rng rng;
  r.rng(rng);
  r.episode();
}

TEST(BinaryIo, EveryTruncationIsACorruptDataErrorNamingTheSource) {
  const std::string full = everything().bytes();
  {
    BinaryReader r(full, "whole.bin");
    readEverything(r);
    EXPECT_TRUE(r.atEnd());
  }
  for (std::size_t n = 0; n < full.size(); ++n) {
    BinaryReader r(full.substr(0, n), "cut.ckpt");
    const std::string msg = corruptMessage([&] { readEverything(r); });
    EXPECT_EQ(msg.rfind("cut.ckpt: corrupt checkpoint: ", 0), 0u) << n << ": " << msg;
  }
}

TEST(BinaryIo, MessagesNameTheSourceAndTheKind) {
  BinaryReader r(std::string(3, '\0'), "runs/a/policy.bin", "policy file");
  EXPECT_EQ(corruptMessage([&] { r.u64(); }),
            "runs/a/policy.bin: corrupt policy file: payload ends early");
  BinaryReader f("", "x.bin");
  EXPECT_EQ(corruptMessage([&] { f.fail("a reason"); }), "x.bin: corrupt checkpoint: a reason");
  // CorruptDataError is a std::runtime_error
  EXPECT_THROW(f.u64(), std::runtime_error);
}

TEST(BinaryIo, LengthsBeyondTheBufferAreRefusedBeforeAllocating) {
  const std::uint64_t huge[] = {std::uint64_t(1) << 32, (std::uint64_t(1) << 32) + 1,
                                std::uint64_t(1) << 61,  // n * 8 wraps to 0
                                std::uint64_t(1) << 63, std::numeric_limits<std::uint64_t>::max()};
  for (std::uint64_t n : huge) {
    BinaryReader s(le(n) + "abc", "s.bin");
    EXPECT_NE(corruptMessage([&] { s.str(); }).find("string longer than the file"),
              std::string::npos);
    BinaryReader v(le(n) + std::string(64, '\0'), "v.bin");
    EXPECT_NE(corruptMessage([&] { v.vec(); }).find("vector longer than the file"),
              std::string::npos)
        << n;
    BinaryReader m(le(n) + le(n) + std::string(64, '\0'), "m.bin");
    EXPECT_NE(corruptMessage([&] { m.mat(); }).find("matrix larger than the file"),
              std::string::npos)
        << n;
  }
  // rows * cols would wrap around 64 bits
  BinaryReader wrap(le(std::uint64_t(1) << 32) + le(std::uint64_t(1) << 32) + std::string(64, '\0'),
                    "w.bin");
  EXPECT_NE(corruptMessage([&] { wrap.mat(); }).find("matrix larger than the file"),
            std::string::npos);
  // one element short of the declared length
  BinaryReader v(le(3) + le(0) + le(0), "v.bin");
  EXPECT_THROW(v.vec(), CorruptDataError);
  BinaryReader m(le(2) + le(2) + le(0) + le(0) + le(0), "m.bin");
  EXPECT_THROW(m.mat(), CorruptDataError);
  BinaryReader s(le(4) + "abc", "s.bin");
  EXPECT_THROW(s.str(), CorruptDataError);
}

TEST(BinaryIo, CorruptRngStateIsRefused) {
  BinaryWriter w;
  w.str("not an engine state");
  w.str("");
  BinaryReader r = readerOf(w, "rng.bin");
  Rng rng;
  EXPECT_NE(corruptMessage([&] { r.rng(rng); }).find("rng.bin: corrupt checkpoint: bad random engine state"),
            std::string::npos);
  EXPECT_THROW(r.rng(rng), CorruptDataError);
  // a state cut short (mt19937_64 has 312 words)
  std::ostringstream o;
  o << Rng(1);
  const std::string state = o.str();
  BinaryWriter cut;
  cut.str(state.substr(0, state.size() / 2));
  BinaryReader rc = readerOf(cut);
  EXPECT_THROW(rc.rng(rng), CorruptDataError);
}

TEST(BinaryIo, EpisodesWithInconsistentLengthsAreRefused) {
  auto write = [](int obs_cols, int act_cols, int rewards) {
    BinaryWriter w;
    w.mat(Eigen::MatrixXd::Zero(2, obs_cols));
    w.mat(Eigen::MatrixXd::Zero(1, act_cols));
    w.vec(Eigen::VectorXd::Zero(rewards));
    w.u64(0);
    return w;
  };
  for (const auto& [o, a, n] : {std::tuple{3, 4, 4}, std::tuple{4, 3, 4}, std::tuple{4, 4, 3}}) {
    BinaryWriter w = write(o, a, n);
    BinaryReader r = readerOf(w, "e.bin");
    EXPECT_NE(corruptMessage([&] { r.episode(); }).find("episode with inconsistent lengths"),
              std::string::npos)
        << o << " " << a << " " << n;
  }
  BinaryWriter ok = write(4, 4, 4);
  BinaryReader r = readerOf(ok);
  EXPECT_EQ(r.episode().length(), 4);
}

TEST(BinaryIo, I32IsAnI64InTheInt32Range) {
  BinaryWriter w;
  for (std::int64_t v : {std::int64_t(0), std::int64_t(-1), std::int64_t(INT32_MAX),
                         std::int64_t(INT32_MIN), std::int64_t(INT32_MAX) + 1,
                         std::int64_t(INT32_MIN) - 1, std::numeric_limits<std::int64_t>::max()})
    w.i64(v);
  BinaryReader r = readerOf(w, "i.bin");
  EXPECT_EQ(r.i32(), 0);
  EXPECT_EQ(r.i32(), -1);
  EXPECT_EQ(r.i32(), INT32_MAX);
  EXPECT_EQ(r.i32(), INT32_MIN);
  EXPECT_EQ(corruptMessage([&] { r.i32(); }), "i.bin: corrupt checkpoint: integer out of range");
  EXPECT_EQ(corruptMessage([&] { r.i32(); }), "i.bin: corrupt checkpoint: integer out of range");
  EXPECT_THROW(r.i32(), CorruptDataError);
  EXPECT_TRUE(r.atEnd());
}

TEST(BinaryIo, AtEndOnlyAfterTheLastByte) {
  BinaryWriter w;
  w.u64(1);
  w.u64(2);
  BinaryReader r = readerOf(w);
  EXPECT_FALSE(r.atEnd());
  r.u64();
  EXPECT_FALSE(r.atEnd());
  r.u64();
  EXPECT_TRUE(r.atEnd());
  EXPECT_THROW(r.u64(), CorruptDataError);
  EXPECT_TRUE(BinaryReader("", "e").atEnd());
}

TEST(BinaryIo, PutLeAndGetLeForEveryWidth) {
  const std::uint64_t v = 0x8877665544332211ULL;
  for (int bytes = 1; bytes <= 8; ++bytes) {
    std::string out = "pre";
    putLe(out, v, bytes);
    ASSERT_EQ(out.size(), 3u + std::size_t(bytes));
    for (int i = 0; i < bytes; ++i)
      EXPECT_EQ(static_cast<unsigned char>(out[3 + std::size_t(i)]), 0x11 * (i + 1)) << bytes;
    const std::uint64_t mask = bytes == 8 ? ~std::uint64_t(0) : (std::uint64_t(1) << (8 * bytes)) - 1;
    EXPECT_EQ(getLe(out, 3, bytes), v & mask) << bytes;  // the high bytes are dropped
  }
  // bytes >= 0x80 are read unsigned (no sign extension)
  const std::string ff(8, '\xFF');
  EXPECT_EQ(getLe(ff, 0, 1), 0xFFu);
  EXPECT_EQ(getLe(ff, 4, 4), 0xFFFFFFFFu);
  EXPECT_EQ(getLe(ff, 0, 8), std::numeric_limits<std::uint64_t>::max());
  // the same bytes as BinaryWriter::u64
  std::string p;
  putLe(p, v, 8);
  BinaryWriter w;
  w.u64(v);
  EXPECT_EQ(p, w.bytes());
}

TEST(BinaryIo, Fnv1a64MatchesKnownVectors) {
  // the published FNV-1a 64 test vectors (offset basis 0xcbf29ce484222325, prime 0x100000001b3)
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("b"), 0xaf63df4c8601f1a5ULL);
  EXPECT_EQ(fnv1a64("foo"), 0xdcb27518fed9d577ULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
  // bytes as unsigned, NULs included (values from an independent big-integer computation)
  EXPECT_EQ(fnv1a64(std::string("\0", 1)), 0xaf63bd4c8601b7dfULL);
  EXPECT_EQ(fnv1a64("\xFF"), 0xaf64724c8602eb6eULL);
  EXPECT_EQ(fnv1a64(std::string("\0\xFF\x80" "a", 4)), 0xd865d27bf628def3ULL);
  EXPECT_NE(fnv1a64("ab"), fnv1a64("ba"));
}

}  // namespace
}  // namespace crawler::core
