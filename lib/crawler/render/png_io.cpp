#include "crawler/render/png_io.hpp"

#include <png.h>
#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <string_view>
#include <utility>

#include "crawler/core/output_file.hpp"

namespace crawler::render {

void PngOptions::validate() const {
  if (compression_level < 0 || compression_level > 9)
    throw std::invalid_argument("PngOptions.compression_level must be in 0..9, got " +
                                std::to_string(compression_level));
}

namespace {

struct EncodeState {
  std::vector<std::uint8_t>* out;
  char message[256];
};

extern "C" void pngErrorFn(png_structp png, png_const_charp msg) {
  auto* st = static_cast<EncodeState*>(png_get_error_ptr(png));
  std::snprintf(st->message, sizeof st->message, "%s", msg ? msg : "libpng error");
  png_longjmp(png, 1);
}
extern "C" void pngWarningFn(png_structp, png_const_charp) {}

extern "C" void pngWriteFn(png_structp png, png_bytep data, png_size_t length) {
  auto* st = static_cast<EncodeState*>(png_get_io_ptr(png));
  try {
    st->out->insert(st->out->end(), data, data + length);
  } catch (const std::bad_alloc&) {
    png_error(png, "out of memory");
  }
}
extern "C" void pngFlushFn(png_structp) {}

int filterFlags(PngOptions::Filter f) {
  switch (f) {
    case PngOptions::Filter::None:
      return PNG_FILTER_NONE;
    case PngOptions::Filter::Sub:
      return PNG_FILTER_SUB;
    case PngOptions::Filter::Up:
      return PNG_FILTER_UP;
    case PngOptions::Filter::Paeth:
      return PNG_FILTER_PAETH;
    case PngOptions::Filter::Adaptive:
      return PNG_ALL_FILTERS;
  }
  return PNG_FILTER_SUB;
}

int zlibStrategy(PngOptions::Strategy s) {
  switch (s) {
    case PngOptions::Strategy::Default:
      return Z_DEFAULT_STRATEGY;
    case PngOptions::Strategy::Filtered:
      return Z_FILTERED;
    case PngOptions::Strategy::Rle:
      return Z_RLE;
    case PngOptions::Strategy::HuffmanOnly:
      return Z_HUFFMAN_ONLY;
  }
  return Z_DEFAULT_STRATEGY;
}

// Only trivially destructible locals live here: libpng reports errors by longjmp.
bool encodeRaw(const Image& image, int level, int filters, int strategy, EncodeState* st) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, st, pngErrorFn, pngWarningFn);
  if (!png) {
    std::snprintf(st->message, sizeof st->message, "cannot create libpng write struct");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(st->message, sizeof st->message, "cannot create libpng info struct");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, st, pngWriteFn, pngFlushFn);
  png_set_compression_level(png, level);
  png_set_compression_strategy(png, strategy);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, filters);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) png_write_row(png, image.row(y));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::vector<std::uint8_t> encodePng(const Image& image, const PngOptions& options) {
  options.validate();
  if (image.empty()) throw RenderError("encodePng: empty image");
  if (image.rgb.size() != image.rowBytes() * static_cast<std::size_t>(image.height))
    throw RenderError("encodePng: pixel buffer does not match " + std::to_string(image.width) +
                      "x" + std::to_string(image.height));
  std::vector<std::uint8_t> out;
  out.reserve(image.rgb.size() / 4);
  EncodeState st{&out, {0}};
  if (!encodeRaw(image, options.compression_level, filterFlags(options.filter),
                 zlibStrategy(options.strategy), &st))
    throw RenderError(std::string("PNG encoding failed: ") + st.message);
  return out;
}

void writePng(const std::string& path, const Image& image, const PngOptions& options) {
  // Encoded, then written atomically (core::writeFileAtomic): a killed render never leaves a
  // truncated PNG, a full disk leaves no PATH.tmp.
  std::vector<std::uint8_t> bytes;
  try {
    bytes = encodePng(image, options);
  } catch (const RenderError& e) {
    throw RenderError(path + ": " + e.what());
  }
  core::writeFileAtomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()),
                                               bytes.size()));
}

Image readPng(const std::string& path) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str()))
    throw RenderError(path + ": cannot read PNG: " + img.message);
  img.format = PNG_FORMAT_RGB;
  Image out(static_cast<int>(img.width), static_cast<int>(img.height));
  if (!png_image_finish_read(&img, nullptr, out.rgb.data(), 0, nullptr)) {
    const std::string msg = img.message;
    png_image_free(&img);
    throw RenderError(path + ": cannot decode PNG: " + msg);
  }
  return out;
}

PngWriteQueue::PngWriteQueue(PngOptions options, int threads, std::size_t max_pending)
    : options_(options), max_pending_(max_pending == 0 ? 1 : max_pending) {
  options_.validate();
  if (threads < 1) throw std::invalid_argument("PngWriteQueue: threads must be >= 1");
  for (int i = 0; i < threads; ++i) workers_.emplace_back([this] { run(); });
}

PngWriteQueue::~PngWriteQueue() {
  stop();
}

void PngWriteQueue::stop() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    idle_cv_.wait(lock, [this] { return jobs_.empty() && busy_ == 0; });
    stopping_ = true;
  }
  work_cv_.notify_all();
  for (std::thread& t : workers_)
    if (t.joinable()) t.join();
}

void PngWriteQueue::push(std::string path, Image image) {
  std::unique_lock<std::mutex> lock(mutex_);
  space_cv_.wait(lock, [this] { return jobs_.size() < max_pending_ || error_; });
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  jobs_.push_back(Job{std::move(path), std::move(image)});
  lock.unlock();
  work_cv_.notify_one();
}

void PngWriteQueue::finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_cv_.wait(lock, [this] { return jobs_.empty() && busy_ == 0; });
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

std::size_t PngWriteQueue::written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

void PngWriteQueue::run() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_cv_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      if (jobs_.empty()) return;
      job = std::move(jobs_.front());
      jobs_.pop_front();
      ++busy_;
    }
    space_cv_.notify_one();
    std::exception_ptr err;
    try {
      writePng(job.path, job.image, options_);
    } catch (...) {
      err = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
      if (err && !error_) error_ = err;
      if (!err) ++written_;
      if (error_) jobs_.clear();  // later files would not be complete anyway
    }
    space_cv_.notify_all();
    idle_cv_.notify_all();
  }
}

}  // namespace crawler::render
