// Hostile input that once hung, overflowed or was silently wrong: non-finite rays and
// cameras, finite values whose sum overflows, tangencies that made the reference search for
// seconds, brick sizes near INT_MAX, the full 16-bit span, and the tie rule (values equal to
// the iso-value are on the surface) shared by Exact and the reference.
#include "TestVolumes.h"

#include "isokd/RayCaster.h"
#include "kernels/ReferenceIntersector.h"

#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <limits>

namespace
{
using namespace isokd;
using isokd::testing::OwnedVolume;

constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

template<class T>
HitQuery queryFor(const OwnedVolume<T>& v, const KdTree& tree, const double* iso, int count = 1)
{
  (void)v;
  return HitQuery(
    { Acceleration::KdTree, nullptr, &tree }, IntersectionMethod::Exact, std::vector<double>(iso, iso + count));
}

TEST(Hardening, NonFiniteRaysTerminateWithoutAHit)
{
  OwnedVolume<float> v({ 16, 16, 16 });
  for (int k = 0; k < 16; ++k)
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i)
        v.at(i, j, k) = float(i);
  const KdTree tree(v.view, KdTreeOptions{});
  const MacroCellGrid grid(v.view, 4);
  const double iso = 7.5;
  const TypedVolume<float> typed(v.view);
  const glm::dvec3 bad[] = { { NaN, 8, 8 }, { 8, NaN, 0 }, { Infinity, 8, 8 }, { -Infinity, 1, 1 } };
  for (const glm::dvec3& value : bad)
  {
    for (int asOrigin = 0; asOrigin < 2; ++asOrigin)
    {
      Ray r;
      r.origin = asOrigin ? value : glm::dvec3(-5.0, 8.2, 8.3);
      r.direction = asOrigin ? glm::dvec3(1.0, 0.0, 0.0) : value;
      const IndexRay ray(r, v.view);
      for (Acceleration a : { Acceleration::None, Acceleration::UniformGrid, Acceleration::KdTree })
      {
        TraversalCounters counters;
        const HitQuery query({ a, &grid, &tree }, IntersectionMethod::Exact, { iso });
        EXPECT_FALSE(findFirstHit(typed, v.view.cells(), ray, query, counters).found);
      }
    }
  }
  // The walk itself is bounded even for a ray it is handed directly (NaN parameters).
  Ray r;
  r.origin = glm::dvec3(NaN);
  r.direction = glm::dvec3(0.0, NaN, 0.0);
  int visits = 0;
  walkCells(IndexRay(r, v.view), v.view.cells(), 0.0, Infinity,
    [&](const CellIndex&, double, double)
    {
      ++visits;
      return false;
    });
  EXPECT_LE(visits, 15 * 3 + 1);
}

TEST(Hardening, NonFiniteCamerasAndProjectionsAreRefused)
{
  Camera parallel;
  parallel.parallelProjection = true;
  parallel.parallelScale = Infinity;
  EXPECT_THROW(RayGenerator(parallel, 8, 8), InvalidInput);
  Camera huge;
  huge.position = glm::dvec3(1e308);
  huge.focalPoint = glm::dvec3(-1e308);
  huge.viewUp = glm::dvec3(0.0, 0.0, 1.0);
  EXPECT_THROW(RayGenerator(huge, 8, 8), InvalidInput);
  glm::dmat4 singular(1.0);
  singular[2][2] = NaN;
  EXPECT_THROW(RayGenerator(Camera{}, 8, 8, singular), InvalidInput);
  EXPECT_THROW(RayGenerator(Camera{}, 1 << 15, 1 << 14), InvalidInput); // 2^29 pixels
  OwnedVolume<float> v({ 4, 4, 4 });
  const KdTree tree(v.view, KdTreeOptions{});
  RenderSettings settings;
  settings.width = settings.height = 4;
  settings.surfaces = { { 0.5, glm::dvec3(1.0) } };
  settings.scene.worldToVolume = glm::dmat4(Infinity);
  Camera camera;
  camera.resetToBounds(v.view.boundsMin(), v.view.boundsMax());
  EXPECT_THROW(render(v.view, { Acceleration::KdTree, nullptr, &tree }, camera, settings), InvalidInput);
}

