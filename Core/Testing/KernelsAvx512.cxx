// KernelsPerIsa.h built for AVX-512 (Core/Testing/CMakeLists.txt sets the flags).
#define ISOKD_KERNEL_ISA avx512
#include "KernelsPerIsaDefinitions.h"
