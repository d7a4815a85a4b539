// Image-sized buffers of the software projection (per-pixel planes, the composited image, its
// display copy): std::vector with an allocator that asks Linux for transparent huge pages.
//
// A 512x512 frame touches some 30 MB of such buffers; the first frame takes a page fault for
// every 4 kB of it (about 7,500), which costs several milliseconds, more than a later frame of a
// small mesh spends projecting. Blocks of at least 2 MB are therefore aligned to 2 MB and marked
// MADV_HUGEPAGE, so that where the system allows it (transparent_hugepage "madvise" or "always")
// each 2 MB is one fault. Elsewhere the advice is ignored and the buffers behave as any vector's.
// ZOO_HUGE_PAGES=0 in the environment leaves the advice out (the blocks stay aligned), so that
// Testing/Benchmarks/huge_pages.py can compare the two in one build.
#ifndef zooImageBuffer_h
#define zooImageBuffer_h

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace zoo
{
// Whether image buffers get MADV_HUGEPAGE: unless ZOO_HUGE_PAGES is "0" (read once).
inline bool AdviseHugePages()
{
  static const bool advise = [] {
    const char* value = std::getenv("ZOO_HUGE_PAGES");
    return !(value && value[0] == '0' && value[1] == '\0');
  }();
  return advise;
}

template <typename T>
struct HugePageAllocator
{
  using value_type = T;
  static constexpr std::size_t HugePage = std::size_t(2) << 20;

  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept
  {
  }

  T* allocate(std::size_t n)
  {
    if (n > static_cast<std::size_t>(-1) / sizeof(T))
    {
      throw std::bad_array_new_length();
    }
    const std::size_t bytes = n * sizeof(T);
    if (bytes < HugePage)
    {
      return static_cast<T*>(::operator new(bytes));
    }
    const std::size_t rounded = (bytes + HugePage - 1) / HugePage * HugePage;
    void* p = std::aligned_alloc(HugePage, rounded);
    if (!p)
    {
      throw std::bad_alloc();
    }
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (AdviseHugePages())
    {
      madvise(p, rounded, MADV_HUGEPAGE); // advice only: a refusal changes nothing but speed
    }
#endif
    return static_cast<T*>(p);
  }

  void deallocate(T* p, std::size_t n) noexcept
  {
    if (n * sizeof(T) < HugePage)
    {
      ::operator delete(p);
    }
    else
    {
      std::free(p);
    }
  }

  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const noexcept
  {
    return true;
  }
  template <typename U>
  bool operator!=(const HugePageAllocator<U>&) const noexcept
  {
    return false;
  }
};

template <typename T>
using ImageBuffer = std::vector<T, HugePageAllocator<T>>;
}

#endif