TEST(Hardening, HugeFiniteValuesAreNotHoles)
{
  OwnedVolume<double> v({ 2, 2, 2 });
  for (int n = 0; n < 8; ++n)
  {
    v.scalars[n] = (1 + n) * 1e307; // their sum overflows to +inf
  }
  const double iso = 3.0e307;
  const KdTree tree(v.view, KdTreeOptions{});
  Ray r;
  r.origin = glm::dvec3(0.5, 0.5, -1.0);
  r.direction = glm::dvec3(0.0, 0.0, 1.0);
  const IndexRay ray(r, v.view);
  TraversalCounters counters;
  const Hit hit = findFirstHit(TypedVolume<double>(v.view), v.view.cells(), ray, queryFor(v, tree, &iso), counters);
  ASSERT_TRUE(hit.found);
  // Along x = y = 0.5 the field is 1e307 (2.5 + 4 w): iso at w = 0.125.
  EXPECT_NEAR(hit.t, 1.125, 1e-9);
  const ReferenceHit reference = referenceFirstHit(v.view, ray, &iso, 1, 7e307);
  ASSERT_TRUE(reference.found);
  EXPECT_NEAR(reference.t, hit.t, 1e-9);
  // The issue's iso-value 2.5e307, on a ray that enters below it (at x = y = 0.1 the entry face
  // is 1.3e307): a hit too. (Through the centre the entry value equals 2.5e307 and the field
  // only rises: at or above the iso-value all along, which is no surface, as in flying edges.)
  const double issueIso = 2.5e307;
  Ray offCentre = r;
  offCentre.origin = glm::dvec3(0.1, 0.1, -1.0);
  const IndexRay ray2(offCentre, v.view);
  EXPECT_TRUE(
    findFirstHit(TypedVolume<double>(v.view), v.view.cells(), ray2, queryFor(v, tree, &issueIso), counters).found);
  EXPECT_TRUE(referenceFirstHit(v.view, ray2, &issueIso, 1, 7e307).found);
}

TEST(Hardening, ReferenceWorkIsBoundedNearATangency)
{
  // f = x, iso 0.5, a ray along y at x = 0.5 - 1.5e-12: below the iso-value by more than the tie
  // tolerance (1e-12) but within the bounds' rounding slack along the whole segment.
  OwnedVolume<double> v({ 2, 2, 2 });
  for (int n = 0; n < 8; ++n)
  {
    v.scalars[n] = double(n & 1);
  }
  const double iso = 0.5;
  Ray r;
  r.origin = glm::dvec3(0.5 - 1.5e-12, -1.0, 0.5);
  r.direction = glm::dvec3(0.0, 1.0, 0.0);
  const ReferenceHit reference = referenceFirstHit(v.view, IndexRay(r, v.view), &iso, 1, 1.0);
  EXPECT_FALSE(reference.found);
  EXPECT_TRUE(reference.grazing);
}

TEST(Hardening, HugeBrickSizeIsOneBrick)
{
  OwnedVolume<std::uint8_t> v({ 101, 101, 2 });
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 101; ++j)
      for (int i = 0; i < 101; ++i)
        v.at(i, j, k) = std::uint8_t(std::abs(i - 50) + std::abs(j - 50));
  const MacroCellGrid grid(v.view, 2147483560);
  EXPECT_EQ(grid.brickSize(), 100);
  EXPECT_EQ(grid.bricks(), (CellIndex{ 1, 1, 1 }));
  const MacroCellGrid small(v.view, 4);
  const double iso = 30.0;
  const TypedVolume<std::uint8_t> typed(v.view);
  int hits = 0;
  for (int n = 0; n < 200; ++n)
  {
    Ray r;
    r.origin = glm::dvec3(-1.0, 0.5 * n, 0.5);
    r.direction = glm::normalize(glm::dvec3(1.0, 0.01, 0.001));
    const IndexRay ray(r, v.view);
    TraversalCounters counters;
    const Hit a = findFirstHit(typed, v.view.cells(), ray,
      HitQuery({ Acceleration::UniformGrid, &grid, nullptr }, IntersectionMethod::Exact, { iso }), counters);
    const Hit b = findFirstHit(typed, v.view.cells(), ray,
      HitQuery({ Acceleration::UniformGrid, &small, nullptr }, IntersectionMethod::Exact, { iso }), counters);
    ASSERT_EQ(a.found, b.found);
    if (a.found)
    {
      EXPECT_EQ(a.t, b.t);
      ++hits;
    }
  }
  EXPECT_GT(hits, 100);
}

