// The definitions of KernelsPerIsa.h for the instruction set ISOKD_KERNEL_ISA names (included
// once, by KernelsAvx2.cxx or KernelsAvx512.cxx).
#include "KernelsPerIsa.h"
#include "kernels/BlockOfRays.h"
#include "kernels/Lanes.h"

#include <cstring>

namespace isokd::testing::ISOKD_KERNEL_ISA
{
void blockOfRays(const RayGenerator& rays, int x, int y, int width, int height, RaysByComponent& out)
{
  rays.blockOfRaysIn<detail::SquareLanes>(x, y, width, height, out);
}
void storeKept(double* to, int* lanes, const double* from, unsigned kept)
{
  detail::WideLanes::Values v;
  std::memcpy(&v, from, sizeof v);
  detail::storeKept<detail::WideLanes>(to, v, kept);
  detail::storeKeptLanes<detail::WideLanes>(lanes, 100, kept);
}
int lanes()
{
  return detail::WideLanes::count;
}
} // namespace isokd::testing::ISOKD_KERNEL_ISA
