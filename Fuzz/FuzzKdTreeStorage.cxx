// Fuzz target: a kD-tree from arbitrary stored parts (what a forged or corrupt .vti field-data
// attachment delivers): KdTree::fromStored must refuse it with InvalidInput or accept a tree
// that rays then traverse without a crash, an out-of-bounds read or a hang.
#include "FuzzInput.h"

#include "kernels/FirstHit.h"

#include <glm/geometric.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  isokd::fuzz::FuzzInput in(data, size);
  const int dims[3] = { 2 + in.take<std::uint8_t>() % 15, 2 + in.take<std::uint8_t>() % 15,
    2 + in.take<std::uint8_t>() % 15 };
  isokd::KdTree::Stored stored;
  stored.leafSize = in.take<std::uint8_t>() % 9;
  stored.policy = isokd::SplitPolicy(in.take<std::uint8_t>() % 3);
  stored.levels = isokd::ValueLevels(double(in.take<float>()), double(in.take<float>()));
  const int farCount = in.take<std::uint8_t>() % 8;
  for (int n = 0; n < farCount; ++n)
  {
    stored.farOffsets.push_back(in.take<std::uint32_t>());
  }
  while (in.left() >= sizeof(isokd::KdNode) && stored.nodes.size() < 4096)
  {
    stored.nodes.push_back(in.take<isokd::KdNode>());
  }
  const isokd::CellBox cells{ { 0, 0, 0 }, { dims[0] - 1, dims[1] - 1, dims[2] - 1 } };
  isokd::KdTree tree;
  try
  {
    tree = isokd::KdTree::fromStored(std::move(stored), cells);
  }
  catch (const isokd::InvalidInput&)
  {
    return 0; // refused with a message: fine
  }
  std::vector<std::uint8_t> scalars(std::size_t(dims[0]) * dims[1] * dims[2]);
  for (std::size_t n = 0; n < scalars.size(); ++n)
  {
    scalars[n] = std::uint8_t(n * 37);
  }
  isokd::VolumeView volume;
  volume.scalars = scalars.data();
  volume.type = isokd::ScalarType::UInt8;
  volume.dimensions = { dims[0], dims[1], dims[2] };
  const isokd::TypedVolume<std::uint8_t> typed(volume);
  const double iso = 100.0;
  const isokd::HitQuery query(
    { isokd::Acceleration::KdTree, nullptr, &tree }, isokd::IntersectionMethod::Exact, { iso });
  for (int n = 0; n < 16; ++n)
  {
    isokd::Ray ray;
    ray.origin = glm::dvec3(-1.0, 0.3 + 0.7 * n, 0.5 + 0.4 * n);
    ray.direction = glm::normalize(glm::dvec3(1.0, 0.05 * (n % 5) - 0.1, 0.03 * (n % 3)));
    isokd::TraversalCounters counters;
    isokd::findFirstHit(typed, cells, isokd::IndexRay(ray, volume), query, counters);
  }
  return 0;
}