TEST(Hardening, FullSixteenBitSpanHasExactLevels)
{
  const ValueLevels levels = ValueLevels::forRange(ValueInterval{ 0.0, 65535.0 }, true);
  EXPECT_EQ(levels.step(), 1.0);
  EXPECT_EQ(levels.floorLevel(65535.0), 65535);
  EXPECT_EQ(levels.ceilLevel(1.0), 1);
  const ValueLevels signedLevels = ValueLevels::forRange(ValueInterval{ -32768.0, 32767.0 }, true);
  EXPECT_EQ(signedLevels.step(), 1.0);
  EXPECT_NE(ValueLevels::forRange(ValueInterval{ 0.0, 65536.0 }, true).step(), 1.0);
}

/// A 4x4x4 volume whose slice z = `plateauSlice` equals the iso-value 100; the slices on one side
/// (z < plateauSlice) are below it (50 + 10 k), those on the other `after` (150 + k, or 20 + k).
OwnedVolume<std::uint8_t> plateauVolume(int plateauSlice, int afterBase = 150)
{
  OwnedVolume<std::uint8_t> v({ 4, 4, 4 });
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i)
        v.at(i, j, k) = std::uint8_t(k == plateauSlice ? 100 : (k < plateauSlice ? 50 + 10 * k : afterBase + k));
  return v;
}

/// Rays from below (z < 0) up through a 4x4x4 volume at varied slants: Exact and the reference
/// give the same decided answer (`expectHit`, then at the plane z = `plane`).
void expectPlateauAnswer(const OwnedVolume<std::uint8_t>& v, bool expectHit, double plane, const char* what)
{
  SCOPED_TRACE(what);
  const KdTree tree(v.view, KdTreeOptions{});
  const double iso = 100.0;
  const TypedVolume<std::uint8_t> typed(v.view);
  for (int n = 0; n < 50; ++n)
  {
    Ray r;
    r.origin = glm::dvec3(0.3 + 0.05 * n, 1.7, -2.0);
    r.direction = glm::normalize(glm::dvec3(0.01 * (n % 7), 0.02 * (n % 5), 1.0));
    const IndexRay ray(r, v.view);
    TraversalCounters counters;
    const Hit hit = findFirstHit(typed, v.view.cells(), ray, queryFor(v, tree, &iso), counters);
    const ReferenceHit reference = referenceFirstHit(v.view, ray, &iso, 1, 150.0);
    ASSERT_EQ(hit.found, expectHit) << "ray " << n;
    ASSERT_EQ(reference.found, expectHit) << "ray " << n;
    EXPECT_FALSE(reference.grazing);
    if (expectHit)
    {
      const double tPlane = (plane - r.origin.z) / r.direction.z;
      EXPECT_NEAR(hit.t, tPlane, 1e-9);
      EXPECT_NEAR(reference.t, tPlane, 1e-9);
    }
  }
}

TEST(Hardening, TieRuleFacesAndPlateausAsVtkContourFilters)
{
  // The surface bounds the region at or above the iso-value (vtkFlyingEdges3D's rule; the
  // mapper test render.tie_rule_coverage compares with its meshes on the same volumes).
  // An interior plateau slice between values below and above: the surface is the slice.
  expectPlateauAnswer(plateauVolume(2), true, 2.0, "plateau between below and above");
  // A plateau slice with values below on both sides: the slice, reached from below.
  expectPlateauAnswer(plateauVolume(2, 20), true, 2.0, "plateau between below and below");
  // The boundary face at the iso-value with values above behind it: all inside, no surface
  // (vtkFlyingEdges3D emits no triangle there either).
  expectPlateauAnswer(plateauVolume(0), false, 0.0, "boundary face, above behind");
  // The boundary face with values below behind it: the face is the surface.
  expectPlateauAnswer(plateauVolume(0, 20), true, 0.0, "boundary face, below behind");
}

