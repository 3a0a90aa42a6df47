// The frame kernel of each instruction set (RenderSettings::instructionSet, ISOKD_ISA): the one
// asked for runs (RenderStatistics::kernel), draws the single-ray path's images, depths and
// hits bit for bit, and counts what the baseline kernel counts, over scenes that reach every
// part of the kernel (several surfaces, translucency, shadows and ambient occlusion, a placed
// volume under a projection with a clip plane, another intersection method, a grid). A kernel
// this CPU cannot run is skipped with a message; a bad ISOKD_ISA is refused.
#include "KernelScenes.h"
#include "TestVolumes.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace
{
using namespace isokd;
using isokd::testing::kernelScenes;

/// ISOKD_ISA unset while it lives (the tests choose kernels themselves), as it was afterwards.
class WithoutIsaVariable
{
public:
  WithoutIsaVariable()
  {
    if (const char* value = std::getenv("ISOKD_ISA"))
    {
      saved_ = value;
      unsetenv("ISOKD_ISA");
    }
  }
  ~WithoutIsaVariable()
  {
    if (saved_.empty())
    {
      unsetenv("ISOKD_ISA");
    }
    else
    {
      setenv("ISOKD_ISA", saved_.c_str(), 1);
    }
  }

private:
  std::string saved_;
};

class Kernel : public ::testing::TestWithParam<InstructionSet>
{
  WithoutIsaVariable isaVariable_;
};

TEST_P(Kernel, DrawsTheSingleRayFrameAndCountsAsTheBaseline)
{
  const InstructionSet isa = GetParam();
  if (isa > widestInstructionSet())
  {
    GTEST_SKIP() << "this CPU has no " << labelOf(isa) << ": its kernel is not run here";
  }
  for (const isokd::testing::KernelScene& scene : kernelScenes())
  {
    auto draw = [&](InstructionSet kernel, bool packets) { return scene.draw(kernel, packets); };
    const RenderResult frame = draw(isa, true), singleRays = draw(isa, false),
                       baseline = draw(InstructionSet::Sse2, true);
    EXPECT_STREQ(frame.statistics.kernel, nameOf(isa)) << scene.name;
    EXPECT_STREQ(baseline.statistics.kernel, "sse2") << scene.name;
    EXPECT_GT(frame.statistics.hits, 300) << scene.name;
    EXPECT_EQ(frame.image.rgba, singleRays.image.rgba) << scene.name;
    EXPECT_EQ(frame.image.depth, singleRays.image.depth) << scene.name;
    EXPECT_EQ(frame.image.surface, singleRays.image.surface) << scene.name;
    EXPECT_EQ(frame.image.windowDepth, singleRays.image.windowDepth) << scene.name;
    EXPECT_EQ(frame.statistics.hits, singleRays.statistics.hits) << scene.name;
    const TraversalCounters &got = frame.statistics.counters, &expected = baseline.statistics.counters;
    EXPECT_EQ(got.intersectCalls, expected.intersectCalls) << scene.name;
    EXPECT_EQ(got.rayBoxTests, expected.rayBoxTests) << scene.name;
    EXPECT_EQ(got.volumeAccesses, expected.volumeAccesses) << scene.name;
    EXPECT_EQ(got.cellsVisited, expected.cellsVisited) << scene.name;
    EXPECT_EQ(got.occlusionRays, expected.occlusionRays) << scene.name;
    EXPECT_EQ(got.occlusionIntersectCalls, expected.occlusionIntersectCalls) << scene.name;
  }
}

INSTANTIATE_TEST_SUITE_P(EachInstructionSet, Kernel,
  ::testing::Values(InstructionSet::Sse2, InstructionSet::Avx2, InstructionSet::Avx512),
  [](const ::testing::TestParamInfo<InstructionSet>& info) { return std::string(nameOf(info.param)); });

TEST(KernelChoice, IsoKdIsaNarrowsTheKernelAndABadNameIsRefused)
{
  const FloatVolume volume = sphereDistanceVolume(16, glm::dvec3(0.0), 0.6);
  Camera camera;
  camera.resetToBounds(volume.view.boundsMin(), volume.view.boundsMax());
  RenderSettings settings;
  settings.width = settings.height = 16;
  settings.surfaces = { { 0.0, glm::dvec3(1.0), 1.0 } };
  const Accelerator none{};
  const WithoutIsaVariable isaVariable;
  EXPECT_STREQ(render(volume.view, none, camera, settings).statistics.kernel, nameOf(widestInstructionSet()));
  setenv("ISOKD_ISA", "sse2", 1);
  EXPECT_STREQ(render(volume.view, none, camera, settings).statistics.kernel, "sse2");
  setenv("ISOKD_ISA", "avx512", 1); // never wider than the CPU or the settings
  settings.instructionSet = InstructionSet::Sse2;
  EXPECT_STREQ(render(volume.view, none, camera, settings).statistics.kernel, "sse2");
  setenv("ISOKD_ISA", "avx3", 1);
  try
  {
    render(volume.view, none, camera, settings);
    ADD_FAILURE() << "ISOKD_ISA=avx3 was accepted";
  }
  catch (const InvalidInput& e)
  {
    EXPECT_STREQ(e.what(), "unknown instruction set 'avx3' (expected sse2, avx2 or avx512)");
  }
}
} // namespace
