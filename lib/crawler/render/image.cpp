#include "crawler/render/image.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <string>

namespace crawler::render {

Image::Image(int w, int h, Rgb fill) : width(w), height(h) {
  if (w < 0 || h < 0) throw std::invalid_argument("Image: negative size");
  rgb.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = fill[0];
    rgb[i + 1] = fill[1];
    rgb[i + 2] = fill[2];
  }
}

Rgb Image::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height)
    throw std::out_of_range("Image::at(" + std::to_string(x) + ", " + std::to_string(y) +
                            ") outside " + std::to_string(width) + "x" + std::to_string(height));
  const std::uint8_t* p = row(y) + static_cast<std::size_t>(x) * 3;
  return {p[0], p[1], p[2]};
}

void Image::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  std::uint8_t* p = row(y) + static_cast<std::size_t>(x) * 3;
  p[0] = c[0];
  p[1] = c[1];
  p[2] = c[2];
}

Image composeFilmstrip(const std::vector<Image>& frames, const FilmstripOptions& options) {
  if (frames.empty()) throw std::invalid_argument("composeFilmstrip: no frames");
  if (options.gap < 0) throw std::invalid_argument("composeFilmstrip: gap must be >= 0");
  if (options.columns < 0) throw std::invalid_argument("composeFilmstrip: columns must be >= 0");
  const int w = frames.front().width, h = frames.front().height;
  for (const Image& f : frames)
    if (f.width != w || f.height != h)
      throw std::invalid_argument("composeFilmstrip: frames differ in size (" + std::to_string(w) +
                                  "x" + std::to_string(h) + " vs " + std::to_string(f.width) + "x" +
                                  std::to_string(f.height) + ")");
  const int n = static_cast<int>(frames.size());
  const int cols = options.columns == 0 ? n : std::min(options.columns, n);
  const int rows = (n + cols - 1) / cols;
  const int g = options.gap;
  Image out(cols * w + (cols + 1) * g, rows * h + (rows + 1) * g, options.background);
  for (int i = 0; i < n; ++i) {
    const int x0 = g + (i % cols) * (w + g), y0 = g + (i / cols) * (h + g);
    for (int y = 0; y < h; ++y)
      std::copy_n(frames[static_cast<std::size_t>(i)].row(y), frames[0].rowBytes(),
                  out.row(y0 + y) + static_cast<std::size_t>(x0) * 3);
  }
  return out;
}

Image downscale(const Image& image, int factor) {
  if (factor < 1 || image.width % factor != 0 || image.height % factor != 0)
    throw std::invalid_argument("downscale: factor " + std::to_string(factor) +
                                " does not divide " + std::to_string(image.width) + "x" +
                                std::to_string(image.height));
  if (factor == 1) return image;
  Image out(image.width / factor, image.height / factor);
  const int area = factor * factor;
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int dy = 0; dy < factor; ++dy) {
          const std::uint8_t* p = image.row(y * factor + dy) + (x * factor) * 3 + c;
          for (int dx = 0; dx < factor; ++dx) sum += p[dx * 3];
        }
        out.row(y)[x * 3 + c] = static_cast<std::uint8_t>((sum + area / 2) / area);
      }
  return out;
}

namespace {

constexpr int kGlyphW = 5, kGlyphH = 7, kAdvance = 6;

struct Glyph {
  char c;
  std::uint8_t rows[kGlyphH];  // bit 4 is the leftmost column
};

// A classic 5x7 font; letters are capitals.
constexpr Glyph kFont[] = {
    {' ', {0, 0, 0, 0, 0, 0, 0}},
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'A', {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}},
    {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}},
    {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}},
    {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
    {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}},
    {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}},
    {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}},
    {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}},
    {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}},
    {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
    {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
    {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}},
    {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
    {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
};
constexpr Glyph kUnknown = {'?', {0x1F, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1F}};

const Glyph& glyphFor(char c) {
  const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  for (const Glyph& g : kFont)
    if (g.c == u) return g;
  return kUnknown;
}

}  // namespace

int textWidth(const std::string& text, int scale) {
  if (text.empty()) return 0;
  return (static_cast<int>(text.size()) * kAdvance - 1) * scale;
}
int textHeight(int scale) {
  return kGlyphH * scale;
}

void drawText(Image& image, int x, int y, const std::string& text, int scale, Rgb colour, Rgb plate,
              double plate_alpha) {
  if (scale < 1) throw std::invalid_argument("drawText: scale must be >= 1");
  if (plate_alpha > 0.0) {
    const double a = std::min(plate_alpha, 1.0);
    const int m = scale * 2;  // margin around the text
    for (int py = y - m; py < y + textHeight(scale) + m; ++py)
      for (int px = x - m; px < x + textWidth(text, scale) + m; ++px) {
        if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
        const Rgb o = image.at(px, py);
        Rgb b;
        for (int c = 0; c < 3; ++c)
          b[static_cast<std::size_t>(c)] =
              static_cast<std::uint8_t>(o[static_cast<std::size_t>(c)] * (1.0 - a) +
                                        plate[static_cast<std::size_t>(c)] * a + 0.5);
        image.set(px, py, b);
      }
  }
  for (std::size_t i = 0; i < text.size(); ++i) {
    const Glyph& g = glyphFor(text[i]);
    const int gx = x + static_cast<int>(i) * kAdvance * scale;
    for (int r = 0; r < kGlyphH; ++r)
      for (int col = 0; col < kGlyphW; ++col) {
        if (!(g.rows[r] & (1u << (kGlyphW - 1 - col)))) continue;
        for (int sy = 0; sy < scale; ++sy)
          for (int sx = 0; sx < scale; ++sx)
            image.set(gx + col * scale + sx, y + r * scale + sy, colour);
      }
  }
}

}  // namespace crawler::render
