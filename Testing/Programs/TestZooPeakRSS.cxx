// zooProgramReport's memory figures across a reset of the high-water mark: after a block of
// 96 MiB is mapped, touched and unmapped and the mark is reset, PeakRSSMegabytes still reports the
// process's peak so far (the block included), while RSSHighWaterMegabytes reports only what
// followed the reset. Exit 77 (skipped) where the kernel cannot reset the mark.
#include "zooProgramReport.h"

#include <cstdio>
#include <cstdlib>

#include <sys/mman.h>

int main()
{
  const std::size_t bytes = std::size_t(96) << 20;
  {
    // Mapped and unmapped directly, so that the pages go back to the system at once (free may
    // keep them: AddressSanitizer's quarantine does).
    void* mapped = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    char* block = mapped == MAP_FAILED ? nullptr : static_cast<char*>(mapped);
    if (!block)
    {
      std::puts("TestZooPeakRSS: could not allocate 96 MiB");
      return 1;
    }
    // Every page written through a volatile pointer, so that the compiler keeps the block.
    volatile char* pages = block;
    for (std::size_t i = 0; i < bytes; i += 4096)
    {
      pages[i] = 1;
    }
    std::printf("with the block: resident %.1f MiB, high-water %.1f MiB\n",
      zoo::CurrentRSSMegabytes(), zoo::RSSHighWaterMegabytes());
    munmap(block, bytes);
  }
  const double peakWithBlock = zoo::PeakRSSMegabytes();
  if (!zoo::ResetRSSHighWater())
  {
    std::puts("TestZooPeakRSS: the high-water mark cannot be reset here: skipped");
    return 77;
  }
  const double afterReset = zoo::RSSHighWaterMegabytes();
  const double peak = zoo::PeakRSSMegabytes();
  std::printf("peak before the reset %.1f MiB; after it: high-water %.1f MiB, peak %.1f MiB\n",
    peakWithBlock, afterReset, peak);
  int failures = 0;
  if (!(peakWithBlock >= 96.0))
  {
    std::puts("FAILED: the peak includes the 96 MiB block");
    ++failures;
  }
  if (!(afterReset >= 0.0 && afterReset < peakWithBlock - 64.0))
  {
    std::puts("FAILED: after the reset the high-water mark is that of what follows");
    ++failures;
  }
  if (!(peak >= peakWithBlock))
  {
    std::puts("FAILED: PeakRSSMegabytes is the process's peak so far, the reset included");
    ++failures;
  }
  return failures == 0 ? 0 : 1;
}
