// Image: an 8-bit RGB picture, rows top-down, and the small operations the render command needs
// on finished frames (filmstrip composition, box downscaling, pixel labels). Pure CPU code: no
// GL context needed.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace crawler::render {

using Rgb = std::array<std::uint8_t, 3>;

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // width*height*3 bytes, row 0 is the top row

  Image() = default;
  Image(int w, int h, Rgb fill = {0, 0, 0});
  bool empty() const { return width == 0 || height == 0; }
  Rgb at(int x, int y) const;  // x right, y down; throws std::out_of_range
  void set(int x, int y, Rgb c);
  std::uint8_t* row(int y) { return rgb.data() + static_cast<std::size_t>(y) * rowBytes(); }
  const std::uint8_t* row(int y) const {
    return rgb.data() + static_cast<std::size_t>(y) * rowBytes();
  }
  std::size_t rowBytes() const { return static_cast<std::size_t>(width) * 3; }
  bool operator==(const Image& o) const {
    return width == o.width && height == o.height && rgb == o.rgb;
  }
  bool operator!=(const Image& o) const { return !(*this == o); }
};

struct FilmstripOptions {
  int columns = 0;                // frames per row; 0 = all frames in one row
  int gap = 4;                    // [px] between frames and around the border
  Rgb background{255, 255, 255};  // colour of the gaps
};

// Several frames of equal size side by side (left to right, then top to bottom) in one image.
// Throws std::invalid_argument on no frames or frames of different sizes.
Image composeFilmstrip(const std::vector<Image>& frames, const FilmstripOptions& options = {});

// Box-filter downscale by an integer factor (width and height divisible by it).
Image downscale(const Image& image, int factor);

// Draws `text` with a built-in 5x7 pixel font (digits, a-z, A-Z as lower case, space and
// ".,:=+-_/()%"; other characters draw as a box) at (x, y) = top left, each font pixel a
// scale x scale square, on a plate of `plate` colour when plate_alpha > 0. Clipped to the image.
void drawText(Image& image, int x, int y, const std::string& text, int scale, Rgb colour,
              Rgb plate = {255, 255, 255}, double plate_alpha = 0.0);
// Width and height in pixels drawText would cover (without plate margin).
int textWidth(const std::string& text, int scale);
int textHeight(int scale);

}  // namespace crawler::render
