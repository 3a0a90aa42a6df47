// Doubles in the lanes of a vector register (GCC's vector extensions, also understood by
// clang): the packet's rays two or four at a time (PacketBounds.h, PacketCells.h).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace isokd::detail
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
/// Four doubles in one AVX register.
struct Lanes4
{
  typedef double Values __attribute__((vector_size(32)));
  typedef std::int64_t Int64s __attribute__((vector_size(32)));
  using LaneMask = Int64s;
  typedef std::int32_t Ints __attribute__((vector_size(16)));
  static constexpr int count = 4;
  static constexpr std::uint64_t groupBits = 0x1111111111111111ull;

  /// The same, a half at a time (one instruction each on x86-64, from any function).
  __attribute__((always_inline)) static Values sqrt(Values v)
  {
    const Lanes2::Values low = Lanes2::sqrt(__builtin_shufflevector(v, v, 0, 1));
    const Lanes2::Values high = Lanes2::sqrt(__builtin_shufflevector(v, v, 2, 3));
    return __builtin_shufflevector(low, high, 0, 1, 2, 3);
  }
};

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
  static_assert(L::count == 2 || L::count == 4, "two or four lanes");
  if constexpr (L::count == 2)
  {
    return typename L::Values{ f(0), f(1) };
  }
  else
  {
    return typename L::Values{ f(0), f(1), f(2), f(3) };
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
// On x86-64 a ray set comes from a mask by SSE2's movmskpd (any x86-64), per 128-bit half.
template<>
__attribute__((always_inline)) inline std::uint64_t raysOf<Lanes2>(Lanes2::LaneMask m, int r)
{
  return std::uint64_t(__builtin_ia32_movmskpd(Lanes2::Values(m))) << r;
}
template<>
__attribute__((always_inline)) inline std::uint64_t raysOf<Lanes4>(Lanes4::LaneMask m, int r)
{
  const Lanes4::Values v = Lanes4::Values(m);
  const Lanes2::Values low = __builtin_shufflevector(v, v, 0, 1), high = __builtin_shufflevector(v, v, 2, 3);
  return std::uint64_t(__builtin_ia32_movmskpd(low) | __builtin_ia32_movmskpd(high) << 2) << r;
}

/// Lanes4 for code that runs only inside functions compiled for AVX2 (the entry points chosen at
/// run time): a ray set in one vmovmskpd, square roots in one vsqrtpd, the kept lanes of
/// storeKept moved by one vpermd. Written as inline assembly, which GCC assembles where it is
/// inlined: GCC inlines no AVX intrinsic into the generic templates, which plain Lanes4 also
/// instantiates in code built without AVX (tests). Clang checks such operands in the function
/// that holds them, before inlining: built with clang (the fuzzing build), Lanes4Avx is Lanes4.
struct Lanes4Avx : Lanes4
{
#if !defined(__clang__)
  __attribute__((always_inline)) static Values sqrt(Values v)
  {
    asm("vsqrtpd %1, %0" : "=x"(v) : "x"(v));
    return v;
  }
#endif
};
#if !defined(__clang__)
template<>
__attribute__((always_inline)) inline std::uint64_t raysOf<Lanes4Avx>(Lanes4::LaneMask m, int r)
{
  int bits;
  asm("vmovmskpd %1, %0" : "=r"(bits) : "x"(m));
  return std::uint64_t(bits) << r;
}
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
__attribute__((always_inline)) inline void storeKept<Lanes4Avx>(double* to, Lanes4::Values v, unsigned kept)
{
  Lanes4::Int64s indices;
  std::memcpy(&indices, keptLanes.halves[kept], sizeof indices);
  asm("vpermd %1, %2, %0" : "=x"(v) : "x"(v), "x"(indices));
  std::memcpy(to, &v, sizeof v);
}
template<>
__attribute__((always_inline)) inline void storeKeptLanes<Lanes4Avx>(int* to, int base, unsigned kept)
{
  Lanes4::Ints lanes;
  std::memcpy(&lanes, keptLanes.lanes[kept], sizeof lanes);
  lanes += base;
  std::memcpy(to, &lanes, sizeof lanes);
}
#endif

/// Whether this CPU runs AVX2 (checked once): the wider lanes' code is chosen at run time.
inline bool hasAvx2()
{
  static const bool avx2 = []
  {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return avx2;
}
#endif
#pragma GCC diagnostic pop
} // namespace isokd::detail
