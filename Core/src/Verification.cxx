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
  const double valueRange = computeValueRange(volume, options.threads).width();
  const std::size_t methodCount = options.methods.size(), accelCount = options.accelerations.size();
  VerifyReport report;
  report.rays = options.rays;
  for (IntersectionMethod m : options.methods)
  {
    MethodVerification v;
    v.method = m;
    v.rays = options.rays;
    v.perAcceleration.resize(accelCount);
    report.methods.push_back(v);
  }
  const VerifyReport zero = report; // per-thread tallies start from this, never from `report`
  std::atomic<std::int64_t> done{ 0 };
  dispatchScalarType(volume.type,
    [&](auto tag)
    {
      const TypedVolume<decltype(tag)> typed(volume);
      const CellBox cells = volume.cells();
      // One query per method and accelerator, built once: queries[m * accelCount + a].
      std::vector<HitQuery> queries;
      for (std::size_t m = 0; m < methodCount; ++m)
      {
        for (std::size_t a = 0; a < accelCount; ++a)
        {
          queries.emplace_back(Accelerator{ options.accelerations[a], &grid, &tree }, options.methods[m], isoValues);
        }
      }
#pragma omp parallel num_threads(resolveThreads(options.threads))
      {
        // Per-thread tallies, summed in a fixed order below.
        VerifyReport local = zero;
        std::int64_t hitsHere = 0, grazingHere = 0;
#pragma omp for schedule(dynamic, 256) nowait
        for (std::int64_t n = 0; n < options.rays; ++n)
        {
          const IndexRay ray(randomRayThroughVolume(volume, options.seed, n), volume);
          const ReferenceHit reference = referenceFirstHit(
            volume, ray, isoValues.data(), int(isoValues.size()), valueRange, options.grazingFraction);
          hitsHere += reference.found;
          grazingHere += reference.grazing;
          const double cellsPerT = glm::length(ray.direction);
          for (std::size_t m = 0; m < methodCount; ++m)
          {
            bool disagree = false;
            for (std::size_t a = 0; a < accelCount; ++a)
            {
              TraversalCounters counters;
              const Hit hit = findFirstHit(typed, cells, ray, queries[m * accelCount + a], counters);
              MismatchCounts& counts = local.methods[m].perAcceleration[a];
              if (hit.found && !reference.found)
              {
                ++counts.falseHits;
                disagree = true;
              }
              else if (!hit.found && reference.found)
              {
                ++counts.misses;
                disagree = true;
              }
              else if (hit.found && std::fabs(hit.t - reference.t) * cellsPerT > options.tolerance)
              {
                ++counts.wrongDistance;
                disagree = true;
              }
            }
            if (disagree)
            {
              ++(reference.grazing ? local.methods[m].grazing : local.methods[m].mismatches);
            }
          }
          const std::int64_t count = ++done;
          if (options.progress && omp_get_thread_num() == 0 && count % 4096 == 0)
          {
            options.progress(double(count) / double(options.rays));
          }
        }
#pragma omp critical
        {
          report.referenceHits += hitsHere;
          report.grazingRays += grazingHere;
          for (std::size_t m = 0; m < methodCount; ++m)
          {
            report.methods[m].mismatches += local.methods[m].mismatches;
            report.methods[m].grazing += local.methods[m].grazing;
            for (std::size_t a = 0; a < accelCount; ++a)
            {
              MismatchCounts& to = report.methods[m].perAcceleration[a];
              const MismatchCounts& from = local.methods[m].perAcceleration[a];
              to.misses += from.misses;
              to.falseHits += from.falseHits;
              to.wrongDistance += from.wrongDistance;
            }
          }
        }
      }
    });
  return report;
}

} // namespace isokd
