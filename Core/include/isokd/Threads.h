// Thread-count convention shared by every parallel loop: 0 (or less) means "all OpenMP threads";
// any request is capped at maxThreads(), so no entry point (CLI, VTK setters, ParaView
// properties) can ask the OpenMP runtime for more threads than it can create.
#pragma once

#include <algorithm>
#include <omp.h>

namespace isokd
{
/// The most threads a parallel loop uses: max(256, processors), within the OpenMP thread limit.
/// More threads than processors only add their stacks and per-thread buffers (a
/// frame's block buffers); far more fail to be created inside the OpenMP runtime, which aborts the process.
inline int maxThreads()
{
  return std::max(1, std::min(std::max(256, omp_get_num_procs()), omp_get_thread_limit()));
}

inline int resolveThreads(int requested)
{
  return std::min(requested > 0 ? requested : omp_get_max_threads(), maxThreads());
}
} // namespace isokd
