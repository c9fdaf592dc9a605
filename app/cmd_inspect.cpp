// `crawler inspect URDF`: the model summary a user checks before training a new arm, then the
// env it gives with the env flags (as train's): where the robot settles, what touches, and what
// each joint's actions command.
#include <algorithm>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "crawler/env/crawler_env.hpp"
#include "crawler/policy/policy.hpp"
#include "crawler/robot/plausibility.hpp"
#include "crawler/robot/robot_model.hpp"

namespace crawler::app {

void addInspectCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("inspect",
                                 "Print a URDF robot's links, actuated joints, touch "
                                 "sensors and the sizes learning will use");
  auto path = std::make_shared<std::string>();
  auto flags = std::make_shared<RobotFlags>();
  auto env_flags = std::make_shared<EnvFlags>();
  cmd->add_option("urdf", *path, "URDF file")->required()->transform(dataFile());
  addRobotFlags(*cmd, *flags);
  addEnvFlags(*cmd, *env_flags);
  cmd->callback([path, flags, env_flags] {
    const env::CrawlerEnvConfig env_config = envConfigFrom(*env_flags);
    const auto model = loadRobot(*path, robotSpec(*flags));
    const robot::RobotModel& m = *model;
    std::printf("robot %s (%s)\n", m.name().c_str(), m.source().c_str());
    std::printf("links %zu, total mass %.3f kg, root '%s', %s base\n", m.links().size(),
                m.totalMass(), m.links()[static_cast<std::size_t>(m.rootLink())].name.c_str(),
                m.fixedBase() ? "fixed" : "floating");
    std::printf("loader notes %zu\n", m.notes().size());
    for (const std::string& n : m.notes()) std::printf("  %s\n", n.c_str());
    const std::vector<std::string> implausible = robot::plausibilityWarnings(m);
    std::printf("plausibility warnings %zu\n", implausible.size());
    for (const std::string& w : implausible) std::printf("  %s\n", w.c_str());
    for (int li : m.topologicalLinks()) {
      const auto& l = m.links()[static_cast<std::size_t>(li)];
      std::printf("  link %-14s mass %.3f kg  visuals %zu  collisions %zu", l.name.c_str(),
                  l.inertial.mass, l.visuals.size(), l.collisions.size());
      std::size_t triangles = 0;
      for (const auto& v : l.visuals)
        if (v.geometry.mesh) triangles += v.geometry.mesh->triangles.size();
      for (const auto& c : l.collisions)
        if (c.geometry.mesh) triangles += c.geometry.mesh->triangles.size();
      if (triangles > 0) std::printf("  mesh triangles %zu", triangles);
      if (l.lateral_friction) std::printf("  friction %.2f", *l.lateral_friction);
      std::printf("\n");
    }
    std::printf("actuated joints (action order) J = %d\n", m.actionSize());
    for (int ji : m.actuatedJoints()) {
      const auto& j = m.joints()[static_cast<std::size_t>(ji)];
      std::printf(
          "  joint %-12s %-10s %s -> %s  limits [%.3f, %.3f]  effort %.2f  velocity %.2f%s\n",
          j.name.c_str(), robot::toString(j.type),
          m.links()[static_cast<std::size_t>(j.parent_link)].name.c_str(),
          m.links()[static_cast<std::size_t>(j.child_link)].name.c_str(), j.lower, j.upper,
          j.effort, j.velocity, j.drive == robot::Joint::Drive::Velocity ? "  velocity servo" : "");
    }
    std::size_t fixed = 0;
    for (const auto& j : m.joints()) fixed += j.type == robot::JointType::Fixed;
    std::printf("fixed joints %zu, mimic joints %zu\n", fixed, m.mimicJoints().size());
    for (int ji : m.mimicJoints()) {
      const auto& j = m.joints()[static_cast<std::size_t>(ji)];
      std::printf("  joint %-12s follows %s x %.3f %+.3f\n", j.name.c_str(),
                  m.joints()[static_cast<std::size_t>(j.mimic->leader)].name.c_str(),
                  j.mimic->multiplier, j.mimic->offset);
    }
    std::printf("touch sensors T = %zu\n", m.touchSensors().size());
    for (const auto& s : m.touchSensors())
      std::printf("  sensor %-12s on link %s\n", s.name.c_str(),
                  m.links()[static_cast<std::size_t>(s.link)].name.c_str());
    const int S = m.observationSize(), J = m.actionSize();
    std::printf("observation S = J + T = %d, action J = %d\n", S, J);
    // every class of the registry (--policy-class), with its size for this robot
    int width = 0;
    for (const policy::PolicyClass* c : policy::policyClasses())
      width = std::max(width, int(std::strlen(c->name())));
    for (const policy::PolicyClass* c : policy::policyClasses())
      std::printf("policy class %-*s  parameters %d\n", width, c->name(), c->parameterCount(S, J));
    std::fflush(stdout);  // the model's summary stands whatever the env says

    // the env of these flags, as train builds it: settled once at rest, every reset from there
    std::unique_ptr<env::CrawlerEnv> e;
    try {
      e = std::make_unique<env::CrawlerEnv>(model, env_config);
    } catch (const std::invalid_argument& err) {
      throw InputError(err.what());
    }
    const Eigen::VectorXd x = e->reset(0);
    std::printf("env %s\n", e->describe().c_str());
    const Eigen::Isometry3d base = e->settledBasePose();
    const Eigen::Vector3d up = base.linear().col(2);  // the root's z axis in world
    const double tilt = std::acos(std::clamp(up.z(), -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
    std::printf("settled at rest (%.2f s; every reset starts here): root at (%.3f, %.3f, %.3f) m, "
                "its z axis %.1f deg from world up\n",
                env_config.settle_time, base.translation().x(), base.translation().y(),
                base.translation().z(), tilt);
    std::string touching;
    for (std::size_t k = 0; k < m.touchSensors().size(); ++k)
      if (x[J + static_cast<Eigen::Index>(k)] > 0.5)
        touching += (touching.empty() ? "" : ", ") + m.touchSensors()[k].name;
    std::printf("touching at rest: %s\n", touching.empty() ? "none" : touching.c_str());
    const Eigen::VectorXd rest = e->restAction();
    const Eigen::VectorXd q = e->jointPositions();
    const Eigen::VectorXd lo = e->servoCommands(Eigen::VectorXd::Zero(J));
    const Eigen::VectorXd hi = e->servoCommands(Eigen::VectorXd::Ones(J));
    std::printf("actions (0 .. 1) command (action range %g):\n", env_config.action_range);
    for (int a = 0; a < J; ++a) {
      const auto& j = m.joints()[static_cast<std::size_t>(m.actuatedJoints()[static_cast<std::size_t>(a)])];
      if (j.drive == robot::Joint::Drive::Velocity)
        std::printf("  joint %-12s speed %.3f .. %.3f, rest action %.3f (stands still)\n",
                    j.name.c_str(), lo[a], hi[a], rest[a]);
      else
        std::printf("  joint %-12s target %.3f .. %.3f, rest action %.3f, at rest %.3f\n",
                    j.name.c_str(), lo[a], hi[a], rest[a], q[a]);
    }
  });
}

}  // namespace crawler::app
