#include "crawler/experiment/experiment.hpp"

#include "crawler/core/number_text.hpp"
#include "crawler/core/output_file.hpp"
#include "crawler/core/output_manifest.hpp"

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "crawler/core/random.hpp"
#include "crawler/core/stats.hpp"
#include "crawler/env/keyframe_gait.hpp"
#include "crawler/experiment/plot.hpp"
#include "crawler/io/settings_json.hpp"
#include "crawler/learn/checkpoint.hpp"
#include "crawler/learn/curve.hpp"
#include "crawler/learn/fault_rule.hpp"
#include "crawler/learn/method.hpp"
#include "crawler/learn/methods/mgg_ga.hpp"
#include "crawler/learn/rollout.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"

namespace crawler::experiment {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

// speedup_by_fraction: thresholds these fractions of the way from the random policy to the top
constexpr double kSpeedupFractions[] = {0.25, 0.5, 0.75};

double seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

void writeFileAtomic(const fs::path& path, const std::string& text) {
  core::writeFileAtomic(path.string(), text);
}

std::string fmt(double v) { return core::significantText(v); }

json optionalSteps(const std::optional<std::uint64_t>& s) {
  return s ? json(*s) : json(nullptr);
}
json optionalValue(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

using MeanStd = core::Summary;
const auto stats = core::summarize;

policy::PolicyShape shapeOf(const env::Env& e,
                            const policy::PolicyClass* c = &policy::sigmoidGaussianClass()) {
  return policy::PolicyShape{e.spaces().observation.size(), e.spaces().action.size(), c};
}

// The random-policy reference draws its policies as the first method with an init_stddev
// setting draws its initial ones (2, the default, when none has one).
double initStddev(const ExperimentConfig& c) {
  for (const auto& m : c.methods)
    for (const core::Field& s : core::listFields(m.config.settings()))
      if (std::string(s.spec.name) == "init_stddev") return std::get<double>(s.value);
  return learn::GaSettings{}.init_stddev;
}

// Envs for a run's pool: more of the one kind, from the shared model.
env::EnvFactory envFactory(const ExperimentConfig& c,
                           const std::shared_ptr<const robot::RobotModel>& model) {
  return [model, ec = c.env] { return std::make_unique<env::CrawlerEnv>(model, ec); };
}

// Called inside the experiment's arena: the episodes spread over its workers.
Reference measureReference(const ExperimentConfig& c,
                           const std::shared_ptr<const robot::RobotModel>& model) {
  env::CrawlerEnv e(model, c.env);
  learn::EnvPool pool(e, envFactory(c, model), learn::EnvPool::kShared);
  const policy::PolicyShape shape = shapeOf(e);
  core::Rng rng(core::mixSeed(c.seed, core::stream::kRandomReference));
  std::vector<double> values;
  const double sd = initStddev(c);
  for (int p = 0; p < c.random_policies; ++p) {
    Eigen::VectorXd theta(shape.parameterCount());
    for (Eigen::Index i = 0; i < theta.size(); ++i) theta[i] = sd * core::standardNormal(rng);
    const policy::SigmoidGaussianPolicy pol(shape, theta);
    const auto run = learn::runEpisodes(pool, pol, c.eval.episodes, c.eval.episode_steps, rng);
    values.insert(values.end(), run.values.begin(), run.values.end());
  }
  Reference r;
  r.unit = e.rewardUnit();
  const MeanStd s = stats(values);
  r.random_mean = s.mean;
  r.random_std = s.std;
  if (!c.gait.empty()) {
    const env::KeyframeGait gait = env::KeyframeGait::load(c.gait);
    gait.checkRobot(model->name(), model->actionSize(), c.gait, c.urdf);
    r.gait_mean = env::runGait(e, gait, c.eval.episode_steps).mean_reward;
  }
  if (!c.ceiling.empty()) {
    // random_policies x eval.episodes episodes, so its standard error is small
    const policy::SigmoidGaussianPolicy ceiling = loadCeilingPolicy(c.ceiling, shape, c.urdf);
    core::Rng crng(core::mixSeed(c.seed, core::stream::kCeilingReference));
    r.ceiling_mean = learn::runEpisodes(pool, ceiling, c.random_policies * c.eval.episodes,
                                        c.eval.episode_steps, crng)
                         .mean();
  }
  return r;
}

// The methods Figure 6 examines: those named in figure6.methods, else the method spec named as
// a method that values candidates by estimate (MethodInfo::examined_by_figure6: "ga-is"), or
// the first spec of such a method (none when disabled or there is none).
std::vector<const MethodSpec*> figure6Methods(const ExperimentConfig& c) {
  std::vector<const MethodSpec*> out;
  if (!c.figure6.enabled) return out;
  for (const std::string& name : c.figure6.methods)
    for (const auto& m : c.methods)
      if (m.name == name) out.push_back(&m);
  if (!c.figure6.methods.empty()) return out;
  auto examined = [](const MethodSpec& m) {
    return learn::findMethod(m.config.method()).examined_by_figure6;
  };
  for (const auto& m : c.methods)
    if (examined(m) && m.name == m.config.method()) return {&m};
  for (const auto& m : c.methods)
    if (examined(m)) return {&m};
  return out;
}

// The method's own episode length (its "episode_steps" setting), else the evaluation's.
int episodeStepsOf(const learn::LearnerConfig& lc) {
  for (const core::Field& f : core::listFields(lc.settings()))
    if (std::string(f.spec.name) == "episode_steps") return std::get<int>(f.value);
  return lc.eval.episode_steps;
}

// Figure 6 through the Algorithm's valuation hook (Algorithm::observeValuations): the first
// iteration valued at or after figure6.steps env steps, its candidates then run for real.
Figure6Data runFigure6(const ExperimentConfig& c, const MethodSpec& spec,
                       const std::shared_ptr<const robot::RobotModel>& model, int trial) {
  env::CrawlerEnv e(model, c.env);
  learn::EnvPool pool(e, envFactory(c, model), learn::EnvPool::kShared);
  learn::LearnerConfig lc = spec.config;
  lc.eval = c.eval;
  learn::Learner learner(lc, shapeOf(e, spec.policy_class),
                         core::mixSeed(c.seed, std::uint64_t(trial)));  // = the trial's
  std::optional<learn::ValuedCandidates> captured;
  std::uint64_t captured_steps = 0;
  // called while the candidates are valued: the learner's env steps are theirs
  const bool observed =
      learner.algorithm().observeValuations([&](const learn::ValuedCandidates& v) {
        if (!captured && learner.envSteps() >= c.figure6.steps) {
          captured = v;
          captured_steps = learner.envSteps();
        }
      });
  if (!observed)
    throw std::invalid_argument(c.name + ": Figure 6 cannot examine " + spec.name + " (method " +
                                lc.method() + " values no candidate by estimate)");
  const int episode_steps = episodeStepsOf(lc);
  std::uint64_t budget = c.figure6.steps;
  while (!captured) {
    budget += std::max<std::uint64_t>(1, learner.nextIterationSteps());
    learner.run(pool, budget);
    if (learn::learnerMostFaulted(learner))  // the fault rule, as for every run
      throw learn::PhysicsFault(learn::faultMessage(
          c.urdf, learner.faultedEpisodes(), learner.episodes(),
          "training episodes of the Figure-6 run of " + spec.name, e.lastFault()));
  }
  Figure6Data out;
  out.method = spec.name;
  out.trial = trial;
  out.generation = captured->iteration;
  out.env_steps = captured_steps;
  const std::uint64_t stream = core::mixSeed(c.seed, core::stream::kFigure6);
  core::Rng rng(trial == 0 ? stream : core::mixSeed(stream, std::uint64_t(trial)));
  for (std::size_t i = 0; i < captured->candidates.size(); ++i) {
    const std::unique_ptr<policy::Policy> pol =
        shapeOf(e, spec.policy_class).make(captured->candidates[i]);
    const MeanStd s =
        stats(learn::runEpisodes(pool, *pol, c.figure6.episodes, episode_steps, rng).values);
    out.children.push_back({captured->values[i], captured->ess[i], s.mean, s.std, s.min, s.max});
  }
  return out;
}

std::string figure5Script(const ExperimentResult& r, const ExperimentConfig& c) {
  const std::string& unit = r.reference.unit;
  std::ostringstream g;
  g << "set terminal pngcairo size 1100,650 font 'DejaVu Sans,11'\n"
       "set output 'figure5.png.tmp'\n"
       "set title \"Learning curves: mean over "
    << c.trials << " trials" << (r.methods.size() <= 4 ? ", band = ±1 sd" : "") << " ("
    << fs::path(c.urdf).filename().string()
    << ")\"\n"
       "set xlabel 'environment steps (charged)'\n"
       "set ylabel 'evaluation: mean reward per step ["
    << unit
    << "]'\n"
       "set key outside right top box\n"
       "set grid\n"
       "set xrange [0:"
    << c.steps
    << "]\n"
       "plot ";
  const int n = static_cast<int>(r.methods.size());
  // distinct colours (gnuplot's default cycle repeats after 8); bands only while they stay
  // readable, i.e. for up to 4 methods
  static const char* kColours[] = {"#9400d3", "#009e73", "#56b4e9", "#e69f00",
                                   "#d55e00", "#0072b2", "#cc79a7", "#444488",
                                   "#8c564b", "#bcbd22", "#7f7f7f", "#17becf"};
  const bool bands = n <= 4;
  for (int i = 0; i < n; ++i) {
    const std::string lc = std::string("lc rgb '") + kColours[i % 12] + "'";
    const char* dash = i < 12 ? "" : " dt 2";
    if (bands)
      g << "'figure5.dat' index " << i
        << " using 1:($2-$3):($2+$3) with filledcurves fs transparent solid 0.15 noborder " << lc
        << " notitle, \\\n     ";
    g << "'figure5.dat' index " << i << " using 1:2 with lines lw 2" << dash << " " << lc
      << " title '" << r.methods[static_cast<std::size_t>(i)].name << "', \\\n     ";
  }
  g << fmt(r.reference.random_mean)
    << " with lines dt 2 lw 1.5 lc rgb '#555555' title 'random policy'";
  if (r.reference.gait_mean)
    g << ", \\\n     " << fmt(*r.reference.gait_mean)
      << " with lines dt 3 lw 2 lc rgb '#000000' title 'hand-made gait'";
  if (r.reference.ceiling_mean)
    g << ", \\\n     " << fmt(*r.reference.ceiling_mean)
      << " with lines dt 5 lw 2 lc rgb '#8b4513' title 'class ceiling (search)'";
  g << ", \\\n     " << fmt(r.threshold)
    << " with lines dt 4 lw 1 lc rgb '#aa0000' title 'threshold'\n";
  return g.str();
}

std::string figure6Script(const Figure6Data& f, const std::string& unit, const std::string& base) {
  std::ostringstream g;
  g << "set terminal pngcairo size 900,550 font 'DejaVu Sans,11'\n"
       "set output '"
    << base
    << ".png.tmp'\n"
       "set title \""
    << f.method << " (trial " << f.trial << ") generation " << f.generation << " at " << f.env_steps
    << " env steps: children's IS values vs real episodes\"\n"
       "set xlabel 'child'\n"
       "set ylabel 'mean reward per step ["
    << unit
    << "]'\n"
       "set xrange [0:"
    << f.children.size() + 1
    << "]\n"
       "set xtics "
    << (f.children.size() <= 20 ? 1 : 5)
    << "\n"
       "set grid ytics\n"
       // below the plot: a key at the side narrows it, and gnuplot centres the title over the
       // plot, so a long title was cut at the left edge
       "set key outside bottom center horizontal box\n"
       "set bmargin 6\n"
       "set datafile separator ','\n"
       "plot '"
    << base
    << ".csv' using 1:5:7:8 with yerrorbars lw 1.5 pt 7 lc rgb '#1f5fbf' "
       "title 'real episodes: mean, min-max', \\\n"
       "     '' using 1:2 with points pt 4 ps 2.2 lw 2 lc rgb '#d62728' title 'IS estimate'\n";
  return g.str();
}

// What a record series says about an importance-sampling learner (null for the others).
json isDiagnostics(const std::vector<const RunResult*>& runs) {
  std::vector<double> early, late, gap, all;
  double lowest = std::numeric_limits<double>::infinity();
  std::uint64_t excluded = 0, at_least_10 = 0, with_ess = 0;
  std::uint64_t last = 0;
  for (const RunResult* r : runs) {
    for (const learn::Record& rec : r->records) last = std::max(last, rec.env_steps);
    if (!r->records.empty())
      excluded += std::uint64_t(r->records.back().diagnostics[learn::kGuardExcluded]);
  }
  for (const RunResult* r : runs)
    for (const learn::Record& rec : r->records) {
      if (rec.env_steps > 0) gap.push_back(rec.best_value - rec.eval_mean);
      const double ess = rec.diagnostics[learn::kEssMean];
      if (std::isnan(ess)) continue;
      ++with_ess;
      at_least_10 += ess >= 10.0 ? 1 : 0;
      all.push_back(ess);
      lowest = std::min(lowest, ess);
      if (rec.env_steps <= 5000) early.push_back(ess);
      if (last >= 5000 && rec.env_steps >= last - 5000) late.push_back(ess);
    }
  if (with_ess == 0) return nullptr;
  auto meanOr = [](const std::vector<double>& v) {
    return v.empty() ? json(nullptr) : json(core::mean(v));
  };
  return {{"children_ess_mean", meanOr(all)},
          {"children_ess_mean_first_5000_steps", meanOr(early)},
          {"children_ess_mean_last_5000_steps", meanOr(late)},
          {"children_ess_lowest_record", lowest},
          {"records_with_children_ess_at_least_10", double(at_least_10) / double(with_ess)},
          {"own_value_minus_eval_mean", meanOr(gap)},
          {"guard_excluded_per_trial", double(excluded) / double(runs.size())}};
}

}  // namespace

Figure6Accuracy figure6Accuracy(const std::vector<Figure6Data>& trials) {
  std::vector<double> is, real, ess;
  for (const Figure6Data& f : trials)
    for (const Figure6Child& c : f.children) {
      is.push_back(c.is_value);
      real.push_back(c.real_mean);
      ess.push_back(c.ess);
    }
  Figure6Accuracy a;
  a.children = static_cast<int>(is.size());
  if (is.empty()) return a;
  const double mi = core::mean(is), mr = core::mean(real);
  double sxy = 0.0, sxx = 0.0, syy = 0.0, bias = 0.0, abs_err = 0.0;
  for (std::size_t k = 0; k < is.size(); ++k) {
    sxy += (is[k] - mi) * (real[k] - mr);
    sxx += (is[k] - mi) * (is[k] - mi);
    syy += (real[k] - mr) * (real[k] - mr);
    bias += is[k] - real[k];
    abs_err += std::abs(is[k] - real[k]);
  }
  a.correlation = sxx > 0.0 && syy > 0.0 ? sxy / std::sqrt(sxx * syy)
                                         : std::numeric_limits<double>::quiet_NaN();
  a.mean_bias = bias / double(is.size());
  a.mean_abs_error = abs_err / double(is.size());
  a.mean_ess = core::mean(ess);
  return a;
}

std::vector<CurvePoint> aggregate(const std::vector<const RunResult*>& runs, std::uint64_t every,
                                  std::uint64_t budget) {
  std::vector<CurvePoint> curve;
  if (runs.empty()) return curve;
  for (std::uint64_t c = 0;; c = std::min(budget, c + every)) {
    std::vector<double> v;
    for (const RunResult* run : runs) {
      const learn::Record* last = nullptr;
      for (const auto& rec : run->records) {
        if (rec.env_steps > c) break;
        last = &rec;
      }
      if (last) v.push_back(last->eval_mean);
    }
    if (!v.empty()) {
      const MeanStd s = stats(v);
      curve.push_back({c, s.mean, s.std, s.min, s.max});
    }
    if (c >= budget) break;
  }
  return curve;
}

std::optional<std::uint64_t> firstReaching(const std::vector<CurvePoint>& curve, double threshold) {
  for (const auto& p : curve)
    if (p.mean >= threshold) return p.env_steps;
  return std::nullopt;
}

std::optional<std::uint64_t> firstReaching(const std::vector<learn::Record>& records,
                                           double threshold) {
  for (const auto& r : records)
    if (r.eval_mean >= threshold) return r.env_steps;
  return std::nullopt;
}

std::optional<double> derivedThreshold(const Reference& reference, double fraction) {
  const std::optional<double> top = reference.top();
  if (!top) return std::nullopt;
  return reference.random_mean + fraction * (*top - reference.random_mean);
}

Speedups computeSpeedups(const std::vector<RunResult>& runs, const SpeedupPair& pair,
                         const Reference& reference, double threshold, std::uint64_t every,
                         std::uint64_t budget) {
  std::vector<const RunResult*> ga_is, naive1;  // the method's runs, the baseline's
  for (const auto& r : runs) {
    if (r.method == pair.method) ga_is.push_back(&r);
    if (r.method == pair.baseline) naive1.push_back(&r);
  }
  Speedups out;
  out.pair = pair;
  if (ga_is.empty() || naive1.empty()) return out;
  const auto ga_curve = aggregate(ga_is, every, budget);
  const auto naive_curve = aggregate(naive1, every, budget);
  // ratio of the mean curves' steps, or the lower bound when only the method reaches it
  auto atThreshold = [&](double t, FractionSpeedup& f) {
    f.threshold = t;
    f.method_steps = firstReaching(ga_curve, t);
    f.baseline_steps = firstReaching(naive_curve, t);
    if (!f.method_steps || *f.method_steps == 0) return;
    if (f.baseline_steps)
      f.speedup = static_cast<double>(*f.baseline_steps) / static_cast<double>(*f.method_steps);
    else
      f.speedup_lower_bound = static_cast<double>(budget) / static_cast<double>(*f.method_steps);
  };
  FractionSpeedup given;
  atThreshold(threshold, given);
  out.speedup = given.speedup;
  out.lower_bound = given.speedup_lower_bound;
  for (double f : kSpeedupFractions) {
    const std::optional<double> t = derivedThreshold(reference, f);
    if (!t) break;
    FractionSpeedup at;
    at.fraction = f;
    atThreshold(*t, at);
    out.by_fraction.push_back(at);
  }
  // per trial index: both trials' own curves, a record past the budget does not count
  auto trialSteps = [&](const RunResult& r) {
    std::optional<std::uint64_t> s = firstReaching(r.records, threshold);
    if (s && *s > budget) s.reset();
    return s;
  };
  int trials = 0;
  for (const RunResult* r : ga_is) trials = std::max(trials, r->trial + 1);
  for (const RunResult* r : naive1) trials = std::max(trials, r->trial + 1);
  out.trials.assign(static_cast<std::size_t>(trials), std::nullopt);
  std::vector<double> reached;
  for (const RunResult* a : ga_is)
    for (const RunResult* b : naive1) {
      if (a->trial != b->trial) continue;
      const auto sa = trialSteps(*a), sb = trialSteps(*b);
      if (!sa || !sb) continue;
      ++out.trials_reaching_both;
      if (*sa == 0) continue;  // no ratio when the method is there from the start
      const double v = static_cast<double>(*sb) / static_cast<double>(*sa);
      out.trials[static_cast<std::size_t>(a->trial)] = v;
      reached.push_back(v);
    }
  if (!reached.empty()) {
    std::sort(reached.begin(), reached.end());
    const std::size_t n = reached.size();
    out.trials_median = n % 2 ? reached[n / 2] : 0.5 * (reached[n / 2 - 1] + reached[n / 2]);
  }
  return out;
}

std::string serializeRuns(const std::vector<std::pair<std::size_t, RunResult>>& runs) {
  learn::BinaryWriter w;
  w.str("crawler-runs-3");
  w.u64(runs.size());
  for (const auto& [task, r] : runs) {
    w.u64(task);
    w.str(r.method);
    w.i64(r.trial);
    w.u64(r.seed);
    w.f64(r.wall_seconds);
    w.u64(r.records.size());
    for (const learn::Record& rec : r.records) learn::writeRecord(w, rec);
    w.str(r.state);
  }
  return w.bytes();
}

std::vector<std::pair<std::size_t, RunResult>> parseRuns(const std::string& bytes,
                                                         const std::string& source) {
  learn::BinaryReader rd(bytes, source);
  if (rd.str() != "crawler-runs-3") rd.fail("not a runs payload");
  const std::uint64_t n = rd.u64();
  if (n > bytes.size()) rd.fail("run count larger than the payload");
  std::vector<std::pair<std::size_t, RunResult>> out;
  for (std::uint64_t k = 0; k < n; ++k) {
    std::pair<std::size_t, RunResult> p;
    p.first = static_cast<std::size_t>(rd.u64());
    p.second.method = rd.str();
    p.second.trial = rd.i32();
    p.second.seed = rd.u64();
    p.second.wall_seconds = rd.f64();
    const std::uint64_t m = rd.u64();
    if (m > bytes.size()) rd.fail("record count larger than the payload");
    for (std::uint64_t j = 0; j < m; ++j) p.second.records.push_back(learn::readRecord(rd));
    p.second.state = rd.str();
    out.push_back(std::move(p));
  }
  if (!rd.atEnd()) rd.fail("trailing bytes");
  return out;
}

namespace {

// A trial's folder is a training run's (io::TrainingRun: checkpoint.bin, curve.csv,
// policy.json), plus timing.json (its wall seconds) and, for a trial Figure 6 examines,
// figure6.bin. Folders of an older crawler kept a finished trial in run.bin: refused.
constexpr const char* kLegacyRunFile = "run.bin";
constexpr const char* kTrialTiming = "timing.json";
constexpr const char* kFigure6File = "figure6.bin";  // Figure 6's data, in a trial folder

fs::path runFolder(const fs::path& out, const std::string& method, int trial) {
  return out / method / ("trial_" + std::to_string(trial));
}

void writeTrialTiming(const fs::path& dir, double wall_seconds) {
  writeFileAtomic(dir / kTrialTiming, json{{"wall_seconds", wall_seconds}}.dump() + "\n");
}

// The wall seconds a resumed trial had taken (0 when its timing.json is missing or unreadable).
double readTrialTiming(const fs::path& dir) {
  try {
    std::ifstream in(dir / kTrialTiming);
    if (!in) return 0.0;
    return json::parse(in).value("wall_seconds", 0.0);
  } catch (const json::exception&) {
    return 0.0;
  }
}

// The trial's training run, its learner and seed as the experiment makes them.
struct TrialSetup {
  learn::LearnerConfig config;
  policy::PolicyShape shape;
  std::uint64_t seed = 0;
};
TrialSetup trialSetup(const ExperimentConfig& config, const MethodSpec& method, int trial,
                      const env::Env& e) {
  TrialSetup t;
  t.config = method.config;
  t.config.eval = config.eval;
  t.shape = shapeOf(e, method.policy_class);
  t.seed = core::mixSeed(config.seed, static_cast<std::uint64_t>(trial));
  return t;
}

// How a trial's messages name what differs (a trial's settings are its method entry's).
io::RunNames trialNames(const MethodSpec& method) {
  io::RunNames n;
  n.name = [name = method.name](const std::string& key) {
    return key == "seed" || key == "steps" ? key : "methods." + name + "." + key;
  };
  n.again = "the trial runs again";
  return n;
}

// A Figure-6 run's data: in its method's trial folder (the learner's seed is that trial's), written
// when it is done, in a checkpoint container; --resume reuses it.
fs::path figure6File(const fs::path& out, const std::string& method, int trial) {
  return runFolder(out, method, trial) / kFigure6File;
}

void writeFigure6File(const fs::path& out, const Figure6Data& f) {
  learn::BinaryWriter w;
  w.str("crawler-figure6-2");
  w.str(f.method);
  w.i64(f.trial);
  w.u64(f.generation);
  w.u64(f.env_steps);
  w.u64(f.children.size());
  for (const Figure6Child& c : f.children)
    for (double v : {c.is_value, c.ess, c.real_mean, c.real_std, c.real_min, c.real_max}) w.f64(v);
  const fs::path file = figure6File(out, f.method, f.trial);
  core::noteOutput(file.parent_path());
  fs::create_directories(file.parent_path());
  learn::writeCheckpointFile(file.string(), w.bytes());
}

// The Figure-6 data in `file` when it is complete and is the one expected; else why not, and
// nullopt (none when the file is absent: that run had not finished).
std::optional<Figure6Data> readFigure6(const fs::path& file, const std::string& method, int trial,
                                       std::string& why) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  try {
    const std::string bytes = learn::readCheckpointFile(file.string());
    learn::BinaryReader rd(bytes, file.string());
    if (rd.str() != "crawler-figure6-2") rd.fail("not Figure 6's data");
    Figure6Data f;
    f.method = rd.str();
    f.trial = rd.i32();
    if (f.method != method || f.trial != trial) {
      why = file.string() + ": holds Figure 6 of " + f.method + " trial " +
            std::to_string(f.trial) + ", not of " + method + " trial " + std::to_string(trial);
      return std::nullopt;
    }
    f.generation = rd.u64();
    f.env_steps = rd.u64();
    const std::uint64_t n = rd.u64();
    if (n > bytes.size()) rd.fail("child count larger than the file");
    for (std::uint64_t k = 0; k < n; ++k) {
      Figure6Child c;
      for (double* v : {&c.is_value, &c.ess, &c.real_mean, &c.real_std, &c.real_min, &c.real_max})
        *v = rd.f64();
      f.children.push_back(c);
    }
    if (!rd.atEnd()) rd.fail("trailing bytes");
    return f;
  } catch (const std::exception& e) {
    why = e.what();
    return std::nullopt;
  }
}

// The effective experiment, in the config-file format: `crawler experiment --config
// DIR/config.json` repeats it (paths made absolute, so they resolve from any folder).
json effectiveConfig(const ExperimentConfig& config) {
  json cfg;
  auto absolute = [](const std::string& p) {
    return p.empty() ? p : fs::absolute(p).lexically_normal().string();
  };
  cfg["description"] = "effective configuration of " + config.name;
  cfg["urdf"] = absolute(config.urdf);
  cfg["gait"] = absolute(config.gait);
  cfg["ceiling"] = absolute(config.ceiling);
  cfg["trials"] = config.trials;
  cfg["steps"] = config.steps;
  cfg["seed"] = config.seed;
  cfg["eval"] = {{"every", config.eval.every},
                 {"episodes", config.eval.episodes},
                 {"episode_steps", config.eval.episode_steps}};
  cfg["threshold"] = config.threshold ? json(*config.threshold) : json(nullptr);
  cfg["threshold_fraction"] = config.threshold_fraction;
  cfg["random_policies"] = config.random_policies;
  cfg["figure6"] = {{"enabled", config.figure6.enabled},
                    {"steps", config.figure6.steps},
                    {"episodes", config.figure6.episodes}};
  if (!config.figure6.methods.empty()) cfg["figure6"]["methods"] = config.figure6.methods;
  if (config.figure6.trials != 1) cfg["figure6"]["trials"] = config.figure6.trials;
  // only when given: the committed results' config.json files keep their bytes
  if (config.speedup) {
    json pairs = json::array();
    for (const SpeedupPair& p : *config.speedup)
      pairs.push_back({{"method", p.method}, {"baseline", p.baseline}});
    cfg["speedup"] = pairs;
  }
  const env::CrawlerEnvConfig& ec = config.env;
  cfg["env"] = io::fieldsToJson(ec);
  // only when set: the committed results' config.json files stay the same bytes
  if (!(config.robot == io::RobotSpec{})) {
    io::RobotSpec r = config.robot;
    for (std::string& p : r.package_paths) p = absolute(p);
    cfg["robot"] = io::robotSpecToJson(r);
  }
  json mj = json::object();
  for (const auto& m : config.methods) {
    mj[m.name] = io::methodToJson(m.config);
    // only when not the default: the committed results' config.json files keep their bytes
    if (m.policy_class != &policy::sigmoidGaussianClass())
      mj[m.name]["policy_class"] = m.policy_class->name();
  }
  cfg["methods"] = mj;
  return cfg;
}

// --resume: the folder's config.json must be this experiment's (its description aside: a
// preset and `--config DIR/config.json` are the same experiment). Returns the description it
// was started with (kept, so a resumed experiment writes the bytes of one run from scratch), or
// nothing when the folder holds no config.json: killed before it was written, nothing ran, and
// the experiment starts from the beginning.
std::optional<json> checkResumable(const fs::path& out, const json& now) {
  const fs::path file = out / "config.json";
  json then;
  try {
    std::ifstream in(file);
    if (!in) return std::nullopt;
    then = json::parse(in);
  } catch (const json::exception& e) {
    throw std::invalid_argument(file.string() + ": unreadable: " + std::string(e.what()));
  }
  json a = then, b = now;
  a.erase("description");
  b.erase("description");
  // an env setting newer than the folder counts as its default there (what its runs had); the
  // settings in the order they are written now (ordered_json compares in order)
  if (a.contains("env") && a["env"].is_object()) {
    const json env_defaults = io::fieldsToJson(env::CrawlerEnvConfig{});
    json env = json::object();
    for (auto it = env_defaults.begin(); it != env_defaults.end(); ++it)
      env[it.key()] = a["env"].contains(it.key()) ? a["env"][it.key()] : it.value();
    for (auto it = a["env"].begin(); it != a["env"].end(); ++it)
      if (!env.contains(it.key())) env[it.key()] = it.value();  // unknown: still a difference
    a["env"] = env;
  }
  if (a == b) return then.value("description", json(now["description"]));
  const json patch = json::diff(a, b);
  std::string where = patch.empty() ? std::string("?") : patch[0].value("path", std::string("?"));
  std::string was = "-", is = "-";
  try {
    was = a.at(json::json_pointer(where)).dump();
  } catch (const json::exception&) {
  }
  try {
    is = b.at(json::json_pointer(where)).dump();
  } catch (const json::exception&) {
  }
  const std::string difference = where + ": " + was + " there, " + is + " now";
  throw std::invalid_argument(file.string() + ": the experiment was started with another " +
                              "configuration (" + difference + "): resume it with the flags " +
                              "it was started with, or with --config " + file.string());
}

}  // namespace

