#include "crawler/robot/plausibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace crawler::robot {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// The corners of a geometry's bounding box in its own frame.
bool localBox(const Geometry& g, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  switch (g.kind) {
    case Geometry::Kind::Box:
      hi = g.box_size / 2;
      break;
    case Geometry::Kind::Cylinder:
      hi = Eigen::Vector3d(g.radius, g.radius, g.length / 2);
      break;
    case Geometry::Kind::Sphere:
      hi = Eigen::Vector3d::Constant(g.radius);
      break;
    case Geometry::Kind::Mesh:
      if (!g.mesh || g.mesh->vertices.empty()) return false;
      lo = g.mesh->min;
      hi = g.mesh->max;
      return true;
  }
  lo = -hi;
  return true;
}

}  // namespace

std::vector<std::string> plausibilityWarnings(const RobotModel& m, const PlausibilityLimits& lim) {
  std::vector<std::string> out;
  const auto& links = m.links();
  const auto& joints = m.joints();
  const int root = m.rootLink();

  // world poses at the zero pose (q = 0), root at the origin, z up
  std::vector<Eigen::Isometry3d> pose(links.size(), Eigen::Isometry3d::Identity());
  for (int l : m.topologicalLinks()) {
    const int pj = links[static_cast<std::size_t>(l)].parent_joint;
    if (pj < 0) continue;
    const Joint& j = joints[static_cast<std::size_t>(pj)];
    pose[static_cast<std::size_t>(l)] = pose[static_cast<std::size_t>(j.parent_link)] * j.origin;
  }
  auto moving = [&](int l) { return !(m.fixedBase() && l == root); };

  // mass
  double moving_mass = 0.0;
  for (int l = 0; l < static_cast<int>(links.size()); ++l)
    if (moving(l)) moving_mass += links[static_cast<std::size_t>(l)].inertial.mass;
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    if (!moving(l)) continue;
    const double mass = links[static_cast<std::size_t>(l)].inertial.mass;
    const double rest = moving_mass - mass;
    if (rest > 0.0 && mass > lim.mass_ratio * rest)
      out.push_back("link '" + links[static_cast<std::size_t>(l)].name + "': weighs " + num(mass) +
                    " kg, " + num(mass / rest) + " times the rest of the moving robot (" +
                    num(rest) + " kg) together: check its <mass>");
  }

  // inertia against the collision shapes' size
  for (const Link& link : links) {
    if (link.collisions.empty()) continue;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    bool any = false;
    for (const Collision& c : link.collisions) {
      Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
      if (!localBox(c.geometry, a, b)) continue;
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d corner((k & 1) ? b.x() : a.x(), (k & 2) ? b.y() : a.y(),
                                     (k & 4) ? b.z() : a.z());
        const Eigen::Vector3d p = c.origin * corner;
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      any = true;
    }
    if (!any) continue;
    const Eigen::Vector3d size = hi - lo;
    const double mass = link.inertial.mass;
    // trace of a solid box's inertia: m/12 * 2 (x^2 + y^2 + z^2)
    const double solid = mass / 6.0 * size.squaredNorm();
    const double trace = link.inertial.inertia.trace();
    if (!(solid > 0.0)) continue;
    const double ratio = trace / solid;
    if (ratio > lim.inertia_above || ratio < lim.inertia_below)
      out.push_back("link '" + link.name + "': its inertia (trace " + num(trace) + " kg m^2) is " +
                    num(ratio) + " times that of a solid box of its collision shapes' size (" +
                    num(size.x()) + " x " + num(size.y()) + " x " + num(size.z()) + " m) and mass (" +
                    num(solid) + " kg m^2): check its <inertia>");
  }

  // efforts against gravity: each actuated position joint holds what it carries
  const Eigen::Vector3d down(0, 0, -1);
  for (int ji : m.actuatedJoints()) {
    const Joint& j = joints[static_cast<std::size_t>(ji)];
    if (j.drive != Joint::Drive::Position) continue;
    if (j.type != JointType::Revolute && j.type != JointType::Continuous &&
        j.type != JointType::Prismatic)
      continue;
    // the subtree below the joint: its mass and centre of mass (world)
    double sub_mass = 0.0;
    Eigen::Vector3d sub_com = Eigen::Vector3d::Zero();
    std::vector<int> stack{j.child_link};
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      const Link& link = links[static_cast<std::size_t>(l)];
      sub_mass += link.inertial.mass;
      sub_com += link.inertial.mass * (pose[static_cast<std::size_t>(l)] * link.inertial.origin.translation());
      for (int c : link.child_joints) stack.push_back(joints[static_cast<std::size_t>(c)].child_link);
    }
    if (!(sub_mass > 0.0)) continue;
    sub_com /= sub_mass;
    const Eigen::Isometry3d frame = pose[static_cast<std::size_t>(j.child_link)];
    const Eigen::Vector3d axis = (frame.linear() * j.axis).normalized();
    const double weight = sub_mass * lim.gravity;
    double need;
    std::string what;
    if (j.type == JointType::Prismatic) {
      need = weight * std::abs(axis.dot(down));
      what = "force";
    } else {
      const Eigen::Vector3d r = sub_com - frame.translation();
      const double arm = (r - r.dot(axis) * axis).norm();  // distance of the COM from the axis
      need = weight * arm * std::sqrt(std::max(0.0, 1.0 - axis.dot(down) * axis.dot(down)));
      what = "torque";
    }
    if (need > j.effort)
      out.push_back("joint '" + j.name + "': its effort " + num(j.effort) + (what == "force" ? " N" : " N m") +
                    " cannot hold the " + num(sub_mass) + " kg it carries against gravity (up to " +
                    num(need) + (what == "force" ? " N" : " N m") + "): check its <limit effort>");
  }
  return out;
}

}  // namespace crawler::robot
