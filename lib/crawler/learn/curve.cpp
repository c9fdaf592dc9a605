#include "crawler/learn/curve.hpp"

#include "crawler/core/output_file.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace crawler::learn {

namespace {
std::string num(double v) {
  if (std::isnan(v)) return "nan";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace

std::string curveCsvHeader() {
  return "env_steps,eval_mean,eval_std,eval_env_steps,iteration,best_value,population_mean,"
         "ess_mean,ess_min,experience,guard_excluded,episodes,faulted_episodes,eval_faulted";
}

std::string curveCsvRow(const Record& r) {
  return std::to_string(r.env_steps) + "," + num(r.eval_mean) + "," + num(r.eval_std) + "," +
         std::to_string(r.eval_env_steps) + "," + std::to_string(r.iteration) + "," +
         num(r.best_value) + "," + num(r.population_mean) + "," + num(r.ess_mean) + "," +
         num(r.ess_min) + "," + std::to_string(r.experience) + "," +
         std::to_string(r.guard_excluded) + "," + std::to_string(r.episodes) + "," +
         std::to_string(r.faulted_episodes) + "," + std::to_string(r.eval_faulted);
}

void writeCurveCsv(std::ostream& out, const std::vector<Record>& records) {
  out << curveCsvHeader() << "\n";
  for (const Record& r : records) out << curveCsvRow(r) << "\n";
}

void writeCurveCsvFile(const std::string& path, const std::vector<Record>& records) {
  std::ostringstream text;
  writeCurveCsv(text, records);
  core::writeFileAtomic(path, text.str());
}

}  // namespace crawler::learn
