#include "crawler/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <LinearMath/btConvexHullComputer.h>
#include <btBulletDynamicsCommon.h>
#include <Eigen/Eigenvalues>

namespace crawler::sim {
namespace {

btVector3 bt(const Eigen::Vector3d& v) {
  return btVector3(v.x(), v.y(), v.z());
}
Eigen::Vector3d eig(const btVector3& v) {
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

btTransform bt(const Eigen::Isometry3d& t) {
  const Eigen::Quaterniond q(t.linear());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()),
                     bt(Eigen::Vector3d(t.translation())));
}

Eigen::Isometry3d eig(const btTransform& t) {
  const btQuaternion q = t.getRotation();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
  out.translation() = eig(t.getOrigin());
  return out;
}

// Principal inertial frame of a link (in the link frame) and its diagonal inertia, so that
// non-diagonal URDF inertias are honoured.
struct Principal {
  btTransform frame;
  btVector3 diagonal;
};

Principal principal(const robot::Inertial& in) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(in.inertia);
  Eigen::Matrix3d axes = solver.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);  // a rotation, not a reflection
  Eigen::Isometry3d frame = in.origin;
  frame.linear() = in.origin.linear() * axes;
  return {bt(frame), bt(Eigen::Vector3d(solver.eigenvalues()))};
}

// Margin of mesh hulls [m]: Bullet's default (4 cm) would float a small robot on a cushion;
// this is the value of Bullet's own URDF importer.
constexpr double kHullMargin = 0.001;
// Meshes with more vertices than this are reduced to their hull's vertices first, so that
// support queries (linear in the point count) stay cheap.
constexpr std::size_t kHullDirectMaxPoints = 64;

btCollisionShape* makeShape(const robot::Geometry& g) {
  using Kind = robot::Geometry::Kind;
  switch (g.kind) {
    case Kind::Box:
      return new btBoxShape(bt(Eigen::Vector3d(g.box_size * 0.5)));
    case Kind::Sphere:
      return new btSphereShape(g.radius);
    case Kind::Cylinder:
      return new btCylinderShapeZ(btVector3(g.radius, g.radius, g.length * 0.5));
    case Kind::Mesh: {
      if (!g.mesh || g.mesh->vertices.empty())
        throw std::invalid_argument("sim: mesh collision geometry without vertices");
      const auto& verts = g.mesh->vertices;
      auto* hull = new btConvexHullShape();
      if (verts.size() <= kHullDirectMaxPoints) {
        for (const auto& v : verts) hull->addPoint(bt(v), false);
      } else {
        std::vector<btScalar> coords;
        coords.reserve(3 * verts.size());
        for (const auto& v : verts) coords.insert(coords.end(), {v.x(), v.y(), v.z()});
        btConvexHullComputer computer;
        computer.compute(coords.data(), 3 * static_cast<int>(sizeof(btScalar)),
                         static_cast<int>(verts.size()), 0, 0);
        if (computer.vertices.size() == 0)  // degenerate (flat or a point): keep every vertex
          for (const auto& v : verts) hull->addPoint(bt(v), false);
        for (int k = 0; k < computer.vertices.size(); ++k)
          hull->addPoint(computer.vertices[k], false);
      }
      hull->recalcLocalAabb();
      hull->setMargin(kHullMargin);
      return hull;
    }
  }
  throw std::invalid_argument("sim: unknown collision geometry");
}

double wrapAngle(double a) {
  return std::remainder(a, 2.0 * M_PI);
}

// Small pools: a crawler has a handful of contacts, and Bullet's defaults (4096 each) make
// building a world cost most of a millisecond, paid at every reset.
btDefaultCollisionConstructionInfo smallPools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 64;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 64;
  return info;
}

}  // namespace

struct World::Impl {
  btDefaultCollisionConfiguration collision_config{smallPools()};
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;

  btStaticPlaneShape ground_shape{btVector3(0, 0, 1), 0};
  btCollisionObject ground;

  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;  // children and compounds
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;

