// The exact method's root finding (firstRootOfCubic, CellIntersection.h) for several cubics at
// once, in the lanes of a vector: the rays of a packet that a block's cells did not reject
// (PacketCells.h).
#pragma once

#include "kernels/KernelIsa.h"

#include "kernels/CellIntersection.h"
#include "kernels/Lanes.h"

namespace isokd
{
namespace detail
{
inline namespace ISOKD_KERNEL_ISA
{
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
/// firstRootOfCubic in the lanes of L (Lanes.h), for the lanes set in `wanted` (the others get
/// any value): lane l gets firstRootOfCubic(CubicAlongRay(A[l], B[l], C[l], D[l]), zero[l]) to
/// the last bit. A cubic monotone on [0, 1] (most hits: one segment, no extrema) takes the same
/// operations in its lane, refineBracketedRoot's steps and exits as masks, until every lane is
/// done; the others are solved one at a time.
template<class L>
__attribute__((always_inline)) inline typename L::Values firstRootsOfCubicsIn(typename L::Values A,
  typename L::Values B, typename L::Values C, typename L::Values D, typename L::Values zero,
  typename L::LaneMask wanted)
{
  using Values = typename L::Values;
  using LaneMask = typename L::LaneMask;
  // firstRootOfCubic's test for a monotone cubic, and its one segment [0, 1].
  const Values qa = 3.0 * A, qb = 2.0 * B, qc = C;
  const Values scale = magnitudeOf(qa) + magnitudeOf(qb) + magnitudeOf(qc);
  const Values q0 = qc, q1 = qc + B, q2 = qa + qb + qc, clear = 1e-9 * scale;
  const LaneMask monotone =
    ((q0 > clear) & (q1 > clear) & (q2 > clear)) | ((q0 < -clear) & (q1 < -clear) & (q2 < -clear));
  const Values atStart = D, atEnd = ((A + B) + C) + D;
  const LaneMask changes = monotone & ((atEnd >= -zero) != (atStart >= -zero));
  const LaneMask startHits = changes & (magnitudeOf(atStart) <= zero);
  const LaneMask endHits = changes & ~startHits & (magnitudeOf(atEnd) <= zero);
  Values root = Values{} + NoHit;
  root = startHits ? Values{} : root;
  root = endHits ? Values{} + 1.0 : root;
  // refineBracketedRoot(f, 0, 1, atStart, atEnd) in the lanes still active.
  LaneMask active = wanted & changes & ~startHits & ~endHits;
  Values s0 = Values{}, s1 = Values{} + 1.0, f0 = atStart, f1 = atEnd;
  Values s = s0 + (s1 - s0) * (f0 / (f0 - f1));
  for (int step = 0; step < 24 && raysOf<L>(active, 0) != 0; ++step)
  {
    s = s < s0 ? s0 : (s > s1 ? s1 : s);
    const Values fs = ((A * s + B) * s + C) * s + D;
    const LaneMask onRoot = active & (fs == 0.0);
    root = onRoot ? s : root;
    active &= ~onRoot;
    const LaneMask sameSide = (fs < 0.0) == (f0 < 0.0);
    s0 = sameSide ? s : s0;
    f0 = sameSide ? fs : f0;
    s1 = sameSide ? s1 : s;
    f1 = sameSide ? f1 : fs;
    // The interpolation between the bracket's ends (a division, on the step's longest chain of
    // dependent operations) only when an active lane takes it: rarely.
    const LaneMask narrow = active & (s1 - s0 <= 1e-10);
    if (raysOf<L>(narrow, 0) != 0)
    {
      root = narrow ? s0 + (s1 - s0) * (f0 / (f0 - f1)) : root;
      active &= ~narrow;
    }
    const Values slope = (3.0 * A * s + 2.0 * B) * s + C;
    const Values change = fs / slope, newton = s - change;
    const LaneMask inside = (newton > s0) & (newton < s1);
    const Values curvature = 6.0 * A * s + 2.0 * B;
    const LaneMask converged =
      active & inside & (magnitudeOf(curvature) * (change * change) <= 2e-12 * magnitudeOf(slope));
    root = converged ? newton : root;
    active &= ~converged;
    Values next = newton;
    if (raysOf<L>(active & ~inside, 0) != 0)
    {
      next = inside ? newton : s0 + (s1 - s0) * (f0 / (f0 - f1));
    }
    const LaneMask shortStep = active & (magnitudeOf(next - s) <= 1e-7);
    root = shortStep ? next : root;
    active &= ~shortStep;
    s = next;
  }
  root = active ? s0 + (s1 - s0) * (f0 / (f0 - f1)) : root;
  for (std::uint64_t others = raysOf<L>(wanted & ~monotone, 0); others; others &= others - 1)
  {
    const int lane = __builtin_ctzll(others);
    root[lane] = firstRootOfCubic(CubicAlongRay(A[lane], B[lane], C[lane], D[lane]), zero[lane]);
  }
  return root;
}
#pragma GCC diagnostic pop
} // namespace ISOKD_KERNEL_ISA
} // namespace detail
} // namespace isokd
