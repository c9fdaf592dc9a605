#include "crawler/experiment/plot.hpp"

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "crawler/core/output_file.hpp"
#include "crawler/core/output_manifest.hpp"

namespace crawler::experiment {

bool gnuplotAvailable() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

std::string runGnuplot(const std::string& dir, const std::string& script_name,
                       const std::string& script, const std::string& output) {
  const std::filesystem::path path = std::filesystem::path(dir) / script_name;
  try {
    core::writeFileAtomic(path.string(), script);
  } catch (const core::OutputFileError& e) {
    return e.what();
  }
  if (!gnuplotAvailable()) return "gnuplot is not installed (apt-get install gnuplot-nox)";
  const std::string cmd = "cd '" + dir + "' && gnuplot '" + script_name + "' 2>'" + script_name + ".log'";
  // The script writes OUTPUT.tmp; renamed only once gnuplot succeeded (never a half-drawn PNG).
  std::error_code ec;
  const std::filesystem::path png = std::filesystem::path(dir) / output;
  try {
    core::noteOutput(png);  // gnuplot writes PNG.tmp: both in the folder's manifest first
    core::noteOutput(path.string() + ".log");
  } catch (const core::OutputFileError& e) {
    return e.what();
  }
  const std::string tmp = png.string() + ".tmp";
  if (std::system(cmd.c_str()) != 0) {  // a figure lost: as any output not written
    std::filesystem::remove(tmp, ec);
    std::string first;
    std::ifstream log(path.string() + ".log");
    std::getline(log, first);
    throw core::OutputFileError(png.string() + ": gnuplot failed" +
                                (first.empty() ? std::string() : " (" + first + ")") + ", see " +
                                path.string() + ".log");
  }
  // gnuplot does not check its writes: on a full disk it exits 0 with a truncated PNG. The
  // image is checked whole (signature, then chunks up to IEND at the very end) and written
  // again through writeFileAtomic, whose every write is checked.
  std::string bytes;
  {
    std::ifstream in(tmp, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::filesystem::remove(tmp, ec);
  if (!completePng(bytes))
    throw core::OutputFileError(png.string() + ": gnuplot wrote an incomplete PNG (" +
                                std::to_string(bytes.size()) +
                                " bytes; is the disk full?), see " + path.string() + ".log");
  core::writeFileAtomic(png.string(), bytes);
  return "";
}

bool completePng(const std::string& b) {
  static const char kSignature[] = "\x89PNG\r\n\x1a\n";
  if (b.size() < 8 || b.compare(0, 8, kSignature, 8) != 0) return false;
  std::size_t at = 8;
  while (at + 12 <= b.size()) {  // length (4), type (4), data, CRC (4)
    const auto u = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(b[i])); };
    const std::uint32_t length = u(at) << 24 | u(at + 1) << 16 | u(at + 2) << 8 | u(at + 3);
    const std::string type = b.substr(at + 4, 4);
    if (length > b.size() - at - 12) return false;
    at += 12 + length;
    if (type == "IEND") return at == b.size();
  }
  return false;
}

}  // namespace crawler::experiment
