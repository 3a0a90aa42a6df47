// isokd pick: the exact surface point under image pixels of the frame `render` would draw.
#include "Commands.h"
#include "RenderSetup.h"

#include "isokd/Picking.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

namespace isokd::cli
{

namespace
{
struct PickOptions
{
  InputOptions input;
  TraceOptions trace;
  ImageOptions image;
  std::vector<std::string> pixels;
  bool json = false;
};

/// "X,Y": pixel column and row from the bottom left (VTK's display coordinates); fractions
/// move the point from the pixel's centre.
glm::dvec2 parsePixel(const std::string& text, int width, int height)
{
  std::istringstream in(text);
  double x = 0.0, y = 0.0;
  char comma = 0;
  std::string rest;
  if (!(in >> x >> comma >> y) || comma != ',' || (in >> rest))
  {
    throw InvalidInput("--pixel expects X,Y, got '" + text + "'");
  }
  const glm::dvec2 point(x + 0.5, y + 0.5);
  if (!(point.x >= 0.0 && point.x <= width && point.y >= 0.0 && point.y <= height))
  {
    throw InvalidInput(
      "--pixel " + text + " lies outside the " + std::to_string(width) + "x" + std::to_string(height) + " image");
  }
  return point;
}

nlohmann::json vector3(const glm::dvec3& v)
{
  return { v.x, v.y, v.z };
}

void run(const PickOptions& o)
{
  const io::LoadedVolume volume = o.input.load();
  Camera camera;
  const RenderSettings settings = o.image.settings(o.trace, volume, camera);
  std::vector<glm::dvec2> points;
  for (const std::string& pixel : o.pixels)
  {
    points.push_back(parsePixel(pixel, settings.width, settings.height));
  }
  const BuiltAccelerator built = buildAccelerator(volume.view, o.trace.acceleration(), o.trace);
  nlohmann::json picks = nlohmann::json::array();
  for (std::size_t n = 0; n < points.size(); ++n)
  {
    const PickedPoint p = pickFirstHit(volume.view, built.accelerator, camera, settings, points[n].x, points[n].y);
    if (o.json)
    {
      nlohmann::json j{ { "pixel", o.pixels[n] }, { "hit", p.hit } };
      if (p.hit)
      {
        j["position"] = vector3(p.position);
        j["distance"] = p.distance;
        j["surface"] = p.surface;
        j["iso"] = settings.surfaces[p.surface].value;
        j["cell"] = p.cell;
        j["gradient"] = vector3(p.gradient);
        j["normal"] = vector3(p.normal);
      }
      picks.push_back(j);
    }
    else if (p.hit)
    {
      std::printf("pixel %s: iso %.17g at (%.17g, %.17g, %.17g), distance %.17g, cell (%d, %d, %d), normal (%.6f, "
                  "%.6f, %.6f), gradient (%.9g, %.9g, %.9g)\n",
        o.pixels[n].c_str(), settings.surfaces[p.surface].value, p.position.x, p.position.y, p.position.z, p.distance,
        p.cell[0], p.cell[1], p.cell[2], p.normal.x, p.normal.y, p.normal.z, p.gradient.x, p.gradient.y, p.gradient.z);
    }
    else
    {
      std::printf("pixel %s: miss\n", o.pixels[n].c_str());
    }
  }
  if (o.json)
  {
    std::cout << nlohmann::json{
      { "file", o.input.file }, { "width", settings.width }, { "height", settings.height }, { "picks", picks }
    }.dump(2) << "\n";
  }
}
} // namespace

void addPickCommand(CLI::App& app)
{
  auto options = std::make_shared<PickOptions>();
  CLI::App* command = app.add_subcommand("pick",
    "the exact iso-surface point under pixels of the image `render` draws with the same options: world position, "
    "distance, surface, cell, gradient and normal");
  options->input.add(*command);
  options->trace.add(*command, true);
  options->image.add(*command);
  command
    ->add_option("--pixel", options->pixels,
      "X,Y: pixel column and row from the bottom left (fractions move from the pixel's centre); repeat for several")
    ->required()
    ->allow_extra_args(false);
  command->add_flag("--json", options->json, "print one JSON object");
  command->callback([options] { run(*options); });
}

} // namespace isokd::cli
