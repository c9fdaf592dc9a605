// Figures through gnuplot (Debian's gnuplot-nox): the data files are written first, so a
// machine without gnuplot still has every number; plotting then says what is missing.
#pragma once

#include <string>

namespace crawler::experiment {

bool gnuplotAvailable();
// Runs `script` (gnuplot commands) in folder `dir`; the script must `set output` to
// OUTPUT.tmp, which is renamed to `output` on success. Returns "" or the reason it failed.
std::string runGnuplot(const std::string& dir, const std::string& script_name,
                       const std::string& script, const std::string& output);

}  // namespace crawler::experiment
