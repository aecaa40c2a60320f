#pragma once
//! Internal (not installed): NATMOTION_UNROLL before a loop asks GCC to unroll it up to 8 times. Kernels
//! templated on a compile-time size (6 and 7: the tool's rows, the LWR's joints) are then unrolled fully, which
//! GCC at -O3 does not do on its own for nested loops of a few trips: fewer loop and index instructions, the
//! same operations in the same order, so the same results as the run-time sized path. Other compilers: no-op.

#if defined(__GNUC__) && !defined(__clang__)
#define NATMOTION_UNROLL _Pragma("GCC unroll 8")
#else
#define NATMOTION_UNROLL
#endif
