// Compiler hints of the software projection's loops, shared by its headers.
#ifndef zooCompilerHints_h
#define zooCompilerHints_h

// Loops of a length fixed at compile time that must be unrolled completely, so that the loop
// around them (a row of pixels) vectorizes.
#if defined(__clang__)
#define ZOO_UNROLL _Pragma("unroll")
#elif defined(__GNUC__)
#define ZOO_UNROLL _Pragma("GCC unroll 64")
#else
#define ZOO_UNROLL
#endif

// Functions the row loops of the software projection are built from: inlined even into loops
// compiled for a wider instruction set than the rest (so that they are compiled for it too), and
// the edge tests, inlined into every cell's row loop that calls them.
#if defined(__GNUC__) || defined(__clang__)
#define ZOO_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define ZOO_ALWAYS_INLINE inline
#endif

#endif
