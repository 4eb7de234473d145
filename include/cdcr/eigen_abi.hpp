// The Eigen configuration cdcr's public types are built with, checked in every translation
// unit that includes a cdcr header.
//
// cdcr's structs hold Eigen objects that one side (the library) allocates and the other
// (your code) frees, and Eigen's allocator depends on the compiler's SIMD flags: compiled for
// AVX or AVX-512 (-march=native, -mavx2), Eigen aligns heap blocks to 32 or 64 bytes with
// its own malloc wrapper and aligns fixed-size members differently, while the library (and
// libpagmo, which it links) uses the x86-64 baseline: 16 bytes, plain malloc. Mixing the two
// crashes in free() or corrupts struct members. The CMake package makes every consumer
// match (its targets carry EIGEN_MAX_ALIGN_BYTES=16, EIGEN_MAX_STATIC_ALIGN_BYTES=16 and
// EIGEN_DONT_VECTORIZE, docs/install.md); this check turns any other mismatch (a build by
// hand, a file that includes Eigen before cdcr with other settings) into a compile error.
#pragma once

#include <Eigen/Core>

static_assert(EIGEN_MAX_ALIGN_BYTES == 16 && EIGEN_MAX_STATIC_ALIGN_BYTES == 16 && EIGEN_DEFAULT_ALIGN_BYTES == 16,
              "cdcr: this file's Eigen configuration differs from the library's (16-byte alignment, "
              "plain malloc): compiled for AVX (-march=native, -mavx2, ...), Eigen would free the "
              "library's matrices with its own allocator and crash. Link the CMake package's targets "
              "(cdcr::core, ...), which set it, or define EIGEN_DONT_VECTORIZE, EIGEN_MAX_ALIGN_BYTES=16 "
              "and EIGEN_MAX_STATIC_ALIGN_BYTES=16 before including Eigen (docs/install.md)");
