#include "crawler/robot/robot_model.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>
#include <assimp/Importer.hpp>

#include "crawler/core/input_file.hpp"

namespace crawler::robot {

const char* toString(JointType type) {
  switch (type) {
    case JointType::Revolute:
      return "revolute";
    case JointType::Continuous:
      return "continuous";
    case JointType::Prismatic:
      return "prismatic";
    case JointType::Fixed:
      return "fixed";
  }
  return "?";
}

const char* toString(Geometry::Kind kind) {
  switch (kind) {
    case Geometry::Kind::Box:
      return "box";
    case Geometry::Kind::Cylinder:
      return "cylinder";
    case Geometry::Kind::Sphere:
      return "sphere";
    case Geometry::Kind::Mesh:
      return "mesh";
  }
  return "?";
}

int RobotModel::linkIndex(const std::string& name) const {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return -1;
}

double RobotModel::totalMass() const {
  double m = 0.0;
  for (const auto& l : links_) m += l.inertial.mass;
  return m;
}

std::vector<std::string> packageSearchPaths(const LoadOptions& options) {
  std::vector<std::string> out;
  for (const auto& p : options.package_paths)
    if (!p.empty()) out.push_back(p);
  if (options.use_environment) {
    if (const char* env = std::getenv("CRAWLER_PACKAGE_PATH")) {
      std::string all(env);
      std::size_t start = 0;
      while (start <= all.size()) {
        const std::size_t end = std::min(all.find(':', start), all.size());
        if (end > start) out.push_back(all.substr(start, end - start));
        start = end + 1;
      }
    }
  }
  return out;
}

namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxUrdfBytes = 16u << 20;     // larger files are refused, not parsed
constexpr std::uintmax_t kMaxMeshBytes = 64u << 20;  // larger mesh files are refused
constexpr std::size_t kMaxLinks = 1000;              // more links (or joints) are refused

// urdfdom reports through console_bridge's global handler; collect its errors instead of
// letting it print, so the caller gets one line. The handler is global, hence the mutex.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty())
      first_error = text;
  }
  std::string first_error;
};
std::mutex& urdfdomMutex() {
  static std::mutex m;
  return m;
}

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  t.linear() = q.normalized().toRotationMatrix();
  return t;
}

bool finite(const Eigen::Isometry3d& t) {
  return t.matrix().allFinite();
}

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

std::string oneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && (s.back() == ' ' || s.back() == '.')) s.pop_back();
  return s;
}

}  // namespace

namespace {

std::string joinLines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += (out.empty() ? "" : "\n") + l;
  return out;
}

// ", line N" for an element tinyxml2 read from the file (elements the loader inserted have none).
std::string lineOf(const tinyxml2::XMLElement* e) {
  return e && e->GetLineNum() > 0 ? ", line " + std::to_string(e->GetLineNum()) : "";
}
std::string lineOf(int line) {
  return line > 0 ? ", line " + std::to_string(line) : "";
}

