// Lists of ints in one array, one after another: a vector per block would be an allocation
// each, 10^5 of them in a large diagram. Shared by the compiler and the feedthrough sort.
#pragma once

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

namespace blockflow::detail {

struct Lists {
  std::vector<std::size_t> first{0};  // where each list starts in items; then items' end
  std::vector<int> items;

  void end_list() { first.push_back(items.size()); }
  std::span<const int> operator[](std::size_t i) const {
    return {items.data() + first[i], first[i + 1] - first[i]};
  }

  // `key_count` lists: list k holds the items of the pairs (k, item), in the order given.
  static Lists grouped(std::size_t key_count, const std::vector<std::pair<int, int>>& pairs) {
    Lists lists;
    lists.first.assign(key_count + 1, 0);
    for (const auto& [key, item] : pairs) ++lists.first[static_cast<std::size_t>(key) + 1];
    for (std::size_t k = 0; k < key_count; ++k) lists.first[k + 1] += lists.first[k];
    lists.items.resize(pairs.size());
    std::vector<std::size_t> filled(lists.first.begin(), lists.first.end() - 1);
    for (const auto& [key, item] : pairs) lists.items[filled[key]++] = item;
    return lists;
  }
};

}  // namespace blockflow::detail
