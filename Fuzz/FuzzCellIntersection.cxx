// Fuzz target: the four cell intersection methods on arbitrary corners, ray segment and
// iso-value. Each must return a fraction in [0, 1] or a miss, never crash or trap (UBSan); where
// the reference root finder is decisive (it finds a hit and the ray is not grazing), Exact must
// agree with it on whether there is a hit.
#include "FuzzInput.h"

#include "kernels/CellIntersection.h"
#include "kernels/ReferenceIntersector.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  isokd::fuzz::FuzzInput in(data, size);
  double corners[8];
  bool finite = true;
  double lo = INFINITY, hi = -INFINITY;
  for (double& c : corners)
  {
    c = double(in.take<float>()); // float-range values: the volume types IsoKD reads
    finite = finite && std::isfinite(c);
    lo = std::fmin(lo, c);
    hi = std::fmax(hi, c);
  }
  glm::dvec3 a, b;
  for (int k = 0; k < 3; ++k)
  {
    a[k] = double(in.take<std::uint16_t>()) / 65535.0; // entry point inside the cell
  }
  for (int k = 0; k < 3; ++k)
  {
    b[k] = double(in.take<std::uint16_t>()) / 65535.0 - a[k]; // exit point inside the cell
  }
  const double iso = lo + (hi - lo) * (double(in.take<std::uint16_t>()) / 65535.0);
  if (!finite || !std::isfinite(iso) || !(lo <= iso && iso <= hi))
  {
    return 0; // the callers only test finite cells whose range holds the iso-value
  }
  for (auto method : { isokd::IntersectionMethod::Exact, isokd::IntersectionMethod::Neubauer,
         isokd::IntersectionMethod::Linear, isokd::IntersectionMethod::Midpoint })
  {
    const double s = isokd::intersectCell(method, corners, a, b, iso);
    if (!(s == isokd::NoHit || (s >= 0.0 && s <= 1.0)))
    {
      std::abort();
    }
  }
  // The reference on a one-cell volume along the same segment.
  float scalars[8];
  for (int n = 0; n < 8; ++n)
  {
    scalars[n] = float(corners[n]);
  }
  isokd::VolumeView volume;
  volume.scalars = scalars;
  volume.type = isokd::ScalarType::Float32;
  volume.dimensions = { 2, 2, 2 };
  isokd::Ray ray;
  ray.origin = a;
  ray.direction = b;
  ray.tMin = 0.0;
  ray.tMax = 1.0;
  if (glm::dot(b, b) < 1e-12)
  {
    return 0;
  }
  const isokd::ReferenceHit reference =
    isokd::referenceFirstHit(volume, isokd::IndexRay(ray, volume), &iso, 1, hi - lo > 0.0 ? hi - lo : 1.0);
  const double exact = isokd::intersectExact(corners, a, b, iso);
  if (reference.found && !reference.grazing && exact == isokd::NoHit)
  {
    std::abort(); // the reference found a clear crossing that Exact missed
  }
  return 0;
}
