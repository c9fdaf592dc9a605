// libFuzzer target for the URDF loader: any input must load or throw UrdfError whose message is
// one line per problem, every line naming its source (the loader reports all of a file's problems
// in one run, issue 21); anything else (a crash, a sanitizer report, another exception, a
// hang) is a finding. Mesh paths resolve against robots/, so seeds reach the mesh loader too.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <string>

#include "crawler/robot/robot_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const crawler::robot::LoadOptions options = [] {
    crawler::robot::LoadOptions o;
    o.base_dir = std::string(CRAWLER_SOURCE_DIR) + "/robots";
    o.package_paths = {std::string(CRAWLER_SOURCE_DIR)};  // package://robots/meshes/..
    o.use_environment = false;
    return o;
  }();
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    const crawler::robot::RobotModel m = crawler::robot::loadUrdfString(xml, "fuzz.urdf", options);
    // a loaded model is consistent: every index in range
    const auto n_links = static_cast<int>(m.links().size());
    const auto n_joints = static_cast<int>(m.joints().size());
    if (m.rootLink() < 0 || m.rootLink() >= n_links || m.actionSize() < 1 ||
        m.topologicalLinks().size() != m.links().size())
      std::abort();
    for (const auto& j : m.joints())
      if (j.parent_link < 0 || j.parent_link >= n_links || j.child_link < 0 ||
          j.child_link >= n_links ||
          (j.type != crawler::robot::JointType::Fixed && !(j.lower < j.upper)))
        std::abort();
    for (int a : m.actuatedJoints())
      if (a < 0 || a >= n_joints) std::abort();
    for (const auto& s : m.touchSensors())
      if (s.link < 0 || s.link >= n_links) std::abort();
  } catch (const crawler::robot::UrdfError& e) {
    const std::string msg = e.what();
    bool ok = !msg.empty() && msg.back() != '\n';
    for (std::size_t at = 0; ok && at <= msg.size();) {
      const std::size_t end = std::min(msg.find('\n', at), msg.size());
      ok = msg.compare(at, 11, "fuzz.urdf: ") == 0 && end - at > 11;
      at = end + 1;
    }
    if (!ok) {
      std::fprintf(stderr, "bad error message: %s\n", msg.c_str());
      std::abort();
    }
  }
  return 0;
}