  std::vector<int> mb_index;                 // per model link: Bullet link index (-1 = base)
  std::vector<btTransform> inertial_frames;  // per model link: principal frame in link frame
  std::vector<btMultiBodyLinkCollider*> link_collider;  // per model link, may be null
  std::vector<btMultiBodyJointMotor*> motors;           // per actuated joint
  std::vector<int> actuated_mb;                         // per actuated joint: Bullet link
  std::vector<double> targets, max_speed, lower, upper;
  std::vector<bool> continuous;
  std::vector<bool> velocity_drive;  // per actuated joint: the target is a speed, not a position
  // mimic joints: each follows its leader (an actuated joint's slot) through its own servo
  struct Follower {
    int mb = -1, leader = -1;  // Bullet link; index into the actuated slots
    double multiplier = 1.0, offset = 0.0, max_speed = 0.0, lower = 0.0, upper = 0.0;
    bool continuous = false;
    btMultiBodyJointMotor* motor = nullptr;
  };
  std::vector<Follower> followers;

  // The constructor's stages, in this order.
  void buildBody(const robot::RobotModel& model, const WorldConfig& config);
  void addServos(const robot::RobotModel& model, const WorldConfig& config,
                 const Eigen::VectorXd& joint_positions);
  void addFollowers(const robot::RobotModel& model, const WorldConfig& config);
  void addColliders(const robot::RobotModel& model, const WorldConfig& config);
  std::vector<int> link_joint;  // per Bullet link: its parent joint (index into joints())
  std::vector<const btCollisionObject*> sensor_collider;  // per touch sensor

  ~Impl() {
    if (world) {
      for (auto& c : constraints) world->removeMultiBodyConstraint(c.get());
      for (auto& c : colliders) world->removeCollisionObject(c.get());
      if (body) world->removeMultiBody(body.get());
      world->removeCollisionObject(&ground);
    }
  }
};

// The multibody: one Bullet link per model link, in topological order, each at its principal
// inertial frame.
void World::Impl::buildBody(const robot::RobotModel& model, const WorldConfig& config) {
  Impl& m = *this;
  const auto& links = model.links();
  const auto& joints = model.joints();
  const auto& topo = model.topologicalLinks();
  const std::size_t n_links = links.size();
  m.mb_index.assign(n_links, -1);
  m.inertial_frames.resize(n_links);
  m.link_collider.assign(n_links, nullptr);
  std::vector<btVector3> diag(n_links);
  for (std::size_t k = 0; k < topo.size(); ++k) {
    const auto li = static_cast<std::size_t>(topo[k]);
    m.mb_index[li] = static_cast<int>(k) - 1;
    const Principal p = principal(links[li].inertial);
    m.inertial_frames[li] = p.frame;
    diag[li] = p.diagonal;
  }

  const auto root = static_cast<std::size_t>(model.rootLink());
  m.body = std::make_unique<btMultiBody>(static_cast<int>(n_links) - 1, links[root].inertial.mass,
                                         diag[root], model.fixedBase(), /*canSleep=*/false);
  btMultiBody& mb = *m.body;

  for (std::size_t k = 1; k < topo.size(); ++k) {
    const auto li = static_cast<std::size_t>(topo[k]);
    const auto& link = links[li];
    const auto& joint = joints[static_cast<std::size_t>(link.parent_joint)];
    const auto pi = static_cast<std::size_t>(joint.parent_link);
    const btTransform offset_a = m.inertial_frames[pi].inverse() * bt(joint.origin);
    const btTransform offset_b = m.inertial_frames[li].inverse();
    const btQuaternion parent_rot_to_this =
        offset_b.getRotation() * offset_a.inverse().getRotation();
    const int i = m.mb_index[li];
    const int parent = m.mb_index[pi];
    const btVector3 axis = quatRotate(offset_b.getRotation(), bt(joint.axis));
    switch (joint.type) {
      case robot::JointType::Fixed:
        mb.setupFixed(i, link.inertial.mass, diag[li], parent, parent_rot_to_this,
                      offset_a.getOrigin(), -offset_b.getOrigin());
        break;
      case robot::JointType::Revolute:
      case robot::JointType::Continuous:
        mb.setupRevolute(i, link.inertial.mass, diag[li], parent, parent_rot_to_this, axis,
                         offset_a.getOrigin(), -offset_b.getOrigin(), true);
        break;
      case robot::JointType::Prismatic:
        mb.setupPrismatic(i, link.inertial.mass, diag[li], parent, parent_rot_to_this, axis,
                          offset_a.getOrigin(), -offset_b.getOrigin(), true);
        break;
    }
    mb.getLink(i).m_jointDamping = joint.damping;
    mb.getLink(i).m_jointFriction = joint.friction;
  }
  m.link_joint.assign(static_cast<std::size_t>(mb.getNumLinks()), -1);
  for (std::size_t li = 0; li < n_links; ++li)
    if (m.mb_index[li] >= 0)
      m.link_joint[static_cast<std::size_t>(m.mb_index[li])] = links[li].parent_joint;
  mb.setHasSelfCollision(false);
  mb.finalizeMultiDof();
  mb.setBaseWorldTransform(bt(config.base_pose) * m.inertial_frames[root]);
  m.world->addMultiBody(&mb);
}

