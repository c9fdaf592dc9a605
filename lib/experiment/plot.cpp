#include "crawler/experiment/plot.hpp"

#include <cstdlib>
#include <filesystem>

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
  if (std::system(cmd.c_str()) != 0) {
    std::filesystem::remove(png.string() + ".tmp", ec);
    return "gnuplot failed, see " + path.string() + ".log";
  }
  std::filesystem::rename(png.string() + ".tmp", png, ec);
  if (ec) return "cannot rename " + png.string() + ".tmp: " + ec.message();
  return "";
}

}  // namespace crawler::experiment
