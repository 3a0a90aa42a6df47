// The coherent packet traversal (PacketTraversal.h) against the single-ray reference path:
// bit-identical hits, depths, images and intersect counts, on random volumes of every scalar type
// and on smooth fields, for every method, several iso-values, cameras inside and outside the
// volume, and the embedding settings (placement, clip planes, opaque depth, projections).
#include "TestVolumes.h"

#include "isokd/AnalyticFields.h"
#include "isokd/RayCaster.h"
#include "kernels/PacketGroup.h"
#include "kernels/PacketTraversal.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <iterator>
#include <limits>
#include <random>
#include <utility>
#include <vector>

namespace
{
using namespace isokd;
using isokd::testing::AllScalarTypes;

/// Renders with and without packets and checks that everything but rayBoxTests is the same.
void expectSameAsSingleRays(
  const VolumeView& volume, const KdTree& tree, const Camera& camera, RenderSettings settings, const char* what)
{
  SCOPED_TRACE(what);
  const Accelerator accelerator{ Acceleration::KdTree, nullptr, &tree };
  settings.coherentPackets = false;
  const RenderResult single = render(volume, accelerator, camera, settings);
  settings.coherentPackets = true;
  const RenderResult packets = render(volume, accelerator, camera, settings);
  EXPECT_EQ(single.image.rgba, packets.image.rgba);
  EXPECT_EQ(single.image.surface, packets.image.surface);
  ASSERT_EQ(single.image.depth.size(), packets.image.depth.size());
  EXPECT_EQ(0, std::memcmp(single.image.depth.data(), packets.image.depth.data(), single.image.depth.size() * 4));
  ASSERT_EQ(single.image.windowDepth.size(), packets.image.windowDepth.size());
  EXPECT_EQ(single.image.windowDepth, packets.image.windowDepth); // depths in [0, 1], never NaN
  EXPECT_EQ(single.statistics.hits, packets.statistics.hits);
  EXPECT_EQ(single.statistics.counters.intersectCalls, packets.statistics.counters.intersectCalls);
  // The packets visit only the cells that the block masks mark (LeafCells.h): never more cells
  // than the single rays' walk, 8 corners each.
  EXPECT_LE(packets.statistics.counters.cellsVisited, single.statistics.counters.cellsVisited);
  EXPECT_EQ(8 * packets.statistics.counters.cellsVisited, packets.statistics.counters.volumeAccesses);
}

Camera orbit(const VolumeView& v, double elevation, double azimuth, double zoom = 1.0)
{
  Camera camera;
  camera.resetToBounds(v.boundsMin(), v.boundsMax());
  camera.elevation(elevation);
  camera.azimuth(azimuth);
  camera.orthogonalizeViewUp();
  camera.zoom(zoom);
  return camera;
}

RenderSettings small(std::vector<double> isoValues, IntersectionMethod method)
{
  RenderSettings s;
  s.width = 61; // partial packets at the right and top edges
  s.height = 47;
  s.method = method;
  for (double iso : isoValues)
  {
    s.surfaces.push_back({ iso, glm::dvec3(0.8, 0.6, 0.4) });
  }
  return s;
}

template<class T>
class PacketTraversal : public ::testing::Test
{
};
TYPED_TEST_SUITE(PacketTraversal, AllScalarTypes);

TYPED_TEST(PacketTraversal, RandomVolumesSameAsSingleRays)
{
  const auto v = isokd::testing::randomVolume<TypeParam>({ 19, 14, 23 }, 11);
  const ValueRange range = computeValueRange(v.view);
  KdTreeOptions options;
  options.leafSize = 2;
  const KdTree tree(v.view, options);
  const double iso = range.min + 0.37 * (range.max - range.min);
  const double iso2 = range.min + 0.71 * (range.max - range.min);
  for (IntersectionMethod method : { IntersectionMethod::Exact, IntersectionMethod::Neubauer,
         IntersectionMethod::Linear, IntersectionMethod::Midpoint })
  {
    expectSameAsSingleRays(v.view, tree, orbit(v.view, 25, 40), small({ iso }, method), "outside");
    expectSameAsSingleRays(v.view, tree, orbit(v.view, -70, 200, 1.5), small({ iso, iso2 }, method), "two isos");
  }
}

TEST(PacketTraversal, SmoothFieldsEveryCameraAndEmbedding)
{
  const FloatVolume ml = marschnerLobbVolume(41);
  const KdTree tree(ml.view, KdTreeOptions{});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  for (int n = 0; n < 12; ++n)
  {
    expectSameAsSingleRays(ml.view, tree, orbit(ml.view, angle(rng) / 2, angle(rng), 1.0 + 0.3 * (n % 4)),
      small({ 0.5, 0.3 }, IntersectionMethod::Exact), "orbit");
  }
  // A camera inside the volume, looking out through the surface.
  Camera inside;
  inside.position = glm::dvec3(0.013, -0.021, 0.037);
  inside.focalPoint = glm::dvec3(0.9, 0.4, -0.3);
  expectSameAsSingleRays(ml.view, tree, inside, small({ 0.5 }, IntersectionMethod::Exact), "inside");
  // A camera exactly on integer index planes: traced ray by ray (same answer by definition).
  Camera onPlanes;
  onPlanes.position = ml.view.origin + ml.view.spacing * glm::dvec3(20.0, 20.0, -30.0);
  onPlanes.focalPoint = ml.view.origin + ml.view.spacing * glm::dvec3(20.0, 20.0, 20.0);
  expectSameAsSingleRays(ml.view, tree, onPlanes, small({ 0.5 }, IntersectionMethod::Exact), "on planes");
  // Embedding: placement, a clip plane, an opaque depth per pixel and a full projection.
  RenderSettings embedded = small({ 0.5 }, IntersectionMethod::Exact);
  const Camera camera = orbit(ml.view, 30, 30);
  embedded.scene.worldToVolume = glm::rotate(glm::dmat4(1.0), 0.3, glm::dvec3(0.2, 1.0, 0.1));
  embedded.scene.clipPlanes = { glm::dvec4(0.3, -0.8, 0.5, 0.1) };
  std::vector<float>& opaque = embedded.scene.maxDistance;
  opaque.resize(std::size_t(embedded.width) * embedded.height);
  for (std::size_t p = 0; p < opaque.size(); ++p)
  {
    opaque[p] = p % 3 ? std::numeric_limits<float>::infinity() : float(3.0 + 0.001 * double(p % 997));
  }
  const glm::dmat4 view = glm::lookAt(camera.position, camera.focalPoint, camera.viewUp);
  const glm::dmat4 projection =
    glm::perspective(glm::radians(30.0), double(embedded.width) / embedded.height, 0.1, 50.0);
  embedded.scene.clipToWorld = glm::inverse(projection * view);
  expectSameAsSingleRays(ml.view, tree, camera, embedded, "embedded");
  // Translucent surfaces: the rays behind them go on as packets, with the same crossings.
  RenderSettings translucent = small({ 0.5, 0.3 }, IntersectionMethod::Exact);
  translucent.surfaces[0].opacity = 0.35;
  translucent.surfaces[1].opacity = 0.6;
  expectSameAsSingleRays(ml.view, tree, orbit(ml.view, 20, 50), translucent, "translucent");
  embedded.surfaces[0].opacity = 0.5;
  expectSameAsSingleRays(ml.view, tree, camera, embedded, "translucent, embedded");
}

TEST(PacketTraversal, GroupsCulledAsRayBundlesKeepEveryHit)
{
  // A small torus off the centre of the volume: many groups of the frame (32x32 pixels) see no
  // node holding the iso-value and are written as background without their rays (RayBundle.h);
  // those beside the surface are not. Every camera kind: pinhole and projected, perspective and
  // parallel, from far, near and inside the volume.
  const FloatVolume torus = torusDistanceVolume(48, 0.45, 0.12);
  KdTreeOptions options;
  options.leafSize = 4;
  const KdTree tree(torus.view, options);
  RenderSettings settings = small({ 0.0 }, IntersectionMethod::Exact);
  settings.width = 320;
  settings.height = 224;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  for (int n = 0; n < 8; ++n)
  {
    Camera camera = orbit(torus.view, angle(rng) / 2, angle(rng), 0.6 + 0.5 * (n % 4));
    camera.parallelProjection = n % 3 == 2;
    RenderSettings s = settings;
    if (n % 2)
    {
      const glm::dmat4 view = glm::lookAt(camera.position, camera.focalPoint, camera.viewUp);
      const double aspect = double(s.width) / s.height;
      const glm::dmat4 projection = camera.parallelProjection
        ? glm::ortho(-1.3 * aspect, 1.1 * aspect, -1.2, 1.3, 0.1, 50.0)
        : glm::perspective(glm::radians(25.0 + 5.0 * n), aspect, 0.1, 50.0);
      s.scene.clipToWorld = glm::inverse(projection * view);
    }
    expectSameAsSingleRays(torus.view, tree, camera, s, camera.parallelProjection ? "parallel" : "perspective");
  }
  Camera inside;
  inside.position = glm::dvec3(0.013, -0.021, 0.037);
  inside.focalPoint = glm::dvec3(0.9, 0.4, -0.3);
  expectSameAsSingleRays(torus.view, tree, inside, settings, "inside");
  // The scene's embedding: an affine placement, then a clip plane, opaque depths and a crop box.
  const Camera camera = orbit(torus.view, 35, -20, 0.8);
  RenderSettings embedded = settings;
  embedded.scene.worldToVolume = glm::scale(
    glm::rotate(glm::translate(glm::dmat4(1.0), glm::dvec3(0.2, -0.1, 0.05)), 0.4, glm::dvec3(0.3, 1.0, -0.2)),
    glm::dvec3(1.1, 0.9, 1.2));
  expectSameAsSingleRays(torus.view, tree, camera, embedded, "placed");
  embedded.scene.clipPlanes = { glm::dvec4(0.3, -0.8, 0.5, 0.1) };
  embedded.scene.maxDistance.assign(std::size_t(embedded.width) * embedded.height, 4.0f);
  expectSameAsSingleRays(torus.view, tree, camera, embedded, "placed, clipped, opaque depth");
  embedded.scene.cropBoxes = { { glm::dvec3(-0.8, -0.9, -0.3), glm::dvec3(0.6, 0.7, 0.9) } };
  expectSameAsSingleRays(torus.view, tree, camera, embedded, "placed, clipped, opaque depth, cropped");
  // No node holds the iso-value: each of the 10 x 7 groups tests the root once, and no more.
  const Accelerator accelerator{ Acceleration::KdTree, nullptr, &tree };
  RenderSettings none = settings;
  none.surfaces[0].value = 5.0;
  const RenderResult empty = render(torus.view, accelerator, orbit(torus.view, 20, 30), none);
  EXPECT_EQ(empty.statistics.hits, 0);
  EXPECT_EQ(empty.statistics.counters.rayBoxTests, 10 * 7);
}

TEST(PacketTraversal, PacketsAreUsedForPinholeCameras)
{
  // The packet path must actually run: with several pixels per voxel (coherent packets, as
  // in real renders) it tests far fewer boxes than one ray at a time.
  const FloatVolume ml = marschnerLobbVolume(41);
  const KdTree tree(ml.view, KdTreeOptions{});
  RenderSettings settings = small({ 0.5 }, IntersectionMethod::Exact);
  settings.width = settings.height = 200;
  const Accelerator accelerator{ Acceleration::KdTree, nullptr, &tree };
  settings.coherentPackets = false;
  const std::int64_t single =
    render(ml.view, accelerator, orbit(ml.view, 30, 30), settings).statistics.counters.rayBoxTests;
  settings.coherentPackets = true;
  const std::int64_t packets =
    render(ml.view, accelerator, orbit(ml.view, 30, 30), settings).statistics.counters.rayBoxTests;
  EXPECT_LT(packets, single / 2);
}

TEST(PacketTraversal, HitsOfAPacketEqualThoseOfItsRays)
{
  // findFirstHits directly, on rays of one origin fanned over a small cone.
  const FloatVolume torus = torusDistanceVolume(33, 0.6, 0.25);
  const KdTree tree(torus.view, KdTreeOptions{});
  const std::vector<double> iso = { 0.0 };
  const HitQuery query({ Acceleration::KdTree, nullptr, &tree }, IntersectionMethod::Exact, iso);
  HitQuery maskedQuery = query;
  CellBlockMasks masks(torus.view.cells());
  maskedQuery.blockMasks = &masks;
  const TypedVolume<float> typed(torus.view);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  std::int64_t maskedCells = 0, walkedCells = 0;
  for (int packet = 0; packet < 200; ++packet)
  {
    const glm::dvec3 origin = torus.view.boundsMin() - glm::dvec3(0.3 + 0.001 * packet, 0.41, 0.27);
    const glm::dvec3 centre = glm::normalize(0.5 * (torus.view.boundsMin() + torus.view.boundsMax()) - origin +
      glm::dvec3(0.3 * std::sin(packet), 0.2 * std::cos(packet), 0.0));
    IndexRay rays[MaxPacketRays];
    for (int r = 0; r < MaxPacketRays; ++r)
    {
      Ray world;
      world.origin = origin;
      world.direction = glm::normalize(centre + glm::dvec3(jitter(rng), jitter(rng), jitter(rng)));
      rays[r] = IndexRay(world, torus.view);
    }
    // The hits' arrays start as left-overs of another frame: a miss's entry is not written.
    Hit stale;
    stale.found = true;
    stale.t = -1.0;
    stale.isoIndex = 7;
    stale.cell = { 1, 2, 3 };
    stale.local = glm::dvec3(0.5);
    Hit hits[MaxPacketRays], maskedHits[MaxPacketRays];
    std::fill(std::begin(hits), std::end(hits), stale);
    std::fill(std::begin(maskedHits), std::end(maskedHits), stale);
    TraversalCounters packetCounters, maskedCounters, singleCounters;
    detail::PacketRays packetRays;
    for (const IndexRay& ray : rays)
    {
      packetRays.add(ray);
    }
    detail::PacketRays maskedRays = packetRays;
    const std::uint64_t hitRays = findFirstHits(typed, torus.view.cells(), packetRays, query, packetCounters, hits);
    const std::uint64_t maskedHitRays =
      findFirstHits(typed, torus.view.cells(), maskedRays, maskedQuery, maskedCounters, maskedHits);
    for (int r = 0; r < MaxPacketRays; ++r)
    {
      const Hit single = findFirstHit(typed, torus.view.cells(), rays[r], query, singleCounters);
      const Hit expected = single.found ? single : stale;
      for (const Hit& hit : { hits[r], maskedHits[r] })
      {
        ASSERT_EQ(expected.found, hit.found) << "packet " << packet << " ray " << r;
        EXPECT_EQ(expected.t, hit.t);
        EXPECT_EQ(expected.cell, hit.cell);
        EXPECT_EQ(expected.isoIndex, hit.isoIndex);
        EXPECT_EQ(expected.local, hit.local);
      }
      EXPECT_EQ(single.found, bool(hitRays >> r & 1)) << "packet " << packet << " ray " << r;
      EXPECT_EQ(single.found, bool(maskedHitRays >> r & 1)) << "packet " << packet << " ray " << r;
    }
    EXPECT_EQ(singleCounters.intersectCalls, packetCounters.intersectCalls);
    EXPECT_EQ(singleCounters.cellsVisited, packetCounters.cellsVisited);
    EXPECT_EQ(singleCounters.intersectCalls, maskedCounters.intersectCalls);
    EXPECT_LE(maskedCounters.cellsVisited, singleCounters.cellsVisited);
    maskedCells += maskedCounters.cellsVisited;
    walkedCells += singleCounters.cellsVisited;
  }
  EXPECT_LT(maskedCells, walkedCells); // the masked leaves skip cells that cannot hold the surface
}

TEST(PacketTraversal, PacketsOfAGroupGetTheHitsTheyGetAlone)
{
  // findFirstHitsOfGroup against findFirstHits for each packet alone: groups of 1 to 16 packets
  // around neighbouring directions (as neighbouring blocks of pixels), some with a packet that
  // does not qualify or whose direction signs differ from the others' (traced alone then), each
  // ray going on behind its first crossing (as behind a translucent surface).
  const FloatVolume torus = torusDistanceVolume(33, 0.6, 0.25);
  const KdTree tree(torus.view, KdTreeOptions{});
  const std::vector<double> iso = { 0.0 };
  HitQuery query({ Acceleration::KdTree, nullptr, &tree }, IntersectionMethod::Exact, iso);
  CellBlockMasks masks(torus.view.cells());
  query.blockMasks = &masks;
  const TypedVolume<float> typed(torus.view);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  struct Crossing
  {
    int ray;
    double t;
    bool operator==(const Crossing& o) const { return ray == o.ray && t == o.t; }
  };
  // Records each crossing; a ray goes on behind its first one.
  struct Recorder
  {
    std::vector<Crossing> crossings;
    std::uint64_t onward = 0;
    bool operator()(int r, const Hit& hit, double& tMin)
    {
      crossings.push_back({ r, hit.t });
      if (onward >> r & 1)
      {
        return false;
      }
      onward |= std::uint64_t(1) << r;
      tMin = hit.t + 1e-6;
      return true;
    }
  };
  std::int64_t groupTests = 0, aloneTests = 0, crossings = 0;
  int together = 0;
  for (int trial = 0; trial < 120; ++trial)
  {
    const int sizes[4] = { 1, 2, 5, MaxGroupPackets };
    const int count = sizes[trial % 4], kind = trial / 4 % 3; // kind 1: one packet disqualified, 2: other signs
    const glm::dvec3 origin = torus.view.boundsMin() - glm::dvec3(0.3 + 0.002 * trial, 0.41, 0.27);
    const glm::dvec3 centre = glm::normalize(0.5 * (torus.view.boundsMin() + torus.view.boundsMax()) - origin +
      glm::dvec3(0.3 * std::sin(trial), 0.2 * std::cos(trial), 0.0));
    const glm::dvec3 across = glm::normalize(glm::cross(centre, glm::dvec3(0.0, 0.0, 1.0)));
    const glm::dvec3 up = glm::cross(across, centre);
    detail::PacketRays group[MaxGroupPackets], alone[MaxGroupPackets];
    for (int p = 0; p < count; ++p)
    {
      glm::dvec3 axis = centre + 0.02 * (p % 4 - 1.5) * across + 0.02 * (p / 4 - 1.5) * up; // a 4x4 grid
      if (kind == 2 && p == count - 1)
      {
        axis.x = -axis.x; // the last packet's rays go the other way along x
      }
      for (int r = 0; r < MaxPacketRays - 3 * (p % 3); ++r) // some packets partial
      {
        Ray world;
        world.origin = kind == 1 && p == count - 1 && r == 5 ? origin + glm::dvec3(1e-3) : origin;
        world.direction = glm::normalize(axis + glm::dvec3(jitter(rng), jitter(rng), jitter(rng)));
        group[p].add(IndexRay(world, torus.view));
      }
      alone[p] = group[p];
    }
    Hit groupHits[MaxGroupPackets][MaxPacketRays], aloneHits[MaxGroupPackets][MaxPacketRays];
    Hit stale; // left-overs of another frame: the misses' entries are not written
    stale.found = true;
    stale.t = -2.0;
    for (int p = 0; p < count; ++p)
    {
      std::fill_n(groupHits[p], MaxPacketRays, stale);
      std::fill_n(aloneHits[p], MaxPacketRays, stale);
    }
    Recorder groupRecorders[MaxGroupPackets], aloneRecorders[MaxGroupPackets];
    PacketGroup<Recorder> packets;
    for (; packets.count < count; ++packets.count)
    {
      const int p = packets.count;
      packets.packets[p] = { &group[p], groupHits[p], &groupRecorders[p], 0 };
    }
    TraversalCounters groupCounters, aloneCounters;
    findFirstHitsOfGroup(typed, torus.view.cells(), query, groupCounters, packets);
    std::uint64_t found[MaxGroupPackets];
    for (int p = 0; p < count; ++p)
    {
      found[p] = packets.packets[p].found;
    }
    for (int p = 0; p < count; ++p)
    {
      SCOPED_TRACE(::testing::Message() << "trial " << trial << " packet " << p);
      const std::uint64_t aloneFound =
        findFirstHits(typed, torus.view.cells(), alone[p], query, aloneCounters, aloneHits[p], aloneRecorders[p]);
      EXPECT_EQ(aloneFound, found[p]);
      EXPECT_TRUE(groupRecorders[p].crossings == aloneRecorders[p].crossings);
      crossings += std::int64_t(groupRecorders[p].crossings.size());
      for (int r = 0; r < group[p].count; ++r)
      {
        const Hit &g = groupHits[p][r], &a = aloneHits[p][r];
        ASSERT_EQ(a.found, g.found) << "ray " << r;
        EXPECT_EQ(bool(found[p] >> r & 1), g.t != -2.0) << "ray " << r; // written exactly where it hit
        EXPECT_EQ(0, std::memcmp(&a.t, &g.t, sizeof a.t));
        EXPECT_EQ(a.cell, g.cell);
        EXPECT_EQ(a.local, g.local);
        EXPECT_EQ(a.isoIndex, g.isoIndex);
        EXPECT_EQ(alone[p].tMin[r], group[p].tMin[r]); // moved behind the first crossing alike
      }
    }
    EXPECT_EQ(aloneCounters.intersectCalls, groupCounters.intersectCalls);
    EXPECT_EQ(aloneCounters.cellsVisited, groupCounters.cellsVisited);
    EXPECT_EQ(aloneCounters.volumeAccesses, groupCounters.volumeAccesses);
    if (count == 1 || kind != 0)
    {
      EXPECT_EQ(aloneCounters.rayBoxTests, groupCounters.rayBoxTests); // traced alone
    }
    else
    {
      ++together;
      groupTests += groupCounters.rayBoxTests;
      aloneTests += aloneCounters.rayBoxTests;
    }
  }
  EXPECT_EQ(together, 30);
  EXPECT_GT(crossings, 100 * 64);    // most rays cross the torus, many twice
  EXPECT_LT(groupTests, aloneTests); // one descent for the group's node tests
}

} // namespace

