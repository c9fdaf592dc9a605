// Frames per second of the renderer at 640x480: render alone, PNG encoding alone (several zlib
// settings), and render + PNG write, synchronous and with the background write queue.
// items_per_second is frames/s. Run: build/bench/render/render_bench
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "crawler/render/png_io.hpp"
#include "crawler/render/renderer.hpp"
#include "crawler/robot/robot_model.hpp"

namespace {

using namespace crawler;

const robot::RobotModel& model() {
  static const robot::RobotModel m =
      robot::loadUrdfFile(std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf");
  return m;
}

// A walking-like pose: the body moving forward, the arm swinging.
render::LinkPoses pose(int frame) {
  const robot::RobotModel& m = model();
  Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
  root.translation() = Eigen::Vector3d(0.004 * frame, 0.0, 0.03);
  render::LinkPoses p = render::restPoses(m, root);
  // Rotate everything after the body about the shoulder, as a stand-in for joint motion.
  const int body = m.rootLink();
  const Eigen::Vector3d shoulder = root * Eigen::Vector3d(0.15, 0.0, 0.03);
  Eigen::Isometry3d swing = Eigen::Isometry3d::Identity();
  swing.translate(shoulder);
  swing.rotate(Eigen::AngleAxisd(0.4 * std::sin(0.2 * frame), Eigen::Vector3d::UnitY()));
  swing.translate(-shoulder);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (static_cast<int>(i) != body) p[i] = swing * p[i];
  return p;
}

// CPU time of the whole process (every thread: llvmpipe's rasteriser threads, the PNG writer)
// [s]: a figure that holds when other jobs share the machine and wall time does not.
double processCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

void setCpuCounter(benchmark::State& state, double cpu0) {
  state.counters["cpu_ms/frame"] =
      1e3 * (processCpuSeconds() - cpu0) / static_cast<double>(state.iterations());
}

std::string outDir() {
  const auto d = std::filesystem::temp_directory_path() / "crawler_render_bench";
  std::filesystem::create_directories(d);
  return d.string();
}

void BM_Render(benchmark::State& state) {
  render::RenderOptions o;
  o.samples = static_cast<int>(state.range(0));
  render::Renderer r(model(), o);
  render::Image img;
  int frame = 0;
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    r.render(pose(frame++), render::Camera{}, &img);
    benchmark::DoNotOptimize(img.rgb.data());
  }
  setCpuCounter(state, cpu0);
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::to_string(o.samples) + "x MSAA");
}
BENCHMARK(BM_Render)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

render::Image sampleFrame() {
  render::Renderer r(model(), render::RenderOptions{});
  return r.render(pose(10), render::Camera{});
}

// range(0): 0 = our default (level 1, Sub), 1 = libpng default (level 6, adaptive filters),
// 2 = level 1 + None, 3 = level 1 + Up, 4 = level 1 + Paeth, 5 = level 1 + Sub + RLE,
// 6 = level 3 + Sub.
render::PngOptions pngSetting(int which, std::string* label) {
  render::PngOptions o;
  using F = render::PngOptions::Filter;
  switch (which) {
    case 1:
      o.compression_level = 6;
      o.filter = F::Adaptive;
      *label = "level 6 adaptive (libpng default)";
      break;
    case 2:
      o.filter = F::None;
      *label = "level 1 none";
      break;
    case 3:
      o.filter = F::Up;
      *label = "level 1 up";
      break;
    case 4:
      o.filter = F::Paeth;
      *label = "level 1 paeth";
      break;
    case 5:
      o.strategy = render::PngOptions::Strategy::Rle;
      *label = "level 1 sub rle";
      break;
    case 6:
      o.compression_level = 3;
      *label = "level 3 sub";
      break;
    default:
      *label = "level 1 sub (default)";
      break;
  }
  return o;
}

void BM_EncodePng(benchmark::State& state) {
  static const render::Image img = sampleFrame();
  std::string label;
  const render::PngOptions o = pngSetting(static_cast<int>(state.range(0)), &label);
  std::size_t bytes = 0;
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    const auto png = render::encodePng(img, o);
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  setCpuCounter(state, cpu0);
  state.SetItemsProcessed(state.iterations());
  state.counters["KiB"] = static_cast<double>(bytes) / 1024.0;
  state.SetLabel(label);
}
BENCHMARK(BM_EncodePng)->DenseRange(0, 6)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderAndWrite(benchmark::State& state) {
  render::Renderer r(model(), render::RenderOptions{});
  std::string label;
  const render::PngOptions o = pngSetting(static_cast<int>(state.range(0)), &label);
  const std::string dir = outDir();
  render::Image img;
  int frame = 0;
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    r.render(pose(frame), render::Camera{}, &img);
    render::writePng(dir + "/sync_" + std::to_string(frame % 8) + ".png", img, o);
    ++frame;
  }
  setCpuCounter(state, cpu0);
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("synchronous, " + label);
}
BENCHMARK(BM_RenderAndWrite)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderAndWriteQueued(benchmark::State& state) {
  render::Renderer r(model(), render::RenderOptions{});
  std::string label;
  const render::PngOptions o = pngSetting(static_cast<int>(state.range(0)), &label);
  const std::string dir = outDir();
  render::PngWriteQueue q(o, 1, 4);
  int frame = 0;
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    render::Image img;
    r.render(pose(frame), render::Camera{}, &img);
    q.push(dir + "/queued_" + std::to_string(frame % 8) + ".png", std::move(img));
    ++frame;
  }
  q.finish();  // inside the timed region's end: the last writes count
  setCpuCounter(state, cpu0);
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("write queue (1 thread), " + label);
}
BENCHMARK(BM_RenderAndWriteQueued)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
