// Tests on the real volumes beside the project (../shared/data): traversal equivalence of
// kD-tree, grid and brute force for 10^4 random rays, and kD-tree invariants. Without the
// folder they are skipped with a message, or fail when the CI variable is set.
#include "TreeChecks.h"

#include "VolumeFile.h"

#include "isokd/Verification.h"

#include <gtest/gtest.h>

#include <cstdlib>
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

TEST_P(RealData, KdTreeGridAndBruteForceGiveIdenticalFirstHits)
{
  const std::string path = sharedFile(GetParam().file);
  REQUIRE_SHARED_DATA(path);
  const io::LoadedVolume volume = io::readVolume(path, std::nullopt, {});
  const isokd::testing::Accelerated accelerated(volume.view, 4, 8);
  const std::vector<double>& iso = GetParam().iso;
  int hits = 0;
  for (std::int64_t n = 0; n < 10000; ++n)
  {
    const Ray ray = randomRayThroughVolume(volume.view, 2026, n);
    for (IntersectionMethod method : { IntersectionMethod::Exact, IntersectionMethod::Neubauer })
    {
      const Hit brute = accelerated.hit(ray, method, Acceleration::None, iso);
      hits += brute.found;
      for (Acceleration a : { Acceleration::UniformGrid, Acceleration::KdTree })
      {
        const Hit fast = accelerated.hit(ray, method, a, iso);
        ASSERT_EQ(fast.found, brute.found) << "ray " << n << " " << accelerationName(a);
        if (brute.found)
        {
          ASSERT_EQ(fast.t, brute.t) << "ray " << n << " " << accelerationName(a);
          ASSERT_EQ(fast.cell, brute.cell) << "ray " << n;
          ASSERT_EQ(fast.isoIndex, brute.isoIndex) << "ray " << n;
        }
      }
    }
  }
  EXPECT_GT(hits, 1000);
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
    for (int leaf : { 4, 8 })
    {
      SCOPED_TRACE(std::string(file) + " leaf " + std::to_string(leaf));
      isokd::testing::checkTreeInvariants(volume.view, leaf);
    }
  }
}

TEST(RealDataTree, EngineTreeIsSmallAndShallow)
{
  const std::string path = sharedFile("engine.vti");
  REQUIRE_SHARED_DATA(path);
  const io::LoadedVolume volume = io::readVolume(path, std::nullopt, {});
  const KdTree tree(volume.view, KdTreeOptions{});
  // 255x255x127 cells, halved at the midpoint until no extent exceeds 4: 8 levels on x and y,
  // 7 on z, less the 6 levels below 4x4x4 leaves = depth 17 and 2^17 leaves.
  EXPECT_EQ(tree.statistics().maxDepth, 17);
  EXPECT_EQ(tree.statistics().nodes, (1 << 18) - 1);
  EXPECT_LE(tree.statistics().bytes, std::int64_t(volume.view.byteSize()) / 2);
}
} // namespace