namespace
{
/// `count` rays from one origin fanned around +x+y-z (one sign per axis), some with later tMin
/// and finite tMax.
detail::PacketRays fannedPacket(int count)
{
  std::mt19937 rng(11 + count);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  detail::PacketRays packet;
  for (int r = 0; r < count; ++r)
  {
    Ray world;
    world.origin = glm::dvec3(-3.3, -2.7, 9.4);
    world.direction = glm::normalize(glm::dvec3(1.0 + unit(rng), 0.5 + unit(rng), -1.0 - unit(rng)));
    world.tMin = r % 3 == 0 ? 2.0 * unit(rng) : 0.0;
    world.tMax = r % 4 == 0 ? 5.0 + unit(rng) : Infinity;
    packet.add(IndexRay(world, glm::dvec3(0.0), glm::dvec3(1.0, 2.0, 0.5)));
  }
  return packet;
}

/// packetBounds as the traversal calls it (the widest lanes this CPU runs), and each width.
struct DispatchedBounds
{
  static bool of(detail::PacketRays& rays, detail::PacketBounds& bounds) { return detail::packetBounds(rays, bounds); }
};
template<class L>
struct BoundsInLanes
{
  static bool of(detail::PacketRays& rays, detail::PacketBounds& bounds)
  {
    return detail::packetBoundsIn<L>(rays, bounds);
  }
};

template<class B>
class PacketBounds : public ::testing::Test
{
};
using BoundsWidths = ::testing::Types<DispatchedBounds, BoundsInLanes<detail::Lanes2>, BoundsInLanes<detail::Lanes4>>;
TYPED_TEST_SUITE(PacketBounds, BoundsWidths);

TYPED_TEST(PacketBounds, BoundsAreTheRaysOwnExtremes)
{
  for (int count : { 1, 2, 3, 17, 63, 64 })
  {
    detail::PacketRays packet = fannedPacket(count);
    detail::PacketBounds bounds;
    ASSERT_TRUE(TypeParam::of(packet, bounds)) << count;
    glm::dvec3 low(Infinity), high(-Infinity);
    double tMinLow = Infinity, tMaxHigh = -Infinity;
    for (int r = 0; r < count; ++r)
    {
      const IndexRay ray = packet.ray(r);
      low = glm::min(low, ray.inverseDirection);
      high = glm::max(high, ray.inverseDirection);
      tMinLow = std::min(tMinLow, ray.tMin);
      tMaxHigh = std::max(tMaxHigh, ray.tMax);
    }
    EXPECT_EQ(low, bounds.inverseLow) << count;
    EXPECT_EQ(high, bounds.inverseHigh) << count;
    EXPECT_EQ(tMinLow, bounds.tMinLow) << count;
    EXPECT_EQ(tMaxHigh, bounds.tMaxHigh) << count;
    EXPECT_EQ(packet.ray(0).origin, bounds.origin);
    EXPECT_TRUE(bounds.positive[0] && bounds.positive[1] && !bounds.positive[2]);
    for (int r = count; r < MaxPacketRays; ++r)
    {
      EXPECT_GT(packet.tMin[r], packet.tMax[r]) << "padding ray " << r << " has an empty interval";
    }
  }
}

TYPED_TEST(PacketBounds, EveryBrokenConditionOfOneRayDisqualifiesThePacket)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::pair<const char*, std::function<void(detail::PacketRays&, int)>>> breaks = {
    { "another origin", [](detail::PacketRays& p, int r) { p.origin[1][r] += 1e-9; } },
    { "a NaN origin", [&](detail::PacketRays& p, int r) { p.origin[2][r] = nan; } },
    { "a direction of the other sign", [](detail::PacketRays& p, int r) { p.direction[2][r] = -p.direction[2][r]; } },
    { "a zero direction", [](detail::PacketRays& p, int r) { p.direction[0][r] = 0.0; } },
    { "an infinite direction", [](detail::PacketRays& p, int r) { p.direction[1][r] = Infinity; } },
    { "a NaN direction", [&](detail::PacketRays& p, int r) { p.direction[0][r] = nan; } },
    { "an infinite inverse", [](detail::PacketRays& p, int r) { p.inverse[2][r] = -Infinity; } },
    { "a NaN inverse", [&](detail::PacketRays& p, int r) { p.inverse[1][r] = nan; } },
    { "a negative tMin", [](detail::PacketRays& p, int r) { p.tMin[r] = -1e-300; } },
    { "an infinite tMin", [](detail::PacketRays& p, int r) { p.tMin[r] = p.tMax[r] = Infinity; } },
    { "a NaN tMin", [&](detail::PacketRays& p, int r) { p.tMin[r] = nan; } },
    { "tMin after tMax", [](detail::PacketRays& p, int r) { p.tMax[r] = p.tMin[r] - 1e-3; } },
    { "a NaN tMax", [&](detail::PacketRays& p, int r) { p.tMax[r] = nan; } },
  };
  for (const auto& [what, breakRay] : breaks)
  {
    for (int r : { 0, 1, 30, 62 })
    {
      detail::PacketRays packet = fannedPacket(63);
      detail::PacketBounds bounds;
      breakRay(packet, r);
      EXPECT_FALSE(TypeParam::of(packet, bounds)) << what << ", ray " << r;
    }
  }
  // The shared origin on a plane of the grid (a split plane or box face may pass through it).
  detail::PacketRays onPlane = fannedPacket(8);
  for (int r = 0; r < 8; ++r)
  {
    onPlane.origin[0][r] = -3.0;
  }
  detail::PacketBounds bounds;
  EXPECT_FALSE(TypeParam::of(onPlane, bounds));
}
} // namespace

