// RayGenerator::blockOfRaysIn (Camera.h): the rays of a block of pixels several at a time, in
// the lanes of the kernel that includes it.
#pragma once

#include "isokd/Camera.h"
#include "kernels/Lanes.h"

#include <cstring>

namespace isokd
{
// The arithmetic of ray() in the lanes, operation for operation (glm's normalize is
// v * (1 / sqrt(dot(v, v))), its dot (x x + y y) + z z), so each ray is ray()'s to the last bit.
template<class L>
__attribute__((always_inline)) inline void RayGenerator::blockOfRaysIn(
  int x, int y, int width, int height, RaysByComponent& out) const
{
  using Values = typename L::Values;
  constexpr int count = L::count;
  static_assert(4 % count == 0, "a square of pixels fills whole groups of lanes");
  if (width % 2 != 0 || height % 2 != 0)
  {
    forEachBlockPixel(width, height, [&](int n, int i, int j) { out.set(n, ray(x + i, y + j)); });
    return;
  }
  int slot = 0;
  for (int j = 0; j < height; j += 2)
  {
    for (int i = 0; i < width; i += 2)
    {
      for (int part = 0; part < 4 / count; ++part, slot += count)
      {
        // Lane l holds corner k = part * count + l of the square: pixel (i + k % 2, j + k / 2).
        Values origin[3], direction[3];
        bool normalize = true;
        if (projected_)
        {
          Values farPoint[4], nearPoint[4];
          for (int c = 0; c < 4; ++c)
          {
            Values sum;
            for (int lane = 0; lane < count; ++lane)
            {
              const int k = part * count + lane;
              sum[lane] = columnTerms_[c][x + i + k % 2] + rowTerms_[y + j + k / 2][c];
            }
            farPoint[c] = sum + farTerm_[c];
            nearPoint[c] = sum + nearTerm_[c];
          }
          for (int a = 0; a < 3; ++a)
          {
            origin[a] = parallel_ ? nearPoint[a] / nearPoint[3] : detail::splat<Values>(eye_[a]);
            direction[a] = farPoint[a] / farPoint[3] - origin[a];
          }
        }
        else
        {
          Values u, v;
          for (int lane = 0; lane < count; ++lane)
          {
            const int k = part * count + lane;
            u[lane] = columns_[x + i + k % 2];
            v[lane] = rows_[y + j + k / 2];
          }
          for (int a = 0; a < 3; ++a)
          {
            origin[a] = parallel_ ? (eye_[a] + u * right_[a]) + v * up_[a] : detail::splat<Values>(eye_[a]);
            direction[a] = parallel_ ? detail::splat<Values>(forward_[a]) : (forward_[a] + u * right_[a]) + v * up_[a];
          }
          normalize = !parallel_;
        }
        if (normalize)
        {
          const Values inverseLength =
            1.0 / L::sqrt((direction[0] * direction[0] + direction[1] * direction[1]) + direction[2] * direction[2]);
          for (int a = 0; a < 3; ++a)
          {
            direction[a] *= inverseLength;
          }
        }
        for (int a = 0; a < 3; ++a)
        {
          std::memcpy(&out.origin[a][slot], &origin[a], sizeof(Values));
          std::memcpy(&out.direction[a][slot], &direction[a], sizeof(Values));
        }
      }
    }
  }
}

} // namespace isokd
