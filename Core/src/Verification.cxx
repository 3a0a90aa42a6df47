// Random-ray verification of every method x accelerator against the reference.
#include "isokd/Verification.h"

#include "isokd/Threads.h"
#include "kernels/FirstHit.h"
#include "kernels/ReferenceIntersector.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <omp.h>

namespace isokd
{

namespace
{
/// splitmix64: a tiny counter-based generator, so ray n is the same for any thread count.
std::uint64_t mix(std::uint64_t x)
{
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
double uniform(std::uint64_t& state)
{
  state = mix(state);
  return double(state >> 11) * 0x1.0p-53;
}
} // namespace

Ray randomRayThroughVolume(const VolumeView& volume, std::uint64_t seed, std::int64_t n)
{
  std::uint64_t state = mix(seed * 0x100000001b3ull + std::uint64_t(n));
  const glm::dvec3 lo = volume.boundsMin(), hi = volume.boundsMax();
  const glm::dvec3 center = 0.5 * (lo + hi);
  const double radius = 0.5 * glm::length(hi - lo);
  // Uniform direction on the sphere (Archimedes: uniform z and azimuth).
  const double z = 2.0 * uniform(state) - 1.0, phi = 2.0 * M_PI * uniform(state);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  const glm::dvec3 origin = center + 1.5 * radius * glm::dvec3(r * std::cos(phi), r * std::sin(phi), z);
  const glm::dvec3 target = lo + (hi - lo) * glm::dvec3(uniform(state), uniform(state), uniform(state));
  Ray ray;
  ray.origin = origin;
  ray.direction = glm::normalize(target - origin);
  return ray;
}

namespace
{
/// The report with no ray counted yet: one entry per method, one per accelerator in each.
VerifyReport emptyReport(const VerifyOptions& options)
{
  VerifyReport report;
  report.rays = options.rays;
  for (IntersectionMethod m : options.methods)
  {
    MethodVerification v;
    v.method = m;
    v.rays = options.rays;
    v.perAcceleration.resize(options.accelerations.size());
    report.methods.push_back(v);
  }
  return report;
}

/// Counts a method's hit against the reference's in `counts`; true when they disagree.
bool countMismatch(
  const Hit& hit, const ReferenceHit& reference, double cellsPerT, double tolerance, MismatchCounts& counts)
{
  if (hit.found && !reference.found)
  {
    ++counts.falseHits;
  }
  else if (!hit.found && reference.found)
  {
    ++counts.misses;
  }
  else if (hit.found && std::fabs(hit.t - reference.t) * cellsPerT > tolerance)
  {
    ++counts.wrongDistance;
  }
  else
  {
    return false;
  }
  return true;
}

/// Adds the mismatch tallies of `from` (one thread's) to `to`.
void addTallies(VerifyReport& to, const VerifyReport& from)
{
  to.referenceHits += from.referenceHits;
  to.grazingRays += from.grazingRays;
  for (std::size_t m = 0; m < to.methods.size(); ++m)
  {
    to.methods[m].mismatches += from.methods[m].mismatches;
    to.methods[m].grazing += from.methods[m].grazing;
    for (std::size_t a = 0; a < to.methods[m].perAcceleration.size(); ++a)
    {
      MismatchCounts& sum = to.methods[m].perAcceleration[a];
      const MismatchCounts& part = from.methods[m].perAcceleration[a];
      sum.misses += part.misses;
      sum.falseHits += part.falseHits;
      sum.wrongDistance += part.wrongDistance;
    }
  }
}

/// What verifyFirstHits checks for each ray, for one scalar type: the reference hit, then every
/// method on every accelerator (queries[m * accelerators + a]), tallied in `tally`.
template<class T>
struct RayVerifier
{
  const VolumeView& volume;
  const TypedVolume<T> typed;
  const std::vector<double>& isoValues;
  const std::vector<HitQuery>& queries;
  const VerifyOptions& options;
  const double valueRange;
  const CellBox cells = volume.cells();

  void verify(std::int64_t n, VerifyReport& tally) const
  {
    const IndexRay ray(randomRayThroughVolume(volume, options.seed, n), volume);
    const ReferenceHit reference =
      referenceFirstHit(volume, ray, isoValues.data(), int(isoValues.size()), valueRange, options.grazingFraction);
    tally.referenceHits += reference.found;
    tally.grazingRays += reference.grazing;
    const double cellsPerT = glm::length(ray.direction);
    const std::size_t accelerators = options.accelerations.size();
    for (std::size_t m = 0; m < options.methods.size(); ++m)
    {
      bool disagree = false;
      for (std::size_t a = 0; a < accelerators; ++a)
      {
        TraversalCounters counters;
        const Hit hit = findFirstHit(typed, cells, ray, queries[m * accelerators + a], counters);
        disagree |= countMismatch(hit, reference, cellsPerT, options.tolerance, tally.methods[m].perAcceleration[a]);
      }
      if (disagree)
      {
        ++(reference.grazing ? tally.methods[m].grazing : tally.methods[m].mismatches);
      }
    }
  }
};
} // namespace

VerifyReport verifyFirstHits(const VolumeView& volume, const std::vector<double>& isoValues, const MacroCellGrid& grid,
  const KdTree& tree, const VerifyOptions& options)
{
  volume.validate();
  if (isoValues.empty())
  {
    throw InvalidInput("no iso-value given");
  }
  if (options.rays < 0)
  {
    throw InvalidInput("the number of rays must not be negative");
  }
  // One query per method and accelerator, built once: queries[m * accelerators + a].
  std::vector<HitQuery> queries;
  for (const IntersectionMethod method : options.methods)
  {
    for (const Acceleration acceleration : options.accelerations)
    {
      queries.emplace_back(Accelerator{ acceleration, &grid, &tree }, method, isoValues);
    }
  }
  const double valueRange = computeValueRange(volume, options.threads).width();
  VerifyReport report = emptyReport(options);
  std::atomic<std::int64_t> done{ 0 };
  dispatchScalarType(volume.type,
    [&](auto tag)
    {
      const RayVerifier<decltype(tag)> verifier{ volume, TypedVolume<decltype(tag)>(volume), isoValues, queries,
        options, valueRange };
#pragma omp parallel num_threads(resolveThreads(options.threads))
      {
        VerifyReport local = emptyReport(options); // this thread's tallies (integer sums: any order)
#pragma omp for schedule(dynamic, 256) nowait
        for (std::int64_t n = 0; n < options.rays; ++n)
        {
          verifier.verify(n, local);
          const std::int64_t count = ++done;
          if (options.progress && omp_get_thread_num() == 0 && count % 4096 == 0)
          {
            options.progress(double(count) / double(options.rays));
          }
        }
#pragma omp critical
        addTallies(report, local);
      }
    });
  return report;
}

} // namespace isokd