namespace
{
/// PacketRays::clip as the traversal calls it, and each width.
struct DispatchedClip
{
  static std::uint64_t of(const detail::PacketRays& rays, const detail::PacketBounds& bounds, const CellBox& box,
    std::uint64_t which, double* t0, double* t1)
  {
    return rays.clip(bounds, box, which, t0, t1);
  }
};
template<class L>
struct ClipInLanes
{
  static std::uint64_t of(const detail::PacketRays& rays, const detail::PacketBounds& bounds, const CellBox& box,
    std::uint64_t which, double* t0, double* t1)
  {
    return detail::clipRaysIn<L>(rays, bounds, box, which, t0, t1);
  }
};

template<class C>
class PacketClip : public ::testing::Test
{
};
using ClipWidths = ::testing::Types<DispatchedClip, ClipInLanes<detail::Lanes2>, ClipInLanes<detail::Lanes4>>;
TYPED_TEST_SUITE(PacketClip, ClipWidths);

TYPED_TEST(PacketClip, EachRaysIntervalIsItsOwnSlabTestToTheLastBit)
{
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> corner(-6, 12), size(1, 9);
  int inside = 0, outside = 0;
  for (int count : { 2, 37, 64 })
  {
    detail::PacketRays packet = fannedPacket(count);
    detail::PacketBounds bounds;
    ASSERT_TRUE(detail::packetBounds(packet, bounds));
    for (int trial = 0; trial < 300; ++trial)
    {
      CellBox box;
      for (int a = 0; a < 3; ++a)
      {
        box.lo[a] = corner(rng);
        box.hi[a] = box.lo[a] + size(rng);
      }
      // Every ray, or a random set of them (the others neither reported nor needed).
      const std::uint64_t which = trial % 2 ? ~0ull : (std::uint64_t(rng()) << 32 | rng());
      double t0[MaxPacketRays], t1[MaxPacketRays];
      const std::uint64_t meets = TypeParam::of(packet, bounds, box, which, t0, t1);
      for (int r = 0; r < MaxPacketRays; ++r)
      {
        const bool in = meets >> r & 1;
        if (r >= count || !(which >> r & 1))
        {
          EXPECT_FALSE(in) << "padding ray or one not asked for: " << r;
          continue;
        }
        const IndexRay ray = packet.ray(r);
        double near = ray.tMin, far = ray.tMax;
        ASSERT_EQ(clipToCellBox(ray, box, near, far), in) << "ray " << r << " trial " << trial;
        (in ? inside : outside) += 1;
        if (in)
        {
          EXPECT_EQ(near, t0[r]);
          EXPECT_EQ(far, t1[r]);
        }
      }
    }
  }
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside, 1000);
}
} // namespace

