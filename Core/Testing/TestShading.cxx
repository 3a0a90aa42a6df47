// Shading in lanes (Shade.h): each lane's colour is shadeHit's to the last bit, for every kind of
// light and the gradients without a usable normal; the gradient in lanes is trilinearGradient's.
#include "isokd/RayCaster.h"
#include "kernels/CellIntersection.h"
#include "kernels/Shade.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

#pragma GCC diagnostic ignored "-Wpsabi"

namespace
{
using namespace isokd;

/// The shadings to check: the headlight, lights of each kind, other exponents, none.
std::vector<std::pair<std::string, Shading>> shadings()
{
  std::vector<std::pair<std::string, Shading>> all;
  Shading headlight;
  all.emplace_back("headlight", headlight);
  Shading odd = headlight;
  odd.specularPower = 7.5; // std::pow, not repeated squaring
  all.emplace_back("non-integer specular power", odd);
  odd.specularPower = 0.0;
  all.emplace_back("specular power 0", odd);
  Shading off = headlight;
  off.enabled = false;
  all.emplace_back("shading off", off);
  Shading lights = headlight;
  Light key;
  key.direction = glm::normalize(glm::dvec3(0.3, -0.0, 1.0));
  key.color = glm::dvec3(1.0, 0.9, 0.8);
  key.intensity = 0.8;
  Light fill;
  fill.direction = glm::dvec3(-0.0, 1.0, 0.0);
  fill.intensity = 0.4;
  lights.lights = { key, fill };
  all.emplace_back("two directional lights", lights);
  Light lamp;
  lamp.positional = true;
  lamp.position = glm::dvec3(0.5, 2.0, 3.0);
  lamp.direction = glm::normalize(glm::dvec3(0.5, 2.0, 3.0));
  lamp.attenuation = glm::dvec3(0.5, 0.2, 0.05);
  Light spot = lamp;
  spot.coneAngle = 35.0;
  spot.exponent = 2.5;
  Light dark = lamp;
  dark.attenuation = glm::dvec3(0.0); // no falloff: the strength stays
  lights.lights = { key, lamp, spot, dark };
  all.emplace_back("positional and spot lights", lights);
  return all;
}

template<class L>
class ShadingLanes : public ::testing::Test
{
};
using Widths = ::testing::Types<detail::Lanes2, detail::Lanes4>;
TYPED_TEST_SUITE(ShadingLanes, Widths);

TYPED_TEST(ShadingLanes, EachLaneIsShadeHitToTheLastBit)
{
  using Values = typename TypeParam::Values;
  constexpr int lanes = TypeParam::count;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), part(0.0, 1.0);
  // Gradients without a usable normal among random ones: zero, overflowing, infinite, NaN.
  const double inf = INFINITY, nan = std::nan("");
  const std::vector<glm::dvec3> special = { glm::dvec3(0.0), glm::dvec3(1e300, 1e300, 0.0), glm::dvec3(inf, 0.0, 1.0),
    glm::dvec3(nan, 1.0, 0.0), glm::dvec3(1e-170, 0.0, 0.0) };
  int checked = 0;
  for (const auto& [name, shading] : shadings())
  {
    for (int trial = 0; trial < 400; ++trial)
    {
      glm::dvec3 gradient[lanes], direction[lanes], color[lanes], point[lanes];
      for (int lane = 0; lane < lanes; ++lane)
      {
        const int pick = (trial * lanes + lane) % 11;
        gradient[lane] = pick < int(special.size()) && trial % 3 == 0
          ? special[pick]
          : glm::dvec3(unit(rng), unit(rng), unit(rng)) * std::pow(10.0, 4.0 * unit(rng));
        direction[lane] = glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)));
        color[lane] = glm::dvec3(part(rng), part(rng), part(rng));
        // Some hits at the positional lights (distance 0), the others around them.
        point[lane] = pick == 7 ? glm::dvec3(0.5, 2.0, 3.0) : glm::dvec3(unit(rng), unit(rng), unit(rng)) * 3.0;
      }
      Values g[3], d[3], c[3], p[3], shaded[3];
      for (int a = 0; a < 3; ++a)
      {
        for (int lane = 0; lane < lanes; ++lane)
        {
          g[a][lane] = gradient[lane][a];
          d[a][lane] = direction[lane][a];
          c[a][lane] = color[lane][a];
          p[a][lane] = point[lane][a];
        }
      }
      detail::shadeOf(g, d, c, shading, p, shaded);
      for (int lane = 0; lane < lanes; ++lane, ++checked)
      {
        const glm::dvec3 expected = shadeHit(gradient[lane], direction[lane], color[lane], shading, point[lane]);
        for (int a = 0; a < 3; ++a)
        {
          const double got = shaded[a][lane];
          ASSERT_EQ(std::memcmp(&expected[a], &got, sizeof got), 0)
            << name << ": trial " << trial << " lane " << lane << " channel " << a << ": " << expected[a] << " vs "
            << got;
        }
      }
    }
  }
  EXPECT_EQ(checked, 6 * 400 * lanes);
}

TYPED_TEST(ShadingLanes, GradientInLanesIsTrilinearGradientToTheLastBit)
{
  using Values = typename TypeParam::Values;
  constexpr int lanes = TypeParam::count;
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> value(-300.0, 300.0), part(0.0, 1.0);
  for (int trial = 0; trial < 500; ++trial)
  {
    double corners[lanes][8];
    glm::dvec3 local[lanes];
    Values c[8], u, v, w, gradient[3];
    for (int lane = 0; lane < lanes; ++lane)
    {
      for (int k = 0; k < 8; ++k)
      {
        corners[lane][k] = c[k][lane] = value(rng);
      }
      local[lane] = glm::dvec3(part(rng), part(rng), part(rng));
      u[lane] = local[lane].x;
      v[lane] = local[lane].y;
      w[lane] = local[lane].z;
    }
    detail::trilinearGradientOf(c, u, v, w, gradient);
    for (int lane = 0; lane < lanes; ++lane)
    {
      const glm::dvec3 expected = trilinearGradient(corners[lane], local[lane]);
      for (int a = 0; a < 3; ++a)
      {
        const double got = gradient[a][lane];
        ASSERT_EQ(std::memcmp(&expected[a], &got, sizeof got), 0) << "trial " << trial << " lane " << lane;
      }
    }
  }
}
} // namespace