TEST(Hardening, TieRuleSingleCornerAtTheIsoValue)
{
  // One corner equals the iso-value, all others are below: the surface is that one point (as
  // the degenerate triangles of a contour filter); all others above: no surface.
  for (const float others : { 1.0f, 10.0f })
  {
    OwnedVolume<float> v({ 2, 2, 2 });
    for (int n = 0; n < 8; ++n)
    {
      v.scalars[n] = others;
    }
    v.at(0, 0, 0) = 5.0f;
    const double iso = 5.0;
    const bool surface = others < 5.0f;
    const KdTree tree(v.view, KdTreeOptions{});
    Ray through;
    through.origin = glm::dvec3(-1.0, -1.0, -1.0);
    through.direction = glm::normalize(glm::dvec3(1.0, 1.0, 1.0));
    const IndexRay ray(through, v.view);
    TraversalCounters counters;
    const Hit hit = findFirstHit(TypedVolume<float>(v.view), v.view.cells(), ray, queryFor(v, tree, &iso), counters);
    const ReferenceHit reference = referenceFirstHit(v.view, ray, &iso, 1, 5.0);
    ASSERT_EQ(hit.found, surface);
    ASSERT_EQ(reference.found, surface);
    if (surface)
    {
      EXPECT_NEAR(hit.t, std::sqrt(3.0), 1e-9);
      EXPECT_NEAR(reference.t, std::sqrt(3.0), 1e-9);
    }
    // A ray past the corner (not through it) misses both ways.
    Ray past = through;
    past.origin.x += 0.01;
    const IndexRay ray2(past, v.view);
    EXPECT_FALSE(
      findFirstHit(TypedVolume<float>(v.view), v.view.cells(), ray2, queryFor(v, tree, &iso), counters).found);
    EXPECT_FALSE(referenceFirstHit(v.view, ray2, &iso, 1, 5.0).found);
  }
}

TEST(Hardening, ProgressEndsAtOneAndAThrowingCallbackPropagates)
{
  OwnedVolume<float> v({ 8, 8, 8 });
  const KdTree tree(v.view, KdTreeOptions{});
  RenderSettings settings;
  settings.width = settings.height = 64;
  settings.tileSize = 8;
  settings.threads = 2;
  settings.surfaces = { { 0.5, glm::dvec3(1.0) } };
  Camera camera;
  camera.resetToBounds(v.view.boundsMin(), v.view.boundsMax());
  std::vector<double> reported;
  settings.progress = [&](double f) { reported.push_back(f); };
  render(v.view, { Acceleration::KdTree, nullptr, &tree }, camera, settings);
  ASSERT_FALSE(reported.empty());
  EXPECT_EQ(reported.back(), 1.0);
  settings.progress = [](double) { throw std::runtime_error("cancelled by the user"); };
  EXPECT_THROW(render(v.view, { Acceleration::KdTree, nullptr, &tree }, camera, settings), std::runtime_error);
}

TEST(Hardening, ValueRangeWithAllThreads)
{
  OwnedVolume<float> v({ 64, 64, 64 });
  for (std::size_t n = 0; n < v.scalars.size(); ++n)
  {
    v.scalars[n] = float(n % 1000) - 300.0f;
  }
  v.scalars[12345] = std::numeric_limits<float>::quiet_NaN();
  for (int threads : { 0, 1, 2 })
  {
    const ValueRange range = computeValueRange(v.view, threads);
    EXPECT_EQ(range.min, -300.0);
    EXPECT_EQ(range.max, 699.0);
  }
}

