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

std::string curveCsvHeader(const MethodInfo& method) {
  const std::vector<DiagnosticColumn> columns = diagnosticColumns(method);
  std::string h = "env_steps,eval_mean,eval_std,eval_env_steps,iteration,best_value";
  for (std::size_t k = 0; k < kSharedDiagnostics; ++k) h += "," + columns[k].name;
  h += ",episodes,faulted_episodes,eval_faulted,fell_episodes,eval_fell";
  for (std::size_t k = kSharedDiagnostics; k < columns.size(); ++k) h += "," + columns[k].name;
  return h;
}

// A count is a whole double below 2^53: "%.17g" prints it as std::to_string does ("600").
std::string curveCsvRow(const Record& r) {
  std::string row = std::to_string(r.env_steps) + "," + num(r.eval_mean) + "," +
                    num(r.eval_std) + "," + std::to_string(r.eval_env_steps) + "," +
                    std::to_string(r.iteration) + "," + num(r.best_value);
  const std::size_t n = r.diagnostics.size();
  for (std::size_t k = 0; k < kSharedDiagnostics && k < n; ++k) row += "," + num(r.diagnostics[k]);
  row += "," + std::to_string(r.episodes) + "," + std::to_string(r.faulted_episodes) + "," +
         std::to_string(r.eval_faulted) + "," + std::to_string(r.fell_episodes) + "," +
         std::to_string(r.eval_fell);
  for (std::size_t k = kSharedDiagnostics; k < n; ++k) row += "," + num(r.diagnostics[k]);
  return row;
}

void writeCurveCsv(std::ostream& out, const std::vector<Record>& records,
                   const MethodInfo& method) {
  out << curveCsvHeader(method) << "\n";
  for (const Record& r : records) out << curveCsvRow(r) << "\n";
}

void writeCurveCsvFile(const std::string& path, const std::vector<Record>& records,
                       const MethodInfo& method) {
  std::ostringstream text;
  writeCurveCsv(text, records, method);
  core::writeFileAtomic(path, text.str());
}

}  // namespace crawler::learn