// urdfdom's first error for `xml` ("" when it parsed cleanly); the model in `out` on success.
std::string runUrdfdom(const std::string& xml, urdf::ModelInterfaceSharedPtr& out) {
  std::lock_guard<std::mutex> lock(urdfdomMutex());
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  try {
    out = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    handler.first_error = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  // urdfdom skips some elements it cannot parse (a <visual> with a bad scale) and still
  // returns a model: any error it reported fails the load.
  if (!out && handler.first_error.empty()) handler.first_error = "urdfdom rejected the model";
  if (!handler.first_error.empty()) out.reset();
  return handler.first_error;
}

// Calls f on `root` and every element below it (iteratively: a deep file cannot exhaust the
// stack).
template <typename F>
void forEachElement(const tinyxml2::XMLElement* root, F f) {
  std::vector<const tinyxml2::XMLElement*> stack{root};
  while (!stack.empty()) {
    const tinyxml2::XMLElement* e = stack.back();
    stack.pop_back();
    f(e);
    for (const auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) stack.push_back(c);
  }
}

std::string printDocument(const tinyxml2::XMLDocument& doc) {
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

// The inertial of `b` (whose link frame is `t` in a's link frame) added to `a`: masses add, the
// COM is their weighted mean, each inertia is rotated into a's link axes and moved to the common
// COM by the parallel-axis theorem. A massless `a` just takes `b` over (exact, no rotation).
Inertial combineInertials(const Inertial& a, const Inertial& b, const Eigen::Isometry3d& t) {
  const Eigen::Isometry3d ob = t * b.origin;
  if (!(a.mass > 0.0)) {
    Inertial r = b;
    r.origin = ob;
    return r;
  }
  Inertial r;
  r.mass = a.mass + b.mass;
  const Eigen::Vector3d ca = a.origin.translation(), cb = ob.translation();
  const Eigen::Vector3d c = (a.mass * ca + b.mass * cb) / r.mass;
  auto about = [&c](double m, const Eigen::Matrix3d& rot, const Eigen::Matrix3d& inertia,
                    const Eigen::Vector3d& com) {
    const Eigen::Vector3d d = com - c;
    return Eigen::Matrix3d(rot * inertia * rot.transpose() +
                           m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  r.origin = Eigen::Isometry3d::Identity();
  r.origin.translation() = c;
  const Eigen::Matrix3d sum =
      about(a.mass, a.origin.linear(), a.inertia, ca) + about(b.mass, ob.linear(), b.inertia, cb);
  r.inertia = 0.5 * (sum + sum.transpose());
  return r;
}

// A wheel: collision geometry (`collisions`, each with its pose in the joint's frame), all of
// it round about `axis` (unit, through the frame's origin): spheres centred on the axis,
// cylinders whose axis is the joint's, meshes whose extent across the axis is centred on it and
// the same in every direction (within 5 %). Turning it changes nothing of its shape: what a
// velocity servo is for.
bool isWheel(const std::vector<Collision>& collisions, const Eigen::Vector3d& axis) {
  if (collisions.empty()) return false;
  const Eigen::Vector3d a = axis.normalized();
  const Eigen::Vector3d u = a.unitOrthogonal(), v = a.cross(u);
  auto offAxis = [&](const Eigen::Vector3d& p) { return (p - p.dot(a) * a).norm(); };
  for (const Collision& c : collisions) {
    const Geometry& g = c.geometry;
    const Eigen::Vector3d centre = c.origin.translation();
    switch (g.kind) {
      case Geometry::Kind::Sphere:
        if (offAxis(centre) > 0.05 * g.radius) return false;
        break;
      case Geometry::Kind::Cylinder: {
        const Eigen::Vector3d along = c.origin.linear().col(2);
        if (std::abs(along.dot(a)) < std::cos(2.0 * M_PI / 180.0)) return false;
        if (offAxis(centre) > 0.05 * g.radius) return false;
        break;
      }
      case Geometry::Kind::Box:
        return false;  // a square wheel is no wheel
      case Geometry::Kind::Mesh: {
        if (!g.mesh || g.mesh->vertices.empty()) return false;
        double lo_u = 1e300, hi_u = -1e300, lo_v = 1e300, hi_v = -1e300;
        for (const Eigen::Vector3d& p0 : g.mesh->vertices) {
          const Eigen::Vector3d p = c.origin * p0;
          lo_u = std::min(lo_u, p.dot(u)), hi_u = std::max(hi_u, p.dot(u));
          lo_v = std::min(lo_v, p.dot(v)), hi_v = std::max(hi_v, p.dot(v));
        }
        const double du = hi_u - lo_u, dv = hi_v - lo_v;
        if (!(du > 0.0 && dv > 0.0)) return false;
        if (std::abs(du - dv) > 0.05 * std::max(du, dv)) return false;
        if (std::abs(hi_u + lo_u) > 0.05 * du || std::abs(hi_v + lo_v) > 0.05 * dv) return false;
        break;
      }
    }
  }
  return true;
}

constexpr double kTinyMass = 1e-3;     // [kg] given to a massless link that cannot merge
constexpr double kTinyInertia = 1e-6;  // [kg m^2] (diagonal) given with it
constexpr double kPointRadius = 0.01;  // [m] a point mass's inertia is at least this sphere's

double leastMoment(const Eigen::Matrix3d& m) {  // the smallest principal moment
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvalues().minCoeff();
}
bool positiveDefinite(const Eigen::Matrix3d& m) { return leastMoment(m) > 0.0; }

// The axis-aligned bounds, in the link frame, of shapes posed in it (Visual or Collision);
// false when there are none.
template <class Shapes>
bool shapeBounds(const Shapes& shapes, Eigen::AlignedBox3d& box) {
  box.setEmpty();
  for (const auto& s : shapes) {
    const Geometry& g = s.geometry;
    auto corners = [&](const Eigen::Vector3d& half) {
      for (int k = 0; k < 8; ++k)
        box.extend(s.origin * Eigen::Vector3d((k & 1 ? 1 : -1) * half.x(),
                                              (k & 2 ? 1 : -1) * half.y(),
                                              (k & 4 ? 1 : -1) * half.z()));
    };
    switch (g.kind) {
      case Geometry::Kind::Box:
        corners(0.5 * g.box_size);
        break;
      case Geometry::Kind::Sphere:
        corners(Eigen::Vector3d::Constant(g.radius));
        break;
      case Geometry::Kind::Cylinder:
        corners(Eigen::Vector3d(g.radius, g.radius, 0.5 * g.length));
        break;
      case Geometry::Kind::Mesh:
        if (g.mesh)
          for (const Eigen::Vector3d& v : g.mesh->vertices) box.extend(s.origin * v);
        break;
    }
  }
  return !box.isEmpty();
}

}  // namespace

UrdfError::UrdfError(std::vector<std::string> problems)
    : std::runtime_error(joinLines(problems)), problems_(std::move(problems)) {}

const Frame* RobotModel::frame(const std::string& urdf_link_name) const {
  for (const auto& f : frames_)
    if (f.name == urdf_link_name) return &f;
  return nullptr;
}

// Builds a RobotModel: pass 1 reads (and patches) the raw XML with tinyxml2, collecting every
// problem it can name with a line; urdfdom parses the patched text; the conversion then merges
// massless frames, decides the fixed base, resolves mimic joints and sensors.
class ModelBuilder {
 public:
  ModelBuilder(std::string source, std::string base_dir, LoadOptions options)
      : source_(std::move(source)), base_dir_(std::move(base_dir)), options_(std::move(options)) {}

  RobotModel build(const std::string& xml) {
    if (xml.size() > kMaxUrdfBytes)
      fail("file", "too large (" + std::to_string(xml.size()) + " bytes, limit " +
                       std::to_string(kMaxUrdfBytes) + ")");
    if (xml.find_first_not_of(" \t\r\n") == std::string::npos) fail("file", "is empty");
    tinyxml2::XMLDocument doc;
    if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
      fail("xml", std::string("malformed XML at line ") + std::to_string(doc.ErrorLineNum()) +
                      ": " + doc.ErrorName());
    tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
    if (!robot) fail("xml", "no <robot> element");
    refuseXacro(robot);
    refusePercentSigns(robot);
    readLinks(robot);
    readJoints(robot);
    if (structural_ok_) checkTree();
    checkMimics();
    readSensors(robot);
    checkpoint();
    urdf::ModelInterfaceSharedPtr urdf_model;
    const std::string error = runUrdfdom(patched_ ? printDocument(doc) : xml, urdf_model);
    if (!error.empty()) {
      locateUrdfdomError(robot, error);
      checkpoint();
    }
    convert(*urdf_model);
    checkpoint();
    finish();
    checkpoint();
    return std::move(model_);
  }

 private:
  bool noted_empty_package_ = false;
  struct LinkInfo {
    std::string name;
    int line = 0;
    bool massless = false;   // no <inertial> or mass 0
    bool zero_mass = false;  // an explicit mass 0
    // a positive mass whose inertia is not positive definite (a point mass, a placeholder, a
    // CAD slip): its inertia is not used (mergeMasslessFrames, givePointMassesInertia)
    bool point_mass = false;
    double least_moment = 0.0;  // the file's smallest principal moment [kg m^2]
    std::vector<int> visual_lines, collision_lines;
  };
  struct JointInfo {
    std::string name, type, parent, child;
    int line = 0;
    bool has_mimic = false;
    std::string leader;
    double multiplier = 1.0, offset = 0.0;
  };

  void problem(const std::string& element, const std::string& text) {
    // element quotes names from the file, which may span lines (found by fuzzing)
    problems_.push_back(source_ + ": " + oneLine(element) + ": " + oneLine(text));
  }
  void checkpoint() const {
    if (!problems_.empty()) throw UrdfError(problems_);
  }
  // A problem after which further checks are meaningless.
  [[noreturn]] void fail(const std::string& element, const std::string& text) {
    problem(element, text);
    throw UrdfError(problems_);
  }
  void note(const std::string& element, const std::string& text) {
    model_.notes_.push_back(oneLine(element) + ": " + oneLine(text));
  }
  std::string linkWhere(const LinkInfo& l) const {
    return "link '" + l.name + "'" + lineOf(l.line);
  }
  std::string jointWhere(const JointInfo& j) const {
    return "joint '" + j.name + "'" + lineOf(j.line);
  }

  // xacro input (macros, properties, ${..} expressions) is not URDF: say so once, and how to
  // expand it, instead of a list of puzzling problems. The first occurrence in the file is named.
  // A bare xmlns:xacro declaration is not: xacro keeps it in its output, and pybullet's own
  // kuka_iiwa, husky and nao carry it, fully expanded.
  void refuseXacro(const tinyxml2::XMLElement* robot) {
    std::string what;
    int line = 0;
    auto consider = [&](const std::string& w, int l) {
      if (what.empty() || l < line) what = w, line = l;
    };
    forEachElement(robot, [&](const tinyxml2::XMLElement* e) {
      if (std::strncmp(e->Name(), "xacro:", 6) == 0)
        consider(std::string("<") + e->Name() + ">", e->GetLineNum());
      for (const auto* a = e->FirstAttribute(); a; a = a->Next()) {
        const char* v = a->Value();
        if (std::strstr(v, "${") || std::strstr(v, "$("))
          consider(std::string(std::strstr(v, "${") ? "${..}" : "$(..)") + " in <" + e->Name() +
                       " " + a->Name() + "=..>",
                   a->GetLineNum());
      }
    });
    if (!what.empty())
      fail("robot", "unexpanded xacro (" + what + " at line " + std::to_string(line) +
                        "): run xacro first, e.g. `xacro robot.urdf.xacro > robot.urdf`");
  }

  // urdfdom passes some of its parse errors, which quote the offending attribute value, to
  // console_bridge as a printf format (CONSOLE_BRIDGE_logError(e.what())): a '%' in a number
  // would be read as a conversion, "%n" writes memory. No URDF number holds a '%', so refuse
  // it in every attribute urdfdom may parse (file names are never parsed as numbers).
  void refusePercentSigns(const tinyxml2::XMLElement* root) {
    forEachElement(root, [&](const tinyxml2::XMLElement* e) {
      for (const auto* a = e->FirstAttribute(); a; a = a->Next()) {
        if (std::strcmp(a->Name(), "filename") == 0) continue;
        if (std::strchr(a->Value(), '%'))
          problem(std::string("<") + e->Name() + " " + a->Name() + "=..> at line " +
                      std::to_string(a->GetLineNum()),
                  "'%' is not allowed in a URDF attribute");
      }
    });
  }

  // Links in file order: mass (a massless link loses its <inertial> in the patched text, so
  // urdfdom never sees a mass-0 inertial without <inertia>), inertia, friction, element lines.
  void readLinks(tinyxml2::XMLElement* robot) {
    for (auto* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
      const char* name = e->Attribute("name");
      if (!name) {
        problem("link" + lineOf(e), "a <link> has no name");
        structural_ok_ = false;
        continue;
      }
      LinkInfo info;
      info.name = name;
      info.line = e->GetLineNum();
      const std::string where = linkWhere(info);
      if (auto* inertial = e->FirstChildElement("inertial"); !inertial) {
        info.massless = true;
      } else {
        const auto* mass = inertial->FirstChildElement("mass");
        double m = 0.0;
        if (!mass || mass->QueryDoubleAttribute("value", &m) != tinyxml2::XML_SUCCESS) {
          problem(where, "<inertial> has no <mass value=..>");
        } else if (!(m >= 0.0) || !std::isfinite(m)) {
          problem(where,
                  "mass must be positive and finite (or 0 for a massless frame), got " + num(m));
        } else if (m == 0.0) {
          info.massless = info.zero_mass = true;
          e->DeleteChild(inertial);
          patched_ = true;
        } else {
          checkInertia(inertial, where, info);
        }
      }
      for (const auto* v = e->FirstChildElement("visual"); v; v = v->NextSiblingElement("visual"))
        info.visual_lines.push_back(v->GetLineNum());
      for (const auto* c = e->FirstChildElement("collision"); c;
           c = c->NextSiblingElement("collision"))
        info.collision_lines.push_back(c->GetLineNum());
      if (const auto* contact = e->FirstChildElement("contact")) {
        if (const auto* lf = contact->FirstChildElement("lateral_friction")) {
          double mu = 0.0;
          if (lf->QueryDoubleAttribute("value", &mu) != tinyxml2::XML_SUCCESS || !(mu >= 0.0) ||
              !std::isfinite(mu))
            problem(where, "<contact><lateral_friction value=..> must be a number >= 0");
          else
            friction_[info.name] = mu;
        }
      }
      links_.push_back(std::move(info));
      if (links_.size() > kMaxLinks)
        fail("robot", "more than " + std::to_string(kMaxLinks) + " links");
    }
  }

  void checkInertia(const tinyxml2::XMLElement* inertial, const std::string& where,
                    LinkInfo& info) {
    const auto* in = inertial->FirstChildElement("inertia");
    if (!in) {
      problem(where, "<inertial> has no <inertia ixx=.. ixy=.. ixz=.. iyy=.. iyz=.. izz=..>");
      return;
    }
    const char* names[6] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
    double v[6] = {};
    for (int k = 0; k < 6; ++k)
      if (in->QueryDoubleAttribute(names[k], &v[k]) != tinyxml2::XML_SUCCESS) {
        problem(where, std::string("<inertia> has no number ") + names[k] +
                           " (it needs ixx, ixy, ixz, iyy, iyz, izz)");
        return;
      }
    Eigen::Matrix3d m;
    m << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
    if (!m.allFinite()) {
      problem(where, "inertial has non-finite values");
      return;
    }
    info.least_moment = leastMoment(m);
    info.point_mass = !(info.least_moment > 0.0);
  }

  void readJoints(tinyxml2::XMLElement* robot) {
    for (auto* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
      const char* name = e->Attribute("name");
      if (!name) {
        problem("joint" + lineOf(e), "a <joint> has no name");
        structural_ok_ = false;
        continue;
      }
      JointInfo info;
      info.name = name;
      info.line = e->GetLineNum();
      const std::string where = jointWhere(info);
      const char* type = e->Attribute("type");
      info.type = type ? type : "";
      const std::string& t = info.type;
      if (t != "revolute" && t != "continuous" && t != "prismatic" && t != "fixed")
        problem(where,
                "unsupported joint type '" + t + "' (revolute, continuous, prismatic, fixed)");
      const auto* parent = e->FirstChildElement("parent");
      const auto* child = e->FirstChildElement("child");
      const char* parent_link = parent ? parent->Attribute("link") : nullptr;
      const char* child_link = child ? child->Attribute("link") : nullptr;
      if (!parent_link) problem(where, "no <parent link=..>");
      if (!child_link) problem(where, "no <child link=..>");
      if (!parent_link || !child_link) structural_ok_ = false;
      info.parent = parent_link ? parent_link : "";
      info.child = child_link ? child_link : "";
      if (t == "revolute" || t == "continuous" || t == "prismatic") readLimit(e, info, where);
      if (const auto* mimic = e->FirstChildElement("mimic"); mimic && t != "fixed") {
        info.has_mimic = true;
        const char* leader = mimic->Attribute("joint");
        if (!leader) problem(where, "<mimic> has no joint=..");
        info.leader = leader ? leader : "";
        for (auto [attr, value] : {std::pair<const char*, double*>{"multiplier", &info.multiplier},
                                   std::pair<const char*, double*>{"offset", &info.offset}})
          if (mimic->Attribute(attr) &&
              (mimic->QueryDoubleAttribute(attr, value) != tinyxml2::XML_SUCCESS ||
               !std::isfinite(*value)))
            problem(where, std::string("<mimic> ") + attr + " must be a finite number");
      }
      joints_.push_back(std::move(info));
      if (joints_.size() > kMaxLinks)
        fail("robot", "more than " + std::to_string(kMaxLinks) + " joints");
    }
  }

  // <limit> of a moving joint: missing effort/velocity take the defaults (patched into the text,
  // since urdfdom refuses them), a revolute joint without a range becomes continuous.
  void readLimit(tinyxml2::XMLElement* e, JointInfo& info, const std::string& where) {
    const bool prismatic = info.type == "prismatic";
    const std::string effort_unit = prismatic ? " N" : " N m",
                      speed_unit = prismatic ? " m/s" : " rad/s";
    const std::string at = "joint '" + info.name + "'";
    tinyxml2::XMLElement* limit = e->FirstChildElement("limit");
    if (!limit) {
      limit = e->GetDocument()->NewElement("limit");
      e->InsertEndChild(limit);
      patched_ = true;
    }
    // 0 is urdfdom's own default and what ROS/MoveIt descriptions write for "not given"
    // (effort="0" velocity="0"): the same as a missing attribute
    auto given = [&](const char* attr) {
      double v = 0.0;
      return limit->Attribute(attr) &&
             !(limit->QueryDoubleAttribute(attr, &v) == tinyxml2::XML_SUCCESS && v == 0.0);
    };
    const bool had_effort = given("effort"), had_velocity = given("velocity");
    for (auto [attr, fallback] : {std::pair<const char*, double>{"effort", kDefaultEffort},
                                  {"velocity", kDefaultVelocity}}) {
      if (!given(attr)) {
        limit->SetAttribute(attr, fallback);
        patched_ = true;
        continue;
      }
      double v = 0.0;
      if (limit->QueryDoubleAttribute(attr, &v) != tinyxml2::XML_SUCCESS || !(v > 0.0) ||
          !std::isfinite(v))
        problem(where,
                std::string(attr) + " must be positive, got '" + limit->Attribute(attr) + "'");
    }
    if (!had_effort || !had_velocity) {
      std::string what;
      if (!had_effort) what += "effort " + num(kDefaultEffort) + effort_unit;
      if (!had_velocity)
        what += (what.empty() ? "" : " and ") + ("velocity " + num(kDefaultVelocity) + speed_unit);
      const std::string missing = !had_effort && !had_velocity ? "effort and velocity"
                                  : !had_effort                ? "effort"
                                                               : "velocity";
      note(at, "<limit> has no " + missing + " (servo; 0 counts as none): " + what + " by default");
    }
    const bool has_lower = limit->Attribute("lower"), has_upper = limit->Attribute("upper");
    if (info.type == "continuous") return;
    // lower = upper = 0 is how exporters (SolidWorks' sw_urdf_exporter) write limits nobody set:
    // read as no range, as a revolute joint without lower/upper
    double lo0 = 1.0, up0 = 1.0;
    const bool unset_zeros = !prismatic && has_lower && has_upper &&
                             limit->QueryDoubleAttribute("lower", &lo0) == tinyxml2::XML_SUCCESS &&
                             limit->QueryDoubleAttribute("upper", &up0) == tinyxml2::XML_SUCCESS &&
                             lo0 == 0.0 && up0 == 0.0;
    if (unset_zeros) {
      e->SetAttribute("type", "continuous");
      info.type = "continuous";
      patched_ = true;
      note(at, "revolute with lower = upper = 0 (limits left unset): continuous");
      return;
    }
    if (!has_lower && !has_upper) {
      if (prismatic) {
        problem(where, "a prismatic joint needs a range <limit lower=.. upper=..>");
      } else {
        e->SetAttribute("type", "continuous");
        info.type = "continuous";
        patched_ = true;
        note(at, "revolute without lower/upper: continuous");
      }
      return;
    }
    double lower = 0.0, upper = 0.0;
    if ((has_lower && limit->QueryDoubleAttribute("lower", &lower) != tinyxml2::XML_SUCCESS) ||
        (has_upper && limit->QueryDoubleAttribute("upper", &upper) != tinyxml2::XML_SUCCESS)) {
      problem(where, "<limit> lower and upper must be numbers");
    } else if (!std::isfinite(lower) || !std::isfinite(upper)) {
      problem(where, "limits must be finite");
    } else if (lower > upper) {
      problem(where, "lower limit " + num(lower) + " > upper limit " + num(upper));
    } else if (lower == upper) {
      problem(where, "lower limit equals upper limit (no range to actuate)");
    }
  }

  // The link/joint graph must be a tree before urdfdom sees it: urdfdom links children by
  // shared_ptr, so a loop leaks the model it builds, and its messages name no joint.
  void checkTree() {
    const std::size_t before = problems_.size();
    for (std::size_t i = 0; i < links_.size(); ++i)
      if (!link_index_.emplace(links_[i].name, static_cast<int>(i)).second)
        problem(linkWhere(links_[i]), "two links have this name");
    std::map<std::string, int> joint_names;
    std::vector<int> parent_of(links_.size(), -1);  // joint index per child link
    std::vector<std::vector<int>> children(links_.size());
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      const JointInfo& ji = joints_[j];
      const std::string where = jointWhere(ji);
      if (!joint_names.emplace(ji.name, static_cast<int>(j)).second)
        problem(where, "two joints have this name");
      const auto p = link_index_.find(ji.parent), c = link_index_.find(ji.child);
      if (p == link_index_.end()) problem(where, "parent link '" + ji.parent + "' does not exist");
      if (c == link_index_.end()) problem(where, "child link '" + ji.child + "' does not exist");
      if (p == link_index_.end() || c == link_index_.end()) continue;
      if (p->second == c->second) {
        problem(where, "link '" + ji.child + "' is its own parent");
        continue;
      }
      auto& slot = parent_of[static_cast<std::size_t>(c->second)];
      if (slot >= 0) {
        problem(where, "link '" + ji.child + "' has two parent joints");
        continue;
      }
      slot = static_cast<int>(j);
      children[static_cast<std::size_t>(p->second)].push_back(c->second);
    }
    if (problems_.size() != before) throw UrdfError(problems_);  // not a tree: stop here
    int root = -1;
    for (std::size_t i = 0; i < parent_of.size(); ++i) {
      if (parent_of[i] >= 0) continue;
      if (root >= 0)
        fail("robot", "more than one root link ('" + links_[static_cast<std::size_t>(root)].name +
                          "' and '" + links_[i].name +
                          "'): every link but one needs a parent joint");
      root = static_cast<int>(i);
    }
    if (links_.empty()) fail("robot", "no <link> in the file (an empty robot)");
    if (root < 0) fail("robot", "no root link: the joints form a kinematic loop");
    std::vector<bool> seen(links_.size(), false);
    std::vector<int> stack{root};
    std::size_t reached = 0;
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      if (seen[static_cast<std::size_t>(l)]) continue;
      seen[static_cast<std::size_t>(l)] = true;
      ++reached;
      for (int c : children[static_cast<std::size_t>(l)]) stack.push_back(c);
    }
    if (reached != links_.size()) {
      std::size_t i = 0;
      while (seen[i]) ++i;
      fail("robot", "kinematic loop: link '" + links_[i].name + "' is not reachable from root '" +
                        links_[static_cast<std::size_t>(root)].name + "'");
    }
  }

  void checkMimics() {
    for (std::size_t j = 0; j < joints_.size(); ++j)
      joint_index_.emplace(joints_[j].name, static_cast<int>(j));
    for (const auto& ji : joints_) {
      if (!ji.has_mimic || ji.leader.empty()) continue;
      const auto it = joint_index_.find(ji.leader);
      if (it == joint_index_.end())
        problem(jointWhere(ji), "<mimic> names joint '" + ji.leader + "', which does not exist");
      else if (ji.leader == ji.name)
        problem(jointWhere(ji), "<mimic> names the joint itself");
      else if (joints_[static_cast<std::size_t>(it->second)].type == "fixed")
        problem(jointWhere(ji), "<mimic> names fixed joint '" + ji.leader + "', which cannot lead");
    }
  }

  void readSensors(const tinyxml2::XMLElement* robot) {
    for (const auto* g = robot->FirstChildElement("gazebo"); g;
         g = g->NextSiblingElement("gazebo")) {
      for (const auto* s = g->FirstChildElement("sensor"); s; s = s->NextSiblingElement("sensor")) {
        const char* type = s->Attribute("type");
        if (!type || std::string(type) != "contact") continue;
        const char* ref = g->Attribute("reference");
        const char* name = s->Attribute("name");
        const std::string sname =
            name ? name : std::string("sensor_") + std::to_string(sensors_.size());
        if (!ref) {
          problem("sensor '" + sname + "'" + lineOf(s),
                  "<gazebo> holding a contact sensor has no reference link");
          continue;
        }
        sensors_.emplace_back(sname, ref);
      }
    }
  }

  // urdfdom's messages name no element: parse each <link> and <joint> alone (with the file's
  // materials, and stand-in links for a joint) to tell which one it refuses.
  void locateUrdfdomError(const tinyxml2::XMLElement* robot, const std::string& error) {
    const std::size_t before = problems_.size();
    auto tryAlone = [&](const tinyxml2::XMLElement* e, const std::vector<std::string>& stand_ins,
                        const std::string& where) {
      tinyxml2::XMLDocument mini;
      auto* r = mini.NewElement("robot");
      r->SetAttribute("name", "element");
      mini.InsertEndChild(r);
      for (const auto* m = robot->FirstChildElement("material"); m;
           m = m->NextSiblingElement("material"))
        r->InsertEndChild(m->DeepClone(&mini));
      for (const auto& n : stand_ins) {
        auto* l = mini.NewElement("link");
        l->SetAttribute("name", n.c_str());
        r->InsertEndChild(l);
      }
      r->InsertEndChild(e->DeepClone(&mini));
      urdf::ModelInterfaceSharedPtr ignored;
      const std::string alone = runUrdfdom(printDocument(mini), ignored);
      if (!alone.empty()) problem(where, "urdfdom: " + alone);
    };
    std::size_t k = 0;
    for (const auto* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link"))
      if (e->Attribute("name") && k < links_.size()) tryAlone(e, {}, linkWhere(links_[k++]));
    k = 0;
    for (const auto* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint"))
      if (e->Attribute("name") && k < joints_.size()) {
        const JointInfo& ji = joints_[k++];
        tryAlone(e, {ji.parent, ji.child}, jointWhere(ji));
      }
    if (problems_.size() == before) problem("robot", "urdfdom: " + error);
  }

  std::optional<Geometry> convertGeometry(const urdf::GeometrySharedPtr& g,
                                          const std::string& where) {
    if (!g) {
      problem(where, "no geometry");
      return std::nullopt;
    }
    Geometry out;
    switch (g->type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*g);
        out.kind = Geometry::Kind::Box;
        out.box_size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
        if (!(out.box_size.minCoeff() > 0.0) || !out.box_size.allFinite()) {
          problem(where, "box size must be positive");
          return std::nullopt;
        }
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(*g);
        out.kind = Geometry::Kind::Cylinder;
        out.radius = c.radius;
        out.length = c.length;
        if (!(c.radius > 0.0 && c.length > 0.0) || !std::isfinite(c.radius + c.length)) {
          problem(where, "cylinder radius and length must be positive");
          return std::nullopt;
        }
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& s = static_cast<const urdf::Sphere&>(*g);
        out.kind = Geometry::Kind::Sphere;
        out.radius = s.radius;
        if (!(s.radius > 0.0) || !std::isfinite(s.radius)) {
          problem(where, "sphere radius must be positive");
          return std::nullopt;
        }
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(*g);
        out.kind = Geometry::Kind::Mesh;
        out.mesh_scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
        if (!out.mesh_scale.allFinite() || !(out.mesh_scale.cwiseAbs().minCoeff() > 0.0)) {
          problem(where, "mesh scale must be finite and non-zero");
          return std::nullopt;
        }
        out.mesh_file = resolveMesh(m.filename, where);
        if (out.mesh_file.empty()) return std::nullopt;
        out.mesh = loadMesh(out.mesh_file, m.filename, out.mesh_scale, where);
        if (!out.mesh) return std::nullopt;
        break;
      }
    }
    return out;
  }

  // The file a mesh URI names, or "" with a problem listing every place it looked.
  std::string resolveMesh(const std::string& uri, const std::string& where) {
    if (uri.empty()) {
      problem(where, "<mesh> has no filename");
      return "";
    }
    std::vector<std::string> candidates;
    const std::string pkg = "package://", file = "file://";
    if (uri.compare(0, pkg.size(), pkg) == 0) {
      std::string rest = uri.substr(pkg.size());
      // package:///NAME/PATH (an empty package name, as some generated files write it) reads as
      // package://NAME/PATH, the way Pinocchio's resolver reads it; noted once per file
      if (const auto lead = rest.find_first_not_of('/'); lead > 0 && lead != std::string::npos) {
        rest.erase(0, lead);
        if (!noted_empty_package_) {
          note("robot", "mesh URIs written package:///NAME/PATH (first: '" + uri +
                            "') read as package://NAME/PATH");
          noted_empty_package_ = true;
        }
      }
      const auto slash = rest.find('/');
      if (slash == std::string::npos || slash == 0 || slash + 1 == rest.size()) {
        problem(where, "mesh '" + uri + "': expected package://NAME/PATH");
        return "";
      }
      const std::string name = rest.substr(0, slash), tail = rest.substr(slash + 1);
      const auto search = packageSearchPaths(options_);
      if (search.empty()) {
        problem(where, "mesh '" + uri +
                           "' not found: no package search paths (set "
                           "CRAWLER_PACKAGE_PATH or pass package paths)");
        return "";
      }
      for (std::string p : search) {
        while (p.size() > 1 && p.back() == '/') p.pop_back();
        candidates.push_back((fs::path(p) / name / tail).string());
        if (fs::path(p).filename() == name) candidates.push_back((fs::path(p) / tail).string());
      }
    } else if (uri.compare(0, file.size(), file) == 0) {
      candidates.push_back(uri.substr(file.size()));
    } else if (uri.find("://") != std::string::npos) {
      problem(where, "mesh '" + uri + "': unsupported URI scheme (package://, file:// or a path)");
      return "";
    } else if (fs::path(uri).is_absolute()) {
      candidates.push_back(uri);
    } else {
      candidates.push_back((fs::path(base_dir_.empty() ? "." : base_dir_) / uri).string());
    }
    for (const auto& c : candidates) {
      std::error_code ec;
      if (fs::exists(c, ec)) return fs::path(c).lexically_normal().string();
    }
    std::string looked;
    for (const auto& c : candidates) looked += (looked.empty() ? "" : ", ") + c;
    problem(where, "mesh '" + uri + "' not found; looked in: " + looked);
    return "";
  }

  // Reads a mesh file once per (file, scale) through assimp (any format it reads): every
  // triangle of every node, node transforms and `scale` applied. COLLADA: assimp applies
  // <unit meter=..>; its <up_axis> is ignored (the file's coordinates are the link's, as in
  // rviz, whose AssimpLoader sets IGNORE_UP_DIRECTION too), so a Z_UP file stays Z up.
  std::shared_ptr<const TriangleMesh> loadMesh(const std::string& path, const std::string& uri,
                                               const Eigen::Vector3d& scale,
                                               const std::string& where) {
    const std::string key =
        path + "|" + num(scale.x()) + " " + num(scale.y()) + " " + num(scale.z());
    if (auto it = meshes_.find(key); it != meshes_.end()) return it->second;
    const std::string what = "mesh '" + uri + "'" + (uri == path ? "" : " (" + path + ")");
    auto refuse = [&](const std::string& text) {
      problem(where, what + ": " + text);
      return nullptr;
    };
    std::string ext = fs::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    Assimp::Importer importer;
    if (ext.size() < 2 || !importer.IsExtensionSupported(ext))
      return refuse("unsupported mesh format '" + ext +
                    "' (not one assimp reads: STL, OBJ, COLLADA .dae, PLY, glTF, ...)");
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return refuse("not a regular file");
    const std::uintmax_t bytes = fs::file_size(path, ec);
    if (ec) return refuse("cannot read (" + ec.message() + ")");
    if (bytes > kMaxMeshBytes)
      return refuse("too large (" + std::to_string(bytes) + " bytes, limit " +
                    std::to_string(kMaxMeshBytes) + ")");
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                                aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
    const aiScene* scene = importer.ReadFile(
        path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
    if (!scene || !scene->mRootNode)
      return refuse(std::string("cannot read: ") + importer.GetErrorString());
    auto mesh = std::make_shared<TriangleMesh>();
    const bool mirrored = scale.prod() < 0.0;  // a mirroring scale flips the winding
    bool too_deep = false;
    std::function<void(const aiNode*, const aiMatrix4x4&, int)> visit =
        [&](const aiNode* node, const aiMatrix4x4& parent, int depth) {
          if (depth > 64) {
            too_deep = true;
            return;
          }
          const aiMatrix4x4 t = parent * node->mTransformation;
          for (unsigned k = 0; k < node->mNumMeshes; ++k) {
            if (node->mMeshes[k] >= scene->mNumMeshes) continue;
            const aiMesh* am = scene->mMeshes[node->mMeshes[k]];
            const auto offset = static_cast<int>(mesh->vertices.size());
            for (unsigned v = 0; v < am->mNumVertices; ++v) {
              const aiVector3D p = t * am->mVertices[v];
              mesh->vertices.emplace_back(scale.x() * p.x, scale.y() * p.y, scale.z() * p.z);
            }
            for (unsigned f = 0; f < am->mNumFaces; ++f) {
              const aiFace& face = am->mFaces[f];
              if (face.mNumIndices != 3) continue;
              std::array<int, 3> tri{};
              bool ok = true;
              for (int c = 0; c < 3; ++c) {
                const unsigned idx = face.mIndices[c];
                ok = ok && idx < am->mNumVertices;
                tri[static_cast<std::size_t>(c)] = offset + static_cast<int>(idx);
              }
              if (!ok) continue;
              if (mirrored) std::swap(tri[1], tri[2]);
              mesh->triangles.push_back(tri);
            }
          }
          for (unsigned c = 0; c < node->mNumChildren; ++c) visit(node->mChildren[c], t, depth + 1);
        };
    visit(scene->mRootNode, aiMatrix4x4(), 0);
    if (too_deep) return refuse("node tree too deep");
    if (mesh->triangles.empty()) return refuse("has no triangles");
    mesh->min = mesh->max = mesh->vertices.front();
    for (const auto& v : mesh->vertices) {
      if (!v.allFinite()) return refuse("has non-finite vertices");
      mesh->min = mesh->min.cwiseMin(v);
      mesh->max = mesh->max.cwiseMax(v);
    }
    meshes_[key] = mesh;
    return mesh;
  }

  // urdfdom's tree to links and joints in file order (indices into the file's lists).
  void convert(const urdf::ModelInterface& u) {
    model_.name_ = u.getName();
    model_.source_ = source_;
    for (const LinkInfo& info : links_) {
      auto it = u.links_.find(info.name);
      if (it == u.links_.end()) fail(linkWhere(info), "missing from the parsed model");
      const urdf::Link& ul = *it->second;
      const std::string where = linkWhere(info);
      Link l;
      l.name = info.name;
      if (!info.massless) {
        if (!ul.inertial) fail(where, "missing <inertial> in the parsed model");
        const auto& in = *ul.inertial;
        l.inertial.mass = in.mass;
        l.inertial.origin = toIsometry(in.origin);
        l.inertial.inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz,
            in.izz;
        if (!l.inertial.inertia.allFinite() || !finite(l.inertial.origin))
          problem(where, "inertial has non-finite values");
      }
      std::size_t k = 0;
      for (const auto& v : ul.visual_array) {
        if (!v) continue;
        const int line = k < info.visual_lines.size() ? info.visual_lines[k] : 0;
        ++k;
        Visual vis;
        vis.origin = toIsometry(v->origin);
        auto geometry =
            convertGeometry(v->geometry, "link '" + info.name + "' <visual>" + lineOf(line));
        if (!geometry) continue;
        vis.geometry = *geometry;
        if (v->material) {
          const auto& c = v->material->color;
          vis.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
        }
        l.visuals.push_back(vis);
      }
      k = 0;
      for (const auto& c : ul.collision_array) {
        if (!c) continue;
        const int line = k < info.collision_lines.size() ? info.collision_lines[k] : 0;
        ++k;
        Collision col;
        col.origin = toIsometry(c->origin);
        auto geometry =
            convertGeometry(c->geometry, "link '" + info.name + "' <collision>" + lineOf(line));
        if (!geometry) continue;
        col.geometry = *geometry;
        l.collisions.push_back(col);
      }
      if (auto f = friction_.find(info.name); f != friction_.end()) l.lateral_friction = f->second;
      model_.links_.push_back(std::move(l));
    }
    for (const JointInfo& info : joints_) {
      auto it = u.joints_.find(info.name);
      if (it == u.joints_.end()) fail(jointWhere(info), "missing from the parsed model");
      const urdf::Joint& uj = *it->second;
      const std::string where = jointWhere(info);
      Joint j;
      j.name = info.name;
      switch (uj.type) {
        case urdf::Joint::REVOLUTE:
          j.type = JointType::Revolute;
          break;
        case urdf::Joint::CONTINUOUS:
          j.type = JointType::Continuous;
          break;
        case urdf::Joint::PRISMATIC:
          j.type = JointType::Prismatic;
          break;
        case urdf::Joint::FIXED:
          j.type = JointType::Fixed;
          break;
        default:
          fail(where, "unsupported joint type");
      }
      j.parent_link = link_index_.at(uj.parent_link_name);
      j.child_link = link_index_.at(uj.child_link_name);
      j.origin = toIsometry(uj.parent_to_joint_origin_transform);
      if (!finite(j.origin)) problem(where, "origin has non-finite values");
      j.axis = Eigen::Vector3d(uj.axis.x, uj.axis.y, uj.axis.z);
      if (j.type != JointType::Fixed) {
        if (!j.axis.allFinite() || j.axis.norm() < 1e-9)
          problem(where, "axis must be a non-zero vector");
        else
          j.axis.normalize();
      }
      if (uj.dynamics) {
        j.damping = uj.dynamics->damping;
        j.friction = uj.dynamics->friction;
      }
      if (j.type != JointType::Fixed && !uj.limits) fail(where, "needs <limit effort velocity>");
      if (j.type == JointType::Revolute || j.type == JointType::Prismatic) {
        j.lower = uj.limits->lower;
        j.upper = uj.limits->upper;  // range checked in readLimit
      } else if (j.type == JointType::Continuous) {
        j.lower = -M_PI;
        j.upper = M_PI;  // the drive (a wheel or a joint) is decided in finish(), after merging
      }
      if (j.type != JointType::Fixed) {
        j.effort = uj.limits->effort;
        j.velocity = uj.limits->velocity;
        if (!(j.effort > 0.0) || !std::isfinite(j.effort))
          problem(where, "effort must be positive");
        if (!(j.velocity > 0.0) || !std::isfinite(j.velocity))
          problem(where, "velocity must be positive");
      }
      model_.joints_.push_back(j);
    }
  }

  // The link tree while massless frames merge, per URDF link: the joint above it, whether it and
  // each joint still live (a merged link and its fixed joint do not), whether it is massless, and
  // the link its frame lives in now with the frame's offset there.
  struct Tree {
    std::size_t n = 0, root = 0;
    std::vector<int> parent_joint;
    std::vector<bool> massless, link_alive, joint_alive;
    std::vector<bool> point;  // a mass without a usable inertia (LinkInfo::point_mass, merges)
    std::vector<int> frame_link;
    std::vector<Eigen::Isometry3d> frame_offset;
  };
  // Old index -> final index (-1: merged away), for links and joints.
  struct Renumbering {
    std::vector<int> link, joint;
  };

  // Decides the fixed base, merges massless frames, gives the remaining massless links a tiny
  // mass, then builds the final index space, mimic joints, drives, frames and sensors.
  void finish() {
    Tree tree = linkTree();
    const bool fixed = decideFixedBase(tree.root);
    mergeMasslessFrames(tree, fixed);
    giveTinyMasses(tree, fixed);
    givePointMassesInertia(tree);
    const Renumbering r = renumber(tree);
    resolveMimics(r.joint);
    const auto& joints = model_.joints_;
    for (std::size_t k = 0; k < joints.size(); ++k)
      if (joints[k].type != JointType::Fixed && !joints[k].mimic)
        model_.actuated_.push_back(static_cast<int>(k));
    if (model_.actuated_.empty())
      problem("robot", "no actuated joint (revolute, continuous or prismatic, not a mimic)");
    // frames: every URDF link, where it lives now
    for (std::size_t i = 0; i < tree.n; ++i)
      model_.frames_.push_back(Frame{links_[i].name,
                                     r.link[static_cast<std::size_t>(tree.frame_link[i])],
                                     tree.frame_offset[i]});
    driveContinuousJoints();
    addSensors();
  }

  Tree linkTree() const {
    Tree t;
    t.n = model_.links_.size();
    t.parent_joint.assign(t.n, -1);
    const auto& joints = model_.joints_;
    for (std::size_t j = 0; j < joints.size(); ++j)
      t.parent_joint[static_cast<std::size_t>(joints[j].child_link)] = static_cast<int>(j);
    int root = -1;
    for (std::size_t i = 0; i < t.n; ++i)
      if (t.parent_joint[i] < 0) root = static_cast<int>(i);
    t.root = static_cast<std::size_t>(root);
    t.massless.resize(t.n);
    t.link_alive.assign(t.n, true);
    t.joint_alive.assign(joints.size(), true);
    for (std::size_t i = 0; i < t.n; ++i) t.massless[i] = links_[i].massless;
    t.point.resize(t.n);
    for (std::size_t i = 0; i < t.n; ++i) t.point[i] = links_[i].point_mass;
    t.frame_link.resize(t.n);
    t.frame_offset.assign(t.n, Eigen::Isometry3d::Identity());
    for (std::size_t i = 0; i < t.n; ++i) t.frame_link[i] = static_cast<int>(i);
    return t;
  }

  // A `world` or mass-0 root fixes the base, unless LoadOptions::fixed_base says otherwise.
  bool decideFixedBase(std::size_t ur) {
    bool fixed = false;
    std::string why;
    if (links_[ur].name == "world") {
      fixed = true;
      why = "root link 'world'";
    } else if (links_[ur].zero_mass) {
      fixed = true;
      why = "root link '" + links_[ur].name + "' of mass 0 (a static base)";
    }
    if (options_.fixed_base && *options_.fixed_base != fixed) {
      fixed = *options_.fixed_base;
      note("robot",
           fixed ? "fixed to the world by LoadOptions::fixed_base"
                 : "floating by LoadOptions::fixed_base (the file's " + why + " would fix it)");
    } else if (fixed) {
      note("robot", why + ": fixed to the world");
    }
    model_.fixed_base_ = fixed;
    return fixed;
  }

  std::string massNote(std::size_t i) const {
    if (links_[i].point_mass) return pointNote(i);
    return links_[i].zero_mass ? std::string("mass 0") : std::string("no <inertial>");
  }
  std::string pointNote(std::size_t i) const {
    return "inertia not positive definite (least principal moment " + num(links_[i].least_moment) +
           " kg m^2)";
  }

  // Moves link c (and everything living in it) into its parent p over fixed joint j.
  void mergeInto(Tree& tree, std::size_t c, std::size_t p, std::size_t j, bool combine) {
    auto& links = model_.links_;
    auto& joints = model_.joints_;
    const std::size_t n = tree.n;
    const Eigen::Isometry3d t = joints[j].origin;
    Link& to = links[p];
    Link& from = links[c];
    for (Visual v : from.visuals) {
      v.origin = t * v.origin;
      to.visuals.push_back(std::move(v));
    }
    for (Collision col : from.collisions) {
      col.origin = t * col.origin;
      to.collisions.push_back(std::move(col));
    }
    if (!to.lateral_friction && from.lateral_friction)
      to.lateral_friction = from.lateral_friction;
    if (combine) to.inertial = combineInertials(to.inertial, from.inertial, t);
    for (std::size_t k = 0; k < joints.size(); ++k)
      if (tree.joint_alive[k] && joints[k].parent_link == static_cast<int>(c)) {
        joints[k].origin = t * joints[k].origin;
        joints[k].parent_link = static_cast<int>(p);
      }
    for (std::size_t f = 0; f < n; ++f)
      if (tree.frame_link[f] == static_cast<int>(c)) {
        tree.frame_link[f] = static_cast<int>(p);
        tree.frame_offset[f] = t * tree.frame_offset[f];
      }
    tree.link_alive[c] = false;
    tree.joint_alive[j] = false;
  }

  // The links still alive, parents first.
  std::vector<std::size_t> topo(const Tree& tree) const {
    const auto& joints = model_.joints_;
    const std::size_t n = tree.n, ur = tree.root;
    std::vector<std::vector<std::size_t>> kids(n);
    for (std::size_t k = 0; k < joints.size(); ++k)
      if (tree.joint_alive[k])
        kids[static_cast<std::size_t>(joints[k].parent_link)].push_back(
            static_cast<std::size_t>(joints[k].child_link));
    std::vector<std::size_t> order, stack{ur};
    while (!stack.empty()) {
      const std::size_t l = stack.back();
      stack.pop_back();
      order.push_back(l);
      for (auto it = kids[l].rbegin(); it != kids[l].rend(); ++it) stack.push_back(*it);
    }
    return order;
  }

  // Until nothing changes: a massless link on a fixed joint merges into its parent; a massless
  // link that cannot merge up (a floating root, or on a moving joint) takes in the massive links
  // fixed to it; a fixed-base root stays a massless link of its own.
  void mergeMasslessFrames(Tree& tree, bool fixed) {
    const auto& links = model_.links_;
    const auto& joints = model_.joints_;
    const std::size_t ur = tree.root;
    for (bool changed = true; changed;) {
      changed = false;
      // a massless link on a fixed joint merges into its parent; so does a point mass, its mass
      // added to the parent's at its COM
      for (std::size_t c : topo(tree)) {
        if (c == ur || !(tree.massless[c] || tree.point[c])) continue;
        const auto j = static_cast<std::size_t>(tree.parent_joint[c]);
        if (joints[j].type != JointType::Fixed) continue;
        const auto p = static_cast<std::size_t>(joints[j].parent_link);
        if (!tree.massless[c] && p == ur && fixed) continue;  // a static base takes no mass
        if (tree.massless[c]) {
          note("link '" + links[c].name + "'", massNote(c) + ", on fixed joint '" + joints[j].name +
                                                   "': merged into '" + links[p].name + "'");
          mergeInto(tree, c, p, j, false);
        } else {
          note("link '" + links[c].name + "'",
               pointNote(c) + ", on fixed joint '" + joints[j].name + "': merged into '" +
                   links[p].name + "' as a point mass of " + num(links[c].inertial.mass) + " kg");
          model_.links_[c].inertial.inertia.setZero();
          mergeInto(tree, c, p, j, true);
          tree.point[p] = !positiveDefinite(links[p].inertial.inertia);
          tree.massless[p] = false;
        }
        changed = true;
      }
      // a massless link that cannot merge up (a floating root, or on a moving joint) takes in
      // the massive links fixed to it; a fixed-base root stays a massless link of its own
      for (std::size_t p : topo(tree)) {
        if (!(tree.massless[p] || tree.point[p]) || (p == ur && fixed)) continue;
        if (p != ur && joints[static_cast<std::size_t>(tree.parent_joint[p])].type == JointType::Fixed)
          continue;
        std::vector<std::size_t> take;
        for (std::size_t k = 0; k < joints.size(); ++k)
          if (tree.joint_alive[k] && joints[k].parent_link == static_cast<int>(p) &&
              joints[k].type == JointType::Fixed &&
              !tree.massless[static_cast<std::size_t>(joints[k].child_link)])
            take.push_back(k);
        for (std::size_t k : take) {
          const auto c = static_cast<std::size_t>(joints[k].child_link);
          const bool point = tree.point[p];
          note("link '" + links[c].name + "'",
               "on fixed joint '" + joints[k].name + "' under " +
                   (point ? "point-mass" : "massless") + " '" + links[p].name + "' (" +
                   massNote(p) + "): merged into '" + links[p].name + "', which takes its mass " +
                   "and inertia" + (point ? " beside its own mass" : ""));
          if (point) model_.links_[p].inertial.inertia.setZero();
          mergeInto(tree, c, p, k, true);
          tree.massless[p] = false;
          tree.point[p] = !positiveDefinite(links[p].inertial.inertia);
          changed = true;
        }
      }
    }
  }

  // Every massless link left, but a fixed base, gets a tiny mass and inertia (and a note).
  void giveTinyMasses(const Tree& tree, bool fixed) {
    auto& links = model_.links_;
    const auto& joints = model_.joints_;
    const std::size_t n = tree.n, ur = tree.root;
    for (std::size_t i = 0; i < n; ++i) {
      if (!tree.link_alive[i] || !tree.massless[i]) continue;
      Inertial& in = links[i].inertial;
      in = Inertial{};
      if (i == ur && fixed) continue;  // a massless fixed base: mass 0, inertia zero
      in.mass = kTinyMass;
      in.inertia = kTinyInertia * Eigen::Matrix3d::Identity();
      note("link '" + links[i].name + "'",
           massNote(i) +
               (i == ur ? ", a floating root"
                        : ", on moving joint '" +
                              joints[static_cast<std::size_t>(tree.parent_joint[i])].name + "'") +
               ": given mass " + num(kTinyMass) + " kg and inertia " + num(kTinyInertia) +
               " kg m^2 (diagonal)");
    }
  }

  // Every point mass left (on a moving joint, fixed to a static base, or a root with nothing
  // fixed to it) gets the inertia of the solid box that bounds its collision shapes (else its
  // visuals) at its mass, about its COM in the link's axes (as pybullet computes a link's inertia
  // unless told to use the file's: Bullet's compound shapes take their bounding box's), each
  // moment at least a 1 cm solid sphere's, with a note.
  void givePointMassesInertia(const Tree& tree) {
    auto& links = model_.links_;
    const auto& joints = model_.joints_;
    for (std::size_t i = 0; i < tree.n; ++i) {
      if (!tree.link_alive[i] || !tree.point[i]) continue;
      Link& l = links[i];
      Eigen::AlignedBox3d box;
      const char* from = "collision shapes";
      if (!shapeBounds(l.collisions, box)) {
        from = "visuals";
        if (!shapeBounds(l.visuals, box)) from = nullptr;
      }
      const double m = l.inertial.mass, floor = 0.4 * m * kPointRadius * kPointRadius;
      const Eigen::Vector3d d = from ? Eigen::Vector3d(box.sizes()) : Eigen::Vector3d::Zero();
      const Eigen::Vector3d moments(m / 12.0 * (d.y() * d.y() + d.z() * d.z()),
                                    m / 12.0 * (d.x() * d.x() + d.z() * d.z()),
                                    m / 12.0 * (d.x() * d.x() + d.y() * d.y()));
      l.inertial.origin.linear().setIdentity();
      l.inertial.inertia = moments.cwiseMax(floor).asDiagonal();
      const std::string where =
          tree.parent_joint[i] < 0
              ? std::string("a root")
              : "on " +
                    std::string(joints[static_cast<std::size_t>(tree.parent_joint[i])].type ==
                                        JointType::Fixed
                                    ? "fixed"
                                    : "moving") +
                    " joint '" + joints[static_cast<std::size_t>(tree.parent_joint[i])].name + "'";
      note("link '" + l.name + "'",
           (links_[i].point_mass ? pointNote(i) : std::string("a point mass after merging")) +
               ", " + where + ": given the inertia of " +
               (from ? "the solid box bounding its " + std::string(from) + " (" + num(d.x()) +
                           " x " + num(d.y()) + " x " + num(d.z()) + " m)"
                     : std::string("a solid sphere of ") + num(kPointRadius) + " m radius") +
               " at its mass " + num(m) + " kg");
    }
  }

  // The final index space: surviving links and joints in file order, the tree's links depth
  // first (children in file order; iterative, so a long chain cannot exhaust the stack).
  Renumbering renumber(const Tree& tree) {
    auto& links = model_.links_;
    auto& joints = model_.joints_;
    const std::size_t n = tree.n, ur = tree.root;
    std::vector<int> new_link(n, -1), new_joint(joints.size(), -1);
    std::vector<Link> out_links;
    for (std::size_t i = 0; i < n; ++i) {
      if (!tree.link_alive[i]) continue;
      new_link[i] = static_cast<int>(out_links.size());
      out_links.push_back(std::move(links[i]));
      out_links.back().parent_joint = -1;
      out_links.back().child_joints.clear();
    }
    std::vector<Joint> out_joints;
    for (std::size_t k = 0; k < joints.size(); ++k) {
      if (!tree.joint_alive[k]) continue;
      new_joint[k] = static_cast<int>(out_joints.size());
      Joint j = joints[k];
      j.parent_link = new_link[static_cast<std::size_t>(j.parent_link)];
      j.child_link = new_link[static_cast<std::size_t>(j.child_link)];
      out_joints.push_back(j);
    }
    for (std::size_t k = 0; k < out_joints.size(); ++k) {
      out_links[static_cast<std::size_t>(out_joints[k].child_link)].parent_joint =
          static_cast<int>(k);
      out_links[static_cast<std::size_t>(out_joints[k].parent_link)].child_joints.push_back(
          static_cast<int>(k));
    }
    links = std::move(out_links);
    joints = std::move(out_joints);
    model_.root_link_ = new_link[ur];
    // depth first, children in file order; iterative, so a long chain cannot exhaust the stack
    std::vector<int> stack{model_.root_link_};
    while (!stack.empty()) {
      const int li = stack.back();
      stack.pop_back();
      model_.topo_links_.push_back(li);
      const auto& children = links[static_cast<std::size_t>(li)].child_joints;
      for (auto it = children.rbegin(); it != children.rend(); ++it)
        stack.push_back(joints[static_cast<std::size_t>(*it)].child_link);
    }
    return {new_link, new_joint};
  }

  // Mimic joints: a mimic of a mimic follows the root leader, multipliers and offsets composed.
  void resolveMimics(const std::vector<int>& new_joint) {
    auto& joints = model_.joints_;
    for (std::size_t k = 0; k < joints_.size(); ++k) {
      const JointInfo& ji = joints_[k];
      if (new_joint[k] < 0 || !ji.has_mimic) continue;
      Joint::Mimic m;
      m.multiplier = ji.multiplier;
      m.offset = ji.offset;
      std::string leader = ji.leader;
      bool cycle = false;
      for (std::size_t steps = 0;; ++steps) {
        const JointInfo& l = joints_[static_cast<std::size_t>(joint_index_.at(leader))];
        if (!l.has_mimic) break;
        if (steps > joints_.size()) {
          cycle = true;
          break;
        }
        // q = m * q_l + o and q_l = m_l * q_ll + o_l
        m.offset += m.multiplier * l.offset;
        m.multiplier *= l.multiplier;
        leader = l.leader;
      }
      if (cycle) {
        problem(jointWhere(ji), "<mimic> joints follow each other in a cycle");
        continue;
      }
      m.leader = new_joint[static_cast<std::size_t>(joint_index_.at(leader))];
      joints[static_cast<std::size_t>(new_joint[k])].mimic = m;
      model_.mimic_.push_back(new_joint[k]);
    }
  }

  // Continuous joints: a wheel (its link round about the joint axis) is a velocity servo; any
  // other (a leg joint declared continuous) a position servo over [-pi, pi], wrapped.
  void driveContinuousJoints() {
    const auto& links = model_.links_;
    auto& joints = model_.joints_;
    for (Joint& j : joints) {
      if (j.type != JointType::Continuous) continue;
      const Link& child = links[static_cast<std::size_t>(j.child_link)];
      // everything that turns with the joint (its link and all below it, at rest), in its frame
      std::vector<Collision> turning;
      std::vector<std::pair<int, Eigen::Isometry3d>> below_stack{{j.child_link, Eigen::Isometry3d::Identity()}};
      while (!below_stack.empty()) {
        const auto [li, t] = below_stack.back();
        below_stack.pop_back();
        for (Collision c : links[static_cast<std::size_t>(li)].collisions) {
          c.origin = t * c.origin;
          turning.push_back(std::move(c));
        }
        for (int cj : links[static_cast<std::size_t>(li)].child_joints) {
          const Joint& below = joints[static_cast<std::size_t>(cj)];
          below_stack.emplace_back(below.child_link, t * below.origin);
        }
      }
      if (isWheel(turning, j.axis)) {
        j.drive = Joint::Drive::Velocity;
        note("joint '" + j.name + "'", "continuous, and link '" + child.name +
                                           "' is round about its axis (a wheel): a velocity servo");
      } else {
        note("joint '" + j.name + "'", "continuous, link '" + child.name +
                                           "' is not round about its axis: a position servo over "
                                           "[-pi, pi]");
      }
    }
  }

  // The file's <sensor type="contact"> and LoadOptions::touch_links, on links that can touch.
  void addSensors() {
    const auto& links = model_.links_;
    for (const auto& [sname, ref] : sensors_) {
      const Frame* f = model_.frame(ref);
      if (!f) {
        problem("sensor '" + sname + "'", "names link '" + ref + "', which does not exist");
        continue;
      }
      if (links[static_cast<std::size_t>(f->link)].collisions.empty()) {
        problem("sensor '" + sname + "'", "link '" + ref + "' has no <collision> to touch with");
        continue;
      }
      model_.sensors_.push_back(TouchSensor{sname, f->link});
    }
    for (const auto& name : options_.touch_links) {
      const Frame* f = model_.frame(name);
      const std::string where = "touch link '" + name + "'";
      if (!f) {
        problem(where, "no link of this name in the file");
        continue;
      }
      const Link& l = links[static_cast<std::size_t>(f->link)];
      if (l.collisions.empty()) {
        problem(where, "link '" + l.name + "' has no <collision> to touch with");
        continue;
      }
      const bool dup = std::any_of(model_.sensors_.begin(), model_.sensors_.end(),
                                   [&](const TouchSensor& s) { return s.link == f->link; });
      if (!dup) model_.sensors_.push_back(TouchSensor{name, f->link});
    }
  }

  std::string source_, base_dir_;
  LoadOptions options_;
  std::map<std::string, std::shared_ptr<const TriangleMesh>> meshes_;  // by file and scale
  RobotModel model_;
  std::vector<std::string> problems_;
  bool structural_ok_ = true;  // every link and joint has its names (the tree can be checked)
  bool patched_ = false;       // pass 1 changed the document: urdfdom parses its printout
  std::vector<LinkInfo> links_;
  std::vector<JointInfo> joints_;
  std::map<std::string, int> link_index_, joint_index_;
  std::map<std::string, double> friction_;
  std::vector<std::pair<std::string, std::string>> sensors_;  // (name, reference link)
};

RobotModel loadUrdfString(const std::string& xml, const std::string& source,
                          const LoadOptions& options) {
  return ModelBuilder(source, options.base_dir, options).build(xml);
}

RobotModel loadUrdfFile(const std::string& path, const LoadOptions& options) {
  std::string text;
  try {
    text = core::readInputFile(path, kMaxUrdfBytes);
  } catch (const core::InputFileError& e) {
    throw UrdfError(path + ": file: " + e.what());
  }
  const std::string dir = fs::path(path).parent_path().string();
  return ModelBuilder(path, dir.empty() ? "." : dir, options).build(text);
}

}  // namespace crawler::robot
