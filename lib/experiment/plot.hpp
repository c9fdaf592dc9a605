// Figures through gnuplot (Debian's gnuplot-nox): the data files are written first, so a
// machine without gnuplot still has every number; plotting then says what is missing.
#pragma once

#include <string>

namespace crawler::experiment {

bool gnuplotAvailable();
// Runs `script` (gnuplot commands) in folder `dir`; returns "" or the reason it failed.
std::string runGnuplot(const std::string& dir, const std::string& script_name,
                       const std::string& script);

}  // namespace crawler::experiment