// Actuated joints: start positions (zero clamped into the limits, unless given), limits, servos.
void World::Impl::addServos(const robot::RobotModel& model, const WorldConfig& config,
                            const Eigen::VectorXd& joint_positions) {
  Impl& m = *this;
  btMultiBody& mb = *m.body;
  const auto& joints = model.joints();
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.actionSize());
  if (joint_positions.size() == q0.size()) q0 = joint_positions;
  for (int a = 0; a < model.actionSize(); ++a) {
    const auto& j =
        joints[static_cast<std::size_t>(model.actuatedJoints()[static_cast<std::size_t>(a)])];
    q0[a] = std::clamp(q0[a], j.lower, j.upper);
  }
  for (int a = 0; a < model.actionSize(); ++a) {
    const auto ji = static_cast<std::size_t>(model.actuatedJoints()[static_cast<std::size_t>(a)]);
    const auto& j = joints[ji];
    const int i = m.mb_index[static_cast<std::size_t>(j.child_link)];
    const bool velocity = j.drive == robot::Joint::Drive::Velocity;
    mb.setJointPos(i, velocity ? 0.0 : q0[a]);
    if (j.type != robot::JointType::Continuous) {
      m.constraints.emplace_back(new btMultiBodyJointLimitConstraint(&mb, i, j.lower, j.upper));
      m.world->addMultiBodyConstraint(m.constraints.back().get());
    }
    auto* motor = new btMultiBodyJointMotor(&mb, i, 0.0, j.effort / config.physics_hz);
    motor->setPositionTarget(0.0, 0.0);  // pure velocity servo; the position loop is ours
    motor->setVelocityTarget(0.0, 1.0);
    m.constraints.emplace_back(motor);
    m.world->addMultiBodyConstraint(motor);
    m.motors.push_back(motor);
    m.actuated_mb.push_back(i);
    m.targets.push_back(velocity ? 0.0 : q0[a]);
    m.max_speed.push_back(j.velocity);
    m.lower.push_back(j.lower);
    m.upper.push_back(j.upper);
    m.continuous.push_back(j.type == robot::JointType::Continuous);
    m.velocity_drive.push_back(velocity);
  }
}

