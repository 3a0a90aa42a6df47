// IsoKD's Core alone, as a program of its own would use it (built by install.downstream_core
// against the installed headers): a sphere's distance field, a midpoint kD-tree, one frame and
// the pick of every 16th pixel, each checked against the frame. Exit 0 when every picked
// distance is the frame's depth at that pixel and the field there is the iso-value.
#include "isokd/AnalyticFields.h"
#include "isokd/Picking.h"
#include "isokd/RayCaster.h"

#include <cmath>
#include <cstdio>

int main()
{
  using namespace isokd;
  const FloatVolume sphere = sphereDistanceVolume(48, glm::dvec3(0.0), 0.6);
  const KdTree tree(sphere.view, KdTreeOptions{});
  CellMaskCache masks;
  const Accelerator accelerator{ Acceleration::KdTree, nullptr, &tree, &masks };
  Camera camera;
  camera.position = { 0.3, 0.4, 4.0 };
  RenderSettings settings;
  settings.width = settings.height = 64;
  settings.surfaces = { IsoSurface{ 0.0, glm::dvec3(1.0), 1.0 } };
  const RenderResult frame = render(sphere.view, accelerator, camera, settings);
  int picked = 0, wrong = 0;
  for (int y = 0; y < settings.height; y += 4)
  {
    for (int x = 0; x < settings.width; x += 4)
    {
      const PickedPoint p = pickFirstHit(sphere.view, accelerator, camera, settings, x + 0.5, y + 0.5);
      const float depth = frame.image.depth[std::size_t(y) * settings.width + x];
      picked += p.hit;
      // The sampled field is a distance to 1e-2 of the spacing away from the sphere's centre.
      const bool onSphere = !p.hit || std::fabs(glm::length(p.position) - 0.6) < 0.01;
      wrong += (p.hit ? float(p.distance) != depth : !std::isinf(depth)) || !onSphere;
    }
  }
  std::printf("%d of 256 picks hit the sphere, %d differ from the frame\n", picked, wrong);
  return picked > 0 && wrong == 0 ? 0 : 1;
}
