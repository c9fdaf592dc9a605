#include "crawler/render/image.hpp"

#include <gtest/gtest.h>

namespace crawler::render {
namespace {

TEST(Filmstrip, PlacesFramesSideBySideWithGaps) {
  const Image a(10, 6, {255, 0, 0}), b(10, 6, {0, 255, 0}), c(10, 6, {0, 0, 255});
  FilmstripOptions o;
  o.gap = 2;
  o.background = {9, 9, 9};
  const Image s = composeFilmstrip({a, b, c}, o);
  EXPECT_EQ(s.width, 3 * 10 + 4 * 2);
  EXPECT_EQ(s.height, 6 + 2 * 2);
  EXPECT_EQ(s.at(0, 0), (Rgb{9, 9, 9}));
  EXPECT_EQ(s.at(2, 2), (Rgb{255, 0, 0}));
  EXPECT_EQ(s.at(11, 7), (Rgb{255, 0, 0}));
  EXPECT_EQ(s.at(12, 7), (Rgb{9, 9, 9}));
  EXPECT_EQ(s.at(14, 2), (Rgb{0, 255, 0}));
  EXPECT_EQ(s.at(26, 7), (Rgb{0, 0, 255}));
}

TEST(Filmstrip, WrapsIntoRows) {
  const Image a(4, 4, {1, 2, 3});
  FilmstripOptions o;
  o.columns = 2;
  o.gap = 0;
  const Image s = composeFilmstrip({a, a, a}, o);
  EXPECT_EQ(s.width, 8);
  EXPECT_EQ(s.height, 8);
  EXPECT_EQ(s.at(5, 5), (Rgb{255, 255, 255}));  // the empty fourth cell
  EXPECT_EQ(s.at(1, 5), (Rgb{1, 2, 3}));
}

TEST(Filmstrip, RejectsMixedSizesAndNoFrames) {
  EXPECT_THROW(composeFilmstrip({}), std::invalid_argument);
  EXPECT_THROW(composeFilmstrip({Image(4, 4), Image(5, 4)}), std::invalid_argument);
}

TEST(Image, DownscaleAverages) {
  Image a(4, 2, {0, 0, 0});
  a.set(0, 0, {200, 100, 40});
  a.set(1, 1, {200, 100, 40});
  const Image d = downscale(a, 2);
  EXPECT_EQ(d.width, 2);
  EXPECT_EQ(d.height, 1);
  EXPECT_EQ(d.at(0, 0), (Rgb{100, 50, 20}));
  EXPECT_EQ(d.at(1, 0), (Rgb{0, 0, 0}));
  EXPECT_THROW(downscale(a, 3), std::invalid_argument);
}

TEST(Image, TextDrawsInsideItsBoxOnly) {
  Image a(60, 20, {0, 0, 0});
  drawText(a, 2, 3, "T 1.5S", 1, {255, 255, 255});
  int lit = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (a.at(x, y)[0] == 255) {
        ++lit;
        EXPECT_GE(x, 2);
        EXPECT_LT(x, 2 + textWidth("T 1.5S", 1));
        EXPECT_GE(y, 3);
        EXPECT_LT(y, 3 + textHeight(1));
      }
  EXPECT_GT(lit, 20);
  drawText(a, 55, 15, "clipped", 2, {1, 1, 1});  // no crash at the border
}

TEST(Image, AtChecksBounds) {
  const Image a(2, 2);
  EXPECT_THROW(a.at(2, 0), std::out_of_range);
  EXPECT_THROW(a.at(0, -1), std::out_of_range);
}

}  // namespace
}  // namespace crawler::render
