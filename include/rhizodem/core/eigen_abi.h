// The Eigen ABI of the rhizodem libraries, and its check in every program
// that includes a core header. Public core headers include Eigen only through
// this file (CMakeLists.txt enforces it).
//
// The core's public types hold Eigen objects (Matrix2Xd, VectorXd, Vector2d)
// that a program creates, copies, resizes and destroys with its own inlined
// Eigen code. Eigen chooses the alignment of those objects, and how it
// allocates and frees their heap blocks, from the compiler's SIMD flags:
// built with -march=native on an AVX-512 CPU it aligns heap blocks to 64
// bytes with its own allocator (offset pointers), while a program built with
// the distribution's default flags (SSE2) frees them with plain free():
// "double free or corruption". EIGEN_MAX_ALIGN_BYTES=16 alone does not help:
// Eigen 3.4 still aligns heap blocks to the vector width it compiles for.
//
// So the core speaks Eigen's default ABI on x86-64 and aarch64 whatever its
// own flags: the project compiles with EIGEN_DONT_VECTORIZE,
// EIGEN_MAX_ALIGN_BYTES=16 and EIGEN_MAX_STATIC_ALIGN_BYTES=16 (CMakeLists.txt).
// Its loops still get -march=native's code (FMA, wide registers); only
// Eigen's own SIMD packets are off, which the hot loops (raw arrays) never used.
// A program built with default flags needs nothing; one built with -mavx or
// -march=native must use the same three definitions, or this check stops its
// compilation (instead of a crash at run time). So does one built with
// -fsanitize=address, for which Eigen uses its own allocator too.
#pragma once

#include <Eigen/Core>

// What the including translation unit's Eigen uses: the largest alignment of
// any object, that of fixed-size objects, that of heap blocks, and whether
// heap blocks come from plain malloc()/free() (1) or Eigen's offset allocator (0).
#define RHIZODEM_EIGEN_ABI_HERE                                                            \
  ::rhizodem::EigenAbi {                                                                   \
    EIGEN_MAX_ALIGN_BYTES, EIGEN_MAX_STATIC_ALIGN_BYTES, EIGEN_DEFAULT_ALIGN_BYTES,       \
        EIGEN_MALLOC_ALREADY_ALIGNED                                                       \
  }

#if EIGEN_MAX_ALIGN_BYTES != 16 || EIGEN_MAX_STATIC_ALIGN_BYTES != 16 || \
    EIGEN_DEFAULT_ALIGN_BYTES != 16 || EIGEN_MALLOC_ALREADY_ALIGNED != 1
#error "rhizodem: this file's Eigen does not use the rhizodem core's Eigen ABI (16-byte alignment, heap blocks from malloc), so objects shared with the core would be freed by the wrong allocator. Compile without -mavx/-march=native, or with -DEIGEN_DONT_VECTORIZE -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MAX_STATIC_ALIGN_BYTES=16 (see rhizodem/core/eigen_abi.h)."
#endif

namespace rhizodem {

struct EigenAbi {
  int max_align = 0;       // EIGEN_MAX_ALIGN_BYTES
  int static_align = 0;    // EIGEN_MAX_STATIC_ALIGN_BYTES
  int heap_align = 0;      // EIGEN_DEFAULT_ALIGN_BYTES
  int malloc_aligned = 0;  // EIGEN_MALLOC_ALREADY_ALIGNED
};

inline bool operator==(const EigenAbi& a, const EigenAbi& b) {
  return a.max_align == b.max_align && a.static_align == b.static_align &&
         a.heap_align == b.heap_align && a.malloc_aligned == b.malloc_aligned;
}
inline bool operator!=(const EigenAbi& a, const EigenAbi& b) { return !(a == b); }

// The Eigen ABI the core library was compiled with; a program compares it
// with RHIZODEM_EIGEN_ABI_HERE (its own).
EigenAbi coreEigenAbi();

}  // namespace rhizodem
