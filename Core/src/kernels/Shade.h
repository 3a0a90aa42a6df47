// Blinn–Phong shading of iso-surface hits, for one hit (V = double: shadeHit, RayCaster.h) or
// for lanes of hits (V a vector type of Lanes.h: a block's first hits, shaded together after
// its traversal): the same operations in the same order either way (glm's length, normalize
// and dot written out as glm computes them), so each lane's colour is shadeHit's to the last
// bit. Branches on a hit's values are selects; those on the shading's settings stay branches.
#pragma once

#include "kernels/KernelIsa.h"

#include "isokd/RayCaster.h"
#include "kernels/Lanes.h"

#include <glm/gtc/constants.hpp>

#include <cmath>

namespace isokd::detail
{
inline namespace ISOKD_KERNEL_ISA
{
// Inlined into their callers only (GCC's note on passing wide vectors by value does not apply).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

__attribute__((always_inline)) inline double sqrtOf(double x)
{
  return std::sqrt(x);
}
__attribute__((always_inline)) inline Lanes2::Values sqrtOf(Lanes2::Values v)
{
  return Lanes2::sqrt(v);
}
__attribute__((always_inline)) inline Lanes4::Values sqrtOf(Lanes4::Values v)
{
  return Lanes4::sqrt(v);
}
__attribute__((always_inline)) inline Lanes8::Values sqrtOf(Lanes8::Values v)
{
  return Lanes8::sqrt(v);
}

/// std::pow(x, p) per lane.
template<class V>
__attribute__((always_inline)) inline V powOf(V x, double p)
{
  for (int lane = 0; lane < int(sizeof(V) / sizeof(double)); ++lane)
  {
    x[lane] = std::pow(x[lane], p);
  }
  return x;
}
template<>
__attribute__((always_inline)) inline double powOf<double>(double x, double p)
{
  return std::pow(x, p);
}

/// x^p, by repeated squaring for the usual integer exponents (std::pow otherwise).
template<class V>
__attribute__((always_inline)) inline V powerOf(V x, double p)
{
  if (p >= 0.0 && p <= 128.0 && p == std::floor(p))
  {
    V result = splat<V>(1.0);
    for (unsigned n = unsigned(p); n; n >>= 1, x *= x)
    {
      if (n & 1u)
      {
        result = result * x;
      }
    }
    return result;
  }
  return powOf(x, p);
}

/// glm::dot of two 3-vectors: (a.x b.x + a.y b.y) + a.z b.z.
template<class V>
__attribute__((always_inline)) inline V dotOf(const V a[3], const V b[3])
{
  return (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2];
}

/// What reaches hits from the lights and their surroundings (Occlusion.h): per light (the
/// headlight when the shading has none) the fraction of its light, and the fraction of the
/// ambient-occlusion rays that stay open. Null in shadeOf: everything reaches them.
template<class V>
struct HitVisibility
{
  const V* lights;
  V ambient;
};

/// What one scene light gives hits at `hitPoint` (V: one hit or lanes of hits): the unit
/// direction towards it, its strength there (intensity, distance attenuation, spot falloff)
/// and whether the hits lie inside its cone (spot lights; all bits set elsewhere).
template<class V>
struct LightAtHit
{
  V towards[3];
  V strength;
  decltype(V{} < V{}) lit;
};
template<class V>
__attribute__((always_inline)) inline LightAtHit<V> lightAt(const Light& light, const V hitPoint[3])
{
  LightAtHit<V> l{ { splat<V>(light.direction.x), splat<V>(light.direction.y), splat<V>(light.direction.z) },
    splat<V>(light.intensity), V{} == V{} };
  if (!light.positional)
  {
    return l;
  }
  const V offset[3] = { light.position.x - hitPoint[0], light.position.y - hitPoint[1],
    light.position.z - hitPoint[2] };
  const V distance = sqrtOf(dotOf(offset, offset));
  for (int a = 0; a < 3; ++a)
  {
    l.towards[a] = distance > 0.0 ? offset[a] / distance : splat<V>(light.direction[a]);
  }
  const V falloff = light.attenuation.x + distance * (light.attenuation.y + distance * light.attenuation.z);
  l.strength = falloff > 0.0 ? l.strength / falloff : l.strength;
  if (light.coneAngle < 90.0)
  {
    const V fromLight[3] = { -l.towards[0], -l.towards[1], -l.towards[2] };
    const V axis[3] = { splat<V>(-light.direction.x), splat<V>(-light.direction.y), splat<V>(-light.direction.z) };
    const V spot = dotOf(fromLight, axis); // angle to the spot axis
    l.lit = l.lit & ((spot < std::cos(light.coneAngle * glm::pi<double>() / 180.0)) == 0);
    l.strength *= powOf(spot, light.exponent);
  }
  return l;
}

/// Adds the diffuse and specular terms of light `light` (as lightAt finds it) to `result`, for
/// hits of unit normal `normal`, unit direction to the eye `toEye` and surface colour `color`.
template<class V>
__attribute__((always_inline)) inline void addLight(const Light& light, const LightAtHit<V>& l, const V normal[3],
  const V toEye[3], const V color[3], const Shading& shading, const HitVisibility<V>* visibility, int index,
  V result[3])
{
  const V cosine = dotOf(normal, l.towards);
  const auto lit = l.lit & ((cosine <= 0.0) == 0);
  V half[3] = { l.towards[0] + toEye[0], l.towards[1] + toEye[1], l.towards[2] + toEye[2] };
  const V inverseLength = 1.0 / sqrtOf(dotOf(half, half)); // glm::normalize
  for (int a = 0; a < 3; ++a)
  {
    half[a] = half[a] * inverseLength;
  }
  const V along = dotOf(normal, half);
  const V specular = shading.specular * powerOf(0.0 < along ? along : V{}, shading.specularPower);
  for (int a = 0; a < 3; ++a)
  {
    const V added = visibility ? ((l.strength * light.color[a]) * visibility->lights[index]) *
        (color[a] * ((shading.diffuse * cosine) * visibility->ambient) + specular)
                               : (l.strength * light.color[a]) * (color[a] * (shading.diffuse * cosine) + specular);
    result[a] = lit ? result[a] + added : result[a];
  }
}

/// shadeHit (RayCaster.h): the colour `out` of hits with world gradient `gradient`, unit ray
/// direction `direction`, surface colour `color` and world point `hitPoint` (positional lights).
template<class V>
__attribute__((always_inline)) inline void shadeOf(const V gradient[3], const V direction[3], const V color[3],
  const Shading& shading, const V hitPoint[3], V out[3], const HitVisibility<V>* visibility = nullptr)
{
  using LaneMask = decltype(V{} < V{});
  if (!shading.enabled)
  {
    for (int a = 0; a < 3; ++a)
    {
      out[a] = color[a];
    }
    return;
  }
  const V length = sqrtOf(dotOf(gradient, gradient));
  const V toEye[3] = { -direction[0], -direction[1], -direction[2] };
  // A flat spot of the field, or a gradient beyond double range (corner differences or tiny
  // spacings overflow): no usable normal. (x - x == 0: x is finite.)
  const LaneMask flat = ((length > 0.0) & ((length - length) == 0.0)) == 0;
  // The unit normal as glm::normalize makes it (one division, not three), two-sided: it faces the viewer.
  const V inverseLength = 1.0 / length;
  V normal[3] = { gradient[0] * inverseLength, gradient[1] * inverseLength, gradient[2] * inverseLength };
  const LaneMask away = dotOf(normal, toEye) < 0.0;
  for (int a = 0; a < 3; ++a)
  {
    normal[a] = away ? -normal[a] : normal[a];
  }
  V result[3];
  if (shading.lights.empty())
  {
    // Headlight: light and view along -ray, so the half vector is the view vector.
    const V cosine = dotOf(normal, toEye);
    const V specular = shading.specular * powerOf(cosine, shading.specularPower);
    for (int a = 0; a < 3; ++a)
    {
      result[a] = visibility
        ? color[a] * ((shading.ambient + (shading.diffuse * cosine) * visibility->lights[0]) * visibility->ambient) +
          specular * visibility->lights[0]
        : color[a] * (shading.ambient + shading.diffuse * cosine) + specular;
    }
  }
  else
  {
    for (int a = 0; a < 3; ++a)
    {
      result[a] = visibility ? (color[a] * shading.ambient) * visibility->ambient : color[a] * shading.ambient;
    }
    int index = 0;
    for (const Light& light : shading.lights)
    {
      addLight<V>(light, lightAt<V>(light, hitPoint), normal, toEye, color, shading, visibility, index++, result);
    }
  }
  for (int a = 0; a < 3; ++a)
  {
    const V unlit = visibility ? (color[a] * (shading.ambient + shading.diffuse)) * visibility->ambient
                               : color[a] * (shading.ambient + shading.diffuse);
    out[a] = flat ? unlit : result[a];
  }
}

#pragma GCC diagnostic pop
} // namespace ISOKD_KERNEL_ISA
} // namespace isokd::detail