io::RunSubject trialSubject(const ExperimentConfig& config, const env::Env& env) {
  io::RunSubject s;
  s.urdf = fs::absolute(config.urdf).lexically_normal().string();
  s.env_description = env.describe();
  s.robot = config.robot;
  s.setEnv(config.env);
  return s;
}

namespace {

// ---- the stages of an experiment: plan, reuse, execute, gather, aggregate, write, plot ------

// Every method x trial, plus the Figure-6 runs, as independent tasks.
struct Task {
  const MethodSpec* method = nullptr;  // null: a Figure-6 task
  int trial = 0;
  std::size_t figure6 = 0;                     // a Figure-6 task's slot in Plan::figure6
  const MethodSpec* figure6_method = nullptr;  // and the method it examines
};

struct Plan {
  std::vector<Task> tasks;
  std::vector<const MethodSpec*> fig6;  // the methods Figure 6 examines
  std::vector<Figure6Data> figure6;     // their trials' data, filled by the tasks
  std::string finished;                 // per task: kToRun, kFinished or kPartial
};

// Costliest first (MethodInfo::task_cost), so the last task to finish is short: every run
// spends the same budget (a hard cap), GA-IS adds its importance-sampling valuation to it.
Plan planTasks(const ExperimentConfig& config) {
  Plan p;
  p.fig6 = figure6Methods(config);
  const auto f6_trials = static_cast<std::size_t>(config.figure6.trials);
  p.figure6.resize(p.fig6.size() * f6_trials);
  for (std::size_t k = 0; k < p.figure6.size(); ++k)
    p.tasks.push_back({nullptr, int(k % f6_trials), k, p.fig6[k / f6_trials]});
  for (const auto& m : config.methods)
    for (int k = 0; k < config.trials; ++k) p.tasks.push_back({&m, k});
  auto cost = [](const Task& t) {
    return t.method ? learn::findMethod(t.method->config.method()).task_cost : 0.0;
  };
  std::stable_sort(p.tasks.begin(), p.tasks.end(),
                   [&](const Task& a, const Task& b) { return cost(a) > cost(b); });
  p.finished.assign(p.tasks.size(), '0');  // kToRun
  return p;
}

using Say = std::function<void(const std::string&)>;

// Plan::finished, per task: what the output folder holds of it.
constexpr char kToRun = '0';     // nothing usable: run from the start
constexpr char kFinished = '1';  // done: taken as it is
constexpr char kPartial = '2';   // a trial's checkpoint short of the budget: continued (rank 0)

// --resume, on rank 0, one trial's folder: its run when finished (records and wall time taken,
// its files saved again, in case the run was killed between them), kPartial when its checkpoint
// is short of the budget, else kToRun and, when the folder holds something unusable, `why`.
char reuseTrial(const ExperimentConfig& config, const MethodSpec& method, int trial,
                const fs::path& dir, const env::Env& e, RunResult& run, std::string& why) {
  std::error_code ec;
  if (fs::exists(dir / kLegacyRunFile, ec))
    throw std::invalid_argument(
        dir.string() + ": a trial folder of an older crawler (run.bin); this one keeps each " +
        "trial as a training run (checkpoint.bin, curve.csv, policy.json): resume the experiment " +
        "with the crawler that began it, or run it again into a new --out");
  if (!fs::exists(dir / io::TrainingRun::kCheckpoint, ec)) {
    if (fs::exists(dir, ec))
      why = (dir / io::TrainingRun::kCheckpoint).string() +
            ": missing (the run had not reached its first record)";
    return kToRun;
  }
  const TrialSetup t = trialSetup(config, method, trial, e);
  try {
    io::TrainingRun tr = io::TrainingRun::resume(dir, t.config, t.shape, t.seed, config.steps,
                                                 trialSubject(config, e), trialNames(method));
    if (!tr.finished(config.steps)) return kPartial;
    tr.save();
    run.method = method.name;
    run.trial = trial;
    run.seed = t.seed;
    run.records = tr.learner().records();
    run.wall_seconds = readTrialTiming(dir);
    return kFinished;
  } catch (const io::TrainingRunError& err) {
    why = err.what();
    return kToRun;
  }
}

// --resume, on rank 0: a finished run in the folder is taken as it is (every run is a function
// of its seed), an unfinished one continues from its checkpoint; a missing or unreadable one is
// run again.
void reuseFinished(const ExperimentConfig& config, const std::string& out,
                   const std::shared_ptr<const robot::RobotModel>& model, Plan& plan,
                   std::vector<RunResult>& runs, const Say& say) {
  const env::CrawlerEnv e(model, config.env);
  std::size_t reused = 0, partial = 0;
  for (std::size_t t = 0; t < plan.tasks.size(); ++t) {
    const Task& task = plan.tasks[t];
    std::string why;
    if (!task.method) {
      const std::string& name = task.figure6_method->name;
      if (auto f = readFigure6(figure6File(out, name, task.trial), name, task.trial, why)) {
        plan.figure6[task.figure6] = std::move(*f);
        plan.finished[t] = kFinished;
      }
    } else {
      plan.finished[t] = reuseTrial(config, *task.method, task.trial,
                                    runFolder(out, task.method->name, task.trial), e, runs[t], why);
    }
    reused += plan.finished[t] == kFinished;
    partial += plan.finished[t] == kPartial;
    if (!why.empty()) say(why + ": running it again");
  }
  say("resume: " + std::to_string(reused) + " of " + std::to_string(plan.tasks.size()) +
      " runs already in " + out +
      (partial ? ", continuing " + std::to_string(partial) +
                     (partial == 1 ? " from its checkpoint" : " from their checkpoints")
               : std::string()) +
      ", running " + std::to_string(plan.tasks.size() - reused - partial));
}

// This process's share of what is left: the Figure-6 runs and the trials continued from their
// checkpoints (the folder is rank 0's) on rank 0, the other runs round-robin over the ranks.
std::vector<std::size_t> shareOf(const Plan& plan, int rank, int ranks) {
  std::vector<std::size_t> mine;
  for (std::size_t t = 0, k = 0; t < plan.tasks.size(); ++t) {
    if (plan.finished[t] == kFinished) continue;
    if (!plan.tasks[t].method || plan.finished[t] == kPartial) {
      if (rank == 0) mine.push_back(t);
      continue;
    }
    if (static_cast<int>(k++ % static_cast<std::size_t>(ranks)) == rank) mine.push_back(t);
  }
  return mine;
}

// One trial of one method as a training run in `dir` (empty: in memory, on a rank > 0; its
// learner's state then goes to rank 0 in the RunResult), continued from its checkpoint when
// `resume`; its episodes on the enclosing arena's workers (a long generation is not one task).
// The fault rule of `crawler train` (learn/fault_rule.hpp): a run whose episodes mostly fault
// says nothing; the experiment stops naming it (the runs done are kept).
RunResult runTrial(const ExperimentConfig& config, const MethodSpec& method, int trial,
                   const std::shared_ptr<const robot::RobotModel>& model, const fs::path& dir,
                   bool resume) {
  const auto t0 = Clock::now();
  env::CrawlerEnv e(model, config.env);
  learn::EnvPool pool(e, envFactory(config, model), learn::EnvPool::kShared);
  const TrialSetup t = trialSetup(config, method, trial, e);
  double before = 0.0;  // a continued trial's wall seconds so far
  std::optional<io::TrainingRun> tr;
  if (resume) {
    tr.emplace(io::TrainingRun::resume(dir, t.config, t.shape, t.seed, config.steps,
                                       trialSubject(config, e), trialNames(method)));
    before = readTrialTiming(dir);
  } else {
    if (!dir.empty()) {
      core::noteOutput(dir);
      fs::create_directories(dir);
    }
    tr.emplace(io::TrainingRun::start(dir, t.config, t.shape, t.seed, config.steps,
                                      trialSubject(config, e), trialNames(method)));
  }
  auto wall = [&] { return before + seconds(t0); };
  const io::TrainingRun::End end = tr->run(pool, config.steps, [&](const learn::Record&) {
    if (!dir.empty()) writeTrialTiming(dir, wall());
  });
  RunResult run;
  run.method = method.name;
  run.trial = trial;
  run.seed = t.seed;
  if (end == io::TrainingRun::End::Faults)
    throw learn::PhysicsFault(learn::faultMessage(
        config.urdf, tr->learner().faultedEpisodes(), tr->learner().episodes(),
        "training episodes of " + run.method + " trial " + std::to_string(run.trial),
        e.lastFault()));
  run.records = tr->learner().records();
  run.wall_seconds = wall();
  if (dir.empty())
    run.state = tr->learner().serialize();
  else
    writeTrialTiming(dir, run.wall_seconds);
  return run;
}

// The share's tasks at once on the arena; rank 0 runs each trial in its folder (--resume
// reuses or continues it), the other ranks in memory.
void executeTasks(const ExperimentConfig& config, const std::string& out,
                  const std::shared_ptr<const robot::RobotModel>& model, Plan& plan,
                  const std::vector<std::size_t>& mine, std::vector<RunResult>& runs, int rank,
                  tbb::task_arena& arena, const Progress& progress, const std::string& unit) {
  std::mutex mutex;
  std::size_t done =
      static_cast<std::size_t>(std::count(plan.finished.begin(), plan.finished.end(), kFinished));
  const std::size_t total = plan.tasks.size();
  auto tell = [&](const std::string& what) {  // with the mutex held
    ++done;
    if (progress) progress("[" + std::to_string(done) + "/" + std::to_string(total) + "] " + what);
  };
  arena.execute([&] {
    tbb::parallel_for(
        std::size_t{0}, mine.size(),
        [&](std::size_t i) {
          const std::size_t t = mine[i];
          const Task& task = plan.tasks[t];
          const auto t0 = Clock::now();
          if (!task.method) {
            const MethodSpec& spec = *task.figure6_method;
            Figure6Data f = runFigure6(config, spec, model, task.trial);
            if (rank == 0) writeFigure6File(out, f);
            std::lock_guard<std::mutex> lock(mutex);
            const std::string what = std::to_string(f.children.size()) + " children at " +
                                     std::to_string(f.env_steps) + " env steps";
            plan.figure6[task.figure6] = std::move(f);
            tell("figure 6, " + spec.name + " trial " + std::to_string(task.trial) + ": " + what +
                 " (" + fmt(seconds(t0)) + " s)");
            return;
          }
          const fs::path dir =
              rank == 0 ? runFolder(out, task.method->name, task.trial) : fs::path();
          RunResult run = runTrial(config, *task.method, task.trial, model, dir,
                                   plan.finished[t] == kPartial);
          std::lock_guard<std::mutex> lock(mutex);
          runs[t] = std::move(run);
          const RunResult& r = runs[t];
          tell(r.method + " trial " + std::to_string(r.trial) + ": final eval " +
               fmt(r.records.back().eval_mean) + " " + unit + " (" + fmt(r.wall_seconds) + " s)");
        },
        tbb::simple_partitioner());
  });
}

// Rank 0 receives the runs of every other rank once and writes their trial folders.
void gatherRuns(const ExperimentConfig& config, const Plan& plan, const std::string& out,
                const std::shared_ptr<const robot::RobotModel>& model, Transport& transport,
                std::vector<RunResult>& runs, const Say& say) {
  const env::CrawlerEnv e(model, config.env);
  const io::RunSubject subject = trialSubject(config, e);
  for (int r = 1; r < transport.size(); ++r) {
    const std::string source = "the runs of rank " + std::to_string(r);
    for (auto& [t, run] : parseRuns(transport.receiveFrom(r), source)) {
      if (t >= plan.tasks.size() || !plan.tasks[t].method || !runs[t].method.empty() ||
          run.method != plan.tasks[t].method->name || run.trial != plan.tasks[t].trial)
        throw std::runtime_error(source + ": a run this rank was not given");
      const fs::path dir = runFolder(out, run.method, run.trial);
      core::noteOutput(dir);
      fs::create_directories(dir);
      io::TrainingRun::adopt(dir, learn::Learner::deserialize(run.state, source), subject).save();
      writeTrialTiming(dir, run.wall_seconds);
      run.state.clear();
      runs[t] = std::move(run);
    }
    say("received the runs of rank " + std::to_string(r));
  }
}

std::vector<const RunResult*> runsOf(const std::vector<RunResult>& runs, const std::string& name) {
  std::vector<const RunResult*> out;
  for (const auto& r : runs)
    if (r.method == name) out.push_back(&r);
  return out;
}

// Per method: the mean curve, its steps to the threshold and each trial's, the final value at
// the budget (not after an iteration's overshoot: naive-ga-2's first generation alone is
// N*M = 18000 steps); curves.csv and figure5.dat as text.
struct Aggregates {
  std::string curves_csv, figure5_dat;
};
Aggregates aggregateMethods(const ExperimentConfig& config, ExperimentResult& result) {
  std::ostringstream curves, dat;
  curves << "method,env_steps,mean,std,min,max,trials\n";
  for (const auto& m : config.methods) {
    const std::vector<const RunResult*> runs = runsOf(result.runs, m.name);
    const auto curve = aggregate(runs, config.eval.every, config.steps);
    MethodSummary s;
    s.name = m.name;
    s.steps_to_threshold = firstReaching(curve, result.threshold);
    for (const RunResult* r : runs) {
      // a record past the budget (the last iteration's overshoot) does not count
      std::optional<std::uint64_t> t = firstReaching(r->records, result.threshold);
      if (t && *t > config.steps) t.reset();
      s.trial_steps_to_threshold.push_back(t);
      if (t) ++s.trials_reaching;
    }
    if (!curve.empty()) {
      s.final_eval_mean = curve.back().mean;
      s.final_eval_std = curve.back().std;
    }
    result.methods.push_back(s);
    dat << "# " << m.name << "\n";
    for (const auto& p : curve) {
      curves << m.name << ',' << p.env_steps << ',' << fmt(p.mean) << ',' << fmt(p.std) << ','
             << fmt(p.min) << ',' << fmt(p.max) << ',' << runs.size() << '\n';
      dat << p.env_steps << ' ' << fmt(p.mean) << ' ' << fmt(p.std) << '\n';
    }
    dat << "\n\n";
  }
  for (const SpeedupPair& pair : config.speedupPairs())
    result.speedups.push_back(computeSpeedups(result.runs, pair, result.reference,
                                              result.threshold, config.eval.every, config.steps));
  return {curves.str(), dat.str()};
}

const char* topName(const Reference& ref) {
  return ref.ceiling_mean ? "the class ceiling" : "the hand-made gait";
}

std::string referenceLine(const ExperimentConfig& config, const ExperimentResult& result) {
  const Reference& ref = result.reference;
  const std::string& unit = ref.unit;
  return "reference: random policy " + fmt(ref.random_mean) + " " + unit + ", hand gait " +
         (ref.gait_mean ? fmt(*ref.gait_mean) + " " + unit : std::string("-")) +
         (ref.ceiling_mean ? ", class ceiling " + fmt(*ref.ceiling_mean) + " " + unit : "") +
         ", threshold " + fmt(result.threshold) + " " + unit +
         (config.threshold
              ? " (given)"
              : " (" + fmt(config.threshold_fraction) + " of the way to " + topName(ref) + ")");
}

std::string speedupLine(const ExperimentResult& result, const Speedups& sp) {
  std::string line = "speedup " + sp.pair.method + " vs " + sp.pair.baseline +
                     " by fraction of the way to " + std::string(topName(result.reference)) + ":";
  for (const auto& f : sp.by_fraction)
    line += " " + fmt(f.fraction) + " (" + fmt(f.threshold) + " " + result.reference.unit + ") " +
            (f.speedup               ? fmt(*f.speedup)
             : f.speedup_lower_bound ? ">= " + fmt(*f.speedup_lower_bound)
                                     : std::string("-")) +
            ";";
  line.pop_back();
  return line;
}

// A method's name as a summary.json key: "ga-is" -> "ga_is".
std::string keyOf(const std::string& name) {
  std::string k = name;
  for (char& ch : k)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return k;
}

// The pair's speedup keys. A summary without a pair keeps the default pair's keys, null (the
// same keys in every summary, and the bytes of the summaries written before pairs were data).
json speedupJson(const Speedups& sp) {
  const std::string m = keyOf(sp.pair.method), b = keyOf(sp.pair.baseline);
  json out;
  out["speedup_" + m + "_vs_" + b] = optionalValue(sp.speedup);
  out["speedup_lower_bound"] = optionalValue(sp.lower_bound);
  out["speedup_rule"] = "steps at which " + sp.pair.baseline +
                        "'s mean curve first reaches the threshold / the same for " +
                        sp.pair.method + "; when only " + sp.pair.method +
                        " reaches it, speedup_lower_bound = budget / " + sp.pair.method + " steps";
  json trials = json::array();
  for (const auto& v : sp.trials) trials.push_back(optionalValue(v));
  out["speedup_trials"] = trials;
  out["speedup_trials_median"] = optionalValue(sp.trials_median);
  out["speedup_trials_reaching_both"] = sp.trials_reaching_both;
  json by_fraction = json::object();
  for (const auto& f : sp.by_fraction)
    by_fraction[fmt(f.fraction)] = {{"threshold", f.threshold},
                                    {m + "_steps", optionalSteps(f.method_steps)},
                                    {b + "_steps", optionalSteps(f.baseline_steps)},
                                    {"speedup", optionalValue(f.speedup)},
                                    {"speedup_lower_bound", optionalValue(f.speedup_lower_bound)}};
  out["speedup_by_fraction"] = sp.by_fraction.empty() ? json(nullptr) : by_fraction;
  out["speedup_trials_rule"] =
      "speedup_trials[k] = " + sp.pair.baseline + " trial k's steps to the threshold / " +
      sp.pair.method + " trial k's, null unless both reach it within the budget (or " +
      sp.pair.method +
      " does at step 0); speedup_trials_reaching_both counts the pairs that reach it; "
      "speedup_by_fraction: the speedup rule at the threshold f of the way from the random "
      "policy to the top reference (null without one)";
  return out;
}

json figure6Json(const ExperimentConfig& config, const Plan& plan, const ExperimentResult& result) {
  json f6 = json::object();
  for (const MethodSpec* m : plan.fig6) {
    std::vector<Figure6Data> examined;
    for (const Figure6Data& f : result.figure6_trials)
      if (f.method == m->name) examined.push_back(f);
    const Figure6Accuracy a = figure6Accuracy(examined);
    f6[m->name] = {{"trials", examined.size()},
                   {"env_steps", config.figure6.steps},
                   {"children", a.children},
                   {"correlation_is_vs_real_mean",
                    std::isnan(a.correlation) ? json(nullptr) : json(a.correlation)},
                   {"mean_bias_is_minus_real", a.mean_bias},
                   {"mean_abs_error", a.mean_abs_error},
                   {"children_ess_mean", a.mean_ess}};
  }
  return f6;
}

// summary.json: the same bytes whatever the jobs, ranks or machine (timing.json holds those).
json summaryJson(const ExperimentConfig& config, const Plan& plan, const ExperimentResult& result,
                 const json& cfg) {
  const Reference& ref = result.reference;
  json summary;
  summary["unit"] = ref.unit;
  summary["threshold"] = result.threshold;
  const std::string top_rule =
      ref.ceiling_mean ? "the class ceiling (best policy of the class found by crawler search)"
                       : "the hand-made gait";
  summary["threshold_rule"] =
      config.threshold
          ? std::string("given in the configuration")
          : fmt(config.threshold_fraction) + " of the way from the random policy to " + top_rule;
  summary["reference"] = {{"random_policy_mean", ref.random_mean},
                          {"random_policy_std", ref.random_std},
                          {"hand_gait_mean", optionalValue(ref.gait_mean)},
                          {"class_ceiling_mean", optionalValue(ref.ceiling_mean)},
                          {"top", ref.ceiling_mean ? json("class_ceiling_mean")
                                  : ref.gait_mean  ? json("hand_gait_mean")
                                                   : json(nullptr)}};
  json methods = json::object();
  for (const auto& s : result.methods) {
    json t = json::array();
    for (const auto& x : s.trial_steps_to_threshold) t.push_back(optionalSteps(x));
    methods[s.name] = {{"steps_to_threshold", optionalSteps(s.steps_to_threshold)},
                       {"trial_steps_to_threshold", t},
                       {"trials_reaching", s.trials_reaching},
                       {"final_eval_mean", s.final_eval_mean},
                       {"final_eval_std", s.final_eval_std}};
    const json diag = isDiagnostics(runsOf(result.runs, s.name));
    if (!diag.is_null()) methods[s.name]["importance_sampling"] = diag;
  }
  summary["methods"] = methods;
  if (!result.figure6_trials.empty()) summary["figure6"] = figure6Json(config, plan, result);
  // the first pair's keys at the top level (the default pair's, null, when there is none);
  // every further pair's under other_speedups
  Speedups none;
  none.pair = {"ga-is", "naive-ga-1"};
  const json first = speedupJson(result.speedups.empty() ? none : result.speedups.front());
  for (const auto& [key, value] : first.items()) summary[key] = value;
  if (result.speedups.size() > 1) {
    json more = json::object();
    for (std::size_t k = 1; k < result.speedups.size(); ++k) {
      const Speedups& sp = result.speedups[k];
      more[sp.pair.method + " vs " + sp.pair.baseline] = speedupJson(sp);
    }
    summary["other_speedups"] = more;
  }
  summary["config"] = cfg;
  return summary;
}

json timingJson(const ExperimentResult& result) {
  json timing_methods = json::object();
  for (const auto& s : result.methods) {
    double wall = 0.0;
    int n = 0;
    for (const RunResult* r : runsOf(result.runs, s.name)) wall += r->wall_seconds, ++n;
    timing_methods[s.name] = {{"mean_wall_seconds_per_trial", n ? wall / n : 0.0}};
  }
  return json{{"wall_seconds", result.wall_seconds},
              {"jobs", result.jobs},
              {"ranks", result.ranks},
              {"hardware_threads", std::thread::hardware_concurrency()},
              {"methods", timing_methods}};
}

// figure6.csv / .png: the first method's trial 0; figure6-<name>.csv / .png: the others'.
std::string figureName(const Plan& plan, const std::string& method, const char* ext) {
  return (plan.fig6.empty() || method == plan.fig6.front()->name ? std::string("figure6")
                                                                 : "figure6-" + method) +
         ext;
}

std::vector<const Figure6Data*> plottedFigure6(const ExperimentResult& result) {
  std::vector<const Figure6Data*> figures;
  for (const Figure6Data& f : result.figure6_trials)
    if (f.trial == 0) figures.push_back(&f);
  return figures;
}

void writeFigure6Csvs(const ExperimentConfig& config, const std::string& out, const Plan& plan,
                      const ExperimentResult& result) {
  // a child's columns from is_value on, in both files
  auto childColumns = [&](std::ostream& o, const Figure6Child& c) {
    o << fmt(c.is_value) << ',' << fmt(c.ess) << ',' << config.figure6.episodes << ','
      << fmt(c.real_mean) << ',' << fmt(c.real_std) << ',' << fmt(c.real_min) << ','
      << fmt(c.real_max) << '\n';
  };
  for (const Figure6Data* f : plottedFigure6(result)) {
    std::ostringstream f6;
    f6 << "child,is_value,is_ess,episodes,real_mean,real_std,real_min,real_max\n";
    int i = 1;
    for (const auto& c : f->children) childColumns(f6 << i++ << ',', c);
    writeFileAtomic(fs::path(out) / figureName(plan, f->method, ".csv"), f6.str());
  }
  if (result.figure6_trials.empty()) return;
  std::ostringstream all;
  all << "method,trial,generation,env_steps,child,is_value,is_ess,episodes,real_mean,real_std,"
         "real_min,real_max\n";
  for (const Figure6Data& f : result.figure6_trials) {
    int k = 1;
    for (const auto& c : f.children)
      childColumns(all << f.method << ',' << f.trial << ',' << f.generation << ',' << f.env_steps
                       << ',' << k++ << ',',
                   c);
  }
  writeFileAtomic(fs::path(out) / "figure6_trials.csv", all.str());
}

// The gnuplot processes at once (they write different files); a figure that gnuplot is not
// there to draw is said, one that it failed to write whole is an error.
void drawFigures(const ExperimentConfig& config, const std::string& out, const Plan& plan,
                 const ExperimentResult& result, const Say& say) {
  const std::vector<const Figure6Data*> figures = plottedFigure6(result);
  std::vector<std::string> why6(figures.size());
  std::vector<std::exception_ptr> lost(figures.size());  // an image not written whole
  std::vector<std::thread> plots;
  for (std::size_t k = 0; k < figures.size(); ++k)
    plots.emplace_back([&, k] {
      const Figure6Data& f = *figures[k];
      try {
        why6[k] =
            runGnuplot(out, figureName(plan, f.method, ".gp"),
                       figure6Script(f, result.reference.unit, figureName(plan, f.method, "")),
                       figureName(plan, f.method, ".png"));
      } catch (...) {
        lost[k] = std::current_exception();
      }
    });
  std::string why;
  try {
    why = runGnuplot(out, "figure5.gp", figure5Script(result, config), "figure5.png");
  } catch (...) {
    for (std::thread& t : plots) t.join();
    throw;
  }
  for (std::thread& t : plots) t.join();
  for (const std::exception_ptr& e : lost)
    if (e) std::rethrow_exception(e);
  if (!why.empty()) say("figure5.png not drawn: " + why + " (the CSV files are written)");
  for (std::size_t k = 0; k < figures.size(); ++k)
    if (!why6[k].empty())
      say(figureName(plan, figures[k]->method, ".png") + " not drawn: " + why6[k] + " (" +
          figureName(plan, figures[k]->method, ".csv") + " is written)");
}

// The reference lines (rank 0) and the threshold they give, unless the configuration gives one.
double thresholdOf(const ExperimentConfig& config, const Reference& reference, int rank) {
  if (config.threshold) return *config.threshold;
  if (rank > 0) return 0.0;  // only rank 0 measures the reference lines and aggregates
  if (const auto t = derivedThreshold(reference, config.threshold_fraction)) return *t;
  throw std::invalid_argument(
      config.name + ": no threshold given and no hand gait or class ceiling to derive one from");
}

}  // namespace

