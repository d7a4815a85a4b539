// The image buffers of the software projection (zooImageBuffer.h): a vector whose blocks of 2 MB
// and more are aligned to 2 MB (for transparent huge pages) and whose smaller ones come from
// operator new, each freed the way it was allocated (the sanitizer build checks the pairing).
// Values survive growth across the 2 MB line both ways, copies and swaps; what the huge pages
// save is measured in BENCHMARKS.md, not here.

#include "zooImageBuffer.h"

#include "zooTestSupport.h"

#include <cstdint>
#include <iostream>
#include <string>
#include <utility>

namespace
{
bool AlignedToHugePage(const void* p)
{
  return reinterpret_cast<std::uintptr_t>(p) % zoo::HugePageAllocator<char>::HugePage == 0;
}

bool HoldsRamp(const zoo::ImageBuffer<double>& b, std::size_t n)
{
  if (b.size() < n)
  {
    return false;
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    if (b[i] != static_cast<double>(i))
    {
      return false;
    }
  }
  return true;
}
}

int TestZooImageBuffer(int, char*[])
{
  const std::size_t small = 1000;                        // 8 kB
  const std::size_t large = 512 * 512 * 3 / 2;           // 3 MB of doubles
  zoo::ImageBuffer<double> b(small);
  for (std::size_t i = 0; i < small; ++i)
  {
    b[i] = static_cast<double>(i);
  }
  ZOO_CHECK(HoldsRamp(b, small), "a small buffer holds its values");
  b.resize(large);
  ZOO_CHECK(AlignedToHugePage(b.data()), "a 3 MB buffer starts on a 2 MB boundary");
  ZOO_CHECK(HoldsRamp(b, small) && b[large - 1] == 0.0, "growth past 2 MB keeps the values");
  for (std::size_t i = 0; i < large; ++i)
  {
    b[i] = static_cast<double>(i);
  }
  zoo::ImageBuffer<double> copy = b;
  ZOO_CHECK(AlignedToHugePage(copy.data()) && HoldsRamp(copy, large), "a copy is one too");
  b.resize(small);
  b.shrink_to_fit();
  ZOO_CHECK(HoldsRamp(b, small), "shrinking below 2 MB keeps the values");
  std::swap(b, copy);
  ZOO_CHECK(HoldsRamp(b, large) && HoldsRamp(copy, small), "swapped buffers keep theirs");
  // Exactly 2 MB (a 512x512 plane of doubles) takes the aligned path too.
  zoo::ImageBuffer<double> plane(512 * 512, 1.0);
  ZOO_CHECK(AlignedToHugePage(plane.data()) && plane.back() == 1.0, "a 512x512 plane is aligned");
  zoo::ImageBuffer<unsigned short> shorts(4 * 512 * 512, 7);
  ZOO_CHECK(AlignedToHugePage(shorts.data()) && shorts[12345] == 7, "16-bit values too");
  bool refused = false;
  try
  {
    zoo::HugePageAllocator<double>().allocate(static_cast<std::size_t>(-1) / 4);
  }
  catch (const std::bad_alloc&)
  {
    refused = true; // std::bad_array_new_length is one
  }
  ZOO_CHECK(refused, "a size beyond the address space is refused with bad_alloc");
  if (zootest::Failures() > 0)
  {
    std::cerr << zootest::Failures() << " check(s) failed\n";
    return 1;
  }
  return 0;
}
