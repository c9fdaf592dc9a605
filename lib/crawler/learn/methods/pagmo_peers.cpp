// The stock optimisers GA-IS is compared with: pagmo2's CMA-ES ("cmaes") and xNES ("xnes"),
// through the ask/tell adapter crawler::peers::PagmoAskTell. Each candidate is valued by one
// sampled episode of M steps (its mean reward per step), charged like the naive GA's children:
// a generation costs population x M env steps, the initial one included.
//
// Generation 0 is `population` policies drawn as the GA draws its initial ones (parameters
// ~ N(0, init_stddev^2), clamped into the box); pagmo then centres its search distribution on
// the best of them. The box is [-bound, bound]^P with bound 10: beyond |theta| ~ 10 the
// sigmoid-Gaussian's sigmoids are saturated (sigmoid(10) = 0.99995), so the box holds every
// distinguishable policy. pagmo scales its initial step by the box width: a per-coordinate
// standard deviation of sigma0 x 2 x bound, 2 with the default sigma0 = 0.1, the GA's
// init_stddev. The population defaults to 14, CMA-ES's usual 4 + 3 ln P rounded up for the
// largest shipped robot's 30-ish parameters (the default crawler has 14: its own default would
// be 11). The best policy is the best candidate ever valued (pagmo's champion), its value that
// one episode's, as the naive GA's best.
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "crawler/core/stats.hpp"
#include "crawler/learn/method.hpp"
#include "crawler/peers/pagmo_ask_tell.hpp"

namespace crawler::learn {

namespace {

struct PeerSearchSettings : SettingsBase<PeerSearchSettings> {
  int population = 14;
  int episode_steps = 20;
  double init_stddev = 2.0;
  double sigma0 = 0.1;
  double bound = 10.0;
  void fields(core::FieldVisitor& v) override {
    v.visit({"population", "lambda: candidates per generation (CMA-ES >= 5, xNES >= 4)", 4, 100000},
            population);
    v.visit({"episode_steps", "M: steps of the one episode that values a candidate", 1, 1000000},
            episode_steps);
    v.visit({"init_stddev", "initial policies ~ N(0, s^2) each (generation 0)", 0, 100},
            init_stddev);
    v.visit({"sigma0", "initial step as a fraction of the box width (sd = sigma0 x 2 x bound)",
             1e-6, 1},
            sigma0);
    v.visit({"bound", "the search box is [-bound, bound] in every parameter", 1e-3, 1e6}, bound);
  }
};

class PeerSearch : public Algorithm {
 public:
  PeerSearch(peers::PeerAlgorithm algorithm, const PeerSearchSettings& s,
             const policy::PolicyShape& shape, core::Rng& rng)
      : settings_(s),
        parameters_(shape.parameterCount()),
        adapter_(make(algorithm, s, shape, rng)) {}

  std::vector<EpisodeRequest> ask(core::Rng&) override {
    std::vector<EpisodeRequest> out;
    for (const Eigen::VectorXd& c : adapter_.ask()) out.push_back({c, settings_.episode_steps, {}});
    return out;
  }

  void tell(std::vector<core::Episode> episodes, core::Rng&) override {
    last_values_.clear();
    for (const core::Episode& e : episodes) last_values_.push_back(e.meanReward());
    adapter_.tell(last_values_);
  }

  Eigen::VectorXd best() const override {
    return adapter_.generations() > 0 ? adapter_.best() : adapter_.ask().front();
  }
  double bestValue() const override {
    return adapter_.generations() > 0 ? adapter_.bestValue()
                                      : std::numeric_limits<double>::quiet_NaN();
  }
  std::uint64_t nextIterationSteps() const override {
    return std::uint64_t(settings_.population) * std::uint64_t(settings_.episode_steps);
  }
  Diagnostics diagnostics() const override {
    if (last_values_.empty()) return {};
    return {{"population_mean", core::mean(last_values_)}};
  }

  void save(core::BinaryWriter& w) const override {
    w.str(adapter_.serialize());
    w.u64(last_values_.size());
    for (double v : last_values_) w.f64(v);
  }
  void load(core::BinaryReader& r) override {
    try {
      adapter_ = peers::PagmoAskTell::deserialize(r.str());
    } catch (const std::invalid_argument& e) {
      r.fail(std::string("optimiser state: ") + e.what());
    }
    if (adapter_.dimension() != parameters_ ||
        adapter_.settings().population != settings_.population)
      r.fail("optimiser state of another configuration");
    const std::uint64_t n = r.u64();
    if (n > std::uint64_t(settings_.population)) r.fail("too many values");
    last_values_.clear();
    for (std::uint64_t k = 0; k < n; ++k) last_values_.push_back(r.f64());
  }

 private:
  static peers::PagmoAskTell make(peers::PeerAlgorithm algorithm, const PeerSearchSettings& s,
                                  const policy::PolicyShape& shape, core::Rng& rng) {
    std::vector<Eigen::VectorXd> initial;
    for (int j = 0; j < s.population; ++j) {
      Eigen::VectorXd t(shape.parameterCount());
      for (Eigen::Index k = 0; k < t.size(); ++k)
        t(k) = std::clamp(s.init_stddev * core::standardNormal(rng), -s.bound, s.bound);
      initial.push_back(std::move(t));
    }
    peers::PeerSettings p;
    p.population = s.population;
    p.sigma0 = s.sigma0;
    p.bound = s.bound;
    return peers::PagmoAskTell(algorithm, p, std::move(initial), rng());
  }

  PeerSearchSettings settings_;
  int parameters_;
  peers::PagmoAskTell adapter_;
  std::vector<double> last_values_;  // the last generation's values
};

MethodInfo peerMethod(peers::PeerAlgorithm algorithm, const char* description) {
  MethodInfo m;
  m.name = peers::toString(algorithm);
  m.description = description;
  m.iteration = "generation";
  m.defaults = [] { return std::make_unique<PeerSearchSettings>(); };
  m.make = [algorithm](const MethodContext& ctx) -> std::unique_ptr<Algorithm> {
    const auto& p = dynamic_cast<const PeerSearchSettings&>(ctx.settings);
    if (p.population < peers::minimumPopulation(algorithm))
      throw std::invalid_argument(
          std::string(peers::toString(algorithm)) +
          " needs population >= " + std::to_string(peers::minimumPopulation(algorithm)));
    return std::make_unique<PeerSearch>(algorithm, p, ctx.shape, ctx.rng);
  };
  m.first_iteration_steps = [](const MethodSettings& s) {
    const auto& p = dynamic_cast<const PeerSearchSettings&>(s);
    return std::uint64_t(p.population) * std::uint64_t(p.episode_steps);
  };
  m.describe_first_iteration = [](const MethodSettings& s) {
    const auto& p = dynamic_cast<const PeerSearchSettings&>(s);
    return "the first generation (" + std::to_string(p.population) + " x " +
           std::to_string(p.episode_steps) + " = " +
           std::to_string(std::uint64_t(p.population) * std::uint64_t(p.episode_steps)) +
           " env steps)";
  };
  return m;
}

}  // namespace

MethodInfo cmaesMethod() {
  return peerMethod(peers::PeerAlgorithm::Cmaes,
                    "pagmo2's CMA-ES: every candidate valued by one episode of its own");
}

MethodInfo xnesMethod() {
  return peerMethod(peers::PeerAlgorithm::Xnes,
                    "pagmo2's xNES: every candidate valued by one episode of its own");
}

}  // namespace crawler::learn
