// RobotModel: the immutable description of a robot, parsed once from URDF and shared read-only
// (also across threads) by the simulator, the environment and the renderer.
//
// Conventions taken from the URDF, never from names in code:
//  - actuated joints are the non-fixed, non-mimic joints, in the order their <joint> elements
//    appear in the file; observation size S = J + T, action size J;
//  - touch sensors are Gazebo-style `<gazebo reference="LINK"><sensor type="contact"/></gazebo>`,
//    in file order, then LoadOptions::touch_links;
//  - friction is Bullet's `<contact><lateral_friction value=".."/></contact>` inside `<link>`.
//
// Robots as people publish them (the conventions of pybullet's and Drake's loaders), each rule
// applied in one place, at load, and reported in notes():
//  - massless frames: a link without <inertial> or of mass 0 that hangs on a fixed joint is
//    merged into its parent (its visuals and collisions move over, its child joints re-attach
//    with composed origins); a massless root whose fixed children carry the mass takes them in.
//    A merged link's name stays usable as a frame (frame(): touch links, reach links);
//  - fixed base: a root link named `world`, or a root of explicit mass 0 (pybullet's static
//    base), is fixed to the world; LoadOptions::fixed_base overrides;
//  - joints: a revolute joint without a range (no lower/upper) is continuous; a continuous joint
//    whose link is round about its axis (a wheel: spheres and cylinders centred on the axis, a
//    mesh as wide every way across it) is a velocity servo, any other continuous joint (a leg
//    joint without limits) a position servo over [-pi, pi] (Joint::drive); a missing effort or velocity takes a documented default
//    (kDefaultEffort, kDefaultVelocity) with a note; a mimic joint follows its leader
//    (Joint::mimic) and takes no action;
//  - every problem of a file is reported in one run (UrdfError::problems(), one line each);
//    unexpanded xacro is recognised and named as such.
//
// The choices in detail (what the loader does, in this order):
//  - merging runs to a fixed point, parents first: a massless link (no <inertial>, or mass 0) on a
//    fixed joint merges into its parent, which keeps its name, inertial and place; a massless
//    link that cannot merge up (a floating root, or a link on a moving joint) takes in every
//    massive link fixed to it: the first one's inertial exactly (its COM frame composed with the
//    joint origin), further ones combined (masses add, COM is the mass-weighted mean, inertias
//    rotated into the link's axes and moved by the parallel-axis theorem, COM axes = link axes).
//    So ROS `base_footprint` -fixed-> `base_link` becomes one link named `base_footprint`.
//    Fixed joints between two massive links stay;
//  - a fixed-base root (`world`, or an explicit mass 0) is never merged into and takes nothing in:
//    it stays a link of mass 0 with a zero inertia matrix (Bullet's static base), and the robot's
//    own base fixed to it stays a real link; LoadOptions::fixed_base = false makes such a root an
//    ordinary massless floating root, true fixes any root (its mass kept);
//  - a massless link still left (on a moving joint, or a floating root with nothing fixed to it)
//    gets 1e-3 kg and 1e-6 kg m^2 (diagonal) with a note; negative or NaN masses and non-finite
//    inertias stay errors;
//  - point masses: a positive mass whose inertia is not positive definite (a zero inertia on a
//    sensor frame, KDL's 1e-6-in-every-entry placeholder root, a CAD export's slip) keeps its
//    mass and COM, its inertia dropped. On a fixed joint it merges into its parent like a
//    massless frame, its mass added (parallel-axis theorem), unless the parent is a static base
//    (which takes no mass); a point mass that cannot merge up
//    takes in the links fixed to it as a massless one does, beside its own mass; a point mass
//    still left gets the inertia of the solid box bounding its collision shapes (else its
//    visuals) at its mass, each moment at least a 1 cm sphere's (pybullet's default inertia);
//  - a revolute joint with lower = upper = 0 (how exporters write limits nobody set) is
//    continuous, as one without lower/upper; lower = upper otherwise stays an error;
//  - `package:///NAME/PATH` (an empty package name) reads as `package://NAME/PATH`;
//  - a revolute joint whose <limit> has neither lower nor upper (or that has no <limit>) becomes
//    continuous; a missing effort / velocity takes kDefaultEffort / kDefaultVelocity (the
//    loader inserts them into the XML urdfdom parses); a prismatic joint without a range, and
//    explicit effort or velocity <= 0 are errors;
//  - a mimic of a mimic follows the root leader (multipliers multiplied, offsets composed); a
//    mimic naming a missing or fixed joint, or mimics in a cycle, are errors;
//  - xacro: `<xacro:...>` elements and `${` / `$(` in attributes; a bare `xmlns:xacro`
//    declaration is not refused, since xacro's own output keeps it;
//  - problems name "link 'x', line N", "joint 'j', line N", "link 'x' <visual>, line N"; an
//    error urdfdom reports (its messages name no element) is located by parsing each <link> and
//    <joint> alone; malformed XML, xacro, and a graph that is not a tree stop at once.
//
// Meshes (`<mesh filename=".." scale=".."/>`, every format Debian's assimp reads: STL, OBJ,
// COLLADA .dae with its <unit> applied and its <up_axis> ignored, as rviz does: the
// file's coordinates are the link's, AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, ...) are read
// once, at load, through assimp: the model keeps their triangles (scaled), so the simulator (convex
// hull) and the renderer share one load. Mesh paths resolve as
//  - `package://NAME/REST`: against each search path P in turn, as P/NAME/REST, or as P/REST
//    when P itself is a folder named NAME; search paths are LoadOptions::package_paths, then
//    the colon-separated environment variable CRAWLER_PACKAGE_PATH;
//  - `file:///abs/path` and absolute paths: as they are;
//  - relative paths: against the URDF file's folder (LoadOptions::base_dir for strings).
// An unresolved path is an error that lists every place it looked.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace crawler::robot {

