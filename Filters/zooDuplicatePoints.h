// Points with identical coordinates, for vtkZooCellDecomposition's duplicate-point report and
// merge: one parallel pass (vtkSMPTools) over the points with an open-addressing hash table keyed
// by the coordinates' bit patterns (linear in the number of points).
#ifndef zooDuplicatePoints_h
#define zooDuplicatePoints_h

#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkType.h" // For vtkIdType

#include <atomic>
#include <memory>
#include <utility>

#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace zoo
{
/// SplitMix64's finalizer: spreads every input bit over the whole word (a hash of ids or bits).
inline std::uint64_t MixBits(std::uint64_t h)
{
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  return h ^ (h >> 31);
}

namespace detail
{
inline std::uint64_t CoordinateBits(double v)
{
  v += 0.0; // -0 becomes +0: the two compare equal, so they must hash alike
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
}

inline std::uint64_t PointHash(const double* p)
{
  return MixBits(CoordinateBits(p[0]) ^ MixBits(CoordinateBits(p[1]) ^ MixBits(CoordinateBits(p[2]))));
}

// Lock-free insertion from several threads: a slot holds the lowest id seen with its
// coordinates (lowered with compare-and-swap), so the result does not depend on the schedule.
template <class Slot>
vtkIdType CountDuplicatePoints(const double* x, vtkIdType n, vtkIdType* canon)
{
  std::size_t size = 16;
  while (size < 2 * static_cast<std::size_t>(n))
  {
    size <<= 1;
  }
  const std::size_t mask = size - 1;
  std::unique_ptr<std::atomic<Slot>[]> table(new std::atomic<Slot>[size]);
  vtkSMPTools::For(0, static_cast<vtkIdType>(size), [&table](vtkIdType begin, vtkIdType end) {
    for (vtkIdType i = begin; i < end; ++i)
    {
      table[i].store(Slot(-1), std::memory_order_relaxed);
    }
  });
  auto find = [&table, mask, x](const double* p, std::size_t slot, Slot s) {
    // the slot of p's coordinates, probing from `slot`, which holds `s`; -1 when none yet
    for (;; slot = (slot + 1) & mask, s = table[slot].load())
    {
      if (s < 0)
      {
        return std::make_pair(slot, s);
      }
      const double* q = x + 3 * static_cast<vtkIdType>(s);
      if (p[0] == q[0] && p[1] == q[1] && p[2] == q[2])
      {
        return std::make_pair(slot, s);
      }
    }
  };
  vtkSMPThreadLocal<vtkIdType> distinct(0);
  vtkSMPTools::For(0, n, [&](vtkIdType begin, vtkIdType end) {
    vtkIdType& count = distinct.Local();
    for (vtkIdType i = begin; i < end; ++i)
    {
      const double* p = x + 3 * i;
      std::size_t slot = PointHash(p) & mask;
      Slot s = table[slot].load();
      for (;;)
      {
        const auto at = find(p, slot, s);
        slot = at.first;
        s = at.second;
        if (s < 0)
        {
          if (table[slot].compare_exchange_strong(s, static_cast<Slot>(i)))
          {
            ++count; // first of its coordinates to arrive
            break;
          }
          continue; // another thread took the slot: s now holds its id, look again
        }
        while (static_cast<Slot>(i) < s && !table[slot].compare_exchange_weak(s, static_cast<Slot>(i)))
        {
        }
        break;
      }
    }
  });
  vtkIdType unique = 0;
  for (vtkIdType count : distinct)
  {
    unique += count;
  }
  if (canon)
  {
    vtkSMPTools::For(0, n, [&](vtkIdType begin, vtkIdType end) {
      for (vtkIdType i = begin; i < end; ++i)
      {
        const double* p = x + 3 * i;
        const std::size_t slot = PointHash(p) & mask;
        canon[i] = find(p, slot, table[slot].load()).second;
      }
    });
  }
  return n - unique;
}
}

/// Number of points (x: 3 finite doubles per point) whose coordinates equal those of a point
/// with a lower id (-0 and +0 are equal). With `canon` (n ids), canon[i] becomes the lowest id
/// with point i's coordinates.
inline vtkIdType CountDuplicatePoints(const double* x, vtkIdType n, vtkIdType* canon = nullptr)
{
  if (n <= 0)
  {
    return 0;
  }
  // 32-bit slots while the ids fit: half the table's memory and cache misses.
  return n < std::numeric_limits<std::int32_t>::max() / 2
    ? detail::CountDuplicatePoints<std::int32_t>(x, n, canon)
    : detail::CountDuplicatePoints<std::int64_t>(x, n, canon);
}
}

#endif
