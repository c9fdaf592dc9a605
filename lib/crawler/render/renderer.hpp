// Renderer: draws a RobotModel at a pose into an off-screen OSMesa context (no X, no DISPLAY, no
// GPU: Mesa's llvmpipe rasteriser on the CPU) and reads the picture back as a top-down Image.
//
// What is drawn: every box, cylinder, sphere and mesh visual of the URDF (meshes flat-shaded
// from RobotModel's triangles) in its material colour, lit by a key and a fill light,
// depth-tested, 4x multisampled; a checkerboard ground (0.1 m squares, a darker line every
// metre, mipmapped) with planar shadows of the robot; a sky gradient and distance fog.
//
// Why legacy (compatibility-profile) GL and not a shader pipeline: the scene is a few dozen
// primitives lit by two directional lights, which fixed-function lighting does exactly per
// vertex for flat faces and closely enough for finely tessellated curved ones; Mesa turns the
// fixed-function state into shaders itself, and on llvmpipe frame time goes to rasterising
// fragments, not to the pipeline. That keeps ~100 lines of shader sources, compile/link error
// paths and uniform plumbing out of the code for no visible or measurable gain. Should we need
// per-pixel effects (soft shadows, SSAO), a small shader pipeline can replace drawScene().
//
// The renderer knows nothing of learning or of Bullet: it takes link frames in world
// coordinates, indexed like RobotModel::links() (CrawlerEnv::linkPoses() gives exactly these).
//
// Threads: an OSMesa context is current on one thread at a time. A Renderer makes its context
// current in every render() call, so use one Renderer per thread (or one thread per Renderer).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "crawler/render/camera.hpp"
#include "crawler/render/image.hpp"
#include "crawler/render/png_io.hpp"
#include "crawler/robot/robot_model.hpp"

namespace crawler::render {

// Link frames in world coordinates, indexed like RobotModel::links().
using LinkPoses = std::vector<Eigen::Isometry3d>;

struct RenderOptions {
  int width = 640;            // [px]
  int height = 480;           // [px]
  int samples = 4;            // multisample anti-aliasing samples per pixel; 1 = off
  bool lighting = true;       // false: flat URDF colours, exact in the picture (for tests)
  bool shadows = true;        // planar shadows of the robot on the ground
  bool fog = true;            // distance fog toward the horizon colour
  double checker_size = 0.1;  // side of one ground square [m]
  void validate() const;      // throws std::invalid_argument naming the field
};

// Flat (unlit) colours of the scene, for tests that check pixels.
struct SceneColours {
  static constexpr Rgb kGroundLight{219, 219, 219};
  static constexpr Rgb kGroundDark{178, 178, 178};
  static constexpr Rgb kGroundLine{115, 115, 115};
};

class Renderer {
 public:
  // Builds the GL context and the meshes of every visual. Throws RenderError when OSMesa
  // cannot make a context, std::invalid_argument on bad options.
  explicit Renderer(const robot::RobotModel& model, RenderOptions options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Throws std::invalid_argument when poses.size() != model.links().size().
  Image render(const LinkPoses& poses, const Camera& camera);
  void render(const LinkPoses& poses, const Camera& camera, Image* out);

  // The view render() uses for these poses (root link position for a Follow camera).
  View view(const LinkPoses& poses, const Camera& camera) const;

  const RenderOptions& options() const { return options_; }
  struct Impl;
  int skippedVisuals() const;         // visuals not drawn (a mesh without triangles)
  std::string glDescription() const;  // GL_RENDERER and GL_VERSION, for logs

 private:
  RenderOptions options_;
  std::unique_ptr<Impl> impl_;
};

// `base` aimed at the robot at `poses`: the look-at offset is the centre of the visuals' bounding
// box relative to the root link (Follow) or that centre itself (Fixed), and the distance is
// `margin` times the one that fits the box's bounding sphere in the vertical field of view
// (below 1 frames tighter: the picture is wider than tall). A fixed base more than 4 times the
// size of the links that move on it (a rail, a table) is framed only near them.
Camera frameRobot(const robot::RobotModel& model, const LinkPoses& poses, Camera base = {},
                  double margin = 0.9);
// The same for the union of several poses (a Follow camera offsets from the first one's root).
Camera frameRobot(const robot::RobotModel& model, const std::vector<LinkPoses>& pose_set,
                  Camera base = {}, double margin = 0.9);

// Link frames of the model with every joint at 0 (the URDF as drawn), root at `root`.
LinkPoses restPoses(const robot::RobotModel& model,
                    const Eigen::Isometry3d& root = Eigen::Isometry3d::Identity());

}  // namespace crawler::render
