// KernelsPerIsa.h built for AVX2 (Core/Testing/CMakeLists.txt sets the flags).
#define ISOKD_KERNEL_ISA avx2
#include "KernelsPerIsaDefinitions.h"
