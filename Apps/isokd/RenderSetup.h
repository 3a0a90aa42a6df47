// What render and stats share: the image options (size, camera, colours, shading) turned
// into Core's RenderSettings, and timing N frames after the structure is built.
#pragma once

#include "CameraOption.h"
#include "CommonOptions.h"

#include "isokd/RayCaster.h"

namespace isokd::cli
{

struct ImageOptions
{
  std::string size;
  std::vector<std::string> colors;
  std::vector<double> opacities;
  std::string background = "0.1,0.1,0.1";
  bool noShading = false;
  bool shadows = false;
  int ambientOcclusion = 0;
  double ambientOcclusionRadius = 0.0;
  std::vector<std::string> lights;
  int tileSize = 32;
  bool singleRays = false;
  CameraOption camera;

  void add(CLI::App& app);
  /// Settings and camera for `volume` (placed by its orientation); the image size comes from
  /// --size, else the camera file, else 512x512.
  RenderSettings settings(const TraceOptions& trace, const io::LoadedVolume& volume, Camera& camera) const;
};

struct TimedRender
{
  RenderResult last;
  std::vector<double> frameSeconds;
  double minimum() const;
  double median() const;
};

/// Renders `frames` frames (at least 1) and keeps the last image and every frame time.
TimedRender renderFrames(const VolumeView& volume, const Accelerator& accelerator, const Camera& camera,
  const RenderSettings& settings, int frames);

/// A directional light from "dx,dy,dz" (the world direction from the surface towards it, not
/// zero); throws InvalidInput otherwise.
Light parseLight(const std::string& text);

/// "r,g,b" with components in [0,1], or "#rrggbb".
glm::dvec3 parseColor(const std::string& text);

} // namespace isokd::cli
