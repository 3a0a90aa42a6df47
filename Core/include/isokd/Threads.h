// Thread-count convention shared by every parallel loop: 0 (or less) means "all OpenMP threads".
#pragma once

#include <omp.h>

namespace isokd
{
inline int resolveThreads(int requested)
{
  return requested > 0 ? requested : omp_get_max_threads();
}
} // namespace isokd