// Mimic joints: each follows its leader through its own servo.
void World::Impl::addFollowers(const robot::RobotModel& model, const WorldConfig& config) {
  Impl& m = *this;
  btMultiBody& mb = *m.body;
  const auto& joints = model.joints();
  auto slotOf = [&](int joint) {
    const auto& act = model.actuatedJoints();
    return static_cast<int>(std::find(act.begin(), act.end(), joint) - act.begin());
  };

  for (const int ji : model.mimicJoints()) {
    const auto& j = joints[static_cast<std::size_t>(ji)];
    Impl::Follower f;
    f.mb = m.mb_index[static_cast<std::size_t>(j.child_link)];
    f.leader = slotOf(j.mimic->leader);
    if (f.leader >= model.actionSize())
      throw std::invalid_argument("sim: mimic joint '" + j.name + "' follows no actuated joint");
    f.multiplier = j.mimic->multiplier;
    f.offset = j.mimic->offset;
    f.max_speed = j.velocity;
    f.lower = j.lower;
    f.upper = j.upper;
    f.continuous = j.type == robot::JointType::Continuous;
    const double q =
        f.multiplier * mb.getJointPos(m.actuated_mb[static_cast<std::size_t>(f.leader)]) + f.offset;
    mb.setJointPos(f.mb, f.continuous ? wrapAngle(q) : std::clamp(q, f.lower, f.upper));
    if (!f.continuous) {
      m.constraints.emplace_back(new btMultiBodyJointLimitConstraint(&mb, f.mb, j.lower, j.upper));
      m.world->addMultiBodyConstraint(m.constraints.back().get());
    }
    f.motor = new btMultiBodyJointMotor(&mb, f.mb, 0.0, j.effort / config.physics_hz);
    f.motor->setPositionTarget(0.0, 0.0);
    f.motor->setVelocityTarget(0.0, 1.0);
    m.constraints.emplace_back(f.motor);
    m.world->addMultiBodyConstraint(f.motor);
    m.followers.push_back(f);
  }
}

// Colliders: one compound per link, children placed relative to the principal frame; then the
// world at rest.
void World::Impl::addColliders(const robot::RobotModel& model, const WorldConfig& config) {
  Impl& m = *this;
  btMultiBody& mb = *m.body;
  const auto& links = model.links();
  const std::size_t n_links = links.size();
  for (std::size_t li = 0; li < n_links; ++li) {
    const auto& link = links[li];
    if (link.collisions.empty()) continue;
    auto* compound = new btCompoundShape();
    m.shapes.emplace_back(compound);
    for (const auto& c : link.collisions) {
      btCollisionShape* child = makeShape(c.geometry);
      m.shapes.emplace_back(child);
      compound->addChildShape(m.inertial_frames[li].inverse() * bt(c.origin), child);
    }
    auto* col = new btMultiBodyLinkCollider(&mb, m.mb_index[li]);
    m.colliders.emplace_back(col);
    col->setCollisionShape(compound);
    col->setFriction(link.lateral_friction.value_or(config.default_friction));
    m.world->addCollisionObject(col, btBroadphaseProxy::DefaultFilter,
                                btBroadphaseProxy::AllFilter);
    if (m.mb_index[li] < 0)
      mb.setBaseCollider(col);
    else
      mb.getLink(m.mb_index[li]).m_collider = col;
    m.link_collider[li] = col;
  }
  for (const auto& s : model.touchSensors())
    m.sensor_collider.push_back(m.link_collider[static_cast<std::size_t>(s.link)]);

  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  mb.forwardKinematics(scratch_q, scratch_m);
  mb.updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
}

World::World(const robot::RobotModel& model, const WorldConfig& config,
             const Eigen::VectorXd& joint_positions)
    : model_(model), config_(config), impl_(std::make_unique<Impl>()) {
  if (!(config.physics_hz > 0) || config.solver_iterations < 1)
    throw std::invalid_argument("sim: physics_hz must be > 0 and solver_iterations >= 1");
  auto& m = *impl_;
  m.world = std::make_unique<btMultiBodyDynamicsWorld>(&m.dispatcher, &m.broadphase, &m.solver,
                                                       &m.collision_config);
  m.world->setGravity(btVector3(0, 0, -config.gravity));
  m.world->getSolverInfo().m_numIterations = config.solver_iterations;

  m.ground.setCollisionShape(&m.ground_shape);
  m.ground.setFriction(config.ground_friction);
  m.world->addCollisionObject(&m.ground, btBroadphaseProxy::StaticFilter,
                              btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);

  m.buildBody(model, config);
  m.addServos(model, config, joint_positions);
  m.addFollowers(model, config);
  m.addColliders(model, config);
}

World::~World() = default;

