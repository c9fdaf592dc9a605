// `crawler render --gif FILE` through the real program: a GIF89a that a parser written here
// (independent of giflib) reads block by block: the screen size, a global palette, the
// NETSCAPE2.0 loop extension, one image per frame inside the screen, frame delays that add up
// to frames / fps, the trailer. And its bad input: --fps above 50, an unwritable file.
#include <unistd.h>

#include <cstdint>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "run_crawler.hpp"

namespace {

namespace fs = std::filesystem;
// A folder of this process: output folders must start empty (the output-folder policy)
const fs::path kWork =
    fs::path(CRAWLER_BINARY_DIR) / "cli_gif_test" / std::to_string(::getpid());

class RemoveWork : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(kWork); }
};
const auto* const kRemoveWork = ::testing::AddGlobalTestEnvironment(new RemoveWork);

using crawler::testing::Outcome;

// CRAWLER_EXE with `args` in the source folder (for its relative robots/ and assets/ paths).
Outcome crawler(const std::vector<std::string>& args) {
  fs::create_directories(kWork);
  crawler::testing::Invocation run;
  run.args = args;
  run.cwd = CRAWLER_SOURCE_DIR;
  return crawler::testing::runCrawler(run);
}

struct Gif {
  int width = 0, height = 0, images = 0, loops = -1;
  bool global_palette = false, trailer = false;
  std::vector<int> delays;
  std::string error;  // first structural problem, "" when none
};

Gif parseGif(const std::vector<std::uint8_t>& b) {
  Gif g;
  std::size_t p = 0;
  auto need = [&](std::size_t n) { return p + n <= b.size(); };
  auto u16 = [&](std::size_t at) { return b[at] | (b[at + 1] << 8); };
  auto subBlocks = [&]() {  // skips data sub-blocks up to the terminator
    while (need(1) && b[p] != 0) p += 1 + b[p];
    if (!need(1)) return false;
    ++p;
    return true;
  };
  if (b.size() < 13 || std::string(b.begin(), b.begin() + 6) != "GIF89a") {
    g.error = "no GIF89a header";
    return g;
  }
  g.width = u16(6), g.height = u16(8);
  const int flags = b[10];
  p = 13;
  if (flags & 0x80) {
    g.global_palette = true;
    p += 3u * (1u << ((flags & 7) + 1));
  }
  while (need(1)) {
    const int kind = b[p++];
    if (kind == 0x3B) {
      g.trailer = p == b.size();
      return g;
    }
    if (kind == 0x21) {
      if (!need(1)) break;
      const int label = b[p++];
      if (label == 0xF9 && need(6) && b[p] == 4) g.delays.push_back(u16(p + 2));
      if (label == 0xFF && need(16) && b[p] == 11 &&
          std::string(b.begin() + static_cast<long>(p) + 1, b.begin() + static_cast<long>(p) + 12) == "NETSCAPE2.0" &&
          b[p + 12] == 3 && b[p + 13] == 1)
        g.loops = u16(p + 14);
      if (!subBlocks()) break;
    } else if (kind == 0x2C) {
      if (!need(10)) break;
      const int x = u16(p), y = u16(p + 2), w = u16(p + 4), h = u16(p + 6), f = b[p + 8];
      if (x + w > g.width || y + h > g.height || w < 1 || h < 1) g.error = "image outside the screen";
      p += 9;
      if (f & 0x80) p += 3u * (1u << ((f & 7) + 1));
      ++p;  // LZW minimum code size
      if (!subBlocks()) break;
      ++g.images;
    } else {
      g.error = "unknown block";
      return g;
    }
  }
  if (g.error.empty()) g.error = "truncated";
  return g;
}

std::vector<std::uint8_t> slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(CliGif, WritesALoopingAnimationAtTheFrameRate) {
  const fs::path gif = kWork / "walk.gif";
  fs::remove(gif);
  const Outcome r = crawler({"render", "--urdf", "robots/crawler.urdf", "--gait",
                             "assets/gaits/crawler-fast.gait", "--frames", "45", "--fps", "30",
                             "--width", "64", "--height", "48", "--samples", "1", "--out",
                             (kWork / "frames").string(), "--gif", gif.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const Gif g = parseGif(slurp(gif));
  EXPECT_EQ(g.error, "");
  EXPECT_EQ(g.width, 64);
  EXPECT_EQ(g.height, 48);
  EXPECT_TRUE(g.global_palette);
  EXPECT_EQ(g.loops, 0);  // forever
  EXPECT_EQ(g.images, 45);
  ASSERT_EQ(g.delays.size(), 45u);
  int sum = 0;
  for (int d : g.delays) {
    EXPECT_TRUE(d == 3 || d == 4) << d;
    sum += d;
  }
  EXPECT_EQ(sum, 150);  // 45 frames at 30 fps = 1.5 s
  EXPECT_TRUE(g.trailer);
  EXPECT_FALSE(fs::exists(gif.string() + ".tmp"));
}

TEST(CliGif, BadInputIsOneLineAndExitTwoAnUnwritableGifExitOne) {
  // a GIF that cannot be created is an output lost (core::AtomicFile: exit 1 with the system's
  // reason), as for every other output file; a bad flag is exit 2
  using Args = std::vector<std::string>;
  for (const auto& [args, words, code] : std::vector<std::tuple<Args, std::string, int>>{
           {{"--fps", "60", "--gif", (kWork / "fast.gif").string()}, "--fps <= 50", 2},
           {{"--gif", "/no/such/dir/a.gif"}, "/no/such/dir/a.gif: cannot create", 1}}) {
    Args all{"render", "--urdf", "robots/crawler.urdf", "--frames", "2", "--width", "32",
             "--height", "32", "--samples", "1", "--out", (kWork / "bad").string()};
    all.insert(all.end(), args.begin(), args.end());
    const Outcome r = crawler(all);
    EXPECT_EQ(r.code, code) << args[0] << " " << args[1];
    EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;  // one line
  }
}

}  // namespace
