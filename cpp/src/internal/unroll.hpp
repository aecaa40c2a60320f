#pragma once
//! Internal (not installed): kernels templated on a compile-time size, unrolled. NATMOTION_UNROLL before a loop
//! asks GCC to unroll it up to 8 times; a kernel templated on its size (6 and 7: the tool's rows, the LWR's
//! joints) is then unrolled fully, which GCC at -O3 does not do on its own for nested loops of a few trips:
//! fewer loop and index instructions, the same operations in the same order, so the same results as the
//! run-time sized path. Other compilers: the pragma is a no-op. Unrolled code costs instruction cache: the step
//! runs more than 128 KB of code (cachegrind: it misses a 128 KB L1i, not a 256 KB one), against a 32 KB L1i, so unroll
//! a loop only where it measurably pays (bench/README.md, "Code size and caches"); the outer loops of a nest usually do
//! not.

#include <type_traits>

#if defined(__GNUC__) && !defined(__clang__)
#define NATMOTION_UNROLL _Pragma("GCC unroll 8")
#else
#define NATMOTION_UNROLL
#endif

namespace natmotion::internal {

//! kernel(std::integral_constant<int, S>{}) for the S of Sizes equal to n, else kernel(std::integral_constant<int,
//! 0>{}) (the kernel then takes n at run time). The one place that picks a compile-time size for a run-time n.
template <int... Sizes, typename Kernel>
decltype(auto) with_fixed_size(int n, Kernel&& kernel) {
    using Result = decltype(kernel(std::integral_constant<int, 0>{}));
    if constexpr (std::is_void_v<Result>) {
        const bool fixed = ((n == Sizes ? (kernel(std::integral_constant<int, Sizes>{}), true) : false) || ...);
        if (!fixed) kernel(std::integral_constant<int, 0>{});
    } else {
        Result result{};
        const bool fixed =
            ((n == Sizes ? (result = kernel(std::integral_constant<int, Sizes>{}), true) : false) || ...);
        if (!fixed) result = kernel(std::integral_constant<int, 0>{});
        return result;
    }
}

}  // namespace natmotion::internal
