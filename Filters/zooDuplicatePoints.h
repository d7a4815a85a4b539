// Points with identical coordinates, for vtkZooCellDecomposition's duplicate-point report and
// merge: the points hashed by their coordinates' bit patterns, grouped by hash into small
// buckets, each bucket resolved in cache (vtkSMPTools; linear in the number of points).
#ifndef zooDuplicatePoints_h
#define zooDuplicatePoints_h

#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkType.h" // For vtkIdType

#include <algorithm>

#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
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

// Points are grouped by the top bits of their hash into buckets of about kBucketPoints (a
// stable counting sort, in parallel over fixed chunks of ids), then each bucket is resolved
// alone with a small open-addressing table that stays in cache: equal coordinates hash alike,
// so duplicates share a bucket, and a bucket lists its points by increasing id, so the first of
// each set is the lowest id whatever the schedule. Coordinates are compared only when the full
// 64-bit hashes match.
constexpr vtkIdType kBucketPoints = 2048;
constexpr vtkIdType kChunks = 64;

template <class Id>
struct HashedPoint
{
  // As many hash bits as the id has (the low ones: the slot in a bucket's table and a filter
  // before the coordinates are compared), so that a 32-bit entry takes 8 bytes.
  using HashBits = typename std::conditional<sizeof(Id) == 4, std::uint32_t, std::uint64_t>::type;
  HashBits Hash;
  Id Point;
};

template <class Id>
vtkIdType CountDuplicatePoints(const double* x, vtkIdType n, vtkIdType* canon)
{
  int bits = 0;
  while (bits < 24 && (n >> bits) > kBucketPoints)
  {
    ++bits;
  }
  const std::size_t buckets = std::size_t(1) << bits;
  auto bucketOf = [bits](std::uint64_t h) {
    return bits == 0 ? std::size_t(0) : static_cast<std::size_t>(h >> (64 - bits));
  };
  const vtkIdType chunkSize = (n + kChunks - 1) / kChunks;
  // starts[chunk * buckets + b]: where chunk's points of bucket b go (after the prefix sum).
  std::vector<vtkIdType> starts(static_cast<std::size_t>(kChunks) * buckets + 1, 0);
  vtkSMPTools::For(0, kChunks, 1, [&](vtkIdType first, vtkIdType last) {
    for (vtkIdType chunk = first; chunk < last; ++chunk)
    {
      vtkIdType* count = starts.data() + chunk * buckets;
      for (vtkIdType i = chunk * chunkSize, end = std::min(n, (chunk + 1) * chunkSize); i < end;
           ++i)
      {
        ++count[bucketOf(PointHash(x + 3 * i))];
      }
    }
  });
  // Bucket-major order: bucket b holds chunk 0's points, then chunk 1's, ...
  std::vector<vtkIdType> bucketStart(buckets + 1, 0);
  vtkIdType at = 0;
  for (std::size_t b = 0; b < buckets; ++b)
  {
    bucketStart[b] = at;
    for (vtkIdType chunk = 0; chunk < kChunks; ++chunk)
    {
      vtkIdType& slot = starts[chunk * buckets + b];
      const vtkIdType count = slot;
      slot = at;
      at += count;
    }
  }
  bucketStart[buckets] = at;
  std::vector<HashedPoint<Id>> sorted(static_cast<std::size_t>(n));
  vtkSMPTools::For(0, kChunks, 1, [&](vtkIdType first, vtkIdType last) {
    for (vtkIdType chunk = first; chunk < last; ++chunk)
    {
      vtkIdType* next = starts.data() + chunk * buckets;
      for (vtkIdType i = chunk * chunkSize, end = std::min(n, (chunk + 1) * chunkSize); i < end;
           ++i)
      {
        const std::uint64_t h = PointHash(x + 3 * i);
        sorted[next[bucketOf(h)]++] = HashedPoint<Id>{
          static_cast<typename HashedPoint<Id>::HashBits>(h), static_cast<Id>(i) };
      }
    }
  });
  starts = std::vector<vtkIdType>();
  vtkSMPThreadLocal<vtkIdType> duplicates(0);
  vtkSMPThreadLocal<std::vector<Id>> tables; // per thread: indices into the bucket, -1 empty
  vtkSMPTools::For(0, static_cast<vtkIdType>(buckets), 1, [&](vtkIdType first, vtkIdType last) {
    vtkIdType& found = duplicates.Local();
    std::vector<Id>& table = tables.Local();
    for (vtkIdType b = first; b < last; ++b)
    {
      const HashedPoint<Id>* bucket = sorted.data() + bucketStart[b];
      const vtkIdType size = bucketStart[b + 1] - bucketStart[b];
      std::size_t slots = 16;
      while (slots < 2 * static_cast<std::size_t>(size))
      {
        slots <<= 1;
      }
      const std::size_t mask = slots - 1;
      table.assign(slots, Id(-1));
      for (vtkIdType k = 0; k < size; ++k)
      {
        const HashedPoint<Id>& e = bucket[k];
        const double* p = x + 3 * static_cast<vtkIdType>(e.Point);
        std::size_t slot = static_cast<std::size_t>(e.Hash) & mask;
        for (;; slot = (slot + 1) & mask)
        {
          const Id other = table[slot];
          if (other < 0)
          {
            table[slot] = static_cast<Id>(k); // the first (lowest id) of its coordinates
            if (canon)
            {
              canon[e.Point] = e.Point;
            }
            break;
          }
          const HashedPoint<Id>& o = bucket[other];
          const double* q = x + 3 * static_cast<vtkIdType>(o.Point);
          if (o.Hash == e.Hash && p[0] == q[0] && p[1] == q[1] && p[2] == q[2])
          {
            ++found;
            if (canon)
            {
              canon[e.Point] = o.Point;
            }
            break;
          }
        }
      }
    }
  });
  vtkIdType total = 0;
  for (vtkIdType count : duplicates)
  {
    total += count;
  }
  return total;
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
  // 32-bit ids (point ids and places in a bucket, both below n) while they fit: 8 bytes a
  // grouped point instead of 16.
  return n < std::numeric_limits<std::int32_t>::max()
    ? detail::CountDuplicatePoints<std::int32_t>(x, n, canon)
    : detail::CountDuplicatePoints<std::int64_t>(x, n, canon);
}
}

#endif