TEST(Hardening, NegativeSpacingRendersLikeTheMirroredVolume)
{
  // VTK allows negative spacing: point j lies at origin - j along y. The same points stored in
  // the other order with positive spacing are the same world volume, so the same picture.
  const int n = 20;
  OwnedVolume<float> flipped({ n, n, n }, glm::dvec3(0.1, -0.1, 0.1), glm::dvec3(-1.0, 1.0, -1.0));
  OwnedVolume<float> plain({ n, n, n }, glm::dvec3(0.1, 0.1, 0.1), glm::dvec3(-1.0, 1.0 - 0.1 * (n - 1), -1.0));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const glm::dvec3 p = plain.view.origin + glm::dvec3(i, j, k) * plain.view.spacing;
        const float value = float(glm::length(p - glm::dvec3(-0.05, 0.25, 0.0)) + 0.3 * p.y * p.x);
        plain.at(i, j, k) = value;
        flipped.at(i, n - 1 - j, k) = value;
      }
  EXPECT_EQ(flipped.view.boundsMin(), plain.view.boundsMin());
  EXPECT_EQ(flipped.view.boundsMax(), plain.view.boundsMax());
  RenderSettings settings;
  settings.width = settings.height = 64;
  settings.surfaces = { { 0.6, glm::dvec3(1.0) } };
  Camera camera;
  camera.resetToBounds(plain.view.boundsMin(), plain.view.boundsMax());
  camera.elevation(35);
  camera.azimuth(20);
  camera.orthogonalizeViewUp();
  const KdTree flippedTree(flipped.view, KdTreeOptions{}), plainTree(plain.view, KdTreeOptions{});
  const RenderResult a = render(flipped.view, { Acceleration::KdTree, nullptr, &flippedTree }, camera, settings);
  const RenderResult b = render(plain.view, { Acceleration::KdTree, nullptr, &plainTree }, camera, settings);
  ASSERT_GT(b.statistics.hits, 300);
  EXPECT_EQ(a.statistics.hits, b.statistics.hits);
  int colourDifferences = 0;
  for (std::size_t p = 0; p < a.image.depth.size(); ++p)
  {
    EXPECT_EQ(std::isinf(a.image.depth[p]), std::isinf(b.image.depth[p])) << p;
    if (!std::isinf(b.image.depth[p]))
    {
      EXPECT_NEAR(a.image.depth[p], b.image.depth[p], 1e-5) << p; // same surface, other rounding
    }
    for (int c = 0; c < 3; ++c)
    {
      const int d = std::abs(int(a.image.rgba[4 * p + c]) - int(b.image.rgba[4 * p + c]));
      EXPECT_LE(d, 1) << p; // the normal flips twice (index gradient and spacing): same shade
      colourDifferences += d;
    }
  }
  EXPECT_LT(colourDifferences, 20);
}

TEST(Hardening, OverflowingGradientsShadeFlatNotNaN)
{
  // Found by the raw-volume fuzzer: doubles near +-1e308 (or tiny spacings) make the gradient
  // infinite, the normal NaN and, converted to a byte, undefined behaviour.
  OwnedVolume<double> v({ 4, 4, 4 });
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i)
        v.at(i, j, k) = i % 2 ? 1.5e308 : -1.5e308; // neighbours differ by more than DBL_MAX
  const KdTree tree(v.view, KdTreeOptions{});
  RenderSettings settings;
  settings.width = settings.height = 16;
  settings.surfaces = { { 0.0, glm::dvec3(1.0, 0.5, 0.25) } };
  Camera camera;
  camera.resetToBounds(v.view.boundsMin(), v.view.boundsMax());
  camera.elevation(20);
  const RenderResult result = render(v.view, { Acceleration::KdTree, nullptr, &tree }, camera, settings);
  ASSERT_GT(result.statistics.hits, 0);
  const Shading shading;
  for (std::size_t p = 0; p < result.image.surface.size(); ++p)
  {
    if (result.image.surface[p] == 0)
    {
      // The flat colour: (ambient + diffuse) times the surface colour.
      EXPECT_EQ(result.image.rgba[4 * p], std::lround(255.0 * (shading.ambient + shading.diffuse)));
    }
  }
  EXPECT_EQ(shadeHit(glm::dvec3(INFINITY, 0.0, 0.0), glm::dvec3(0.0, 0.0, -1.0), glm::dvec3(1.0), shading),
    glm::dvec3(shading.ambient + shading.diffuse));
}

} // namespace
