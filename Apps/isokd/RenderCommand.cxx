// isokd render: one image (or N timed frames) of the iso-surface(s) to PNG.
#include "Commands.h"
#include "RenderSetup.h"
#include "SafeOutput.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

namespace isokd::cli
{

namespace
{
struct RenderOptions
{
  InputOptions input;
  TraceOptions trace;
  ImageOptions image;
  std::string output = "isokd.png";
  bool alpha = false;
  int repeat = 0;
};

void run(const RenderOptions& o)
{
  io::refuseOutputThatIsAnInput(o.output, { o.input.file, o.image.camera.spec });
  const io::LoadedVolume volume = o.input.load();
  Camera camera;
  const RenderSettings settings = o.image.settings(o.trace, volume, camera);
  const BuiltAccelerator built = buildAccelerator(volume.view, o.trace.acceleration(), o.trace);
  const TimedRender timed = renderFrames(volume.view, built.accelerator, camera, settings, std::max(1, o.repeat));
  io::writePng(o.output, timed.last.image, o.alpha);
  const RenderStatistics& s = timed.last.statistics;
  std::printf("%s: %dx%d, %s + %s, %.1f%% of pixels hit, build %.1f ms, frame %.1f ms -> %s\n", o.input.file.c_str(),
    settings.width, settings.height, nameOf(settings.method), nameOf(built.accelerator.acceleration),
    100.0 * double(s.hits) / double(s.rays), 1e3 * built.statistics.seconds, 1e3 * timed.frameSeconds.back(),
    o.output.c_str());
  if (o.repeat > 0)
  {
    std::printf("frames %d: min %.1f ms, median %.1f ms\n", o.repeat, 1e3 * timed.minimum(), 1e3 * timed.median());
  }
}
} // namespace

void addRenderCommand(CLI::App& app)
{
  auto options = std::make_shared<RenderOptions>();
  CLI::App* command = app.add_subcommand("render", "ray-cast iso-surfaces of a volume to a PNG image");
  options->input.add(*command);
  options->trace.add(*command, true);
  options->image.add(*command);
  command->add_option("-o,--output", options->output, "PNG file to write")->capture_default_str();
  command->add_flag("--alpha", options->alpha, "write RGBA (background transparent) instead of RGB");
  command->add_option("--repeat", options->repeat, "render N frames after loading and building; print min/median")
    ->check(nonNegative());
  command->callback([options] { run(*options); });
}

} // namespace isokd::cli
