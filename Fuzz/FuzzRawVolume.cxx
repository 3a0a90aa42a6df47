// Fuzz target: a raw volume file and its layout from arbitrary bytes (dimensions, scalar type,
// header size, byte order, spacing and origin, NaN and infinite values included), read through
// isokd's file layer as `isokd render volume.raw --dims ... --type ...` does, then rendered
// small with a kD-tree: a one-line InvalidInput or a defined image, never a crash or a hang.
#include "FuzzInput.h"

#include "VolumeFile.h"

#include "isokd/RayCaster.h"

#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  isokd::fuzz::FuzzInput in(data, size);
  isokd::io::RawLayout layout;
  for (int a = 0; a < 3; ++a)
  {
    layout.dimensions[a] = int(in.take<std::uint8_t>() % 20) - 1; // -1 .. 18
  }
  layout.type = isokd::ScalarType(in.take<std::uint8_t>() % 8);
  layout.headerBytes = in.take<std::uint8_t>() % 17;
  layout.bigEndian = in.take<std::uint8_t>() & 1;
  for (int a = 0; a < 3; ++a)
  {
    layout.spacing[a] = double(in.take<float>());
    layout.origin[a] = double(in.take<float>());
  }
  const double iso = double(in.take<float>());
  const std::string path = "/tmp/isokd-fuzz-raw-" + std::to_string(getpid()) + ".raw";
  {
    std::ofstream file(path, std::ios::binary);
    while (in.left() > 0)
    {
      const char byte = char(in.take<std::uint8_t>());
      file.write(&byte, 1);
    }
  }
  try
  {
    const isokd::io::LoadedVolume volume = isokd::io::readVolume(path, layout, {});
    const isokd::KdTree tree(volume.view, isokd::KdTreeOptions{});
    isokd::Camera camera;
    camera.resetToBounds(volume.view.boundsMin(), volume.view.boundsMax());
    camera.elevation(30.0);
    isokd::RenderSettings settings;
    settings.width = settings.height = 16;
    settings.threads = 1;
    settings.surfaces = { { iso, glm::dvec3(1.0) } };
    isokd::render(volume.view, { isokd::Acceleration::KdTree, nullptr, &tree }, camera, settings);
  }
  catch (const isokd::InvalidInput&)
  {
  }
  std::remove(path.c_str());
  return 0;
}
