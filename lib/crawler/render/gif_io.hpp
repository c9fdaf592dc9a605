// Animated GIF output with giflib: RGB frames (render::Image) quantised to one fixed palette,
// looping forever, each frame shown for a delay in 1/100 s.
//
// Palette: a 6 x 7 x 6 colour cube (252 colours: six levels of red and blue, seven of green, to
// which the eye is most sensitive) with 4 x 4 ordered (Bayer) dithering, so gradients (the sky,
// shading) do not band. One fixed palette for every frame: a pixel that does not change keeps
// its index, and each frame after the first stores only the rectangle that changed since the
// previous one (the rest is kept: disposal "do not dispose"); with a fixed camera that is the
// robot alone.
//
// Frame rate: GIF delays are whole hundredths of a second, so frame i is shown for
// round(100 (i+1) / fps) - round(100 i / fps) cs: at 30 fps the delays run 3, 4, 3, 3, 4, 3, ...
// and the animation's total length equals frames / fps to within 1/100 s. maxGifFps (50): browsers
// show delays under 2 cs as 10 cs, so faster rates cannot play at their rate.
//
// Every failure throws RenderError with one line naming the file and the problem.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "crawler/render/image.hpp"
#include "crawler/render/png_io.hpp"

namespace crawler::render {

constexpr double kMaxGifFps = 50.0;

// Delay of frame `index` [1/100 s] at `fps` frames per second (see above).
int gifDelayCentiseconds(std::size_t index, double fps);

// The palette index of each pixel (width*height bytes, row 0 on top), dithered.
std::vector<std::uint8_t> quantiseToGifPalette(const Image& image);
// The 252 palette colours (r, g, b), in index order.
std::vector<Rgb> gifPalette();

class GifWriter {
 public:
  // Opens PATH.tmp for frames of width x height at `fps`; finish() renames it to PATH. The
  // bytes go through core::AtomicFile, the program's one atomic write: a file that cannot be
  // created or written (a missing folder, a full disk) is a core::OutputFileError with the
  // system's reason, a failure inside giflib a RenderError.
  GifWriter(std::string path, int width, int height, double fps);
  ~GifWriter();  // without finish(): closes and removes PATH.tmp
  GifWriter(const GifWriter&) = delete;
  GifWriter& operator=(const GifWriter&) = delete;

  void add(const Image& frame);  // std::invalid_argument when its size differs
  void finish();                 // at least one frame; then the file is complete
  std::size_t frames() const { return frames_; }

  struct Impl;  // opaque (giflib's output function reaches it)

 private:
  [[noreturn]] void fail(const std::string& giflib_message);
  std::unique_ptr<Impl> impl_;
  std::string path_;
  int width_, height_;
  double fps_;
  std::size_t frames_ = 0;
};

// All frames at once.
void writeGif(const std::string& path, const std::vector<Image>& frames, double fps);

}  // namespace crawler::render
