#pragma once
// Large arrays on transparent huge pages where the system allows them (Linux madvise
// MADV_HUGEPAGE; elsewhere, or when the kernel says no, ordinary pages). The exact analysis
// fills hundreds of MB of fresh vectors, and on a virtual machine each first touch of a
// 4 KiB page costs microseconds: one 2 MiB page instead of 512 (docs/benchmarks.md).
// Only where memory lives changes, never a value.
#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace swarmform::support {

// Asks for huge pages on the 2 MiB-aligned part of a vector's capacity that no element has
// touched yet (call it right after reserve).
template <class T>
void advise_huge_pages(const std::vector<T>& v) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto begin = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t end = begin + v.capacity() * sizeof(T);
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1), last = end & ~(kHuge - 1);
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#else
  (void)v;
#endif
}

// A vector of n copies of value whose storage was advised before it was filled.
template <class T>
std::vector<T> large_vector(std::size_t n, const T& value = T{}) {
  std::vector<T> v;
  v.reserve(n);
  advise_huge_pages(v);
  v.assign(n, value);
  return v;
}

}  // namespace swarmform::support
