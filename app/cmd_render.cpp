// `crawler render`: pictures of a robot, headless (OSMesa, no display needed).
//  - with --policy DIR/policy.json: runs the saved policy in the Bullet env (mean action, or
//    sampled with --stochastic) and writes FRAMES/frame_0000.png ... at a fixed sim-time rate,
//    plus FRAMES/filmstrip.png: one gait cycle (found from the joint trajectory) in one picture;
//  - with --gait FILE: the same for a hand-made keyframe gait (assets/gaits/*.gait);
//  - with --gif FILE: the same frames as a looping animated GIF too (render/gif_io.hpp: a fixed
//    252-colour palette, dithered; frame delays in 1/100 s follow --fps, which is at most 50);
//  - with --urdf only: the robot at rest, settled on the ground, in FRAMES/frame_0000.png and a
//    filmstrip of four views (side, front, top, rear), for checking a new arm.
// FRAMES/render.json records the effective settings and seed ("options": every option's
// effective value) and FRAMES/options.toml repeats the run (crawler --options FILE render).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "crawler/core/random.hpp"
#include "crawler/env/capture.hpp"
#include "crawler/env/crawler_env.hpp"
#include "crawler/env/episode.hpp"
#include "crawler/env/keyframe_gait.hpp"
#include "crawler/learn/rollout.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"
#include "crawler/render/gif_io.hpp"
#include "crawler/render/image.hpp"
#include "crawler/render/png_io.hpp"
#include "crawler/render/renderer.hpp"
#include "crawler/robot/robot_model.hpp"
#include "policy_file.hpp"

namespace crawler::app {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct RenderCmdOptions {
  std::string policy, urdf, gait, out, gif;
  int frames = 150;
  double fps = 30.0;
  int width = 640, height = 480;
  std::uint64_t seed = 0;
  bool stochastic = false;
  bool fixed_camera = false;
  int filmstrip_frames = 6;
  int samples = 4;
  bool no_labels = false;
  bool quiet = false;
  bool force = false;
  RobotFlags robot;
};

// The URDF to load: --urdf, else the one the policy file names (resolvePolicyUrdf).
std::string resolveUrdf(const RenderCmdOptions& o, const PolicyFile* pf) {
  if (!o.urdf.empty()) return o.urdf;
  if (!pf) throw InputError("render: pass --policy DIR/policy.json or --urdf URDF");
  return resolvePolicyUrdf(o.policy, *pf, o.urdf);
}

std::string timeLabel(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "t %.2f s", t);
  return buf;
}

void label(render::Image& img, const std::string& text, int scale) {
  render::drawText(img, 3 * scale, 3 * scale, text, scale, {30, 30, 40}, {255, 255, 255}, 0.65);
}

// Filmstrip with a caption band on top.
render::Image captioned(const std::vector<render::Image>& tiles, const std::string& caption) {
  render::FilmstripOptions fo;
  fo.gap = 4;
  fo.background = {250, 250, 250};
  const render::Image strip = render::composeFilmstrip(tiles, fo);
  const int scale = 2, band = render::textHeight(scale) + 10;
  render::Image out(strip.width, strip.height + band, fo.background);
  for (int y = 0; y < strip.height; ++y)
    std::copy_n(strip.row(y), strip.rowBytes(), out.row(y + band));
  render::drawText(out, fo.gap + 2, 7, caption, scale, {40, 40, 50});
  return out;
}

