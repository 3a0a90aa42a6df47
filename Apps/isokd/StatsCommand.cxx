// isokd stats: the evaluation columns of Schilling 2009 for one configuration (structure build +
// one or more frames), as a text table or one JSON object.
#include "Commands.h"
#include "RenderSetup.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

namespace isokd::cli
{

namespace
{
struct StatsOptions
{
  InputOptions input;
  TraceOptions trace;
  ImageOptions image;
  int repeat = 1;
  bool json = false;
};

void run(const StatsOptions& o)
{
  const io::LoadedVolume volume = o.input.load();
  Camera camera;
  RenderSettings settings = o.image.settings(o.trace, volume, camera);
  const BuiltAccelerator built = buildAccelerator(volume.view, o.trace.acceleration(), o.trace);
  const TimedRender timed = renderFrames(volume.view, built.accelerator, camera, settings, o.repeat);
  const RenderStatistics& r = timed.last.statistics;
  const BuildStatistics& b = built.statistics;
  const Acceleration acceleration = built.accelerator.acceleration;
  if (o.json)
  {
    nlohmann::json j;
    j["file"] = o.input.file;
    j["dimensions"] = volume.view.dimensions;
    j["scalar_type"] = nameOf(volume.view.type);
    j["volume_bytes"] = volume.view.byteSize();
    j["iso"] = o.trace.iso;
    j["method"] = nameOf(settings.method);
    j["accel"] = nameOf(acceleration);
    const KdTreeOptions tree = o.trace.treeOptions();
    const bool sah = acceleration == Acceleration::KdTree && tree.policy != SplitPolicy::Midpoint;
    j["split"] = acceleration == Acceleration::KdTree ? nameOf(tree.policy) : "";
    j["sah_cost"] = sah ? nameOf(tree.sahCost) : "";
    j["sah_iso"] = sah ? tree.isoValue : 0.0;
    j["hybrid_ratio"] = sah && tree.policy == SplitPolicy::Hybrid ? tree.hybridRatio : 0.0;
    j["sat_bytes"] = b.satBytes;
    j["sat_seconds"] = b.satSeconds;
    j["leaf"] = acceleration == Acceleration::KdTree ? o.trace.leaf : 0;
    j["grid_cell"] = acceleration == Acceleration::UniformGrid ? o.trace.gridCell : 0;
    j["width"] = settings.width;
    j["height"] = settings.height;
    j["threads"] = settings.threads;
    j["nodes"] = b.nodes;
    j["leaves"] = b.leaves;
    j["max_depth"] = b.maxDepth;
    j["tree_bytes"] = b.bytes;
    j["build_seconds"] = b.seconds;
    j["render_seconds"] = timed.median();
    j["render_seconds_min"] = timed.minimum();
    j["frames"] = timed.frameSeconds.size();
    j["rays"] = r.rays;
    j["hits"] = r.hits;
    j["intersect_calls"] = r.counters.intersectCalls;
    j["ray_box_tests"] = r.counters.rayBoxTests;
    j["volume_accesses"] = r.counters.volumeAccesses;
    j["cells_visited"] = r.counters.cellsVisited;
    j["occlusion_rays"] = r.counters.occlusionRays;
    j["occlusion_intersect_calls"] = r.counters.occlusionIntersectCalls;
    j["kernel"] = r.kernel; // the instruction set of the frame kernel that ran (ISOKD_ISA narrows it)
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("%s\n", describeVolume(o.input.file, volume.view).c_str());
  std::printf("iso");
  for (double v : o.trace.iso)
  {
    std::printf(" %g", v);
  }
  std::printf(", %s, %s", nameOf(settings.method), nameOf(acceleration));
  if (acceleration == Acceleration::KdTree)
  {
    std::printf(" (%s, leaf %d)", o.trace.split.c_str(), o.trace.leaf);
  }
  else if (acceleration == Acceleration::UniformGrid)
  {
    std::printf(" (macro cell %d)", o.trace.gridCell);
  }
  std::printf(", %dx%d, %zu frame(s)\n\n", settings.width, settings.height, timed.frameSeconds.size());
  std::printf("%10s %9s %12s %10s %11s %16s %15s %17s\n", "nodes", "max depth", "tree memory", "build s", "render s",
    "intersect calls", "ray-box tests", "volume accesses");
  std::printf("%10lld %9d %10.2f M %10.4f %11.4f %16lld %15lld %17lld\n", (long long)b.nodes, b.maxDepth,
    double(b.bytes) / (1024.0 * 1024.0), b.seconds, timed.median(), (long long)r.counters.intersectCalls,
    (long long)r.counters.rayBoxTests, (long long)r.counters.volumeAccesses);
  if (r.counters.occlusionRays > 0)
  {
    std::printf("shadow and ambient-occlusion rays: %lld, their intersect calls: %lld\n",
      (long long)r.counters.occlusionRays, (long long)r.counters.occlusionIntersectCalls);
  }
  if (b.satBytes > 0)
  {
    std::printf("summed-area table: %.2f MB, %.4f s (part of the build time; freed after the build)\n",
      double(b.satBytes) / (1024.0 * 1024.0), b.satSeconds);
  }
  std::printf("\n%.1f%% of %lld rays hit; tree memory is %.2f%% of the volume's %.2f MB\n",
    100.0 * double(r.hits) / double(r.rays), (long long)r.rays,
    100.0 * double(b.bytes) / double(volume.view.byteSize()), double(volume.view.byteSize()) / (1024.0 * 1024.0));
}
} // namespace

void addStatsCommand(CLI::App& app)
{
  auto options = std::make_shared<StatsOptions>();
  CLI::App* command = app.add_subcommand("stats",
    "build the structure, render, and print nodes, max depth, memory, build/render time, "
    "intersect calls, ray-box tests and volume accesses");
  options->input.add(*command);
  options->trace.add(*command, true);
  options->image.add(*command);
  command->add_option("--repeat", options->repeat, "frames to render; render time is their median")
    ->check(positive())
    ->capture_default_str();
  command->add_flag("--json", options->json, "print one JSON object instead of the table");
  command->callback([options] { run(*options); });
}

} // namespace isokd::cli