void World::setServoTargets(const Eigen::VectorXd& targets) {
  auto& m = *impl_;
  if (static_cast<std::size_t>(targets.size()) != m.targets.size())
    throw std::invalid_argument("sim: servo target size " + std::to_string(targets.size()) +
                                " != actuated joints " + std::to_string(m.targets.size()));
  for (std::size_t a = 0; a < m.targets.size(); ++a) {
    const double t = targets[static_cast<Eigen::Index>(a)];
    m.targets[a] = m.velocity_drive[a] ? std::clamp(t, -m.max_speed[a], m.max_speed[a])
                   : m.continuous[a]   ? wrapAngle(t)
                                       : std::clamp(t, m.lower[a], m.upper[a]);
  }
}

void World::step() {
  auto& m = *impl_;
  for (std::size_t a = 0; a < m.motors.size(); ++a) {
    if (m.velocity_drive[a]) {
      m.motors[a]->setVelocityTarget(m.targets[a], 1.0);
      continue;
    }
    const double q = m.body->getJointPos(m.actuated_mb[a]);
    const double error = m.continuous[a] ? wrapAngle(m.targets[a] - q) : m.targets[a] - q;
    const double v = std::clamp(config_.servo_gain * error, -m.max_speed[a], m.max_speed[a]);
    m.motors[a]->setVelocityTarget(v, 1.0);
  }
  for (const auto& f : m.followers) {
    const double lead = m.body->getJointPos(m.actuated_mb[static_cast<std::size_t>(f.leader)]);
    const double target = f.multiplier * lead + f.offset;
    const double q = m.body->getJointPos(f.mb);
    const double error =
        f.continuous ? wrapAngle(target - q) : std::clamp(target, f.lower, f.upper) - q;
    f.motor->setVelocityTarget(std::clamp(config_.servo_gain * error, -f.max_speed, f.max_speed),
                               1.0);
  }
  stepBulletOnly();
}

void World::stepBulletOnly() {
  const double dt = timeStep();
  impl_->world->stepSimulation(dt, 0, dt);
  time_ += dt;
  ++substeps_;
}

Eigen::VectorXd World::jointPositions() const {
  Eigen::VectorXd q;
  jointPositions(q);
  return q;
}

void World::jointPositions(Eigen::VectorXd& q) const {
  const auto& m = *impl_;
  q.resize(static_cast<Eigen::Index>(m.actuated_mb.size()));
  for (std::size_t a = 0; a < m.actuated_mb.size(); ++a) {
    const double v = m.body->getJointPos(m.actuated_mb[a]);
    q[static_cast<Eigen::Index>(a)] = m.continuous[a] ? wrapAngle(v) : v;
  }
}

Eigen::VectorXd World::jointVelocities() const {
  const auto& m = *impl_;
  Eigen::VectorXd v(static_cast<Eigen::Index>(m.actuated_mb.size()));
  for (std::size_t a = 0; a < m.actuated_mb.size(); ++a)
    v[static_cast<Eigen::Index>(a)] = m.body->getJointVel(m.actuated_mb[a]);
  return v;
}

bool World::touching(int sensor) const {
  const auto& m = *impl_;
  const btCollisionObject* tip = m.sensor_collider.at(static_cast<std::size_t>(sensor));
  const int n = m.dispatcher.getNumManifolds();
  for (int k = 0; k < n; ++k) {
    const btPersistentManifold* pm =
        const_cast<btCollisionDispatcher&>(m.dispatcher).getManifoldByIndexInternal(k);
    const bool ours = (pm->getBody0() == tip && pm->getBody1() == &m.ground) ||
                      (pm->getBody1() == tip && pm->getBody0() == &m.ground);
    if (!ours) continue;
    for (int c = 0; c < pm->getNumContacts(); ++c)
      if (pm->getContactPoint(c).getDistance() < config_.touch_distance) return true;
  }
  return false;
}

