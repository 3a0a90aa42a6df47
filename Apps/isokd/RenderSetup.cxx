// Image options and frame timing for render and stats.
#include "RenderSetup.h"

#include "ProgressLine.h"

#include <CLI/CLI.hpp>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace isokd::cli
{

namespace
{
// Colours for surfaces without --color: light bone, then distinct hues.
const glm::dvec3 Palette[] = { { 0.95, 0.9, 0.8 }, { 0.9, 0.35, 0.25 }, { 0.3, 0.6, 0.95 }, { 0.4, 0.85, 0.4 },
  { 0.95, 0.8, 0.25 }, { 0.75, 0.45, 0.9 } };
}

glm::dvec3 parseColor(const std::string& text)
{
  glm::dvec3 c;
  if (text.size() == 7 && text[0] == '#')
  {
    for (int n = 0; n < 3; ++n)
    {
      const std::string hex = text.substr(1 + 2 * n, 2);
      if (hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
      {
        throw InvalidInput("colour '" + text + "' is not #rrggbb");
      }
      c[n] = std::stoi(hex, nullptr, 16) / 255.0;
    }
    return c;
  }
  std::istringstream in(text);
  char comma1 = 0, comma2 = 0;
  std::string rest;
  if (!(in >> c.r >> comma1 >> c.g >> comma2 >> c.b) || comma1 != ',' || comma2 != ',' || (in >> rest) ||
    std::min({ c.r, c.g, c.b }) < 0.0 || std::max({ c.r, c.g, c.b }) > 1.0)
  {
    throw InvalidInput("colour '" + text + "' is not r,g,b with components in [0,1] or #rrggbb");
  }
  return c;
}

Light parseLight(const std::string& text)
{
  glm::dvec3 d;
  std::istringstream in(text);
  char comma1 = 0, comma2 = 0;
  std::string rest;
  if (!(in >> d.x >> comma1 >> d.y >> comma2 >> d.z) || comma1 != ',' || comma2 != ',' || (in >> rest) ||
    !std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z) || glm::length(d) == 0.0 ||
    !std::isfinite(glm::length(d)))
  {
    throw InvalidInput("light '" + text + "' is not a direction dx,dy,dz of finite numbers, not all zero");
  }
  Light light;
  light.direction = glm::normalize(d);
  return light;
}

void ImageOptions::add(CLI::App& app)
{
  app.add_option("--size", size, "image size WxH (default: the camera file's, else 512x512)");
  app.add_option("--color", colors, "colour of each iso-surface in order, r,g,b in [0,1] or #rrggbb")
    ->allow_extra_args(false);
  app
    .add_option("--opacity", opacities,
      "opacity in [0,1] of each iso-surface in order (default 1); translucent surfaces are composited "
      "front to back with the exact crossings behind them")
    ->delimiter(',')
    ->check(CLI::Range(0.0, 1.0))
    ->allow_extra_args(false);
  app.add_option("--background", background, "background colour r,g,b or #rrggbb")->capture_default_str();
  app.add_flag("--no-shading", noShading, "flat colours instead of Blinn-Phong headlight shading");
  app.add_flag("--shadows", shadows,
    "hard shadows: each light (the headlight without --light) reaches a hit only through the iso-surfaces "
    "between them (translucent ones let 1 - opacity through)");
  app
    .add_option("--ao", ambientOcclusion,
      "ambient occlusion with N rays per hit (1..256) over the normal's hemisphere: ambient and diffuse light "
      "scaled by the fraction that meets no surface within --ao-radius")
    ->check(CLI::Range(1, 256));
  app
    .add_option("--ao-radius", ambientOcclusionRadius,
      "length of the ambient-occlusion rays in world units (default: a tenth of the volume's diagonal)")
    ->check(positive());
  app
    .add_option("--light", lights,
      "a directional light dx,dy,dz (world direction from the surface towards it) instead of the headlight; "
      "repeat for several")
    ->allow_extra_args(false);
  app.add_option("--tile", tileSize, "pixels per tile edge for the OpenMP schedule (rounded up to a multiple of 32)")
    ->check(positive())
    ->capture_default_str();
  app.add_flag("--single-rays", singleRays,
    "trace ray by ray instead of 8x8 packets: the same image, slower; ray-box tests counted per ray as "
    "Schilling 2009 counts them");
  camera.add(app);
}

RenderSettings ImageOptions::settings(
  const TraceOptions& trace, const io::LoadedVolume& volume, Camera& cameraOut) const
{
  RenderSettings s;
  // An image with a direction matrix: traced in its axis-aligned frame, framed by its world bounds.
  glm::dvec3 lo = volume.view.boundsMin(), hi = volume.view.boundsMax();
  if (volume.orientation != glm::dmat4(1.0))
  {
    s.scene.worldToVolume = glm::inverse(volume.orientation);
    const glm::dvec3 a = lo, b = hi;
    lo = glm::dvec3(Infinity);
    hi = glm::dvec3(-Infinity);
    for (int corner = 0; corner < 8; ++corner)
    {
      const glm::dvec3 world(volume.orientation * glm::dvec4(boxCorner(a, b, corner), 1.0));
      lo = glm::min(lo, world);
      hi = glm::max(hi, world);
    }
  }
  s.width = s.height = 512;
  if (!size.empty())
  {
    parseImageSize(size, s.width, s.height);
  }
  int jsonWidth = 0;
  cameraOut = camera.resolve(lo, hi, double(s.width) / s.height, jsonWidth);
  if (size.empty() && jsonWidth > 0)
  {
    s.width = s.height = jsonWidth;
  }
  if (colors.size() > trace.iso.size())
  {
    throw InvalidInput("more --color options (" + std::to_string(colors.size()) + ") than iso-values (" +
      std::to_string(trace.iso.size()) + ")");
  }
  if (opacities.size() > trace.iso.size())
  {
    throw InvalidInput("more --opacity values (" + std::to_string(opacities.size()) + ") than iso-values (" +
      std::to_string(trace.iso.size()) + ")");
  }
  for (std::size_t n = 0; n < trace.iso.size(); ++n)
  {
    const glm::dvec3 color = n < colors.size() ? parseColor(colors[n]) : Palette[n % std::size(Palette)];
    s.surfaces.push_back({ trace.iso[n], color, n < opacities.size() ? opacities[n] : 1.0 });
  }
  s.method = trace.intersectionMethod();
  s.shading.enabled = !noShading;
  s.shading.shadows = shadows;
  s.shading.ambientOcclusionSamples = ambientOcclusion;
  s.shading.ambientOcclusionRadius = ambientOcclusionRadius;
  for (const std::string& light : lights)
  {
    s.shading.lights.push_back(parseLight(light));
  }
  s.background = parseColor(background);
  s.threads = trace.threads;
  s.tileSize = tileSize;
  s.coherentPackets = !singleRays;
  return s;
}

double TimedRender::minimum() const
{
  return *std::min_element(frameSeconds.begin(), frameSeconds.end());
}

double TimedRender::median() const
{
  std::vector<double> sorted = frameSeconds;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  return n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
}

TimedRender renderFrames(const VolumeView& volume, const Accelerator& accelerator, const Camera& camera,
  const RenderSettings& settings, int frames)
{
  TimedRender timed;
  ProgressLine progress("rendering");
  RenderSettings withProgress = settings;
  for (int n = 0; n < std::max(1, frames); ++n)
  {
    withProgress.progress = progress.callback();
    timed.last = render(volume, accelerator, camera, withProgress, std::move(timed.last.image));
    timed.frameSeconds.push_back(timed.last.statistics.seconds);
  }
  return timed;
}

} // namespace isokd::cli
