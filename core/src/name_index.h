// Names -> indices for the 10^5 blocks of a generated diagram, looked up once per block and
// twice per connection while flattening. Open addressing over (hash, index) pairs, the names
// held by the caller: std::unordered_map allocates a node per name and reaches each through
// the node before it, three cache misses a lookup where this takes one or two.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace blockflow::detail {

// `NameOf`: a callable giving the name of an index added, valid while the index lives. A
// default-constructed index is empty, and is given its NameOf before a name is added.
template <typename NameOf, typename Hash = std::hash<std::string_view>>
class NameIndex {
 public:
  NameIndex() = default;
  explicit NameIndex(NameOf name_of) : name_of_(std::move(name_of)) {}

  void reserve(std::size_t count) {
    if (2 * count > slots_.size()) grow(2 * count);
  }

  // The index of `name`, or -1.
  int find(std::string_view name) const {
    if (slots_.empty()) return -1;
    const std::uint32_t hash = hash_of(name);
    for (std::size_t s = hash & mask(); slots_[s].index >= 0; s = (s + 1) & mask()) {
      if (slots_[s].hash == hash && name_of_(slots_[s].index) == name) return slots_[s].index;
    }
    return -1;
  }

  // Adds `index` under `name`, unless the name is there: the index it has then.
  int try_add(std::string_view name, int index) {
    if (2 * (count_ + 1) > slots_.size()) grow(2 * (count_ + 1));
    const std::uint32_t hash = hash_of(name);
    std::size_t s = hash & mask();
    for (; slots_[s].index >= 0; s = (s + 1) & mask()) {
      if (slots_[s].hash == hash && name_of_(slots_[s].index) == name) return slots_[s].index;
    }
    slots_[s] = {hash, index};
    ++count_;
    return index;
  }

  // Every name, in no particular order.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    out.reserve(count_);
    for (const Slot& slot : slots_) {
      if (slot.index >= 0) out.emplace_back(name_of_(slot.index));
    }
    return out;
  }

 private:
  struct Slot {
    std::uint32_t hash = 0;
    int index = -1;  // -1: empty
  };

  static std::uint32_t hash_of(std::string_view name) {
    return static_cast<std::uint32_t>(Hash{}(name));
  }
  std::size_t mask() const { return slots_.size() - 1; }

  // To a power of two of at least `least` slots (at most half full), every name placed again.
  void grow(std::size_t least) {
    std::size_t size = 16;
    while (size < least) size *= 2;
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(size, Slot{});
    for (const Slot& slot : old) {
      if (slot.index < 0) continue;
      std::size_t s = slot.hash & mask();
      while (slots_[s].index >= 0) s = (s + 1) & mask();
      slots_[s] = slot;
    }
  }

  NameOf name_of_{};
  std::vector<Slot> slots_;
  std::size_t count_ = 0;
};

}  // namespace blockflow::detail