void runRender(const RenderCmdOptions& o, const CLI::App& cmd) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  if (!o.policy.empty() && !o.gait.empty())
    throw InputError("render: --policy and --gait exclude each other");
  if (o.stochastic && o.policy.empty()) throw InputError("render: --stochastic needs --policy");
  if (!o.gif.empty() && o.fps > render::kMaxGifFps) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "render: --gif needs --fps <= %g (GIF delays are whole 1/100 s and viewers "
                  "slow delays under 2/100 s down), not %g",
                  render::kMaxGifFps, o.fps);
    throw InputError(buf);
  }
  std::optional<PolicyFile> pf;
  if (!o.policy.empty()) pf = loadPolicyFile(o.policy);
  const std::string urdf = resolveUrdf(o, pf ? &*pf : nullptr);
  auto model = loadRobot(urdf, pf ? replaySpec(o.robot, *pf, o.policy) : robotSpec(o.robot));

  std::unique_ptr<policy::Policy> pol;
  if (pf) pol = policyForModel(*pf, o.policy, *model, urdf);
  std::optional<env::KeyframeGait> gait;
  if (!o.gait.empty()) {
    try {
      gait = env::KeyframeGait::load(o.gait);
      gait->checkRobot(model->name(), model->actionSize(), o.gait, urdf);
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
  }
  const bool rest = !pol && !gait;

  const fs::path dir(o.out);
  prepareOutputFolder(o.out, "render", false, false, o.force, commandInputs(cmd));

  // Simulate and keep the link poses at a fixed sim-time rate (frame 0 = the settled start).
  env::CrawlerEnv environment(model, pf ? replayEnvConfig(*pf, o.policy) : env::CrawlerEnvConfig{});
  core::Rng rng(core::mixSeed(o.seed, core::stream::kRender));
  std::unique_ptr<env::Controller> controller;
  if (pol)
    controller = std::make_unique<learn::PolicyController>(
        *pol, rng, o.stochastic ? learn::Actions::Sampled : learn::Actions::Mean);
  else if (gait)
    controller = std::make_unique<env::KeyframeGait>(*gait);
  else
    controller = std::make_unique<env::SequenceController>(  // at rest: no step is taken
        Eigen::MatrixXd::Zero(environment.spaces().action.size(), 1));
  const env::Capture captured =
      env::captureEpisode(environment, *controller, rest ? 1 : o.frames, o.fps, o.seed);
  const std::vector<env::CapturedFrame>& frames = captured.frames;
  const int steps = captured.steps;
  const bool faulted = captured.faulted;
  const double sim_wall = std::chrono::duration<double>(clock::now() - start).count();
  if (faulted)
    std::fprintf(stderr,
                 "crawler: warning: the physics faulted after %d steps; rendering the %zu "
                 "frames before it\n",
                 steps, frames.size());
  if (captured.fell)
    std::fprintf(stderr,
                 "crawler: the robot fell over (tilted past max_tilt, %g degrees) after %d steps; "
                 "rendering the %zu frames up to the fall\n",
                 environment.config().max_tilt, steps, frames.size());

  // Frames.
  render::RenderOptions ro;
  ro.width = o.width;
  ro.height = o.height;
  ro.samples = o.samples;
  render::Renderer renderer(*model, ro);
  if (renderer.skippedVisuals() > 0)
    std::fprintf(stderr,
                 "crawler: warning: %d visual(s) of %s are not drawn (meshes without triangles)\n",
                 renderer.skippedVisuals(), urdf.c_str());
  // A floating robot: framed at its start and followed. A fixed-base one (an arm) does not
  // travel but reaches out: framed over every captured pose, so no frame cuts it off.
  std::vector<render::LinkPoses> every_pose;
  if (model->fixedBase())
    for (const env::CapturedFrame& f : frames) every_pose.push_back(f.poses);
  render::Camera follow = model->fixedBase() ? render::frameRobot(*model, every_pose)
                                             : render::frameRobot(*model, frames.front().poses);
  render::Camera camera = follow;
  if (o.fixed_camera) {
    render::Camera fixed_base;
    fixed_base.mode = render::Camera::Mode::Fixed;
    camera = render::frameRobot(*model, frames.front().poses, fixed_base, 1.5);
  }
  std::size_t written = 0;
  try {
    render::PngWriteQueue queue(render::PngOptions{}, 1, 4);
    std::optional<render::GifWriter> gif;
    if (!o.gif.empty()) gif.emplace(o.gif, o.width, o.height, o.fps);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      render::Image img = renderer.render(frames[i].poses, camera);
      if (!o.no_labels) label(img, timeLabel(frames[i].t), o.width >= 480 ? 2 : 1);
      if (gif) gif->add(img);
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04zu.png", i);
      queue.push((dir / name).string(), std::move(img));
    }
    queue.finish();
    if (gif) gif->finish();
    written = queue.written();
  } catch (const render::RenderError& e) {
    throw InputError(e.what());
  }

  const double frames_wall = std::chrono::duration<double>(clock::now() - start).count() - sim_wall;

  // Filmstrip: one gait cycle, or four views of the robot at rest.
  const int tw = std::max(64, o.width / 2), th = std::max(48, o.height / 2);
  render::RenderOptions to = ro;
  to.width = tw;
  to.height = th;
  render::Renderer tiles_renderer(*model, to);
  std::vector<render::Image> tiles;
  std::vector<std::size_t> strip_idx;
  double period = 0.0;
  env::Motion motion = env::Motion::Aperiodic;
  std::string caption;
  if (rest) {
    struct ViewSpec {
      const char* name;
      double azimuth, elevation;
    };
    const ViewSpec views[] = {{"side", follow.azimuth, follow.elevation},
                              {"front", -20.0, 12.0},
                              {"top", -90.0, 80.0},
                              {"rear", -150.0, 22.0}};
    for (const ViewSpec& v : views) {
      render::Camera c = follow;
      c.azimuth = v.azimuth;
      c.elevation = v.elevation;
      render::Image img = tiles_renderer.render(frames.front().poses, c);
      label(img, v.name, 1);
      tiles.push_back(std::move(img));
    }
    caption = model->name() + " at rest";
  } else {
    strip_idx = env::pickCycle(frames, std::max(1, o.filmstrip_frames), &period, &motion);
    // A camera fixed on the cycle, framing every pose of it: the body's advance reads against
    // the picture's edge and the ground.
    std::vector<render::LinkPoses> cycle_poses;
    for (std::size_t i : strip_idx) cycle_poses.push_back(frames[i].poses);
    render::Camera fixed_base = follow;
    fixed_base.mode = render::Camera::Mode::Fixed;
    const render::Camera c = render::frameRobot(*model, cycle_poses, fixed_base);
    for (std::size_t i : strip_idx) {
      render::Image img = tiles_renderer.render(frames[i].poses, c);
      label(img, timeLabel(frames[i].t), 1);
      tiles.push_back(std::move(img));
    }
    char buf[64];
    if (motion == env::Motion::Cycle)
      std::snprintf(buf, sizeof buf, ": one gait cycle, %.2f s", period);
    else if (motion == env::Motion::Rough)
      std::snprintf(buf, sizeof buf, ": about one gait cycle, %.2f s", period);
    else if (motion == env::Motion::Still)
      std::snprintf(buf, sizeof buf, ": %.2f s (comes to rest)", frames.back().t);
    else
      std::snprintf(buf, sizeof buf, ": last %.2f s (no clear cycle)",
                    frames.back().t - frames[strip_idx.front()].t);
    caption = model->name() +
              (pol ? (o.stochastic ? " policy, sampled" : " policy, mean action")
                   : std::string(" keyframe gait")) +
              buf;
  }
  const fs::path strip_path = dir / "filmstrip.png";
  try {
    render::writePng(strip_path.string(), captioned(tiles, caption));
  } catch (const render::RenderError& e) {
    throw InputError(e.what());
  }

  const Eigen::Vector3d moved = frames.back().body - frames.front().body;
  const double forward = env::forwardTravel(moved, environment.config().heading);  // [m]
  json meta{
      {"command", "render"},
      {"policy", o.policy.empty() ? json(nullptr) : json(o.policy)},
      {"gait", o.gait.empty() ? json(nullptr) : json(o.gait)},
      {"urdf", urdf},
      {"mode",
       rest ? "rest" : (pol ? (o.stochastic ? "policy-sampled" : "policy-mean") : "keyframe-gait")},
      {"seed", o.seed},
      {"frames", frames.size()},
      {"fps", o.fps},
      {"gif", o.gif.empty() ? json(nullptr) : json(o.gif)},
      {"env_steps", steps},
      {"sim_seconds", frames.back().t},
      {"body_moved_m", {moved.x(), moved.y(), moved.z()}},
      {"heading_degrees", environment.config().heading},
      {"forward_speed_cm_per_s", frames.back().t > 0.0 ? 100.0 * forward / frames.back().t : 0.0},
      {"faulted", faulted},
      {"fell", captured.fell},
      {"width", o.width},
      {"height", o.height},
      {"samples", o.samples},
      {"camera", o.fixed_camera ? "fixed" : "follow"},
      {"filmstrip",
       {{"frames", strip_idx},
        {"period_s", period},
        {"motion", rest                           ? "rest"
                   : motion == env::Motion::Cycle ? "cycle"
                   : motion == env::Motion::Rough ? "rough-cycle"
                   : motion == env::Motion::Still ? "still"
                                                  : "aperiodic"},
        {"tile", {tw, th}}}},
      {"wall_seconds", {{"simulation", sim_wall}, {"frames_render_and_write", frames_wall}}},
      {"env", environment.describe()},
      {"gl", renderer.glDescription()},
      {"options", optionsJson(cmd)},
      {"command_line", commandLine()},
      {"version", programVersion()}};
  writeTextAtomic(dir / "render.json", meta.dump(2) + "\n");
  writeOptionsFile(dir, cmd);

  if (!o.quiet) {
    const double secs = std::chrono::duration<double>(clock::now() - start).count();
    std::printf(
        "%s: %zu frame(s) %s/frame_0000.png..%04zu, %.2f s sim at %g fps, body moved "
        "%+.1f cm forward\n",
        urdf.c_str(), written, dir.string().c_str(), frames.size() - 1, frames.back().t, o.fps,
        100.0 * forward);
    if (motion == env::Motion::Still && pol && !o.stochastic)
      std::printf(
          "note: under the mean action the joints come to rest (a fixed point of the "
          "policy); --stochastic shows the sampled behaviour\n");
    std::printf("filmstrip %s (%s), settings %s, %.1f s wall\n", strip_path.string().c_str(),
                caption.c_str(), (dir / "render.json").string().c_str(), secs);
    if (!o.gif.empty())
      std::printf("animation %s: %zu frames at %g fps, looping\n", o.gif.c_str(), written, o.fps);
  }
}

}  // namespace

void addRenderCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "render",
      "Render a saved policy (or a keyframe gait, or the robot at rest) off-screen to "
      "FRAMES/frame_NNNN.png and FRAMES/filmstrip.png; no display needed");
  auto o = std::make_shared<RenderCmdOptions>();
  cmd->add_option("--policy", o->policy, "policy file written by `crawler train` (DIR/policy.json)")
      ->transform(dataFile());
  cmd->add_option("--urdf", o->urdf,
                  "URDF robot (default: the one named in the policy file); alone: the robot at "
                  "rest")
      ->transform(dataFile());
  addRobotFlags(*cmd, o->robot);
  cmd->add_option("--gait", o->gait, "hand-made keyframe gait file instead of a policy")
      ->transform(dataFile());
  cmd->add_option("--out", o->out, "output folder FRAMES")->required();
  cmd->add_option("--gif", o->gif,
                  "also write the frames as a looping animated GIF FILE (at --fps <= 50)");
  cmd->add_option("--frames", o->frames, "frames to write (one at rest)")
      ->transform(wholeInRange(1, 100000))
      ->capture_default_str();
  cmd->add_option("--fps", o->fps, "frames per second of simulated time")
      ->transform(realInRange(0.1, 1000.0))
      ->capture_default_str();
  cmd->add_option("--width", o->width, "image width [px]")
      ->transform(wholeInRange(16, 8192))
      ->capture_default_str();
  cmd->add_option("--height", o->height, "image height [px]")
      ->transform(wholeInRange(16, 8192))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the env reset and of --stochastic actions")
      ->transform(unsignedInteger())
      ->capture_default_str();
  cmd->add_flag("--stochastic", o->stochastic, "sample actions from the policy (default: mean)");
  cmd->add_flag("--fixed-camera", o->fixed_camera,
                "camera fixed at the start (default: follows the body from the side)");
  cmd->add_option("--filmstrip-frames", o->filmstrip_frames, "frames in the filmstrip")
      ->transform(wholeInRange(1, 64))
      ->capture_default_str();
  cmd->add_option("--samples", o->samples, "multisample anti-aliasing samples (1 = off)")
      ->transform(wholeInRange(1, 16))
      ->capture_default_str();
  cmd->add_flag("--no-labels", o->no_labels, "no time label on the frames");
  addForceFlag(*cmd, o->force);
  cmd->add_flag("--quiet", o->quiet, "no summary lines");
  cmd->callback([o, cmd] { runRender(*o, *cmd); });
}

}  // namespace crawler::app
