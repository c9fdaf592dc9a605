// Figures through gnuplot (Debian's gnuplot-nox): the data files are written first, so a
// machine without gnuplot still has every number; plotting then says what is missing.
#pragma once

#include <string>

namespace crawler::experiment {

bool gnuplotAvailable();
// Runs `script` (gnuplot commands) in folder `dir`; the script must `set output` to
// OUTPUT.tmp, which is checked to be a complete PNG and written to `output` atomically. Returns
// "" or why it could not draw (gnuplot is not installed: the data files stand, the command
// goes on); throws core::OutputFileError when gnuplot failed or the image could not be written
// whole (a full disk): an output lost, as for any other file (exit 1).

std::string runGnuplot(const std::string& dir, const std::string& script_name,
                       const std::string& script, const std::string& output);
// `bytes` are a whole PNG file: the signature, then well-formed chunks ending with IEND.
bool completePng(const std::string& bytes);

}  // namespace crawler::experiment
