#include "crawler/render/png_io.hpp"

#include "crawler/core/output_file.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace crawler::render {
namespace {

namespace fs = std::filesystem;

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("crawler_render_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Image pattern(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      img.set(x, y,
              {static_cast<std::uint8_t>(x * 7), static_cast<std::uint8_t>(y * 13),
               static_cast<std::uint8_t>((x ^ y) * 3)});
  return img;
}

TEST(Png, RoundTripKeepsSizeAndPixelsTopDown) {
  const fs::path d = tempDir("roundtrip");
  const Image img = pattern(37, 21);  // odd sizes: no row padding assumptions
  for (auto filter : {PngOptions::Filter::None, PngOptions::Filter::Sub, PngOptions::Filter::Up,
                      PngOptions::Filter::Paeth, PngOptions::Filter::Adaptive}) {
    PngOptions o;
    o.filter = filter;
    const std::string path = (d / "p.png").string();
    writePng(path, img, o);
    const Image back = readPng(path);
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.height, 21);
    EXPECT_TRUE(back == img);
  }
  // Row 0 is the top: the first bytes after decoding are pixel (0, 0).
  const Image back = readPng((d / "p.png").string());
  EXPECT_EQ(back.at(0, 20)[1], static_cast<std::uint8_t>(20 * 13));
}

TEST(Png, WritesAtomicallyAndLeavesNoTemporary) {
  const fs::path d = tempDir("atomic");
  const std::string path = (d / "a.png").string();
  writePng(path, pattern(8, 8));
  writePng(path, pattern(5, 3));  // overwrite: the reader sees the old or the new file, whole
  EXPECT_EQ(readPng(path).width, 5);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(d)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
  // a failed encode (zero-sized image) leaves neither the file nor a temporary
  const std::string bad = (d / "bad.png").string();
  EXPECT_THROW(writePng(bad, Image()), RenderError);
  EXPECT_FALSE(fs::exists(bad));
  EXPECT_FALSE(fs::exists(bad + ".tmp"));
}

TEST(Png, BadOutputPathGivesClearError) {
  const std::string path = "/nonexistent_dir_for_crawler_test/frame.png";
  try {
    writePng(path, pattern(4, 4));
    FAIL() << "no error";
  } catch (const core::OutputFileError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("cannot create"), std::string::npos) << msg;
    EXPECT_NE(msg.find("No such file or directory"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(Png, ReadingNonPngNamesTheFile) {
  const fs::path d = tempDir("notpng");
  const std::string path = (d / "x.png").string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  std::fputs("not a png", f);
  std::fclose(f);
  try {
    readPng(path);
    FAIL();
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(Png, BadCompressionLevelNamesTheField) {
  PngOptions o;
  o.compression_level = 12;
  try {
    encodePng(pattern(2, 2), o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("compression_level"), std::string::npos);
  }
}

TEST(PngWriteQueue, WritesEveryFileAndReportsErrors) {
  const fs::path d = tempDir("queue");
  {
    PngWriteQueue q(PngOptions{}, 2, 2);
    for (int i = 0; i < 6; ++i)
      q.push((d / ("f" + std::to_string(i) + ".png")).string(), pattern(16 + i, 8));
    q.finish();
    EXPECT_EQ(q.written(), 6u);
  }
  for (int i = 0; i < 6; ++i) {
    const Image back = readPng((d / ("f" + std::to_string(i) + ".png")).string());
    EXPECT_EQ(back.width, 16 + i);
    EXPECT_TRUE(back == pattern(16 + i, 8));
  }
  PngWriteQueue q;
  q.push("/nonexistent_dir_for_crawler_test/a.png", pattern(4, 4));
  EXPECT_THROW(q.finish(), core::OutputFileError);
  q.finish();  // the error is reported once
}

}  // namespace
}  // namespace crawler::render
