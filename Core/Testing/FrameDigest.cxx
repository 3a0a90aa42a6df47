// Prints a digest (FNV-1a, 64 bits) of the colours, depths, surfaces and window depths of each
// scene of KernelScenes.h drawn by each kernel this CPU runs: "<scene>: <kernel> <digest>".
// scripts/clang.sh compares the output of a GCC and a clang build of Core: the same frames.
#include "KernelScenes.h"

#include <cstdint>
#include <cstdio>
#include <cstring>

namespace
{
template<class Buffer>
void mix(std::uint64_t& h, const Buffer& buffer)
{
  const auto* bytes = reinterpret_cast<const unsigned char*>(buffer.data());
  for (std::size_t n = 0; n < buffer.size() * sizeof(buffer[0]); ++n)
  {
    h = (h ^ bytes[n]) * 1099511628211ull;
  }
}
} // namespace

int main()
{
  using namespace isokd;
  for (const testing::KernelScene& scene : testing::kernelScenes())
  {
    for (const InstructionSet isa : { InstructionSet::Sse2, InstructionSet::Avx2, InstructionSet::Avx512 })
    {
      if (isa > widestInstructionSet())
      {
        continue;
      }
      const RenderedImage image = scene.draw(isa, true).image;
      std::uint64_t h = 14695981039346656037ull;
      mix(h, image.rgba);
      mix(h, image.depth);
      mix(h, image.surface);
      mix(h, image.windowDepth);
      std::printf("%s: %s %016llx\n", scene.name.c_str(), nameOf(isa), (unsigned long long)h);
    }
  }
  return 0;
}