ExperimentResult runExperiment(const ExperimentConfig& config, const std::string& out, int jobs,
                               const Progress& progress, Transport* transport, bool resume) {
  config.validate();
  if (jobs < 1) throw std::invalid_argument("jobs must be >= 1");
  const int rank = transport ? transport->rank() : 0;
  const int ranks = transport ? transport->size() : 1;
  const auto start = Clock::now();
  std::mutex mutex;
  const Say say = [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex);
    if (progress && rank == 0) progress(line);
  };
  const auto model = std::make_shared<const robot::RobotModel>(
      robot::loadUrdfFile(config.urdf, io::loadOptionsOf(config.robot)));
  ExperimentResult result;
  result.jobs = jobs;
  result.ranks = ranks;
  result.worker = rank > 0;
  tbb::task_arena arena(jobs);  // every parallel loop below, nested ones included, runs here

  // plan: the effective configuration (written first, so an interrupted experiment says what
  // it was), the reference lines and the threshold, the tasks
  json cfg = effectiveConfig(config);
  if (rank == 0) {
    fs::create_directories(out);
    bool fresh = !resume;
    if (resume) {
      if (const std::optional<json> description = checkResumable(out, cfg))
        cfg["description"] = *description;
      else
        fresh = true;
      if (fresh)
        say("nothing had finished in " + out + " (no config.json): starting from the beginning");
    }
    arena.execute([&] { result.reference = measureReference(config, model); });
    if (fresh) writeFileAtomic(fs::path(out) / "config.json", cfg.dump(2) + "\n");
  }
  result.threshold = thresholdOf(config, result.reference, rank);
  say(referenceLine(config, result));
  Plan plan = planTasks(config);
  result.runs.resize(plan.tasks.size());
  if (resume && rank == 0) reuseFinished(config, out, model, plan, result.runs, say);
  if (resume && transport) plan.finished = transport->broadcastFromRoot(plan.finished);
  if (plan.finished.size() != plan.tasks.size())
    throw std::runtime_error("the task list of rank 0 differs from this rank's");

  // execute this process's share; a worker rank sends its runs to rank 0 and is done
  const std::vector<std::size_t> mine = shareOf(plan, rank, ranks);
  executeTasks(config, out, model, plan, mine, result.runs, rank, arena, progress,
               result.reference.unit);
  if (rank > 0) {
    std::vector<std::pair<std::size_t, RunResult>> share;
    for (std::size_t t : mine) share.emplace_back(t, std::move(result.runs[t]));
    transport->sendToRoot(serializeRuns(share));
    result.runs.clear();
    result.wall_seconds = seconds(start);
    return result;
  }
  result.figure6_trials = std::move(plan.figure6);
  if (transport) gatherRuns(config, plan, out, model, *transport, result.runs, say);
  result.runs.erase(std::remove_if(result.runs.begin(), result.runs.end(),
                                   [](const RunResult& r) { return r.method.empty(); }),
                    result.runs.end());

  // aggregate, write, plot
  const Aggregates agg = aggregateMethods(config, result);
  for (const Speedups& sp : result.speedups)
    if (!sp.by_fraction.empty()) say(speedupLine(result, sp));
  result.wall_seconds = seconds(start);
  writeFileAtomic(fs::path(out) / "curves.csv", agg.curves_csv);
  writeFileAtomic(fs::path(out) / "figure5.dat", agg.figure5_dat);
  writeFileAtomic(fs::path(out) / "summary.json",
                  summaryJson(config, plan, result, cfg).dump(2) + "\n");
  writeFileAtomic(fs::path(out) / "timing.json", timingJson(result).dump(2) + "\n");
  writeFileAtomic(fs::path(out) / "config.json", cfg.dump(2) + "\n");
  writeFigure6Csvs(config, out, plan, result);
  drawFigures(config, out, plan, result, say);
  return result;
}

}  // namespace crawler::experiment