std::vector<bool> World::touchesNow() const {
  auto& m = *impl_;
  struct Within final : btCollisionWorld::ContactResultCallback {
    bool touching = false;
    btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                             const btCollisionObjectWrapper*, int, int) override {
      if (cp.getDistance() < m_closestDistanceThreshold) touching = true;
      return 0;
    }
  };
  std::vector<bool> out(m.sensor_collider.size());
  for (std::size_t s = 0; s < out.size(); ++s) {
    Within within;  // reports the points closer than the threshold; touching is strictly closer
    within.m_closestDistanceThreshold = btScalar(config_.touch_distance);
    m.world->contactPairTest(const_cast<btCollisionObject*>(m.sensor_collider[s]), &m.ground,
                             within);
    out[s] = within.touching;
  }
  return out;
}

std::vector<bool> World::touches() const {
  std::vector<bool> out(impl_->sensor_collider.size());
  for (std::size_t s = 0; s < out.size(); ++s) out[s] = touching(static_cast<int>(s));
  return out;
}

std::vector<Eigen::Isometry3d> World::linkPoses() const {
  const auto& m = *impl_;
  std::vector<Eigen::Isometry3d> poses(m.mb_index.size());
  for (std::size_t li = 0; li < poses.size(); ++li) {
    const int i = m.mb_index[li];
    const btTransform com =
        i < 0 ? m.body->getBaseWorldTransform() : m.body->getLink(i).m_cachedWorldTransform;
    poses[li] = eig(com * m.inertial_frames[li].inverse());
  }
  return poses;
}

Eigen::Vector3d World::basePosition() const {
  return basePose().translation();
}

Eigen::Isometry3d World::basePose() const {
  const auto root = static_cast<std::size_t>(model_.rootLink());
  return eig(impl_->body->getBaseWorldTransform() * impl_->inertial_frames[root].inverse());
}

Eigen::Vector3d World::baseVelocity() const {
  return eig(impl_->body->getBaseVel());
}

double World::maxLinkSpeed() const {
  const auto& mb = *impl_->body;
  // Bullet caches no link COM velocities; this bound (base speed + base spin + fastest joint)
  // flags a blow-up and never a normal motion. Fixed joints have no DOF to read.
  double v = 0.0;
  for (int i = 0; i < mb.getNumLinks(); ++i)
    if (mb.getLink(i).m_dofCount > 0) v = std::max(v, std::abs(mb.getJointVel(i)));
  return mb.getBaseVel().length() + mb.getBaseOmega().length() + v;
}

std::string World::fault(double base_limit, double joint_factor) const {
  const auto& mb = *impl_->body;
  if (!finite()) return "non-finite state (a position or velocity is NaN or infinite)";
  const double v = mb.getBaseVel().length(), w = mb.getBaseOmega().length();
  auto num = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", x);
    return std::string(buf);
  };
  if (v > base_limit)
    return "base speed " + num(v) + " m/s over the limit of " + num(base_limit) + " m/s";
  if (w > base_limit)
    return "base spin " + num(w) + " rad/s over the limit of " + num(base_limit) + " rad/s";
  for (int i = 0; i < mb.getNumLinks(); ++i) {
    if (mb.getLink(i).m_dofCount == 0) continue;
    const auto& joint =
        model_.joints()[static_cast<std::size_t>(impl_->link_joint[static_cast<std::size_t>(i)])];
    const double limit = std::max(base_limit, joint_factor * joint.velocity);
    const double q = std::abs(mb.getJointVel(i));
    if (q > limit)
      return "joint '" + joint.name + "' at " + num(q) + " rad/s over the limit of " + num(limit) +
             " (max(" + num(base_limit) + ", " + num(joint_factor) + " x its URDF velocity " +
             num(joint.velocity) + "))";
  }
  return "";
}

bool World::finite() const {
  const auto& mb = *impl_->body;
  const btTransform t = mb.getBaseWorldTransform();
  if (!std::isfinite(t.getOrigin().length2()) || !std::isfinite(mb.getBaseVel().length2()) ||
      !std::isfinite(mb.getBaseOmega().length2()))
    return false;
  for (int i = 0; i < mb.getNumLinks(); ++i)
    if (mb.getLink(i).m_dofCount > 0 &&
        (!std::isfinite(mb.getJointPos(i)) || !std::isfinite(mb.getJointVel(i))))
      return false;
  return true;
}

}  // namespace crawler::sim