// Every loading problem of a file: problems() holds one line "SOURCE: ELEMENT: problem" each
// (with ", line N" in ELEMENT where the XML gives it); what() is them joined by newlines.
class UrdfError : public std::runtime_error {
 public:
  explicit UrdfError(const std::string& problem)
      : std::runtime_error(problem), problems_{problem} {}
  explicit UrdfError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

// What a joint gets when its <limit> lacks effort or velocity (with a note in notes()).
inline constexpr double kDefaultEffort = 10.0;   // [N m] or [N]
inline constexpr double kDefaultVelocity = 5.0;  // [rad/s] or [m/s]

enum class JointType { Revolute, Continuous, Prismatic, Fixed };
const char* toString(JointType type);

// Triangles of a mesh geometry, in the geometry's frame with the URDF scale applied.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;          // [m] (V)
  std::vector<std::array<int, 3>> triangles;      // indices into vertices, counter-clockwise seen
                                                  // from outside (F)
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  // bounding box of vertices [m]
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
};

struct Geometry {
  enum class Kind { Box, Cylinder, Sphere, Mesh };
  Kind kind = Kind::Box;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();    // full extents x, y, z [m] (box)
  double radius = 0.0;                                   // [m] (cylinder, sphere)
  double length = 0.0;                                   // along local z [m] (cylinder)
  std::string mesh_file;                                 // resolved path (mesh)
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();  // (mesh), already applied to `mesh`
  std::shared_ptr<const TriangleMesh> mesh;  // (mesh) never null for a mesh; shared read-only
};
const char* toString(Geometry::Kind kind);

struct Visual {
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the link frame
  Geometry geometry;
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1.0};  // material colour, grey when none is given
};

struct Collision {
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the link frame
  Geometry geometry;
};

struct Inertial {
  double mass = 0.0;                                         // [kg], > 0
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // COM frame in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();         // about the COM, in `origin` axes
};

struct Link {
  std::string name;
  int parent_joint = -1;          // index into RobotModel::joints(), -1 for the root
  std::vector<int> child_joints;  // indices into joints(), in file order
  Inertial inertial;
  std::vector<Visual> visuals;
  std::vector<Collision> collisions;
  std::optional<double> lateral_friction;  // Bullet <contact><lateral_friction>
};

struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1;                                      // index into links()
  int child_link = -1;                                       // index into links()
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // child frame in parent frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();           // unit, in the child frame
  double lower = 0.0;                                        // [rad] or [m]; continuous joints: -pi
  double upper = 0.0;                                        // [rad] or [m]; continuous joints: +pi
  double effort = 0.0;    // max torque [N m] or force [N], > 0 when actuated
  double velocity = 0.0;  // max speed [rad/s] or [m/s], > 0 when actuated
  double damping = 0.0;
  double friction = 0.0;
  // Position: the servo drives the joint to a target in [lower, upper] (revolute, prismatic,
  // continuous joints that are not wheels: [-pi, pi], the short way round).
  // Velocity: the servo drives the joint at a target speed in [-velocity, velocity] (continuous
  // joints, or revolute joints without a range, whose link is a wheel).
  enum class Drive { Position, Velocity };
  Drive drive = Drive::Position;
  // A mimic joint follows its leader: q = multiplier * q_leader + offset (no action of its own).
  struct Mimic {
    int leader = -1;  // index into RobotModel::joints(), an actuated joint
    double multiplier = 1.0;
    double offset = 0.0;  // [rad] or [m]
  };
  std::optional<Mimic> mimic;
};

// A URDF link name and where it lives in the model: a link of its own (offset identity) or a
// link merged into another (`link` is the one it was merged into, `offset` its frame there).
struct Frame {
  std::string name;
  int link = -1;  // index into RobotModel::links()
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
};

struct TouchSensor {
  std::string name;
  int link = -1;  // index into links()
};

class RobotModel {
 public:
  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }  // file path or "<string>"
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  int rootLink() const { return root_link_; }
  // Links ordered so every parent comes before its children (depth first, file order).
  const std::vector<int>& topologicalLinks() const { return topo_links_; }
  const std::vector<int>& actuatedJoints() const { return actuated_; }  // indices into joints()
  const std::vector<TouchSensor>& touchSensors() const { return sensors_; }

  int actionSize() const { return static_cast<int>(actuated_.size()); }                     // J
  int observationSize() const { return actionSize() + static_cast<int>(sensors_.size()); }  // S
  int linkIndex(const std::string& name) const;  // -1 when absent
  double totalMass() const;
  // Fixed to the world (a `world` root, a mass-0 root, or LoadOptions::fixed_base).
  bool fixedBase() const { return fixed_base_; }
  // Mimic joints (indices into joints()), in file order: not actuated, they follow a leader.
  const std::vector<int>& mimicJoints() const { return mimic_; }
  // Every URDF link name of the file, merged ones included, in file order.
  const std::vector<Frame>& frames() const { return frames_; }
  const Frame* frame(const std::string& urdf_link_name) const;  // nullptr when absent
  // What the loader did beyond reading the file, one line each ("link 'imu_link': no <inertial>
  // on a fixed joint: merged into 'base_link'"); inspect prints them, train warns with them.
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  friend class ModelBuilder;
  std::string name_, source_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  int root_link_ = -1;
  std::vector<int> topo_links_;
  std::vector<int> actuated_;
  std::vector<TouchSensor> sensors_;
  bool fixed_base_ = false;
  std::vector<int> mimic_;
  std::vector<Frame> frames_;
  std::vector<std::string> notes_;
};

struct LoadOptions {
  // Searched, in order, for `package://NAME/...` mesh paths, before CRAWLER_PACKAGE_PATH.
  std::vector<std::string> package_paths;
  bool use_environment = true;  // also search CRAWLER_PACKAGE_PATH (colon-separated)
  // Folder that relative mesh paths resolve against in loadUrdfString ("" = current folder);
  // loadUrdfFile uses the file's own folder.
  std::string base_dir;
  // Fixed to the world or floating; nothing = from the file (a `world` root or a mass-0 root).
  std::optional<bool> fixed_base;
  // Contact sensors added on these links (URDF link names, merged frames allowed, each needing
  // a <collision> on the link it lives in), after the file's own, named after the link.
  std::vector<std::string> touch_links;
};

// Load from a file; relative paths in the file resolve against its folder.
RobotModel loadUrdfFile(const std::string& path, const LoadOptions& options = {});
// Load from text; `source` names it in error messages.
RobotModel loadUrdfString(const std::string& xml, const std::string& source = "<string>",
                          const LoadOptions& options = {});

// Where `package://` paths are searched: options.package_paths, then CRAWLER_PACKAGE_PATH.
std::vector<std::string> packageSearchPaths(const LoadOptions& options);

}  // namespace crawler::robot
