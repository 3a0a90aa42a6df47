// The --camera option: "elevation,azimuth[,zoom]" applied to VTK's ResetCamera view of the
// volume (as ../shared/bench/anchors_vtk.py does), or a *_camera.json written by that script.
#pragma once

#include "isokd/Camera.h"
#include "isokd/Volume.h"

#include <string>

namespace CLI
{
class App;
}

namespace isokd::cli
{

struct CameraOption
{
  std::string spec = "30,30";
  bool parallel = false;

  void add(CLI::App& app);
  /// The camera for a volume with world bounds [lo, hi] and an image of aspect width/height.
  /// `jsonWidth` receives the image width stored in a camera file (0 when the camera came
  /// from angles).
  Camera resolve(const glm::dvec3& lo, const glm::dvec3& hi, double aspect, int& jsonWidth) const;
};

/// VTK's default camera, ResetCamera on the bounds, Elevation, Azimuth, OrthogonalizeViewUp, Zoom.
Camera framedCamera(const glm::dvec3& lo, const glm::dvec3& hi, double aspect, double elevation, double azimuth,
  double zoom, bool parallel);

} // namespace isokd::cli
