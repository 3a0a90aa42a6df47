// The instruction set a kernel is compiled for. Core's frame kernel is built once per
// instruction set (src/FrameKernel*.cxx, with the flags CMake sets per file) and one is chosen per
// frame (RayCaster.cxx). Every kernel header puts its code into the inline namespace
// ISOKD_KERNEL_ISA: the copies of an inline function or template built for different
// instruction sets then have different names and never merge at link time, where an AVX2 copy
// could be kept for a CPU without AVX2, or a baseline copy for the AVX2 kernel. Other files
// (and the tests) see the kernels in the namespace `generic`, built for the baseline.
#pragma once

#ifndef ISOKD_KERNEL_ISA
#define ISOKD_KERNEL_ISA generic
#endif
