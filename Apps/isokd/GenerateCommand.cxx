// isokd generate: writes the project's analytic volumes (the embedded defaults in Data/).
#include "Commands.h"

#include "VolumeFile.h"

#include "isokd/AnalyticFields.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

namespace isokd::cli
{

namespace
{
struct GenerateOptions
{
  std::string kind;
  int size = 64;
  std::string output;
};

void run(const GenerateOptions& o)
{
  FloatVolume volume;
  std::string array;
  if (o.kind == "marschner-lobb")
  {
    volume = marschnerLobbVolume(o.size);
    array = "density";
  }
  else if (o.kind == "sphere")
  {
    volume = sphereDistanceVolume(o.size, glm::dvec3(0.0), 0.6);
    array = "distance";
  }
  else
  {
    volume = torusDistanceVolume(o.size, 0.6, 0.25);
    array = "distance";
  }
  io::writeImageData(o.output, volume.view, array);
  std::printf("wrote %s (%d^3 float, %s)\n", o.output.c_str(), o.size, o.kind.c_str());
}
} // namespace

void addGenerateCommand(CLI::App& app)
{
  auto options = std::make_shared<GenerateOptions>();
  CLI::App* command = app.add_subcommand("generate",
    "write an analytic test volume on [-1,1]^3 as .vti: the Marschner-Lobb signal (iso 0.5), or the "
    "signed distance to a sphere (radius 0.6) or a torus (radii 0.6, 0.25) (iso 0)");
  command->add_option("kind", options->kind, "marschner-lobb, sphere or torus")
    ->required()
    ->check(CLI::IsMember({ "marschner-lobb", "sphere", "torus" }));
  command->add_option("-n,--size", options->size, "points per axis")->check(CLI::Range(2, 1024))->capture_default_str();
  command->add_option("-o,--output", options->output, ".vti file to write")->required();
  command->callback([options] { run(*options); });
}

} // namespace isokd::cli
