#include "crawler/learn/curve.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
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
         "ess_mean,ess_min";
}

std::string curveCsvRow(const Record& r) {
  return std::to_string(r.env_steps) + "," + num(r.eval_mean) + "," + num(r.eval_std) + "," +
         std::to_string(r.eval_env_steps) + "," + std::to_string(r.iteration) + "," +
         num(r.best_value) + "," + num(r.population_mean) + "," + num(r.ess_mean) + "," +
         num(r.ess_min);
}

void writeCurveCsv(std::ostream& out, const std::vector<Record>& records) {
  out << curveCsvHeader() << "\n";
  for (const Record& r : records) out << curveCsvRow(r) << "\n";
}

void writeCurveCsvFile(const std::string& path, const std::vector<Record>& records) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    if (!f) throw std::runtime_error(tmp + ": cannot open for writing");
    writeCurveCsv(f, records);
    f.flush();
    if (!f) throw std::runtime_error(tmp + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot rename the temporary file into place");
}

}  // namespace crawler::learn
