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

// (placeholder until the loader branch lands: replaced by its definitions)
UrdfError::UrdfError(std::vector<std::string> problems)
    : std::runtime_error([&] {
        std::string all;
        for (const auto& p : problems) all += (all.empty() ? "" : "\n") + p;
        return all;
      }()),
      problems_(std::move(problems)) {}

const Frame* RobotModel::frame(const std::string& name) const {
  for (const auto& f : frames_)
    if (f.name == name) return &f;
  return nullptr;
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

// Builds a RobotModel from urdfdom's tree plus the extensions urdfdom ignores.
class ModelBuilder {
 public:
  ModelBuilder(std::string source, std::string base_dir, LoadOptions options)
      : source_(std::move(source)), base_dir_(std::move(base_dir)), options_(std::move(options)) {}

  [[noreturn]] void fail(const std::string& element, const std::string& problem) const {
    // element quotes names from the file, which may span lines (found by fuzzing)
    throw UrdfError(source_ + ": " + oneLine(element) + ": " + oneLine(problem));
  }

  RobotModel build(const std::string& xml) {
    if (xml.size() > kMaxUrdfBytes)
      fail("file", "too large (" + std::to_string(xml.size()) + " bytes, limit " +
                       std::to_string(kMaxUrdfBytes) + ")");
    readXml(xml);
    urdf::ModelInterfaceSharedPtr urdf_model;
    {
      std::lock_guard<std::mutex> lock(urdfdomMutex());
      CollectingHandler handler;
      console_bridge::useOutputHandler(&handler);
      try {
        urdf_model = urdf::parseURDF(xml);
      } catch (const std::exception& e) {
        handler.first_error = e.what();
      }
      console_bridge::restorePreviousOutputHandler();
      // urdfdom skips some elements it cannot parse (a <visual> with a bad scale) and still
      // returns a model: any error it reported fails the load.
      if (!urdf_model || !handler.first_error.empty())
        fail("robot",
             handler.first_error.empty() ? "urdfdom rejected the model" : handler.first_error);
    }
    convert(*urdf_model);
    return std::move(model_);
  }

 private:
  // Pass 1 over the raw XML: well-formedness with a line number, file order of links and joints,
  // Bullet <contact> friction, Gazebo contact sensors, and the checks urdfdom does not make.
  void readXml(const std::string& xml) {
    if (xml.find_first_not_of(" \t\r\n") == std::string::npos) fail("file", "is empty");
    tinyxml2::XMLDocument doc;
    if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
      fail("xml", std::string("malformed XML at line ") + std::to_string(doc.ErrorLineNum()) +
                      ": " + doc.ErrorName());
    const auto* robot = doc.FirstChildElement("robot");
    if (!robot) fail("xml", "no <robot> element");
    refusePercentSigns(robot);
    for (const auto* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
      const char* name = e->Attribute("name");
      if (!name) fail("link", "a <link> has no name");
      link_order_.push_back(name);
      if (link_order_.size() > kMaxLinks)
        fail("robot", "more than " + std::to_string(kMaxLinks) + " links");
      const std::string where = std::string("link '") + name + "'";
      const auto* inertial = e->FirstChildElement("inertial");
      if (!inertial) fail(where, "no <inertial> (every link needs a mass and an inertia)");
      const auto* mass = inertial->FirstChildElement("mass");
      double m = 0.0;
      if (!mass || mass->QueryDoubleAttribute("value", &m) != tinyxml2::XML_SUCCESS)
        fail(where, "<inertial> has no <mass value=..>");
      if (!(m > 0.0) || !std::isfinite(m))
        fail(where, "mass must be positive and finite, got " + num(m));
      if (const auto* contact = e->FirstChildElement("contact")) {
        if (const auto* lf = contact->FirstChildElement("lateral_friction")) {
          double mu = 0.0;
          if (lf->QueryDoubleAttribute("value", &mu) != tinyxml2::XML_SUCCESS || !(mu >= 0.0) ||
              !std::isfinite(mu))
            fail(where, "<contact><lateral_friction value=..> must be a number >= 0");
          friction_[name] = mu;
        }
      }
    }
    for (const auto* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
      const char* name = e->Attribute("name");
      if (!name) fail("joint", "a <joint> has no name");
      const char* type = e->Attribute("type");
      const std::string t = type ? type : "";
      if (t != "revolute" && t != "continuous" && t != "prismatic" && t != "fixed")
        fail(std::string("joint '") + name + "'",
             "unsupported joint type '" + t + "' (revolute, continuous, prismatic, fixed)");
      if (t != "fixed") {
        const auto* limit = e->FirstChildElement("limit");
        const std::string where = std::string("joint '") + name + "'";
        if (!limit) fail(where, "needs <limit effort=.. velocity=..> for its servo");
        if (!limit->Attribute("effort")) fail(where, "<limit> has no effort (servo torque)");
        if (!limit->Attribute("velocity")) fail(where, "<limit> has no velocity (servo speed)");
      }
      const auto* parent = e->FirstChildElement("parent");
      const auto* child = e->FirstChildElement("child");
      const char* parent_link = parent ? parent->Attribute("link") : nullptr;
      const char* child_link = child ? child->Attribute("link") : nullptr;
      if (!parent_link) fail(std::string("joint '") + name + "'", "no <parent link=..>");
      if (!child_link) fail(std::string("joint '") + name + "'", "no <child link=..>");
      joint_order_.push_back(name);
      joint_links_.emplace_back(parent_link, child_link);
      if (joint_order_.size() > kMaxLinks)
        fail("robot", "more than " + std::to_string(kMaxLinks) + " joints");
    }
    checkTree();
    for (const auto* g = robot->FirstChildElement("gazebo"); g;
         g = g->NextSiblingElement("gazebo")) {
      for (const auto* s = g->FirstChildElement("sensor"); s; s = s->NextSiblingElement("sensor")) {
        const char* type = s->Attribute("type");
        if (!type || std::string(type) != "contact") continue;
        const char* ref = g->Attribute("reference");
        const char* name = s->Attribute("name");
        const std::string sname =
            name ? name : std::string("sensor_") + std::to_string(sensors_.size());
        if (!ref)
          fail("sensor '" + sname + "'", "<gazebo> holding a contact sensor has no reference link");
        sensors_.emplace_back(sname, ref);
      }
    }
  }

  // urdfdom passes some of its parse errors, which quote the offending attribute value, to
  // console_bridge as a printf format (CONSOLE_BRIDGE_logError(e.what())): a '%' in a number
  // would be read as a conversion, "%n" writes memory. No URDF number holds a '%', so refuse
  // it in every attribute urdfdom may parse (file names are never parsed as numbers).
  void refusePercentSigns(const tinyxml2::XMLElement* root) const {
    std::vector<const tinyxml2::XMLElement*> stack{root};
    while (!stack.empty()) {
      const tinyxml2::XMLElement* e = stack.back();
      stack.pop_back();
      for (const auto* a = e->FirstAttribute(); a; a = a->Next()) {
        if (std::strcmp(a->Name(), "filename") == 0) continue;
        if (std::strchr(a->Value(), '%'))
          fail(std::string("<") + e->Name() + " " + a->Name() + "=..> at line " +
                   std::to_string(a->GetLineNum()),
               "'%' is not allowed in a URDF attribute");
      }
      for (const auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
        stack.push_back(c);
    }
  }

  // The link/joint graph must be a tree before urdfdom sees it: urdfdom links children by
  // shared_ptr, so a loop leaks the model it builds, and its messages name no joint.
  void checkTree() const {
    std::map<std::string, int> link_index;
    for (std::size_t i = 0; i < link_order_.size(); ++i)
      if (!link_index.emplace(link_order_[i], static_cast<int>(i)).second)
        fail("link '" + link_order_[i] + "'", "two links have this name");
    std::map<std::string, int> joint_names;
    std::vector<int> parent_of(link_order_.size(), -1);  // joint index per child link
    std::vector<std::vector<int>> children(link_order_.size());
    for (std::size_t j = 0; j < joint_order_.size(); ++j) {
      const std::string where = "joint '" + joint_order_[j] + "'";
      if (!joint_names.emplace(joint_order_[j], static_cast<int>(j)).second)
        fail(where, "two joints have this name");
      const auto& [parent, child] = joint_links_[j];
      const auto p = link_index.find(parent), c = link_index.find(child);
      if (p == link_index.end()) fail(where, "parent link '" + parent + "' does not exist");
      if (c == link_index.end()) fail(where, "child link '" + child + "' does not exist");
      if (p->second == c->second) fail(where, "link '" + child + "' is its own parent");
      auto& slot = parent_of[static_cast<std::size_t>(c->second)];
      if (slot >= 0) fail(where, "link '" + child + "' has two parent joints");
      slot = static_cast<int>(j);
      children[static_cast<std::size_t>(p->second)].push_back(c->second);
    }
    int root = -1;
    for (std::size_t i = 0; i < parent_of.size(); ++i) {
      if (parent_of[i] >= 0) continue;
      if (root >= 0)
        fail("robot", "more than one root link ('" + link_order_[static_cast<std::size_t>(root)] +
                          "' and '" + link_order_[i] +
                          "'): every link but one needs a parent joint");
      root = static_cast<int>(i);
    }
    if (root < 0) fail("robot", "no root link: the joints form a kinematic loop");
    std::vector<bool> seen(link_order_.size(), false);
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
    if (reached != link_order_.size()) {
      std::size_t i = 0;
      while (seen[i]) ++i;
      fail("robot", "kinematic loop: link '" + link_order_[i] + "' is not reachable from root '" +
                        link_order_[static_cast<std::size_t>(root)] + "'");
    }
  }

  Geometry convertGeometry(const urdf::GeometrySharedPtr& g, const std::string& where) {
    if (!g) fail(where, "no geometry");
    Geometry out;
    switch (g->type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*g);
        out.kind = Geometry::Kind::Box;
        out.box_size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
        if (!(out.box_size.minCoeff() > 0.0) || !out.box_size.allFinite())
          fail(where, "box size must be positive");
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(*g);
        out.kind = Geometry::Kind::Cylinder;
        out.radius = c.radius;
        out.length = c.length;
        if (!(c.radius > 0.0 && c.length > 0.0) || !std::isfinite(c.radius + c.length))
          fail(where, "cylinder radius and length must be positive");
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& s = static_cast<const urdf::Sphere&>(*g);
        out.kind = Geometry::Kind::Sphere;
        out.radius = s.radius;
        if (!(s.radius > 0.0) || !std::isfinite(s.radius))
          fail(where, "sphere radius must be positive");
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(*g);
        out.kind = Geometry::Kind::Mesh;
        out.mesh_scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
        if (!out.mesh_scale.allFinite() || !(out.mesh_scale.cwiseAbs().minCoeff() > 0.0))
          fail(where, "mesh scale must be finite and non-zero");
        out.mesh_file = resolveMesh(m.filename, where);
        out.mesh = loadMesh(out.mesh_file, m.filename, out.mesh_scale, where);
        break;
      }
    }
    return out;
  }

  // The file a mesh URI names, or an error listing every place it looked.
  std::string resolveMesh(const std::string& uri, const std::string& where) const {
    if (uri.empty()) fail(where, "<mesh> has no filename");
    std::vector<std::string> candidates;
    const std::string pkg = "package://", file = "file://";
    if (uri.compare(0, pkg.size(), pkg) == 0) {
      const std::string rest = uri.substr(pkg.size());
      const auto slash = rest.find('/');
      if (slash == std::string::npos || slash == 0 || slash + 1 == rest.size())
        fail(where, "mesh '" + uri + "': expected package://NAME/PATH");
      const std::string name = rest.substr(0, slash), tail = rest.substr(slash + 1);
      const auto search = packageSearchPaths(options_);
      if (search.empty())
        fail(where, "mesh '" + uri +
                        "' not found: no package search paths (set "
                        "CRAWLER_PACKAGE_PATH or pass package paths)");
      for (std::string p : search) {
        while (p.size() > 1 && p.back() == '/') p.pop_back();
        candidates.push_back((fs::path(p) / name / tail).string());
        if (fs::path(p).filename() == name) candidates.push_back((fs::path(p) / tail).string());
      }
    } else if (uri.compare(0, file.size(), file) == 0) {
      candidates.push_back(uri.substr(file.size()));
    } else if (uri.find("://") != std::string::npos) {
      fail(where, "mesh '" + uri + "': unsupported URI scheme (package://, file:// or a path)");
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
    fail(where, "mesh '" + uri + "' not found; looked in: " + looked);
  }

  // Reads an STL or OBJ file once per (file, scale) through assimp: every triangle of every
  // node, node transforms and `scale` applied.
  std::shared_ptr<const TriangleMesh> loadMesh(const std::string& path, const std::string& uri,
                                               const Eigen::Vector3d& scale,
                                               const std::string& where) {
    const std::string key =
        path + "|" + num(scale.x()) + " " + num(scale.y()) + " " + num(scale.z());
    if (auto it = meshes_.find(key); it != meshes_.end()) return it->second;
    const std::string what = "mesh '" + uri + "'" + (uri == path ? "" : " (" + path + ")");
    std::string ext = fs::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".stl" && ext != ".obj")
      fail(where, what + ": unsupported mesh format '" + ext + "' (STL, OBJ)");
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) fail(where, what + ": not a regular file");
    const std::uintmax_t bytes = fs::file_size(path, ec);
    if (ec) fail(where, what + ": cannot read (" + ec.message() + ")");
    if (bytes > kMaxMeshBytes)
      fail(where, what + ": too large (" + std::to_string(bytes) + " bytes, limit " +
                      std::to_string(kMaxMeshBytes) + ")");
    Assimp::Importer importer;
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                                aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    const aiScene* scene = importer.ReadFile(
        path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
    if (!scene || !scene->mRootNode)
      fail(where, what + ": cannot read: " + importer.GetErrorString());
    auto mesh = std::make_shared<TriangleMesh>();
    const bool mirrored = scale.prod() < 0.0;  // a mirroring scale flips the winding
    std::function<void(const aiNode*, const aiMatrix4x4&, int)> visit =
        [&](const aiNode* node, const aiMatrix4x4& parent, int depth) {
          if (depth > 64) fail(where, what + ": node tree too deep");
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
    if (mesh->triangles.empty()) fail(where, what + ": has no triangles");
    mesh->min = mesh->max = mesh->vertices.front();
    for (const auto& v : mesh->vertices) {
      if (!v.allFinite()) fail(where, what + ": has non-finite vertices");
      mesh->min = mesh->min.cwiseMin(v);
      mesh->max = mesh->max.cwiseMax(v);
    }
    meshes_[key] = mesh;
    return mesh;
  }

  void convert(const urdf::ModelInterface& u) {
    model_.name_ = u.getName();
    model_.source_ = source_;
    // links in file order
    for (const auto& name : link_order_) {
      auto it = u.links_.find(name);
      if (it == u.links_.end()) fail("link '" + name + "'", "missing from the parsed model");
      const urdf::Link& ul = *it->second;
      const std::string where = "link '" + name + "'";
      Link l;
      l.name = name;
      const auto& in = *ul.inertial;  // presence checked in readXml
      l.inertial.mass = in.mass;
      l.inertial.origin = toIsometry(in.origin);
      l.inertial.inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      if (!l.inertial.inertia.allFinite() || !finite(l.inertial.origin))
        fail(where, "inertial has non-finite values");
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(l.inertial.inertia);
      if (eig.eigenvalues().minCoeff() <= 0.0)
        fail(where, "inertia matrix must be positive definite");
      for (const auto& v : ul.visual_array) {
        if (!v) continue;
        Visual vis;
        vis.origin = toIsometry(v->origin);
        vis.geometry = convertGeometry(v->geometry, where + " <visual>");
        if (v->material) {
          const auto& c = v->material->color;
          vis.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
        }
        l.visuals.push_back(vis);
      }
      for (const auto& c : ul.collision_array) {
        if (!c) continue;
        Collision col;
        col.origin = toIsometry(c->origin);
        col.geometry = convertGeometry(c->geometry, where + " <collision>");
        l.collisions.push_back(col);
      }
      if (auto f = friction_.find(name); f != friction_.end()) l.lateral_friction = f->second;
      model_.links_.push_back(std::move(l));
    }
    // joints in file order
    for (const auto& name : joint_order_) {
      auto it = u.joints_.find(name);
      if (it == u.joints_.end()) fail("joint '" + name + "'", "missing from the parsed model");
      const urdf::Joint& uj = *it->second;
      const std::string where = "joint '" + name + "'";
      Joint j;
      j.name = name;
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
      j.parent_link = model_.linkIndex(uj.parent_link_name);
      j.child_link = model_.linkIndex(uj.child_link_name);
      if (j.parent_link < 0)
        fail(where, "parent link '" + uj.parent_link_name + "' does not exist");
      if (j.child_link < 0) fail(where, "child link '" + uj.child_link_name + "' does not exist");
      j.origin = toIsometry(uj.parent_to_joint_origin_transform);
      if (!finite(j.origin)) fail(where, "origin has non-finite values");
      j.axis = Eigen::Vector3d(uj.axis.x, uj.axis.y, uj.axis.z);
      if (j.type != JointType::Fixed) {
        if (!j.axis.allFinite() || j.axis.norm() < 1e-9)
          fail(where, "axis must be a non-zero vector");
        j.axis.normalize();
      }
      if (uj.dynamics) {
        j.damping = uj.dynamics->damping;
        j.friction = uj.dynamics->friction;
      }
      if (j.type == JointType::Revolute || j.type == JointType::Prismatic) {
        if (!uj.limits) fail(where, "needs <limit lower upper effort velocity>");
        j.lower = uj.limits->lower;
        j.upper = uj.limits->upper;
        if (!std::isfinite(j.lower) || !std::isfinite(j.upper))
          fail(where, "limits must be finite");
        if (j.lower > j.upper)
          fail(where, "lower limit " + num(j.lower) + " > upper limit " + num(j.upper));
        if (j.lower == j.upper) fail(where, "lower limit equals upper limit (no range to actuate)");
      } else if (j.type == JointType::Continuous) {
        j.lower = -M_PI;
        j.upper = M_PI;
      }
      if (j.type != JointType::Fixed) {
        if (!uj.limits) fail(where, "needs <limit effort velocity> for its servo");
        j.effort = uj.limits->effort;
        j.velocity = uj.limits->velocity;
        if (!(j.effort > 0.0) || !std::isfinite(j.effort)) fail(where, "effort must be positive");
        if (!(j.velocity > 0.0) || !std::isfinite(j.velocity))
          fail(where, "velocity must be positive");
      }
      const int ji = static_cast<int>(model_.joints_.size());
      auto& child = model_.links_[static_cast<std::size_t>(j.child_link)];
      if (child.parent_joint >= 0) fail(where, "link '" + child.name + "' has two parent joints");
      child.parent_joint = ji;
      model_.links_[static_cast<std::size_t>(j.parent_link)].child_joints.push_back(ji);
      if (j.type != JointType::Fixed) model_.actuated_.push_back(ji);
      model_.joints_.push_back(j);
    }
    // the tree: exactly one root, every link reachable once (no loops)
    for (std::size_t i = 0; i < model_.links_.size(); ++i) {
      if (model_.links_[i].parent_joint >= 0) continue;
      if (model_.root_link_ >= 0)
        fail("robot", "more than one root link ('" +
                          model_.links_[static_cast<std::size_t>(model_.root_link_)].name +
                          "' and '" + model_.links_[i].name + "')");
      model_.root_link_ = static_cast<int>(i);
    }
    if (model_.root_link_ < 0) fail("robot", "no root link (the joints form a loop)");
    // depth first, children in file order; iterative, so a long chain cannot exhaust the stack
    std::vector<int> stack{model_.root_link_};
    while (!stack.empty() && model_.topo_links_.size() <= model_.links_.size()) {
      const int li = stack.back();
      stack.pop_back();
      model_.topo_links_.push_back(li);
      const auto& children = model_.links_[static_cast<std::size_t>(li)].child_joints;
      for (auto it = children.rbegin(); it != children.rend(); ++it)
        stack.push_back(model_.joints_[static_cast<std::size_t>(*it)].child_link);
    }
    if (model_.topo_links_.size() != model_.links_.size())
      fail("robot", "kinematic loop: some links are not reachable from the root");
    if (model_.actuated_.empty())
      fail("robot", "no actuated joint (revolute, continuous or prismatic)");
    for (const auto& [sname, ref] : sensors_) {
      const int li = model_.linkIndex(ref);
      if (li < 0) fail("sensor '" + sname + "'", "names link '" + ref + "', which does not exist");
      if (model_.links_[static_cast<std::size_t>(li)].collisions.empty())
        fail("sensor '" + sname + "'", "link '" + ref + "' has no <collision> to touch with");
      model_.sensors_.push_back(TouchSensor{sname, li});
    }
  }

  std::string source_, base_dir_;
  LoadOptions options_;
  std::map<std::string, std::shared_ptr<const TriangleMesh>> meshes_;  // by file and scale
  RobotModel model_;
  std::vector<std::string> link_order_, joint_order_;
  std::vector<std::pair<std::string, std::string>> joint_links_;  // (parent, child) per joint
  std::map<std::string, double> friction_;
  std::vector<std::pair<std::string, std::string>> sensors_;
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
