#include "crawler/render/gif_io.hpp"

#include <gif_lib.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string_view>

#include "crawler/core/output_file.hpp"

namespace crawler::render {

namespace {

constexpr int kR = 6, kG = 7, kB = 6;  // levels per channel: 252 colours
// 4 x 4 Bayer matrix, thresholds (k + 0.5) / 16 - 0.5 in units of one level step.
constexpr int kBayer[4][4] = {{0, 8, 2, 10}, {12, 4, 14, 6}, {3, 11, 1, 9}, {15, 7, 13, 5}};

int level(std::uint8_t v, int levels, double dither) {
  const double x = v / 255.0 * (levels - 1) + dither;
  return std::clamp(static_cast<int>(std::lround(x)), 0, levels - 1);
}

std::string gifError(const std::string& path, int code) {
  return path + ": GIF: " + (GifErrorString(code) ? GifErrorString(code) : "unknown error");
}

}  // namespace

int gifDelayCentiseconds(std::size_t index, double fps) {
  const auto at = [fps](std::size_t i) {
    return std::llround(100.0 * static_cast<double>(i) / fps);
  };
  return static_cast<int>(at(index + 1) - at(index));
}

std::vector<Rgb> gifPalette() {
  std::vector<Rgb> p;
  for (int r = 0; r < kR; ++r)
    for (int g = 0; g < kG; ++g)
      for (int b = 0; b < kB; ++b)
        p.push_back({static_cast<std::uint8_t>(std::lround(255.0 * r / (kR - 1))),
                     static_cast<std::uint8_t>(std::lround(255.0 * g / (kG - 1))),
                     static_cast<std::uint8_t>(std::lround(255.0 * b / (kB - 1)))});
  return p;
}

std::vector<std::uint8_t> quantiseToGifPalette(const Image& image) {
  std::vector<std::uint8_t> idx(static_cast<std::size_t>(image.width) *
                                static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* p = image.row(y);
    for (int x = 0; x < image.width; ++x, p += 3) {
      const double d = (kBayer[y & 3][x & 3] + 0.5) / 16.0 - 0.5;
      const int r = level(p[0], kR, d), g = level(p[1], kG, d), b = level(p[2], kB, d);
      idx[static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
          static_cast<std::size_t>(x)] = static_cast<std::uint8_t>((r * kG + g) * kB + b);
    }
  }
  return idx;
}

struct GifWriter::Impl {
  GifFileType* gif = nullptr;
  std::unique_ptr<core::AtomicFile> file;  // PATH.tmp until finish() (the one atomic write)
  std::string error;                       // why the last write to `file` failed
  std::vector<std::uint8_t> previous;      // palette indices of the last frame
};

namespace {

// giflib's output function: the bytes go to the AtomicFile; a failed write is kept and reported
// to giflib as a short write (it then fails the call, and the error is thrown as it was).
int writeToFile(GifFileType* gif, const GifByteType* data, int n) {
  auto* impl = static_cast<GifWriter::Impl*>(gif->UserData);
  try {
    impl->file->write(std::string_view(reinterpret_cast<const char*>(data),
                                       static_cast<std::size_t>(n)));
    return n;
  } catch (const core::OutputFileError& e) {
    impl->error = e.what();
    return 0;
  }
}

}  // namespace

void GifWriter::fail(const std::string& giflib_message) {
  if (!impl_->error.empty()) throw core::OutputFileError(impl_->error);  // the disk's reason
  throw RenderError(giflib_message);
}

GifWriter::GifWriter(std::string path, int width, int height, double fps)
    : impl_(std::make_unique<Impl>()), path_(std::move(path)), width_(width), height_(height),
      fps_(fps) {
  if (width < 1 || height < 1 || width > 65535 || height > 65535)
    throw std::invalid_argument("GifWriter: size out of [1, 65535]");
  if (!(fps > 0.0 && fps <= kMaxGifFps))
    throw std::invalid_argument("GifWriter: fps out of (0, 50]");
  impl_->file = std::make_unique<core::AtomicFile>(path_);  // OutputFileError: cannot create
  int err = 0;
  impl_->gif = EGifOpen(impl_.get(), writeToFile, &err);
  if (!impl_->gif) throw RenderError(gifError(path_, err));
  EGifSetGifVersion(impl_->gif, true);
  const std::vector<Rgb> colours = gifPalette();
  ColorMapObject* map = GifMakeMapObject(256, nullptr);
  if (!map) throw RenderError(path_ + ": out of memory");
  for (int i = 0; i < 256; ++i) {
    const Rgb c = i < static_cast<int>(colours.size()) ? colours[static_cast<std::size_t>(i)]
                                                        : Rgb{0, 0, 0};
    map->Colors[i] = {c[0], c[1], c[2]};
  }
  const int ok = EGifPutScreenDesc(impl_->gif, width, height, 8, 0, map);
  GifFreeMapObject(map);
  // NETSCAPE2.0 application extension: loop forever (count 0).
  static const unsigned char loop[3] = {1, 0, 0};
  if (ok == GIF_ERROR || EGifPutExtensionLeader(impl_->gif, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
      EGifPutExtensionBlock(impl_->gif, 11, "NETSCAPE2.0") == GIF_ERROR ||
      EGifPutExtensionBlock(impl_->gif, 3, loop) == GIF_ERROR ||
      EGifPutExtensionTrailer(impl_->gif) == GIF_ERROR)
    fail(gifError(path_, impl_->gif->Error));
}

GifWriter::~GifWriter() {
  if (impl_ && impl_->gif) {
    int err = 0;
    EGifCloseFile(impl_->gif, &err);  // its last bytes go to PATH.tmp, which file removes
  }
}

void GifWriter::add(const Image& frame) {
  if (frame.width != width_ || frame.height != height_)
    throw std::invalid_argument("GifWriter: frame size differs from the animation's");
  std::vector<std::uint8_t> idx = quantiseToGifPalette(frame);
  const auto w = static_cast<std::size_t>(width_);
  // The rectangle that changed since the previous frame (all of the first one).
  int x0 = 0, y0 = 0, x1 = width_ - 1, y1 = height_ - 1;
  if (!impl_->previous.empty()) {
    x0 = width_, y0 = height_, x1 = -1, y1 = -1;
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) {
        const std::size_t k = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
        if (idx[k] == impl_->previous[k]) continue;
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
    if (x1 < 0) x0 = y0 = x1 = y1 = 0;  // nothing changed: one pixel, shown for the delay
  }
  const int delay = gifDelayCentiseconds(frames_, fps_);
  // Graphics control extension: disposal 1 (keep the frame), delay, no transparency.
  const unsigned char gce[4] = {0x04, static_cast<unsigned char>(delay & 0xff),
                                static_cast<unsigned char>(delay >> 8), 0};
  GifFileType* gif = impl_->gif;
  if (EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, 4, gce) == GIF_ERROR ||
      EGifPutImageDesc(gif, x0, y0, x1 - x0 + 1, y1 - y0 + 1, false, nullptr) == GIF_ERROR)
    fail(gifError(path_, gif->Error));
  for (int y = y0; y <= y1; ++y)
    if (EGifPutLine(gif, idx.data() + static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x0),
                    x1 - x0 + 1) == GIF_ERROR)
      fail(gifError(path_, gif->Error));
  impl_->previous = std::move(idx);
  ++frames_;
}

void GifWriter::finish() {
  if (!impl_->gif) throw RenderError(path_ + ": GIF already finished");
  if (frames_ == 0) throw RenderError(path_ + ": GIF has no frames");
  int err = 0;
  GifFileType* gif = impl_->gif;
  impl_->gif = nullptr;
  if (EGifCloseFile(gif, &err) == GIF_ERROR) fail(gifError(path_, err));
  impl_->file->commit();  // OutputFileError naming the system's reason
}

void writeGif(const std::string& path, const std::vector<Image>& frames, double fps) {
  if (frames.empty()) throw RenderError(path + ": GIF has no frames");
  GifWriter w(path, frames.front().width, frames.front().height, fps);
  for (const Image& f : frames) w.add(f);
  w.finish();
}

}  // namespace crawler::render
