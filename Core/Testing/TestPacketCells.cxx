// The lane walk of a block for a whole packet (PacketCells.h) against one ray at a time: for
// each ray the crossings that intersectExact finds on CellTester's clipped interval in the cells
// of walkMaskedCells, with the same cells, [tIn, tOut], order and roots to the last bit, and
// CellTester's counts; the roots in lanes (firstRootsOfCubicsIn) against firstRootOfCubic; for
// the lanes the CPU picks and for each width.
#include "KernelsPerIsa.h"
#include "TestVolumes.h"

#include "kernels/PacketCells.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <iostream>
#include <optional>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace
{
using namespace isokd;
using Crossing = std::tuple<CellIndex, double, double, double>; ///< cell, tIn, tOut, s

/// CellTester's visit of cell c by `ray` over [tIn, tOut] with the exact method for one
/// iso-value: the crossing at s, if any, and its counts.
void scalarVisit(const TypedVolume<double>& volume, const IndexRay& ray, const CellIndex& c, double tIn, double tOut,
  double iso, TraversalCounters& counters, std::vector<Crossing>& crossings)
{
  ++counters.cellsVisited;
  counters.volumeAccesses += 8;
  const double from = tIn > ray.tMin ? tIn : ray.tMin, to = tOut < ray.tMax ? tOut : ray.tMax;
  if (from > to)
  {
    return;
  }
  ++counters.intersectCalls;
  double corners[8];
  volume.loadCorners(c[0], c[1], c[2], corners);
  const glm::dvec3 cellOrigin(c[0], c[1], c[2]);
  const glm::dvec3 a = ray.at(from) - cellOrigin;
  const double s = intersectExact(corners, a, ray.at(to) - cellOrigin - a, iso);
  if (s >= 0.0)
  {
    crossings.emplace_back(c, tIn, tOut, s);
  }
}

/// The lane walk as the traversal calls it (the widest lanes this CPU runs), and each width.
struct Dispatched
{
  template<class... Arguments>
  static void walk(Arguments&&... arguments)
  {
    detail::walkBlockCells(std::forward<Arguments>(arguments)...);
  }
};
template<class L>
struct InLanes
{
  template<class... Arguments>
  static void walk(Arguments&&... arguments)
  {
    detail::walkBlockCellsIn<L>(std::forward<Arguments>(arguments)...);
  }
};

/// storeKept and storeKeptLanes of L as built here (the generic loop).
template<class L>
void storeKeptWith(double* to, int* lanes, const double* from, unsigned kept)
{
  typename L::Values v;
  std::memcpy(&v, from, sizeof v);
  detail::storeKept<L>(to, v, kept);
  detail::storeKeptLanes<L>(lanes, 100, kept);
}

TEST(PacketCellsLanes, KeptLanesGoToTheFrontInOrder)
{
  // Each width's storeKept: the generic loop (2, 4 and 8 lanes) and the one-instruction forms
  // of the AVX2 (vpermd) and AVX-512 (compressing store) kernels where the CPU runs them.
  using Store = void (*)(double*, int*, const double*, unsigned);
  std::vector<std::tuple<std::string, int, Store>> widths = { { "Lanes2", 2, &storeKeptWith<detail::Lanes2> },
    { "Lanes4", 4, &storeKeptWith<detail::Lanes4> }, { "Lanes8", 8, &storeKeptWith<detail::Lanes8> } };
#if defined(ISOKD_X86_KERNELS)
  for (const auto& [isa, store, lanes] :
    { std::tuple<InstructionSet, Store, int>(InstructionSet::Avx2, &isokd::testing::avx2::storeKept, 4),
      std::tuple<InstructionSet, Store, int>(InstructionSet::Avx512, &isokd::testing::avx512::storeKept, 8) })
  {
    if (widestInstructionSet() >= isa)
    {
      widths.emplace_back(std::string(nameOf(isa)) + " kernel", lanes, store);
    }
    else
    {
      std::cout << "no " << labelOf(isa) << " on this CPU: its kernel's storeKept is not checked\n";
    }
  }
#endif
  const double values[8] = { 1.5, -0.0, 7.25, 1e300, -3.0, 0.5, -1e-300, 42.0 };
  for (const auto& [name, count, store] : widths)
  {
    for (unsigned kept = 0; kept < (1u << count); ++kept)
    {
      double expected[8], got[8];
      int gotLanes[8];
      std::vector<int> expectedLanes;
      int n = 0;
      for (int lane = 0; lane < count; ++lane)
      {
        if (kept & (1u << lane))
        {
          expected[n++] = values[lane];
          expectedLanes.push_back(100 + lane);
        }
      }
      store(got, gotLanes, values, kept);
      EXPECT_EQ(0, std::memcmp(expected, got, n * sizeof(double))) << name << " kept " << kept;
      EXPECT_EQ(expectedLanes, std::vector<int>(gotLanes, gotLanes + n)) << name << " kept " << kept;
    }
  }
}

template<class W>
class PacketCells : public ::testing::Test
{
};
using Walks = ::testing::Types<Dispatched, InLanes<detail::Lanes2>, InLanes<detail::Lanes4>>;
TYPED_TEST_SUITE(PacketCells, Walks);

/// A random packet walking a random part of a block with random cells marked, as the packet
/// traversal hands it to the lane walk.
struct RandomPacketInBlock
{
  CellIndex origin;
  CellBox part;
  std::uint64_t mask;
  std::vector<IndexRay> rays;
  detail::PacketRays packet;
  detail::PacketBounds bounds;
  double t0[MaxPacketRays], t1[MaxPacketRays]; ///< the rays' intervals in the part
  std::uint64_t entering;                      ///< the rays that enter it
  double iso;

  /// A new one from `rng`; false when its directions crossed an axis (not a packet).
  bool draw(std::mt19937& rng)
  {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    // A block of cells [4b, 4b + 4) and a random part of it, every cell marked or not.
    origin = { 4 * int(unit(rng) * 3), 4 * int(unit(rng) * 3), 4 * int(unit(rng) * 3) };
    for (int a = 0; a < 3; ++a)
    {
      part.lo[a] = origin[a] + int(unit(rng) * 4);
      part.hi[a] = part.lo[a] + 1 + int(unit(rng) * (origin[a] + 4 - part.lo[a]));
    }
    mask = (std::uint64_t(rng()) << 32 | rng()) & blockCells(origin, part);
    // A packet from one origin outside the block, directions of one octant around a random one.
    glm::dvec3 from, along;
    for (int a = 0; a < 3; ++a)
    {
      from[a] = origin[a] + (unit(rng) < 0.5 ? -3.0 - 5.0 * unit(rng) : 7.0 + 5.0 * unit(rng)) + 0.37;
      along[a] = origin[a] + 2.0 - from[a];
    }
    rays.clear();
    const int count = 2 + int(unit(rng) * 63);
    for (int r = 0; r < count; ++r)
    {
      Ray world;
      world.origin = from;
      world.direction = glm::normalize(along + glm::dvec3(unit(rng), unit(rng), unit(rng)) * 3.0 - 1.5);
      // Some rays start or stop inside the block (opaque geometry, a translucent layer behind).
      world.tMin = unit(rng) < 0.3 ? 3.0 + 6.0 * unit(rng) : 0.0;
      world.tMax = unit(rng) < 0.3 ? world.tMin + 4.0 * unit(rng) : Infinity;
      rays.emplace_back(world, glm::dvec3(0.0), glm::dvec3(1.0));
    }
    packet.count = 0;
    for (const IndexRay& ray : rays)
    {
      packet.add(ray);
    }
    if (!detail::packetBounds(packet, bounds))
    {
      return false;
    }
    entering = packet.clip(bounds, part, count == 64 ? ~0ull : (1ull << count) - 1, t0, t1);
    iso = 0.4 + 0.2 * unit(rng);
    return true;
  }
};

TYPED_TEST(PacketCells, EachRayGetsTheCrossingsAndCountsOfItsOwnWalk)
{
  const auto v = isokd::testing::randomVolume<double>({ 13, 13, 13 }, 5);
  const TypedVolume<double> volume(v.view);
  std::mt19937 rng(3);
  RandomPacketInBlock p;
  TraversalCounters lanes, scalar;
  int crossings = 0;
  for (int trial = 0; trial < 3000; ++trial)
  {
    if (!p.draw(rng))
    {
      continue;
    }
    const int count = int(p.rays.size());
    const BlockPart block(p.origin, p.part, p.bounds.origin);
    std::vector<std::vector<Crossing>> byLanes(count), byRay(count);
    std::uint64_t entering = p.entering;
    TypeParam::walk(volume, detail::PacketInBlock{ block, p.bounds, p.packet, p.t0, p.t1, p.iso }, p.mask, entering,
      lanes,
      [&](int r, const CellIndex& c, double tIn, double tOut, double s)
      {
        byLanes[r].emplace_back(c, tIn, tOut, s);
        return false;
      });
    for (std::uint64_t m = p.entering; m; m &= m - 1)
    {
      const int r = __builtin_ctzll(m);
      walkMaskedCells(p.rays[r], block, p.t0[r], p.t1[r], p.mask,
        [&](const CellIndex& c, double tIn, double tOut)
        {
          scalarVisit(volume, p.rays[r], c, tIn, tOut, p.iso, scalar, byRay[r]);
          return false;
        });
    }
    for (int r = 0; r < count; ++r)
    {
      // Bit for bit: the tuples compare the doubles with ==, and no root here is -0.
      ASSERT_EQ(byRay[r], byLanes[r]) << "trial " << trial << " ray " << r;
      crossings += int(byRay[r].size());
    }
    ASSERT_EQ(scalar.cellsVisited, lanes.cellsVisited) << "trial " << trial;
    ASSERT_EQ(scalar.volumeAccesses, lanes.volumeAccesses) << "trial " << trial;
    ASSERT_EQ(scalar.intersectCalls, lanes.intersectCalls) << "trial " << trial;
  }
  EXPECT_GT(scalar.cellsVisited, 20000);
  EXPECT_GT(scalar.intersectCalls, 15000);
  EXPECT_GT(crossings, 2000);
  EXPECT_EQ(lanes.rayBoxTests, 0);
}

/// Where a ray goes on behind its crossing at s of the clipped [tIn, tOut] (`ray`: its tMin and
/// tMax), as translucent surfaces make it: `step` behind the crossing; nothing when that leaves
/// the ray.
std::optional<double> onwardFrom(const IndexRay& ray, double tIn, double tOut, double s, double step)
{
  const double from = tIn > ray.tMin ? tIn : ray.tMin, to = tOut < ray.tMax ? tOut : ray.tMax;
  const double t = from + s * (to - from) + step;
  return t <= ray.tMax ? std::optional(t) : std::nullopt;
}

TYPED_TEST(PacketCells, RaysGoingOnBehindCrossingsGetTheCrossingsOfTheirWalksFromThere)
{
  // Translucent surfaces: behind each crossing a ray goes on in the same lane walk (`visit`
  // moves its t0 and tMin on), and gets the crossings and counts that walkMaskedCells gives it
  // walked again from there after each crossing, as the traversal did before: second roots in
  // the crossing's cell too, found when the walk tests that cell again. A short step behind
  // each crossing finds second roots in its cell; a long one often leaves that cell and the thin
  // cells behind it, which the narrowed slabs drop as walkMaskedCells does.
  const auto v = isokd::testing::randomVolume<double>({ 13, 13, 13 }, 9);
  const TypedVolume<double> volume(v.view);
  std::mt19937 rng(11);
  RandomPacketInBlock p;
  TraversalCounters lanes, scalar;
  int crossings = 0, sameCellAgain = 0, leftTheCell = 0;
  for (int trial = 0; trial < 6000; ++trial)
  {
    const double step = trial % 2 ? 0.3 : 1e-6;
    if (!p.draw(rng))
    {
      continue;
    }
    const int count = int(p.rays.size());
    const BlockPart block(p.origin, p.part, p.bounds.origin);
    std::vector<std::vector<Crossing>> byLanes(count), byRay(count);
    // The scalar walks first: the lane walk moves the packet's intervals and tMin on.
    for (std::uint64_t m = p.entering; m; m &= m - 1)
    {
      const int r = __builtin_ctzll(m);
      IndexRay ray = p.rays[r];
      double t0 = p.t0[r];
      for (;;)
      {
        const std::size_t before = byRay[r].size();
        walkMaskedCells(ray, block, t0, p.t1[r], p.mask,
          [&](const CellIndex& c, double tIn, double tOut)
          {
            scalarVisit(volume, ray, c, tIn, tOut, p.iso, scalar, byRay[r]);
            return byRay[r].size() > before;
          });
        if (byRay[r].size() == before)
        {
          break;
        }
        const auto& [c, tIn, tOut, s] = byRay[r].back();
        const std::optional<double> onward = onwardFrom(ray, tIn, tOut, s, step);
        leftTheCell += onward && *onward > tOut;
        if (!onward)
        {
          break;
        }
        ray.tMin = *onward;
        t0 = std::max(t0, *onward);
        if (t0 > p.t1[r])
        {
          break;
        }
      }
    }
    std::uint64_t entering = p.entering;
    const auto goesOn = [&](int r, double tIn, double tOut, double s)
    {
      const std::optional<double> onward = onwardFrom(p.packet.ray(r), tIn, tOut, s, step);
      if (onward)
      {
        p.packet.tMin[r] = *onward;
        p.t0[r] = std::max(p.t0[r], *onward);
      }
      if (!onward || p.t0[r] > p.t1[r])
      {
        entering &= ~(std::uint64_t(1) << r);
        return false;
      }
      return true;
    };
    TypeParam::walk(volume, detail::PacketInBlock{ block, p.bounds, p.packet, p.t0, p.t1, p.iso }, p.mask, entering,
      lanes,
      [&](int r, const CellIndex& c, double tIn, double tOut, double s)
      {
        sameCellAgain += !byLanes[r].empty() && std::get<0>(byLanes[r].back()) == c;
        byLanes[r].emplace_back(c, tIn, tOut, s);
        return goesOn(r, tIn, tOut, s);
      });
    for (int r = 0; r < count; ++r)
    {
      ASSERT_EQ(byRay[r], byLanes[r]) << "trial " << trial << " ray " << r;
      crossings += int(byRay[r].size());
    }
    ASSERT_EQ(scalar.cellsVisited, lanes.cellsVisited) << "trial " << trial;
    ASSERT_EQ(scalar.intersectCalls, lanes.intersectCalls) << "trial " << trial;
  }
  EXPECT_GT(crossings, 4000);
  EXPECT_GT(sameCellAgain, 50) << "second roots in one cell";
  EXPECT_GT(leftTheCell, 500) << "rays going on from beyond their crossing's cell";
}

TYPED_TEST(PacketCells, RaysClearedByTheVisitSeeNoMoreCells)
{
  // Rays along +x through a row of four marked cells that each hold a crossing (the field
  // alternates 0, 1 along x): each ray stops at its first cell, so the walk gives each ray
  // exactly one crossing, in the nearest cell.
  isokd::testing::OwnedVolume<double> v({ 9, 9, 9 });
  for (int k = 0; k < 9; ++k)
  {
    for (int j = 0; j < 9; ++j)
    {
      for (int i = 0; i < 9; ++i)
      {
        v.at(i, j, k) = i % 2;
      }
    }
  }
  const TypedVolume<double> volume(v.view);
  std::vector<IndexRay> rays;
  for (int r = 0; r < 6; ++r)
  {
    Ray world;
    world.origin = glm::dvec3(-2.5, 1.3, 1.6);
    world.direction = glm::normalize(glm::dvec3(1.0, 1e-3 * (r + 1), 2e-3));
    rays.emplace_back(world, glm::dvec3(0.0), glm::dvec3(1.0));
  }
  detail::PacketRays packet;
  for (const IndexRay& ray : rays)
  {
    packet.add(ray);
  }
  detail::PacketBounds bounds;
  ASSERT_TRUE(detail::packetBounds(packet, bounds));
  const CellBox part{ { 0, 0, 0 }, { 4, 4, 4 } };
  double t0[MaxPacketRays], t1[MaxPacketRays];
  std::uint64_t walking = packet.clip(bounds, part, 63, t0, t1);
  ASSERT_EQ(63u, walking);
  const std::uint64_t row = 0xFull << (4 * 1 + 16 * 1); // cells (0..3, 1, 1)
  const auto walk = [&](bool clear)
  {
    std::uint64_t rays = walking;
    std::vector<int> crossingsOf(6, 0);
    TraversalCounters counters;
    const BlockPart block({ 0, 0, 0 }, part, bounds.origin);
    TypeParam::walk(volume, detail::PacketInBlock{ block, bounds, packet, t0, t1, 0.5 }, row, rays, counters,
      [&](int r, const CellIndex& c, double, double, double)
      {
        EXPECT_TRUE(!clear || c[0] == 0);
        ++crossingsOf[r];
        if (clear)
        {
          rays &= ~(std::uint64_t(1) << r);
        }
        return false;
      });
    return crossingsOf;
  };
  EXPECT_EQ(std::vector<int>(6, 1), walk(true));
  EXPECT_EQ(std::vector<int>(6, 4), walk(false)) << "without clearing, each cell's crossing";
}
} // namespace