namespace
{
/// PacketRays::assign as the tracer calls it, and each width.
struct DispatchedAssign
{
  static void of(detail::PacketRays& rays, const RaysByComponent& world, int n, const glm::dvec3& origin,
    const glm::dvec3& inverseSpacing)
  {
    rays.assign(world, n, origin, inverseSpacing);
  }
};
template<class L>
struct AssignInLanes
{
  static void of(detail::PacketRays& rays, const RaysByComponent& world, int n, const glm::dvec3& origin,
    const glm::dvec3& inverseSpacing)
  {
    detail::assignRaysIn<L>(rays, world, n, origin, inverseSpacing);
  }
};

template<class A>
class PacketAssign : public ::testing::Test
{
};
using AssignWidths = ::testing::Types<DispatchedAssign, AssignInLanes<detail::Lanes2>, AssignInLanes<detail::Lanes4>>;
TYPED_TEST_SUITE(PacketAssign, AssignWidths);

TYPED_TEST(PacketAssign, EachRayIsItsIndexRayToTheLastBit)
{
  // World rays with directions of both signs, and components of +0 and -0 (their inverse is
  // +inf, as IndexRay makes it), for every count 1..64.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const glm::dvec3 origin(-2.5, 0.75, 3.0), inverseSpacing(1.0 / 0.7, 2.0, 1.0 / 1.3);
  int zeros = 0;
  for (int n = 1; n <= MaxPacketRays; ++n)
  {
    RaysByComponent world;
    for (int r = 0; r < n; ++r)
    {
      Ray ray;
      ray.origin = glm::dvec3(10.0 * unit(rng), 10.0 * unit(rng), 10.0 * unit(rng));
      ray.direction = glm::dvec3(unit(rng), unit(rng), unit(rng));
      if ((r + n) % 5 == 0)
      {
        ray.direction[(r + n) % 3] = (r % 2 ? -0.0 : 0.0);
        ++zeros;
      }
      world.set(r, ray);
    }
    detail::PacketRays packet;
    packet.count = 17; // assign replaces what was there
    TypeParam::of(packet, world, n, origin, inverseSpacing);
    ASSERT_EQ(packet.count, n);
    for (int r = 0; r < n; ++r)
    {
      const IndexRay expected(world.ray(r), origin, inverseSpacing), got = packet.ray(r);
      for (int a = 0; a < 3; ++a)
      {
        ASSERT_EQ(std::memcmp(&expected.origin[a], &got.origin[a], sizeof(double)), 0) << "ray " << r << " of " << n;
        ASSERT_EQ(std::memcmp(&expected.direction[a], &got.direction[a], sizeof(double)), 0)
          << "ray " << r << " of " << n;
        ASSERT_EQ(std::memcmp(&expected.inverseDirection[a], &got.inverseDirection[a], sizeof(double)), 0)
          << "ray " << r << " of " << n << " axis " << a;
      }
      EXPECT_EQ(got.tMin, 0.0);
      EXPECT_EQ(got.tMax, Infinity);
    }
  }
  EXPECT_GT(zeros, 100);
}
} // namespace
