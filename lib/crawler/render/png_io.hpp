// PNG output and input with libpng, and a background writer so encoding overlaps rendering.
// Images are top-down RGB (render::Image). Every failure throws RenderError with one line that
// names the file and the problem.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "crawler/render/image.hpp"

namespace crawler::render {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PngOptions {
  // zlib level 0..9. Level 1 with the Sub filter encodes a 640x480 frame ~5x faster than
  // libpng's defaults (level 6, adaptive filters: 19.5 vs 3.9 ms CPU, bench/render) for a file
  // ~1.25x larger (80 vs 65 KiB): rendered frames are mostly flat colour and a checker texture,
  // which one cheap filter already predicts well.
  int compression_level = 1;
  enum class Filter { None, Sub, Up, Paeth, Adaptive } filter = Filter::Sub;
  enum class Strategy { Default, Filtered, Rle, HuffmanOnly } strategy = Strategy::Default;
  void validate() const;  // throws std::invalid_argument naming the field
};

std::vector<std::uint8_t> encodePng(const Image& image, const PngOptions& options = {});
// Atomic (core::writeFileAtomic): a killed process leaves no truncated PNG, a failed write no
// PATH.tmp; overwrites an existing file. Throws RenderError when encoding fails and
// core::OutputFileError (with the system's reason) when writing does.
void writePng(const std::string& path, const Image& image, const PngOptions& options = {});
// Any PNG (palette, grey, 16-bit, alpha composited on black) converted to 8-bit RGB.
Image readPng(const std::string& path);

// Encodes and writes PNGs on `threads` background threads. push() blocks while `max_pending`
// images wait, so memory stays bounded; the first failure is rethrown by the next push() or by
// finish(). Files are written in any order; each file is complete once finish() returns.
class PngWriteQueue {
 public:
  explicit PngWriteQueue(PngOptions options = {}, int threads = 1, std::size_t max_pending = 4);
  ~PngWriteQueue();  // waits for pending writes; errors not collected by finish() are dropped
  PngWriteQueue(const PngWriteQueue&) = delete;
  PngWriteQueue& operator=(const PngWriteQueue&) = delete;

  void push(std::string path, Image image);
  void finish();  // waits until every pushed image is written; rethrows the first error
  std::size_t written() const;

 private:
  struct Job {
    std::string path;
    Image image;
  };
  void run();
  void stop();

  PngOptions options_;
  std::size_t max_pending_;
  mutable std::mutex mutex_;
  std::condition_variable work_cv_, space_cv_, idle_cv_;
  std::deque<Job> jobs_;
  std::size_t busy_ = 0, written_ = 0;
  bool stopping_ = false;
  std::exception_ptr error_;
  std::vector<std::thread> workers_;
};

}  // namespace crawler::render
