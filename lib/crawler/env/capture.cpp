#include "crawler/env/capture.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

namespace crawler::env {

Capture captureEpisode(CrawlerEnv& env, Controller& controller, int frames, double fps,
                       std::uint64_t seed) {
  if (frames < 1) throw std::invalid_argument("captureEpisode: frames must be >= 1");
  if (!(fps > 0.0)) throw std::invalid_argument("captureEpisode: fps must be > 0");
  Capture c;
  c.frames.reserve(static_cast<std::size_t>(frames));
  double t0 = 0.0, next_t = 0.0;
  const double dt = 1.0 / fps;
  auto capture = [&](double t) {
    c.frames.push_back({t - t0, env.linkPoses(), env.jointPositions(), env.bodyPosition()});
  };
  auto more = [&] { return static_cast<int>(c.frames.size()) < frames; };
  // frame 0 at the reset, the rest at their sim times inside the steps (the substep observer);
  // the episode ends when the frames are there
  struct Observer final : EpisodeObserver {
    std::function<void()> start;
    std::function<bool()> go_on;
    void started(const Eigen::VectorXd&) override { start(); }
    bool stepped(int, const Eigen::VectorXd&, const Eigen::VectorXd&, const StepResult&) override {
      return go_on();
    }
  } observer;
  observer.start = [&] {
    t0 = env.simTime();
    capture(t0);
    next_t = t0 + dt;
  };
  observer.go_on = more;
  env.setSubstepObserver([&](double t) {
    if (more() && t >= next_t - 1e-9) {
      capture(t);
      next_t += dt;
    }
  });
  try {
    const EpisodeRun run = runEpisode(
        env, controller, frames > 1 ? std::numeric_limits<int>::max() : 0, seed, &observer);
    c.steps = run.episode.length();
    c.faulted = run.episode.faulted;
    c.fell = run.last_end == StepEnd::Fell;
  } catch (...) {
    env.setSubstepObserver(nullptr);
    throw;
  }
  env.setSubstepObserver(nullptr);
  return c;
}

std::vector<std::size_t> pickCycle(const std::vector<CapturedFrame>& f, int k, double* period_s,
                                   Motion* motion) {
  const std::size_t n = f.size();
  *period_s = 0.0;
  *motion = Motion::Aperiodic;
  auto spread = [&](std::size_t first, std::size_t span) {
    std::vector<std::size_t> idx;
    const std::size_t m = std::min<std::size_t>(static_cast<std::size_t>(k), span);
    for (std::size_t i = 0; i < m; ++i) idx.push_back(first + (i * span) / m);
    return idx;
  };
  if (n < 12 || f.front().q.size() == 0) return spread(0, n);
  const std::size_t s = n / 3;
  const Eigen::Index J = f.front().q.size();
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(J), var = Eigen::VectorXd::Zero(J);
  for (std::size_t t = s; t < n; ++t) mean += f[t].q;
  mean /= static_cast<double>(n - s);
  for (std::size_t t = s; t < n; ++t) var += (f[t].q - mean).cwiseAbs2();
  var /= static_cast<double>(n - s);
  Eigen::VectorXd scale(J);
  // Joints moving less than ~0.2 degrees rms count as still.
  for (Eigen::Index i = 0; i < J; ++i) scale[i] = var[i] > 1e-5 ? 1.0 / std::sqrt(var[i]) : 0.0;
  if (scale.isZero()) {
    *motion = Motion::Still;
    return spread(0, n);
  }
  const std::size_t max_lag = (n - s) / 2;
  std::vector<double> d(max_lag + 2, 0.0);
  for (std::size_t lag = 1; lag <= max_lag + 1 && s + lag < n; ++lag) {
    double sum = 0.0;
    for (std::size_t t = s; t + lag < n; ++t)
      sum += (f[t + lag].q - f[t].q).cwiseProduct(scale).squaredNorm();
    d[lag] = sum / static_cast<double>(n - s - lag) / (2.0 * static_cast<double>(J));
  }
  double peak = 0.0, rough_d = 0.6;
  std::size_t rough_lag = 0;
  for (std::size_t lag = 2; lag <= max_lag; ++lag) {
    peak = std::max(peak, d[lag - 1]);
    if (peak <= 0.5 || d[lag] > d[lag - 1] || d[lag] > d[lag + 1]) continue;  // not a dip
    if (d[lag] < 0.2) {
      *period_s = f[n - 1].t - f[n - 1 - lag].t;
      *motion = Motion::Cycle;
      return spread(n - 1 - lag, lag);
    }
    if (d[lag] < rough_d) rough_d = d[lag], rough_lag = lag;
  }
  if (rough_lag > 0) {
    *period_s = f[n - 1].t - f[n - 1 - rough_lag].t;
    *motion = Motion::Rough;
    return spread(n - 1 - rough_lag, rough_lag);
  }
  std::size_t span = 1;
  while (span < n - 1 && f[n - 1].t - f[n - 1 - span].t < kAperiodicWindow) ++span;
  return spread(n - 1 - span, span + 1);
}

}  // namespace crawler::env
