// The pages of a large array reserved for 10^5 elements, made present in one call before it
// is filled, as huge pages where the system has them. Filled element by element, each 4 KiB
// page costs a fault, and on a virtual machine a second one in the host: `blockflow
// validate` of a 300 001-block diagram, whose largest arrays are 30 to 94 MB, took 1.6 s of
// CPU with them faulted page by page, 1.45 s made present at once, 1.25 s as huge pages
// (scripts/bench, validate_lags). Only a hint: where the system cannot (before Linux 5.14,
// transparent huge pages off, another system), the pages come as they did.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace blockflow::detail {

inline void prefault(const void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  constexpr std::size_t kWorthIt = std::size_t{1} << 20;  // below this, faults cost little
  constexpr std::uintptr_t kPage = 4096;
  constexpr std::uintptr_t kHugePage = std::uintptr_t{1} << 21;
  if (bytes < kWorthIt) return;
  // Only whole pages inside the array: whatever shares its first and last is left as it is.
  const auto start = reinterpret_cast<std::uintptr_t>(data);
  const auto inside = [&](std::uintptr_t page) {
    return std::pair{(start + page - 1) & ~(page - 1), (start + bytes) & ~(page - 1)};
  };
  if (const auto [begin, end] = inside(kHugePage); end > begin) {
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
  if (const auto [begin, end] = inside(kPage); end > begin) {
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
  }
#else
  (void)data;
  (void)bytes;
#endif
}

// `items.reserve(count)`, the new capacity made present (prefault).
template <typename T>
void reserve_present(std::vector<T>& items, std::size_t count) {
  const std::size_t before = items.capacity();
  items.reserve(count);
  if (items.capacity() == before) return;
  prefault(items.data() + items.size(), (items.capacity() - items.size()) * sizeof(T));
}

}  // namespace blockflow::detail
