#include "crawler/core/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace crawler::core {

namespace fs = std::filesystem;

std::uintmax_t checkInputFile(const std::string& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st))
    throw InputFileError(std::string("cannot open: ") +
                         std::strerror(ec ? ec.value() : ENOENT));
  if (fs::is_directory(st)) throw InputFileError("is a folder, not a file");
  if (!fs::is_regular_file(st))
    throw InputFileError("is not a regular file (a FIFO, a device or a socket)");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputFileError("cannot read its size: " + ec.message());
  if (size > max_bytes)
    throw InputFileError("too large (" + std::to_string(size) + " bytes, limit " +
                         std::to_string(max_bytes) + ")");
  return size;
}

std::string readInputFile(const std::string& path, std::uintmax_t max_bytes) {
  const std::uintmax_t size = checkInputFile(path, max_bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputFileError(std::string("cannot open: ") + std::strerror(errno));
  std::string text;
  text.resize(static_cast<std::size_t>(size));
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size)
    throw InputFileError("read error (it changed while being read?)");
  return text;
}

}  // namespace crawler::core
