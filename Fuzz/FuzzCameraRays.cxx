// Fuzz target: camera and ray set-up from arbitrary doubles (NaN, infinities, huge and tiny
// values), then a small render: must end (no hang), with an image or an InvalidInput, never a
// crash or undefined behaviour.
#include "FuzzInput.h"

#include "isokd/RayCaster.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  isokd::fuzz::FuzzInput in(data, size);
  isokd::Camera camera;
  for (int k = 0; k < 3; ++k)
  {
    camera.position[k] = in.take<double>();
    camera.focalPoint[k] = in.take<double>();
    camera.viewUp[k] = in.take<double>();
  }
  camera.viewAngle = in.take<double>();
  camera.parallelScale = in.take<double>();
  camera.parallelProjection = in.take<std::uint8_t>() & 1;
  const int width = 1 + in.take<std::uint8_t>() % 16, height = 1 + in.take<std::uint8_t>() % 16;
  const bool projected = in.take<std::uint8_t>() & 1;
  glm::dmat4 clipToWorld(1.0);
  if (projected)
  {
    for (int c = 0; c < 4; ++c)
    {
      for (int r = 0; r < 4; ++r)
      {
        clipToWorld[c][r] = in.take<double>();
      }
    }
  }
  std::vector<float> scalars(8 * 8 * 8);
  for (std::size_t n = 0; n < scalars.size(); ++n)
  {
    scalars[n] = float(n % 8) + float(n / 64);
  }
  isokd::VolumeView volume;
  volume.scalars = scalars.data();
  volume.type = isokd::ScalarType::Float32;
  volume.dimensions = { 8, 8, 8 };
  isokd::RenderSettings settings;
  settings.width = width;
  settings.height = height;
  settings.threads = 1;
  settings.surfaces = { { 4.5, glm::dvec3(1.0) } };
  if (projected)
  {
    settings.scene.clipToWorld = clipToWorld;
  }
  try
  {
    const isokd::KdTree tree(volume, isokd::KdTreeOptions{});
    isokd::render(volume, { isokd::Acceleration::KdTree, nullptr, &tree }, camera, settings);
  }
  catch (const isokd::InvalidInput&)
  {
  }
  return 0;
}
