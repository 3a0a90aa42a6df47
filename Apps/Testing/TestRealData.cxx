// Tests on the real volumes beside the project (../shared/data): traversal equivalence of
// kD-tree, grid and brute force for 10^4 random rays, and kD-tree invariants. Without the
// folder they are skipped with a message, or fail when the CI variable is set.
#include "TreeChecks.h"

#include "VolumeFile.h"

#include "isokd/RayCaster.h"
#include "isokd/Verification.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace
{
using namespace isokd;

struct Dataset
{
  const char* file;
  std::vector<double> iso;
};
const Dataset Datasets[] = { { "engine.vti", { 120.0 } }, { "engine.vti", { 60.0, 200.0 } }, { "neghip.vti", { 40.0 } },
  { "neghip.vti", { 150.0 } }, { "headsq.vti", { 500.0 } }, { "headsq.vti", { 1150.0 } },
  { "nucleon.vti", { 30.0, 100.0 } }, { "fuel.vti", { 20.0 } } };

std::string sharedFile(const char* name)
{
  return std::string(ISOKD_SHARED_DATA_DIR) + "/" + name;
}

#define REQUIRE_SHARED_DATA(path)                                                                                      \
  if (!std::filesystem::exists(path))                                                                                  \
  {                                                                                                                    \
    if (std::getenv("CI"))                                                                                             \
    {                                                                                                                  \
      FAIL() << "CI is set but " << path << " is missing: put the shared data folder beside the project";              \
    }                                                                                                                  \
    GTEST_SKIP() << path << " not found: real-data test skipped (the shared data folder is not beside the "            \
                 << "project)";                                                                                        \
  }

class RealData : public ::testing::TestWithParam<Dataset>
{
};

/// The trees a dataset is checked with: midpoint, and SAH and hybrid built for its first
/// iso-value and for a value it is not rendered at (the splits differ, the hits must not).
std::vector<std::pair<std::string, KdTree>> treesFor(const VolumeView& view, double iso)
{
  std::vector<std::pair<std::string, KdTree>> trees;
  trees.emplace_back("midpoint", KdTree(view, KdTreeOptions{}));
  const ValueRange range = computeValueRange(view);
  for (SplitPolicy policy : { SplitPolicy::SurfaceAreaHeuristic, SplitPolicy::Hybrid })
  {
    for (double builtFor : { iso, range.min + 0.37 * range.width() })
    {
      KdTreeOptions options;
      options.policy = policy;
      options.isoValue = builtFor;
      trees.emplace_back(std::string(nameOf(policy)) + " built for " + std::to_string(builtFor), KdTree(view, options));
    }
  }
  return trees;
}

TEST_P(RealData, EveryAcceleratorGivesTheBruteForceFirstHits)
{
  const std::string path = sharedFile(GetParam().file);
  REQUIRE_SHARED_DATA(path);
  const io::LoadedVolume volume = io::readVolume(path, std::nullopt, {});
  const VolumeView& view = volume.view;
  const std::vector<double>& iso = GetParam().iso;
  const MacroCellGrid grid(view, 8);
  const auto trees = treesFor(view, iso.front());
  int hits = 0;
  dispatchScalarType(view.type,
    [&](auto tag)
    {
      const TypedVolume<decltype(tag)> typed(view);
      // Per method: brute force, then the grid and every tree (queries built once, as per frame).
      std::vector<std::vector<std::pair<std::string, HitQuery>>> queries;
      for (IntersectionMethod method : { IntersectionMethod::Exact, IntersectionMethod::Neubauer })
      {
        auto& perMethod = queries.emplace_back();
        perMethod.emplace_back("brute force", HitQuery({ Acceleration::None, nullptr, nullptr }, method, iso));
        perMethod.emplace_back("grid", HitQuery({ Acceleration::UniformGrid, &grid, nullptr }, method, iso));
        for (const auto& [name, tree] : trees)
        {
          perMethod.emplace_back(name, HitQuery({ Acceleration::KdTree, nullptr, &tree }, method, iso));
        }
      }
      for (std::int64_t n = 0; n < 10000; ++n)
      {
        const IndexRay ray(randomRayThroughVolume(view, 2026, n), view);
        for (const auto& perMethod : queries)
        {
          TraversalCounters counters;
          const Hit brute = findFirstHit(typed, view.cells(), ray, perMethod.front().second, counters);
          hits += brute.found;
          std::vector<std::pair<std::string, Hit>> fast;
          for (std::size_t q = 1; q < perMethod.size(); ++q)
          {
            fast.emplace_back(
              perMethod[q].first, findFirstHit(typed, view.cells(), ray, perMethod[q].second, counters));
          }
          for (const auto& [name, hit] : fast)
          {
            ASSERT_EQ(hit.found, brute.found) << "ray " << n << " " << name;
            if (brute.found)
            {
              ASSERT_EQ(hit.t, brute.t) << "ray " << n << " " << name;
              ASSERT_EQ(hit.cell, brute.cell) << "ray " << n << " " << name;
              ASSERT_EQ(hit.isoIndex, brute.isoIndex) << "ray " << n << " " << name;
            }
          }
        }
      }
    });
  EXPECT_GT(hits, 1000);
}

/// Whole renders of the real volumes with 4x4 packets and ray by ray: bit-identical images,
/// depths and cell counters for every tree kind, from two views and the camera inside.
TEST_P(RealData, PacketRendersEqualSingleRayRenders)
{
  const std::string path = sharedFile(GetParam().file);
  REQUIRE_SHARED_DATA(path);
  const io::LoadedVolume volume = io::readVolume(path, std::nullopt, {});
  const VolumeView& view = volume.view;
  const auto trees = treesFor(view, GetParam().iso.front());
  RenderSettings settings;
  settings.width = 203;
  settings.height = 157;
  for (double iso : GetParam().iso)
  {
    settings.surfaces.push_back({ iso, glm::dvec3(0.9, 0.8, 0.7) });
  }
  Camera cameras[3];
  for (int c = 0; c < 2; ++c)
  {
    cameras[c].resetToBounds(view.boundsMin(), view.boundsMax(), double(settings.width) / settings.height);
    cameras[c].elevation(30 - 70 * c);
    cameras[c].azimuth(30 + 130 * c);
    cameras[c].orthogonalizeViewUp();
    cameras[c].zoom(1.0 + 1.5 * c);
  }
  cameras[2].position = view.boundsMin() + glm::dvec3(0.31, 0.47, 0.53) * (view.boundsMax() - view.boundsMin());
  cameras[2].focalPoint = view.boundsMax();
  for (const auto& [name, tree] : trees)
  {
    for (const Camera& camera : cameras)
    {
      const Accelerator accelerator{ Acceleration::KdTree, nullptr, &tree };
      settings.coherentPackets = false;
      const RenderResult single = render(view, accelerator, camera, settings);
      settings.coherentPackets = true;
      const RenderResult packets = render(view, accelerator, camera, settings);
      ASSERT_EQ(single.image.rgba, packets.image.rgba) << name;
      ASSERT_EQ(0, std::memcmp(single.image.depth.data(), packets.image.depth.data(), single.image.depth.size() * 4))
        << name;
      ASSERT_EQ(single.statistics.counters.intersectCalls, packets.statistics.counters.intersectCalls) << name;
      // The packets read the corners of the candidate cells of leaves up to 4 cells a side only
      // (LeafCells.h; SAH leaves may be larger and are walked): fewer cells on midpoint trees.
      ASSERT_LE(packets.statistics.counters.cellsVisited, single.statistics.counters.cellsVisited) << name;
      if (name == "midpoint")
      {
        ASSERT_LT(packets.statistics.counters.cellsVisited, single.statistics.counters.cellsVisited) << name;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SharedData, RealData, ::testing::ValuesIn(Datasets),
  [](const ::testing::TestParamInfo<Dataset>& info)
  {
    std::string name = std::filesystem::path(info.param.file).stem().string();
    for (double v : info.param.iso)
    {
      name += "_" + std::to_string(int(v));
    }
    return name;
  });

TEST(RealDataTree, InvariantsOnEveryVolume)
{
  for (const char* file : { "engine.vti", "neghip.vti", "headsq.vti", "nucleon.vti", "fuel.vti" })
  {
    const std::string path = sharedFile(file);
    REQUIRE_SHARED_DATA(path);
    const io::LoadedVolume volume = io::readVolume(path, std::nullopt, {});
    const ValueRange range = computeValueRange(volume.view);
    for (int leaf : { 4, 8 })
    {
      for (SplitPolicy policy : { SplitPolicy::Midpoint, SplitPolicy::SurfaceAreaHeuristic, SplitPolicy::Hybrid })
      {
        SCOPED_TRACE(std::string(file) + " " + nameOf(policy) + " leaf " + std::to_string(leaf));
        KdTreeOptions options;
        options.leafSize = leaf;
        options.policy = policy;
        options.isoValue = range.min + 0.3 * range.width();
        isokd::testing::checkTreeInvariants(volume.view, options);
      }
    }
  }
}

TEST(RealDataTree, EngineTreeIsSmallAndShallow)
{
  const std::string path = sharedFile("engine.vti");
  REQUIRE_SHARED_DATA(path);
  const io::LoadedVolume volume = io::readVolume(path, std::nullopt, {});
  const KdTree tree(volume.view, KdTreeOptions{});
  // 255x255x127 cells, halved in whole 8-cell leaves until no extent exceeds 8: 32 x 32 x 16
  // leaves, 5 + 5 + 4 levels = depth 14 and 2^14 leaves; the tree takes under 1/8 of the volume.
  EXPECT_EQ(tree.statistics().maxDepth, 14);
  EXPECT_EQ(tree.statistics().nodes, (1 << 15) - 1);
  EXPECT_LE(tree.statistics().bytes, std::int64_t(volume.view.byteSize()) / 8);
}
} // namespace
