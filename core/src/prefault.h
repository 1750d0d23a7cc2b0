// The pages of a large array reserved for 10^5 elements, made present in one call before it
// is filled, as huge pages where the system has them. Filled element by element, each page
// costs a fault, and on a virtual machine a second one in the host: `blockflow validate` of
// a 300 001-block diagram, whose largest arrays are 30 to 94 MB, took 1.6 s of CPU with them
// faulted page by page, about 1.25 s with them made present at once as huge pages
// (scripts/bench, validate_lags). What is made present is resident: an array reserved from
// an estimate is made present as it fills (PresentAhead). Both are hints: on a system
// without them the pages come as they did. The huge-page mark stays on that range of the
// heap after the array is freed; what the heap places there later may come in huge pages
// too, never beyond what the array held.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#if !defined(MADV_POPULATE_WRITE)
#define MADV_POPULATE_WRITE 23  // Linux 5.14; older kernels refuse it (EINVAL), harmlessly
#endif
#endif

namespace blockflow::detail {

inline void prefault(const void* data, std::size_t bytes) {
#if defined(__linux__)
  constexpr std::size_t kWorthIt = std::size_t{1} << 20;  // below this, faults cost little
  if (bytes < kWorthIt) return;
  static const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  // Only whole pages inside the array: whatever shares its first and last is left as it is.
  const auto start = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t begin = (start + page - 1) & ~(page - 1);
  const std::uintptr_t end = (start + bytes) & ~(page - 1);
  if (end <= begin) return;
#if defined(MADV_HUGEPAGE)
  // The kernel uses huge pages for the aligned huge parts of a range so marked.
  madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
  madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
#else
  (void)data;
  (void)bytes;
#endif
}

// `items.reserve(count)`, the new capacity made present (prefault). `count` is what the
// array will hold.
template <typename T>
void reserve_present(std::vector<T>& items, std::size_t count) {
  const std::size_t before = items.capacity();
  items.reserve(count);
  if (items.capacity() == before) return;
  prefault(items.data() + items.size(), (items.capacity() - items.size()) * sizeof(T));
}

// An array reserved from an estimate, made present a window at a time ahead of its
// elements as it fills (what is made present is resident: all of an estimate at once could
// be memory the array never uses). The windows end on huge-page boundaries, so that they
// join into huge pages.
template <typename T>
class PresentAhead {
 public:
  explicit PresentAhead(std::vector<T>& items) : items_(items) {}

  // After an element is added at the end.
  void added() {
    const auto begin = reinterpret_cast<std::uintptr_t>(items_.data());
    const std::uintptr_t filled = begin + items_.size() * sizeof(T);
    const std::uintptr_t end = begin + items_.capacity() * sizeof(T);
    if (ahead_ < begin || ahead_ > end) ahead_ = filled;  // the first, or it has moved
    if (filled < ahead_) return;
    const std::uintptr_t to = std::min(end, (filled + kWindow) & ~(kHugePage - 1));
    if (to > filled) prefault(reinterpret_cast<const void*>(filled), to - filled);
    ahead_ = to;
  }

 private:
  static constexpr std::uintptr_t kHugePage = std::uintptr_t{1} << 21;
  static constexpr std::uintptr_t kWindow = std::uintptr_t{8} << 20;
  std::vector<T>& items_;
  std::uintptr_t ahead_ = 0;  // made present up to here
};

}  // namespace blockflow::detail
