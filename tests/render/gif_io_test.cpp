// gif_io: the frame delays that keep the animation's rate, the palette and its dithering, and
// the files GifWriter refuses. The file format itself is checked through the program
// (tests/app/cli_gif_test.cpp), by a parser independent of giflib.
#include "crawler/render/gif_io.hpp"

#include "crawler/core/output_file.hpp"

#include <filesystem>
#include <numeric>

#include <gtest/gtest.h>

namespace crawler::render {
namespace {

TEST(GifDelay, FollowsTheFrameRateInHundredths) {
  int sum = 0;
  for (std::size_t i = 0; i < 30; ++i) {
    const int d = gifDelayCentiseconds(i, 30.0);
    EXPECT_TRUE(d == 3 || d == 4) << i;
    sum += d;
  }
  EXPECT_EQ(sum, 100);  // 30 frames at 30 fps: one second
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(gifDelayCentiseconds(i, 25.0), 4);
  EXPECT_EQ(gifDelayCentiseconds(0, 0.5), 200);
}

TEST(GifPalette, CubeWithExactCorners) {
  const std::vector<Rgb> p = gifPalette();
  ASSERT_EQ(p.size(), 252u);
  EXPECT_EQ(p.front(), (Rgb{0, 0, 0}));
  EXPECT_EQ(p.back(), (Rgb{255, 255, 255}));
  Image img(8, 8, {255, 255, 255});
  for (std::uint8_t v : quantiseToGifPalette(img)) EXPECT_EQ(v, 251);
  Image red(4, 4, {255, 0, 0});
  for (std::uint8_t v : quantiseToGifPalette(red)) EXPECT_EQ(p[v], (Rgb{255, 0, 0}));
}

TEST(GifPalette, DitheringKeepsTheMeanColour) {
  // a colour between two palette levels comes out as a mix whose mean is that colour
  for (int grey : {20, 77, 128, 201}) {
    Image img(16, 16, {static_cast<std::uint8_t>(grey), static_cast<std::uint8_t>(grey),
                       static_cast<std::uint8_t>(grey)});
    const std::vector<Rgb> p = gifPalette();
    double r = 0, g = 0;
    for (std::uint8_t v : quantiseToGifPalette(img)) r += p[v][0], g += p[v][1];
    EXPECT_NEAR(r / 256.0, grey, 4.0) << grey;
    EXPECT_NEAR(g / 256.0, grey, 4.0) << grey;
  }
}

TEST(GifWriter, RefusesBadPathsAndSizes) {
  EXPECT_THROW(GifWriter("/no/such/dir/a.gif", 8, 8, 30.0), core::OutputFileError);
  EXPECT_THROW(GifWriter("a.gif", 0, 8, 30.0), std::invalid_argument);
  EXPECT_THROW(GifWriter("a.gif", 8, 8, 60.0), std::invalid_argument);
  const std::string path = (std::filesystem::temp_directory_path() / "gif_io_test.gif").string();
  {
    GifWriter w(path, 8, 8, 30.0);
    EXPECT_THROW(w.add(Image(4, 4)), std::invalid_argument);
    EXPECT_THROW(w.finish(), RenderError);  // no frames
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));  // the unfinished file is removed
  writeGif(path, {Image(8, 8), Image(8, 8, {255, 0, 0})}, 30.0);
  EXPECT_TRUE(std::filesystem::exists(path));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace crawler::render
