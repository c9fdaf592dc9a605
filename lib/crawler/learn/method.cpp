#include "crawler/learn/method.hpp"

#include <algorithm>
#include <cctype>
#include <deque>
#include <stdexcept>
#include <utility>

namespace crawler::learn {

#define CRAWLER_METHOD(f) MethodInfo f();
#include "methods/method_list.inc"
#undef CRAWLER_METHOD

namespace {

// A deque: registering a method never moves the others (findMethod's references stay valid).
std::deque<MethodInfo>& registry() {
  static std::deque<MethodInfo> all = {
#define CRAWLER_METHOD(f) f(),
#include "methods/method_list.inc"
#undef CRAWLER_METHOD
  };
  return all;
}

}  // namespace

const std::vector<DiagnosticColumn>& sharedDiagnostics() {
  static const std::vector<DiagnosticColumn> shared = {
      {"population_mean"}, {"ess_mean"}, {"ess_min"}, {"experience", 0.0}, {"guard_excluded", 0.0}};
  return shared;
}

std::vector<double> missingDiagnostics() {
  std::vector<double> out;
  for (const DiagnosticColumn& c : sharedDiagnostics()) out.push_back(c.missing);
  return out;
}

std::vector<DiagnosticColumn> diagnosticColumns(const MethodInfo& method) {
  std::vector<DiagnosticColumn> out = sharedDiagnostics();
  out.insert(out.end(), method.diagnostics.begin(), method.diagnostics.end());
  return out;
}

std::vector<double> diagnosticValues(const MethodInfo& method, const Diagnostics& given) {
  const std::vector<DiagnosticColumn> columns = diagnosticColumns(method);
  std::vector<double> out;
  for (const DiagnosticColumn& c : columns) out.push_back(c.missing);
  for (const Diagnostic& d : given) {
    std::size_t k = 0;
    while (k < columns.size() && columns[k].name != d.name) ++k;
    if (k == columns.size())
      throw std::logic_error("method " + method.name + " reports a diagnostic '" + d.name +
                             "' it does not declare (MethodInfo::diagnostics)");
    out[k] = d.value;
  }
  return out;
}

const std::deque<MethodInfo>& methods() {
  return registry();
}

void registerMethod(MethodInfo method) {
  if (method.name.empty()) throw std::invalid_argument("registerMethod: a method needs a name");
  if (!method.defaults || !method.make || !method.first_iteration_steps ||
      !method.describe_first_iteration)
    throw std::invalid_argument("registerMethod: method '" + method.name +
                                "' lacks defaults, make, first_iteration_steps or "
                                "describe_first_iteration");
  for (const MethodInfo& m : registry())
    if (m.name == method.name)
      throw std::invalid_argument("registerMethod: a method '" + method.name +
                                  "' is already registered");
  // the record's other columns (curve.csv), the shared diagnostics and the method's own
  std::vector<std::string> taken = {"env_steps", "eval_mean", "eval_std", "eval_env_steps",
                                    "iteration", "best_value", "episodes", "faulted_episodes",
                                    "eval_faulted", "fell_episodes", "eval_fell"};
  for (const DiagnosticColumn& c : sharedDiagnostics()) taken.push_back(c.name);
  for (const DiagnosticColumn& c : method.diagnostics) {
    const bool plain = !c.name.empty() && std::all_of(c.name.begin(), c.name.end(), [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
    });
    if (!plain || std::find(taken.begin(), taken.end(), c.name) != taken.end())
      throw std::invalid_argument("registerMethod: method '" + method.name +
                                  "' declares a diagnostic column '" + c.name +
                                  "': a column needs a name of letters, digits and '_' that no "
                                  "other column has");
    taken.push_back(c.name);
  }
  if (method.iteration.empty()) method.iteration = "iteration";
  registry().push_back(std::move(method));
}

std::vector<std::string> methodNames() {
  std::vector<std::string> out;
  for (const MethodInfo& m : methods()) out.push_back(m.name);
  return out;
}

const MethodInfo& findMethod(const std::string& name) {
  std::string list;
  for (const MethodInfo& m : methods()) {
    if (m.name == name) return m;
    list += (list.empty() ? "" : ", ") + m.name;
  }
  throw std::invalid_argument("unknown method '" + name + "' (expected one of " + list + ")");
}

}  // namespace crawler::learn
