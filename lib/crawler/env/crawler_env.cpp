#include "crawler/env/crawler_env.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "crawler/sim/world.hpp"

namespace crawler::env {
namespace {

[[noreturn]] void bad(const std::string& field, const std::string& why) {
  throw std::invalid_argument("env config: " + field + " " + why);
}

// Lowest z of a link's collision geometry with the link frame at `pose`.
double lowestPoint(const robot::Link& link, const Eigen::Isometry3d& pose) {
  double z = std::numeric_limits<double>::infinity();
  for (const auto& c : link.collisions) {
    const Eigen::Isometry3d t = pose * c.origin;
    const auto& g = c.geometry;
    switch (g.kind) {
      case robot::Geometry::Kind::Box:
        for (int k = 0; k < 8; ++k) {
          const Eigen::Vector3d corner(k & 1 ? 0.5 : -0.5, k & 2 ? 0.5 : -0.5, k & 4 ? 0.5 : -0.5);
          z = std::min(z, (t * corner.cwiseProduct(g.box_size)).z());
        }
        break;
      case robot::Geometry::Kind::Sphere: z = std::min(z, t.translation().z() - g.radius); break;
      case robot::Geometry::Kind::Cylinder: {
        const Eigen::Vector3d axis = t.linear().col(2);
        const double rim = g.radius * std::sqrt(std::max(0.0, 1.0 - axis.z() * axis.z()));
        for (double end : {-0.5, 0.5})
          z = std::min(z, (t.translation() + end * g.length * axis).z() - rim);
        break;
      }
      case robot::Geometry::Kind::Mesh:
        if (g.mesh)
          for (const auto& v : g.mesh->vertices) z = std::min(z, (t * v).z());
        break;
    }
  }
  return z;
}

}  // namespace

double forwardTravel(const Eigen::Vector3d& moved, double heading_degrees) {
  // heading 0 is exactly the x travel (the bits of every run before the setting existed)
  if (heading_degrees == 0.0) return moved.x();
  const double a = heading_degrees * (3.14159265358979323846 / 180.0);
  return std::cos(a) * moved.x() + std::sin(a) * moved.y();
}

void CrawlerEnvConfig::validate() const {
  if (!(physics_hz >= 30.0 && physics_hz <= 100000.0)) bad("physics_hz", "must be in [30, 1e5]");
  if (solver_iterations < 1) bad("solver_iterations", "must be >= 1");
  if (!(gravity >= 0.0)) bad("gravity", "must be >= 0");
  if (!(ground_friction >= 0.0)) bad("ground_friction", "must be >= 0");
  if (!(target_tolerance > 0.0 && target_tolerance < 0.5)) bad("target_tolerance", "must be in (0, 0.5)");
  if (!(step_timeout > 0.0)) bad("step_timeout", "must be > 0");
  if (touch_debounce < 1) bad("touch_debounce", "must be >= 1");
  if (!(touch_distance >= 0.0)) bad("touch_distance", "must be >= 0");
  if (!(min_reward_duration >= 0.0)) bad("min_reward_duration", "must be >= 0");
  if (!(settle_time >= 0.0)) bad("settle_time", "must be >= 0");
  if (!(drop_height >= 0.0)) bad("drop_height", "must be >= 0");
  if (!(servo_gain > 0.0)) bad("servo_gain", "must be > 0");
  if (!(fault_speed > 0.0)) bad("fault_speed", "must be > 0");
  if (!(fault_joint_factor >= 1.0)) bad("fault_joint_factor", "must be >= 1");
  if (reward == RewardKind::Reach && reach_link.empty())
    bad("reach_link", "must name a link for reward reach");
  if (!std::isfinite(reach_x) || !std::isfinite(reach_y) || !std::isfinite(reach_z))
    bad("reach_x/y/z", "must be finite");
  if (!(action_range > 0.0 && action_range <= 1.0)) bad("action_range", "must be in (0, 1]");
  if (!(heading >= -360.0 && heading <= 360.0)) bad("heading", "must be in [-360, 360] degrees");
  if (!(max_tilt > 0.0 && max_tilt <= 180.0)) bad("max_tilt", "must be in (0, 180] degrees");
}

void CrawlerEnvConfig::fields(core::FieldVisitor& v) {
  // the reward kind as its name (a text field with three choices)
  std::string r = reward == RewardKind::Speed ? "speed"
                  : reward == RewardKind::Reach ? "reach"
                                                : "displacement";
  v.visit({"reward",
           "displacement (cm per step), speed (cm per simulated second) or reach (cm closer to "
           "the target than at the start, for fixed-base arms)",
           0, 0, {"displacement", "speed", "reach"}},
          r);
  reward = r == "speed" ? RewardKind::Speed : r == "reach" ? RewardKind::Reach : RewardKind::Displacement;
  std::string end = touch_ends_step ? "touch" : "reached";
  v.visit({"step_end",
           "what ends a step besides the timeout and a fault: touch (the servos reach their "
           "targets or a touch bit changes, the paper's) or reached (the servos reach their "
           "targets; touch bits are still observed)",
           0, 0, {"touch", "reached"}},
          end);
  touch_ends_step = end == "touch";
  v.visit({"physics_hz", "fixed physics rate [Hz]", 30, 100000}, physics_hz);
  v.visit({"solver_iterations", "Bullet constraint solver iterations", 1, 100000},
          solver_iterations);
  v.visit({"gravity", "[m/s^2]", 0, 1000}, gravity);
  v.visit({"ground_friction", "multiplied with each link's lateral friction", 0, 1000},
          ground_friction);
  v.visit({"target_tolerance", "fraction of each joint's range counted as reached, (0, 0.5)", 0,
           0.5},
          target_tolerance);
  v.visit({"step_timeout", "longest step [s], > 0", 0, 1e6}, step_timeout);
  v.visit({"touch_debounce", "substeps a changed touch bit must persist", 1, 100000},
          touch_debounce);
  v.visit({"touch_distance", "contact points closer than this count as touch [m]", 0, 1},
          touch_distance);
  v.visit({"min_reward_duration", "speed reward: floor of the denominator [s]", 0, 1e6},
          min_reward_duration);
  v.visit({"settle_time", "settling once at construction [s]", 0, 1e6}, settle_time);
  v.visit({"drop_height", "gap under the lowest collider at reset [m]", 0, 100}, drop_height);
  v.visit({"servo_gain", "servo speed command per rad of error [1/s], > 0", 0, 1e6}, servo_gain);
  v.visit({"fault_speed",
           "base speed or spin above this is a blow-up, and a joint speed above the larger of "
           "this and fault_joint_factor x its URDF velocity limit [m/s, rad/s], > 0",
           0, 1e9},
          fault_speed);
  v.visit({"fault_joint_factor",
           "a joint faster than this many times its URDF velocity limit "
           "(and than fault_speed) is a blow-up, >= 1",
           1, 1e9},
          fault_joint_factor);
  v.visit({"reach_link", "reward reach: the URDF link whose frame origin reaches for the target"},
          reach_link);
  v.visit({"reach_x", "reward reach: target x in world [m]", -1e6, 1e6}, reach_x);
  v.visit({"reach_y", "reward reach: target y in world [m]", -1e6, 1e6}, reach_y);
  v.visit({"reach_z", "reward reach: target z in world [m]", -1e6, 1e6}, reach_z);
  v.visit({"action_range",
           "the fraction of each position servo's range its actions span, around its rest "
           "target (0 clamped into the range) on both sides, (0, 1]; 1: the whole range",
           0, 1},
          action_range);
  v.visit({"heading",
           "the forward direction of the displacement and speed rewards, degrees counterclockwise "
           "from world +x in the ground plane (90: a robot that drives along +y)",
           -360, 360},
          heading);
  v.visit({"max_tilt",
           "the robot has fallen over when its root link tilts more than this from its settled "
           "orientation's up: the step ends (fell, reward 0) and so does the episode, worth 0 "
           "[degrees], (0, 180]; 180: never",
           0, 180},
          max_tilt);
}

struct CrawlerEnv::Impl {
  sim::WorldConfig world_config;
  std::unique_ptr<sim::World> world;
  Eigen::VectorXd rest;                 // rest joint targets (J)
  Eigen::VectorXd start_q;              // joint positions after settling (J)
  Eigen::VectorXd lower, range;         // action 0 and 1 map to lower, lower + range (J)
  Eigen::VectorXd q_lower, q_range;     // joint positions observed over [q_lower, +q_range] (J)
  std::vector<int> positional;          // the position-driven slots: the "reached" test
  Eigen::VectorXd reached_tolerance;      // per positional slot [rad or m]
  std::string last_fault;
  const robot::Frame* reach = nullptr;  // reward reach: the reaching frame
  double reach_start = 0.0;             // its distance to the target at reset [m]
  Eigen::VectorXd q_scratch;            // joint positions inside the substep loop (J)
  std::vector<bool> touch;              // debounced touch state (T)
  std::vector<int> touch_pending;       // substeps the raw state has differed (T)
  bool faulted = false;
  Eigen::Vector3d up_in_root = Eigen::Vector3d::UnitZ();  // world up when settled, in root frame
  double min_up_z = -2.0;  // cos(max_tilt): its up's z below this, the robot fell (-2: never)
  std::function<void(double)> observer;
};

CrawlerEnv::CrawlerEnv(std::shared_ptr<const robot::RobotModel> model, CrawlerEnvConfig config)
    : model_(std::move(model)), config_(config), impl_(std::make_unique<Impl>()) {
  if (!model_) throw std::invalid_argument("CrawlerEnv: no model");
  config_.validate();
  const int J = model_->actionSize();
  const int S = model_->observationSize();
  spaces_.observation = Box{Eigen::VectorXd::Zero(S), Eigen::VectorXd::Ones(S)};
  spaces_.action = Box{Eigen::VectorXd::Zero(J), Eigen::VectorXd::Ones(J)};
  auto& m = *impl_;
  m.lower.resize(J);
  m.range.resize(J);
  m.q_lower.resize(J);
  m.q_range.resize(J);
  m.rest = Eigen::VectorXd::Zero(J);
  for (int a = 0; a < J; ++a) {
    const auto& j = model_->joints()[static_cast<std::size_t>(model_->actuatedJoints()[static_cast<std::size_t>(a)])];
    m.q_lower[a] = j.lower;
    m.q_range[a] = j.upper - j.lower;
    if (j.drive == robot::Joint::Drive::Velocity) {
      // a velocity servo: action 0..1 is a speed in [-velocity, +velocity], 0.5 stands still
      m.lower[a] = -j.velocity;
      m.range[a] = 2.0 * j.velocity;
      m.rest[a] = 0.0;
    } else {
      m.rest[a] = std::clamp(0.0, j.lower, j.upper);
      if (config_.action_range == 1.0) {  // the whole range (the bits of before the setting)
        m.lower[a] = j.lower;
        m.range[a] = j.upper - j.lower;
      } else {  // the fraction action_range of the range on each side of the rest target
        m.lower[a] = m.rest[a] - config_.action_range * (m.rest[a] - j.lower);
        m.range[a] = config_.action_range * (j.upper - j.lower);
      }
      m.positional.push_back(a);
    }
  }
  m.reached_tolerance.resize(static_cast<Eigen::Index>(m.positional.size()));
  for (std::size_t k = 0; k < m.positional.size(); ++k)
    m.reached_tolerance[static_cast<Eigen::Index>(k)] =
        config_.target_tolerance * m.range[m.positional[k]];
  if (config_.reward == RewardKind::Reach) {
    m.reach = model_->frame(config_.reach_link);
    if (!m.reach)
      throw std::invalid_argument(model_->source() + ": reach_link '" + config_.reach_link +
                                  "' is not a link of the robot");
  }
  m.world_config.physics_hz = config_.physics_hz;
  m.world_config.solver_iterations = config_.solver_iterations;
  m.world_config.gravity = config_.gravity;
  m.world_config.ground_friction = config_.ground_friction;
  m.world_config.servo_gain = config_.servo_gain;
  m.world_config.touch_distance = config_.touch_distance;
  // place the robot so its lowest collider in the rest pose hangs drop_height above the ground
  {
    sim::World probe(*model_, m.world_config, m.rest);
    const auto poses = probe.linkPoses();
    double z = std::numeric_limits<double>::infinity();
    for (std::size_t li = 0; li < poses.size(); ++li)
      z = std::min(z, lowestPoint(model_->links()[li], poses[li]));
    if (!std::isfinite(z)) throw std::invalid_argument(model_->source() + ": robot has no collision geometry");
    // a fixed base stays where the URDF puts it (a `world` root: the world origin), lifted
    // only when a collider would start inside the ground
    const double lift =
        model_->fixedBase() ? std::max(0.0, -z + config_.drop_height) : -z + config_.drop_height;
    m.world_config.base_pose.translation() = Eigen::Vector3d(0, 0, lift);
  }
  // settle once; every reset then starts a fresh world at the settled pose, at rest
  {
    sim::World settling(*model_, m.world_config, m.rest);
    settling.setServoTargets(m.rest);
    const auto n = static_cast<long>(std::lround(config_.settle_time * config_.physics_hz));
    for (long k = 0; k < n; ++k) settling.step();
    if (!settling.finite())
      throw std::invalid_argument(model_->source() + ": the robot blows up while settling at rest");
    m.world_config.base_pose = settling.basePose();
    m.start_q = settling.jointPositions();
  }
  m.up_in_root = m.world_config.base_pose.linear().transpose() * Eigen::Vector3d::UnitZ();
  if (config_.max_tilt < 180.0)
    m.min_up_z = std::cos(config_.max_tilt * (3.14159265358979323846 / 180.0));
  reset(0);
}

CrawlerEnv::~CrawlerEnv() = default;

Eigen::VectorXd CrawlerEnv::reset(std::uint64_t /*seed*/) {
  auto& m = *impl_;
  m.world = std::make_unique<sim::World>(*model_, m.world_config, m.start_q);
  m.world->setServoTargets(m.rest);
  m.faulted = false;
  if (m.reach) m.reach_start = reachDistance();
  // a fresh world has run no collision detection yet: its contacts are queried (a robot that
  // stands on its feet observes them touching at decision 0)
  m.touch = m.world->touchesNow();
  m.touch_pending.assign(m.touch.size(), 0);
  Eigen::VectorXd obs(model_->observationSize());
  const Eigen::VectorXd q = m.world->jointPositions();
  const int J = model_->actionSize();
  for (int a = 0; a < J; ++a) obs[a] = std::clamp((q[a] - m.q_lower[a]) / m.q_range[a], 0.0, 1.0);
  for (std::size_t s = 0; s < m.touch.size(); ++s) obs[J + static_cast<Eigen::Index>(s)] = m.touch[s] ? 1.0 : 0.0;
  return obs;
}

StepResult CrawlerEnv::step(const Eigen::VectorXd& action) {
  auto& m = *impl_;
  const int J = model_->actionSize();
  if (action.size() != J)
    throw std::invalid_argument("CrawlerEnv::step: action size " + std::to_string(action.size()) +
                                " != " + std::to_string(J));
  if (!action.allFinite()) throw std::invalid_argument("CrawlerEnv::step: non-finite action");
  ++total_steps_;
  StepResult r;
  auto observe = [&] {
    Eigen::VectorXd obs(model_->observationSize());
    const Eigen::VectorXd q = m.world->jointPositions();
    for (int a = 0; a < J; ++a) {
      const double x = (q[a] - m.q_lower[a]) / m.q_range[a];
      obs[a] = std::isfinite(x) ? std::clamp(x, 0.0, 1.0) : 0.5;
    }
    for (std::size_t s = 0; s < m.touch.size(); ++s)
      obs[J + static_cast<Eigen::Index>(s)] = m.touch[s] ? 1.0 : 0.0;
    return obs;
  };
  if (m.faulted) {
    r.observation = observe();
    r.end = StepEnd::Fault;
    return r;
  }
  const Eigen::VectorXd a = action.cwiseMax(0.0).cwiseMin(1.0);
  const Eigen::VectorXd target = m.lower + a.cwiseProduct(m.range);
  m.world->setServoTargets(target);
  const Eigen::Vector3d p0 = m.world->basePosition();
  const double t0 = m.world->time();
  const long max_substeps =
      std::max(1L, static_cast<long>(std::lround(config_.step_timeout * config_.physics_hz)));
  const Eigen::VectorXd& tolerance = m.reached_tolerance;
  const bool all_positional = m.positional.size() == static_cast<std::size_t>(J);
  r.end = StepEnd::Timeout;
  Eigen::VectorXd& q = m.q_scratch;
  for (long k = 0; k < max_substeps; ++k) {
    m.world->step();
    ++r.substeps;
    if (m.observer) m.observer(m.world->time());
    std::string why;
    if (!m.world->finite() || m.world->maxLinkSpeed() > config_.fault_speed)
      // the quick bound passed its limit: judge each quantity against its own
      why = m.world->fault(config_.fault_speed, config_.fault_joint_factor);
    if (!why.empty()) {
      m.last_fault = std::move(why);
      m.faulted = true;
      r.end = StepEnd::Fault;
      break;
    }
    if (m.min_up_z > -2.0 && (m.world->basePose().linear() * m.up_in_root).z() < m.min_up_z) {
      r.end = StepEnd::Fell;
      break;
    }
    bool changed = false;
    for (std::size_t s = 0; s < m.touch.size(); ++s) {
      if (m.world->touching(static_cast<int>(s)) != m.touch[s]) {
        if (++m.touch_pending[s] >= config_.touch_debounce) {
          m.touch[s] = !m.touch[s];
          m.touch_pending[s] = 0;
          changed = true;
        }
      } else {
        m.touch_pending[s] = 0;
      }
    }
    if (changed && config_.touch_ends_step) {
      r.end = StepEnd::TouchChanged;
      break;
    }
    // velocity-driven joints turn through the step: only the position-driven ones "reach"
    if (m.positional.empty()) continue;
    m.world->jointPositions(q);
    bool reached = true;
    if (all_positional) {
      reached = ((q - target).cwiseAbs().array() <= tolerance.array()).all();
    } else {
      for (std::size_t p = 0; p < m.positional.size() && reached; ++p)
        reached = std::abs(q[m.positional[p]] - target[m.positional[p]]) <=
                  tolerance[static_cast<Eigen::Index>(p)];
    }
    if (reached) {
      r.end = StepEnd::Reached;
      break;
    }
  }
  total_substeps_ += static_cast<std::uint64_t>(r.substeps);
  r.sim_seconds = m.world->time() - t0;
  r.observation = observe();
  if (r.end != StepEnd::Fault && r.end != StepEnd::Fell) {
    const double dx_cm = 100.0 * forwardTravel(m.world->basePosition() - p0, config_.heading);
    switch (config_.reward) {
      case RewardKind::Displacement: r.reward = dx_cm; break;
      case RewardKind::Speed:
        r.reward = dx_cm / std::max(r.sim_seconds, config_.min_reward_duration);
        break;
      case RewardKind::Reach: r.reward = 100.0 * std::max(0.0, m.reach_start - reachDistance()); break;
    }
  }
  return r;
}

std::string CrawlerEnv::describe() const {
  std::ostringstream o;
  o << "CrawlerEnv(" << model_->source() << ", J=" << model_->actionSize()
    << ", T=" << model_->touchSensors().size() << ", " << config_.physics_hz << " Hz, timeout "
    << config_.step_timeout << " s, reward " << rewardUnit() << ")";
  return o.str();
}

std::string CrawlerEnv::rewardUnit() const {
  return config_.reward == RewardKind::Speed ? "cm/s" : "cm/step";
}

double CrawlerEnv::reachDistance() const {
  const auto& m = *impl_;
  const Eigen::Isometry3d link = m.world->linkPoses()[static_cast<std::size_t>(m.reach->link)];
  const Eigen::Vector3d target(config_.reach_x, config_.reach_y, config_.reach_z);
  return ((link * m.reach->offset).translation() - target).norm();
}

void CrawlerEnv::setSubstepObserver(std::function<void(double)> observer) {
  impl_->observer = std::move(observer);
}
LinkPoses CrawlerEnv::linkPoses() const { return impl_->world->linkPoses(); }
std::string CrawlerEnv::lastFault() const {
  return impl_->last_fault;
}
Eigen::Vector3d CrawlerEnv::bodyPosition() const { return impl_->world->basePosition(); }
Eigen::VectorXd CrawlerEnv::jointPositions() const { return impl_->world->jointPositions(); }
double CrawlerEnv::simTime() const { return impl_->world->time(); }
Eigen::VectorXd CrawlerEnv::servoCommands(const Eigen::VectorXd& action) const {
  if (action.size() != impl_->lower.size())
    throw std::invalid_argument("CrawlerEnv::servoCommands: an action of size " +
                                std::to_string(action.size()) + " for " +
                                std::to_string(impl_->lower.size()) + " joints");
  return impl_->lower + action.cwiseMax(0.0).cwiseMin(1.0).cwiseProduct(impl_->range);
}
Eigen::VectorXd CrawlerEnv::restAction() const {
  const Impl& m = *impl_;
  Eigen::VectorXd a(m.lower.size());
  for (Eigen::Index k = 0; k < a.size(); ++k)
    a[k] = m.range[k] > 0.0 ? (m.rest[k] - m.lower[k]) / m.range[k] : 0.5;
  return a;
}
Eigen::Isometry3d CrawlerEnv::settledBasePose() const { return impl_->world_config.base_pose; }

}  // namespace crawler::env
