// Verification of the fast first-hit paths against the reference: N seeded random rays
// through the volume, each traced with every intersection method on every accelerator and
// compared with referenceFirstHit. A mismatch is a hit where the reference misses, a miss
// where it hits, or a first-hit distance off by more than `tolerance` cell widths; rays the
// reference flags as grazing are counted apart (see ReferenceIntersector.h).
#pragma once

#include "isokd/KdTree.h"
#include "isokd/MacroCellGrid.h"
#include "isokd/Types.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace isokd
{

struct VerifyOptions
{
  std::int64_t rays = 100000;
  std::uint64_t seed = 1;
  double tolerance = 1e-3;       ///< cell widths
  double grazingFraction = 1e-6; ///< of the value range
  std::vector<IntersectionMethod> methods{ IntersectionMethod::Exact, IntersectionMethod::Neubauer,
    IntersectionMethod::Linear, IntersectionMethod::Midpoint };
  std::vector<Acceleration> accelerations{ Acceleration::KdTree, Acceleration::UniformGrid };
  int threads = 0;
  std::function<void(double)> progress;
};

struct MismatchCounts
{
  std::int64_t misses = 0;        ///< reference hits, method misses
  std::int64_t falseHits = 0;     ///< reference misses, method hits
  std::int64_t wrongDistance = 0; ///< both hit, distance off by more than the tolerance
  std::int64_t total() const { return misses + falseHits + wrongDistance; }
};

struct MethodVerification
{
  IntersectionMethod method;
  std::int64_t rays = 0;
  std::int64_t mismatches = 0;                 ///< non-grazing rays where any accelerator disagrees with the reference
  std::int64_t grazing = 0;                    ///< grazing rays where any accelerator disagrees
  std::vector<MismatchCounts> perAcceleration; ///< parallel to VerifyOptions::accelerations
};

struct VerifyReport
{
  std::int64_t rays = 0;
  std::int64_t referenceHits = 0;
  std::int64_t grazingRays = 0;
  std::vector<MethodVerification> methods;
};

/// The ray with index `n` of a seeded sequence: from a random point on a sphere around the
/// volume towards a uniformly random point inside it (world space, unit direction).
Ray randomRayThroughVolume(const VolumeView& volume, std::uint64_t seed, std::int64_t n);

VerifyReport verifyFirstHits(const VolumeView& volume, const std::vector<double>& isoValues, const MacroCellGrid& grid,
  const KdTree& tree, const VerifyOptions& options);

} // namespace isokd
