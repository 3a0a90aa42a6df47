// Doubles in the lanes of a vector register (GCC's vector extensions, also understood by
// clang): the packet's rays two, four or eight at a time (PacketBounds.h, PacketCells.h).
// WideLanes is the widest the file's instruction set has (KernelIsa.h): each kernel translation
// unit is compiled for one, and its one-instruction forms below (movmskpd, sqrtpd, vpermd,
// compress) come from the flags it is compiled with, not from run-time checks.
#pragma once

#include "kernels/KernelIsa.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace isokd::detail
{
inline namespace ISOKD_KERNEL_ISA
{
// Used only inside functions inlined into one (GCC's note on passing vectors wider than the
// target's registers by value does not apply).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
/// Two doubles in one SSE2 register (any x86-64). A LaneMask is a comparison of lanes: all bits
/// set in a lane where it holds.
struct Lanes2
{
  typedef double Values __attribute__((vector_size(16)));
  typedef std::int64_t Int64s __attribute__((vector_size(16))); ///< 64-bit integers in the lanes
  using LaneMask = Int64s;
  typedef std::int32_t Ints __attribute__((vector_size(8))); ///< 32-bit integers in as many lanes
  static constexpr int count = 2;
  static constexpr std::uint64_t groupBits = 0x5555555555555555ull;

  /// The lanes' square roots, correctly rounded as std::sqrt (sqrtpd on x86-64).
  __attribute__((always_inline)) static Values sqrt(Values v)
  {
#if defined(__x86_64__) && defined(__GNUC__)
    return _mm_sqrt_pd(v);
#else
    return Values{ std::sqrt(v[0]), std::sqrt(v[1]) };
#endif
  }
};
/// Four doubles in one AVX register (two SSE2 registers where the file is built without AVX).
struct Lanes4
{
  typedef double Values __attribute__((vector_size(32)));
  typedef std::int64_t Int64s __attribute__((vector_size(32)));
  using LaneMask = Int64s;
  typedef std::int32_t Ints __attribute__((vector_size(16)));
  static constexpr int count = 4;
  static constexpr std::uint64_t groupBits = 0x1111111111111111ull;

  /// The same: one vsqrtpd with AVX, else a half at a time.
  __attribute__((always_inline)) static Values sqrt(Values v)
  {
#if defined(__AVX__)
    return _mm256_sqrt_pd(v);
#else
    const Lanes2::Values low = Lanes2::sqrt(__builtin_shufflevector(v, v, 0, 1));
    const Lanes2::Values high = Lanes2::sqrt(__builtin_shufflevector(v, v, 2, 3));
    return __builtin_shufflevector(low, high, 0, 1, 2, 3);
#endif
  }
};
/// Eight doubles in one AVX-512 register (two Lanes4 halves without AVX-512).
struct Lanes8
{
  typedef double Values __attribute__((vector_size(64)));
  typedef std::int64_t Int64s __attribute__((vector_size(64)));
  using LaneMask = Int64s;
  typedef std::int32_t Ints __attribute__((vector_size(32)));
  static constexpr int count = 8;
  static constexpr std::uint64_t groupBits = 0x0101010101010101ull;

  __attribute__((always_inline)) static Values sqrt(Values v)
  {
#if defined(__AVX512F__)
    return _mm512_sqrt_pd(v);
#else
    const Lanes4::Values low = Lanes4::sqrt(__builtin_shufflevector(v, v, 0, 1, 2, 3));
    const Lanes4::Values high = Lanes4::sqrt(__builtin_shufflevector(v, v, 4, 5, 6, 7));
    return __builtin_shufflevector(low, high, 0, 1, 2, 3, 4, 5, 6, 7);
#endif
  }
};

/// The widest lanes of the instruction set this file is compiled for: the frame kernel's.
#if defined(__AVX512F__) && defined(__AVX512DQ__) && defined(__AVX512VL__)
using WideLanes = Lanes8;
#elif defined(__AVX2__)
using WideLanes = Lanes4;
#else
using WideLanes = Lanes2;
#endif
/// The widest lanes that a 2x2 square of pixels fills (RayGenerator::blockOfRaysIn).
using SquareLanes = std::conditional_t<(WideLanes::count > 4), Lanes4, WideLanes>;

/// d in every lane, its sign of zero too (d itself for V = double); Values{} + d would turn -0
/// into +0.
template<class V>
__attribute__((always_inline)) inline V splat(double d)
{
  V v{};
  for (int lane = 0; lane < int(sizeof(V) / sizeof(double)); ++lane)
  {
    v[lane] = d;
  }
  return v;
}
template<>
__attribute__((always_inline)) inline double splat<double>(double d)
{
  return d;
}

template<class L>
__attribute__((always_inline)) inline typename L::Values lanesAt(const double* p)
{
  typename L::Values v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
/// The lanes f(0), f(1), ... built in registers. Values stored a lane at a time and then loaded
/// whole stall the load until the stores retire (no store forwarding across several stores).
template<class L, class F>
__attribute__((always_inline)) inline typename L::Values lanesFrom(F&& f)
{
  static_assert(L::count == 2 || L::count == 4 || L::count == 8, "two, four or eight lanes");
  if constexpr (L::count == 2)
  {
    return typename L::Values{ f(0), f(1) };
  }
  else if constexpr (L::count == 4)
  {
    return typename L::Values{ f(0), f(1), f(2), f(3) };
  }
  else
  {
    return typename L::Values{ f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7) };
  }
}
/// Bit n in lane n (the lanes' part of a ray set).
template<class L>
__attribute__((always_inline)) inline typename L::Int64s laneBits()
{
  typename L::Int64s bits;
  for (int lane = 0; lane < L::count; ++lane)
  {
    bits[lane] = std::int64_t(1) << lane;
  }
  return bits;
}

/// Lane n set where ray r + n is in `rays`, and back. Written as whole-vector operations (a
/// broadcast and compare; an AND and an OR across the lanes), not lane by lane.
template<class L>
__attribute__((always_inline)) inline typename L::LaneMask lanesOf(std::uint64_t rays, int r)
{
  const typename L::Int64s group = typename L::Int64s{} + std::int64_t(rays >> r);
  return (group & laneBits<L>()) != 0;
}
template<class L>
__attribute__((always_inline)) inline std::uint64_t raysOf(typename L::LaneMask m, int r)
{
  const typename L::Int64s bits = m & laneBits<L>();
  std::int64_t rays = bits[0];
  for (int lane = 1; lane < L::count; ++lane)
  {
    rays |= bits[lane];
  }
  return std::uint64_t(rays) << r;
}

/// The groups of L::count rays (r, r + 1, ...) holding a ray of `rays`, as the bits of their first rays.
template<class L>
__attribute__((always_inline)) inline std::uint64_t groupsOf(std::uint64_t rays)
{
  std::uint64_t any = rays;
  for (int lane = 1; lane < L::count; ++lane)
  {
    any |= rays >> lane;
  }
  return any & L::groupBits;
}

/// 0, 1, ... in the lanes.
template<class L>
__attribute__((always_inline)) inline typename L::Int64s laneIndices()
{
  typename L::Int64s indices;
  for (int lane = 0; lane < L::count; ++lane)
  {
    indices[lane] = lane;
  }
  return indices;
}

/// The lanes of v set in `kept` (bit n: lane n), in order, to to[0], to[1], ...; up to L::count
/// values may be written.
template<class L>
__attribute__((always_inline)) inline void storeKept(double* to, typename L::Values v, unsigned kept)
{
  for (int n = 0; kept; kept &= kept - 1)
  {
    to[n++] = v[__builtin_ctz(kept)];
  }
}
/// base + the lanes set in `kept`, in order, to to[0], to[1], ...; up to L::count may be written.
template<class L>
__attribute__((always_inline)) inline void storeKeptLanes(int* to, int base, unsigned kept)
{
  for (int n = 0; kept; kept &= kept - 1)
  {
    to[n++] = base + __builtin_ctz(kept);
  }
}

#if defined(__x86_64__) && defined(__GNUC__)
// On x86-64 a ray set comes from a mask by movmskpd: SSE2's (any x86-64) per 128-bit half, or
// one vmovmskpd (AVX), or the mask register of one vpmovq2m (AVX-512).
template<>
__attribute__((always_inline)) inline std::uint64_t raysOf<Lanes2>(Lanes2::LaneMask m, int r)
{
  return std::uint64_t(__builtin_ia32_movmskpd(Lanes2::Values(m))) << r;
}
template<>
__attribute__((always_inline)) inline std::uint64_t raysOf<Lanes4>(Lanes4::LaneMask m, int r)
{
#if defined(__AVX__)
  return std::uint64_t(_mm256_movemask_pd(Lanes4::Values(m))) << r;
#else
  const Lanes4::Values v = Lanes4::Values(m);
  const Lanes2::Values low = __builtin_shufflevector(v, v, 0, 1), high = __builtin_shufflevector(v, v, 2, 3);
  return std::uint64_t(__builtin_ia32_movmskpd(low) | __builtin_ia32_movmskpd(high) << 2) << r;
#endif
}
#if defined(__AVX512DQ__)
template<>
__attribute__((always_inline)) inline std::uint64_t raysOf<Lanes8>(Lanes8::LaneMask m, int r)
{
  return std::uint64_t(_mm512_movepi64_mask(__m512i(m))) << r;
}
#endif

#if defined(__AVX2__)
/// Per set of kept lanes (4 bits), the kept lanes in order (the entries after them are 0: what
/// they give is written past the kept values, never read as one).
struct KeptLanes
{
  std::int32_t halves[16][8]; ///< as vpermd's indices: the two 32-bit halves of each double
  std::int32_t lanes[16][4];
  constexpr KeptLanes()
    : halves()
    , lanes()
  {
    for (int kept = 0; kept < 16; ++kept)
    {
      int n = 0;
      for (int lane = 0; lane < 4; ++lane)
      {
        if (kept & (1 << lane))
        {
          lanes[kept][n] = lane;
          halves[kept][2 * n] = 2 * lane;
          halves[kept][2 * n + 1] = 2 * lane + 1;
          ++n;
        }
      }
    }
  }
};
inline constexpr KeptLanes keptLanes{};
/// storeKept without a loop: the kept lanes moved to the front by one vpermd, stored whole.
template<>
__attribute__((always_inline)) inline void storeKept<Lanes4>(double* to, Lanes4::Values v, unsigned kept)
{
  __m256i indices;
  std::memcpy(&indices, keptLanes.halves[kept], sizeof indices);
  const __m256i moved = _mm256_permutevar8x32_epi32(__m256i(v), indices);
  std::memcpy(to, &moved, sizeof moved);
}
template<>
__attribute__((always_inline)) inline void storeKeptLanes<Lanes4>(int* to, int base, unsigned kept)
{
  Lanes4::Ints lanes;
  std::memcpy(&lanes, keptLanes.lanes[kept], sizeof lanes);
  lanes += base;
  std::memcpy(to, &lanes, sizeof lanes);
}
#endif
#if defined(__AVX512F__) && defined(__AVX512VL__)
/// The kept lanes by one compressing store each.
template<>
__attribute__((always_inline)) inline void storeKept<Lanes8>(double* to, Lanes8::Values v, unsigned kept)
{
  _mm512_mask_compressstoreu_pd(to, __mmask8(kept), v);
}
template<>
__attribute__((always_inline)) inline void storeKeptLanes<Lanes8>(int* to, int base, unsigned kept)
{
  const __m256i lanes = _mm256_add_epi32(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), _mm256_set1_epi32(base));
  _mm256_mask_compressstoreu_epi32(to, __mmask8(kept), lanes);
}
#endif
#endif
#pragma GCC diagnostic pop
} // namespace ISOKD_KERNEL_ISA
} // namespace isokd::detail
