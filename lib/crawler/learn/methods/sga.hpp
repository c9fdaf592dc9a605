// Sga: Kimura's stochastic gradient ascent (the paper's SGA baseline, [2]) with an eligibility
// trace and a running reward baseline, updating at every step:
//   e_t = grad log pi(a_t | x_t), D_t = e_t + trace_decay D_{t-1} (D reset per episode),
//   theta += learning_rate (r_t - b) D_t  (the step clipped to norm max_update_norm if > 0),
//   b += baseline_rate (r_t - b)          (running reward baseline, starts at the first reward).
// One iteration is one episode of episode_steps steps, run through EpisodeRequest::after_step.
// Its own value is the running baseline b, and its best policy is the current one.
#pragma once

#include "crawler/learn/algorithm.hpp"
#include "crawler/learn/method.hpp"
#include "crawler/learn/settings.hpp"
#include "crawler/policy/policy.hpp"

namespace crawler::learn {

struct SgaSettings : SettingsBase<SgaSettings> {
  int episode_steps = 20;        // steps per episode (the trace is reset at each reset)
  double init_stddev = 2.0;      // initial parameters ~ N(0, init_stddev^2) each (as the GA's)
  double learning_rate = 0.01;   // alpha (measured on the default crawler: 0.003 / 0.01 / 0.03 /
                                 // 0.1 end at 3.2 / 3.2 / 0.05 / 0.2 cm/step; see the README)
  double trace_decay = 0.9;      // gamma in [0, 1)
  double baseline_rate = 0.05;   // in (0, 1]
  double max_update_norm = 1.0;  // per-step clip of |delta theta|; 0 disables
  void fields(core::FieldVisitor& v) override;
  void validateMore() const override;
};

class Sga : public Algorithm {
 public:
  // The initial parameters are drawn from `rng`.
  Sga(const SgaSettings& settings, policy::PolicyShape shape, core::Rng& rng);

  std::vector<EpisodeRequest> ask(core::Rng& rng) override;
  void tell(std::vector<core::Episode> episodes, core::Rng& rng) override;
  Eigen::VectorXd best() const override { return theta_; }
  double bestValue() const override;
  std::uint64_t nextIterationSteps() const override {
    return static_cast<std::uint64_t>(settings_.episode_steps);
  }
  void save(core::BinaryWriter& w) const override;
  void load(core::BinaryReader& r) override;

  const Eigen::VectorXd& parameters() const { return theta_; }
  double baseline() const { return baseline_; }

 private:
  // One step's update (the after_step hook): returns the parameters that act next.
  const Eigen::VectorXd& update(const Eigen::VectorXd& x, int t, const Eigen::VectorXd& a,
                                double reward);

  SgaSettings settings_;
  policy::PolicyShape shape_;
  Eigen::VectorXd theta_;
  Eigen::VectorXd trace_;  // within an episode only
  double baseline_ = 0.0;
  bool has_baseline_ = false;
};

MethodInfo sgaMethod();

}  // namespace crawler::learn
