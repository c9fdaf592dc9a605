// Experiments over several robots (ExperimentSuite): one experiment per robot, then the robots
// compared in one table and one figure.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "crawler/core/number_text.hpp"
#include "crawler/core/output_file.hpp"
#include "crawler/experiment/experiment.hpp"
#include "crawler/experiment/plot.hpp"

namespace crawler::experiment {
namespace {

namespace fs = std::filesystem;

std::string fmt(double v) { return core::significantText(v); }
std::string fmt(const std::optional<double>& v) { return v ? fmt(*v) : std::string(); }

// The figure: per robot (x) a bar per method, its final value over the robot's top reference.
std::string suiteScript(const ExperimentSuite& suite, const std::vector<SuiteRow>& rows,
                        const std::vector<std::string>& methods, std::string& dat) {
  std::ostringstream d;
  d << "robot";
  for (const std::string& m : methods) d << ' ' << m;
  d << '\n';
  for (const std::string& robot : suite.robots) {
    d << robot;
    for (const std::string& m : methods) {
      std::string v = "?";
      for (const SuiteRow& r : rows)
        if (r.robot == robot && r.method == m && r.fraction_of_top) v = fmt(*r.fraction_of_top);
      d << ' ' << v;
    }
    d << '\n';
  }
  dat = d.str();
  static const char* kColours =
      "#9400d3 #009e73 #56b4e9 #e69f00 #d55e00 #0072b2 #cc79a7 #444488 #8c564b #bcbd22 #7f7f7f "
      "#17becf";
  const ExperimentConfig& c = suite.configs.front();
  // Twelve colours; from the 13th method on they repeat with a hatched fill, and the figure
  // widens so that a bar stays about as wide as with 12 methods (the robots preset has 19).
  const std::size_t n = methods.size();
  const std::size_t width = 1400 + (n > 12 ? 75 * (n - 12) : 0);
  std::ostringstream g;
  g << "set terminal pngcairo noenhanced size " << width
    << ",650 font 'DejaVu Sans,10'\n"
       "set output 'robots.png.tmp'\n"
       "set title \"Final value after "
    << c.steps << " env steps, mean of " << c.trials
    << " trials, as a fraction of each robot's top reference\"\n"
       "set ylabel 'final value / top reference (class ceiling, else hand-made gait)'\n"
       "set style data histograms\n"
       "set style histogram clustered gap 1\n"
       "set style fill solid 0.85 noborder\n"
       "set boxwidth 0.9\n"
       "set key outside right top box\n"
       "set grid ytics\n"
       "set datafile missing '?'\n"
       "set arrow from graph 0, first 1 to graph 1, first 1 nohead dt 2 lc rgb '#000000'\n"
       "colours = '"
    << kColours
    << "'\n"
       "plot for [i=2:"
    << std::min<std::size_t>(n, 12) + 1
    << "] 'robots.dat' using i:xtic(1) title columnheader(i) "
       "lc rgb word(colours, (i - 2) % 12 + 1)";
  if (n > 12)
    g << ", \\\n     for [i=14:" << n + 1
      << "] 'robots.dat' using i:xtic(1) title columnheader(i) fs pattern 4 border "
         "lc rgb word(colours, (i - 2) % 12 + 1)";
  g << '\n';
  return g.str();
}

}  // namespace

std::vector<SuiteRow> suiteRows(const ExperimentSuite& suite,
                                const std::vector<ExperimentResult>& results) {
  std::vector<SuiteRow> rows;
  for (std::size_t k = 0; k < suite.configs.size() && k < results.size(); ++k) {
    const ExperimentConfig& c = suite.configs[k];
    const ExperimentResult& r = results[k];
    const std::size_t first = rows.size();
    for (const MethodSummary& m : r.methods) {
      SuiteRow row;
      row.robot = k < suite.robots.size() ? suite.robots[k] : std::string();
      row.method = m.name;
      for (const MethodSpec& spec : c.methods)
        if (spec.name == m.name) {
          row.method_kind = spec.config.method();
          row.policy_class = spec.policy_class->name();
        }
      row.trials = static_cast<int>(m.trial_steps_to_threshold.size());
      row.final_mean = m.final_eval_mean;
      row.final_sd = m.final_eval_std;
      row.final_se = row.trials > 0 ? m.final_eval_std / std::sqrt(double(row.trials)) : 0.0;
      row.steps_to_threshold = m.steps_to_threshold;
      row.trials_reaching = m.trials_reaching;
      row.random_policy = r.reference.random_mean;
      row.hand_gait = r.reference.gait_mean;
      row.class_ceiling = r.reference.ceiling_mean;
      if (const std::optional<double> top = r.reference.top(); top && *top != 0.0)
        row.fraction_of_top = m.final_eval_mean / *top;
      rows.push_back(row);
    }
    for (std::size_t i = first; i < rows.size(); ++i)
      for (std::size_t j = first; j < rows.size(); ++j) {
        const SuiteRow& rs = rows[j];
        if (i == j || rs.method_kind != "random-search" || rs.policy_class != rows[i].policy_class)
          continue;
        rows[i].versus = rs.method;
        const double se = std::hypot(rows[i].final_se, rs.final_se);
        if (se > 0.0) rows[i].ahead_se = (rows[i].final_mean - rs.final_mean) / se;
        break;
      }
  }
  return rows;
}

std::vector<SuiteRow> bestGaIsRows(const ExperimentSuite& suite, const std::vector<SuiteRow>& rows) {
  std::vector<SuiteRow> best;
  for (const std::string& robot : suite.robots) {
    const SuiteRow* b = nullptr;
    for (const SuiteRow& r : rows)
      if (r.robot == robot && r.method_kind == "ga-is" && (!b || r.final_mean > b->final_mean))
        b = &r;
    if (b) best.push_back(*b);
  }
  return best;
}

std::string suiteCsv(const std::vector<SuiteRow>& rows) {
  std::ostringstream o;
  o << "robot,method,method_kind,policy_class,trials,final_mean,final_sd,final_se,"
       "steps_to_threshold,trials_reaching,random_policy,hand_gait,class_ceiling,"
       "fraction_of_top,versus,ahead_se\n";
  for (const SuiteRow& r : rows)
    o << r.robot << ',' << r.method << ',' << r.method_kind << ',' << r.policy_class << ','
      << r.trials << ',' << fmt(r.final_mean) << ',' << fmt(r.final_sd) << ',' << fmt(r.final_se)
      << ',' << (r.steps_to_threshold ? std::to_string(*r.steps_to_threshold) : std::string())
      << ',' << r.trials_reaching << ',' << fmt(r.random_policy) << ',' << fmt(r.hand_gait) << ','
      << fmt(r.class_ceiling) << ',' << fmt(r.fraction_of_top) << ',' << r.versus << ','
      << fmt(r.ahead_se) << '\n';
  return o.str();
}

std::vector<ExperimentResult> runExperimentSuite(const ExperimentSuite& suite,
                                                 const std::string& out, int jobs,
                                                 const Progress& progress, Transport* transport,
                                                 bool resume) {
  if (suite.robots.empty() || suite.robots.size() != suite.configs.size())
    throw std::invalid_argument(suite.name + ": not a suite of robots");
  std::vector<ExperimentResult> results;
  for (std::size_t k = 0; k < suite.robots.size(); ++k) {
    const std::string& robot = suite.robots[k];
    const Progress say = [&progress, robot](const std::string& line) {
      if (progress) progress("[" + robot + "] " + line);
    };
    results.push_back(runExperiment(suite.configs[k], (fs::path(out) / robot).string(), jobs, say,
                                    transport, resume));
  }
  if (!results.empty() && results.front().worker) return results;
  const std::vector<SuiteRow> rows = suiteRows(suite, results);
  core::writeFileAtomic((fs::path(out) / "robots.csv").string(), suiteCsv(rows));
  std::vector<std::string> methods;  // every robot's, in the first robot's order
  for (const SuiteRow& r : rows)
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end())
      methods.push_back(r.method);
  // the figure scales each value by its robot's top reference: with none anywhere (robots given
  // a threshold only) there is nothing to draw, which gnuplot would call an error
  const bool scaled = std::any_of(rows.begin(), rows.end(),
                                  [](const SuiteRow& r) { return r.fraction_of_top.has_value(); });
  if (!scaled) {
    if (progress)
      progress("robots.png not drawn: no robot has a class ceiling or a hand gait to scale its "
               "values by (robots.csv is written)");
    return results;
  }
  std::string dat;
  const std::string script = suiteScript(suite, rows, methods, dat);
  core::writeFileAtomic((fs::path(out) / "robots.dat").string(), dat);
  const std::string why = runGnuplot(out, "robots.gp", script, "robots.png");
  if (!why.empty() && progress) progress("robots.png not drawn: " + why + " (robots.csv is written)");
  return results;
}

}  // namespace crawler::experiment
