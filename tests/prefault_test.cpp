// core/src/prefault.h only hints to the kernel: what it must never do is change an array's
// contents or touch memory outside it (ASan and the contents say so), whatever the array's
// size, its filling, and its moving when it grows past what was reserved.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <catch2/catch.hpp>

#include "prefault.h"

TEST_CASE("arrays made present keep what they hold", "[prefault]") {
  for (const std::size_t count :
       {std::size_t{0}, std::size_t{10}, std::size_t{1} << 18, (std::size_t{3} << 20) + 17}) {
    INFO(count);
    std::vector<std::uint32_t> items = {7, 8, 9};
    blockflow::detail::reserve_present(items, count);
    CHECK(items.capacity() >= count);
    REQUIRE(items.size() == 3);
    CHECK(items[0] == 7);
    CHECK(items[2] == 9);
    for (std::size_t i = 3; i < count; ++i) items.push_back(static_cast<std::uint32_t>(i));
    bool kept = true;
    for (std::size_t i = 3; i < count; ++i) kept = kept && items[i] == i;
    CHECK(kept);
  }
  // Odd addresses and sizes: the whole pages inside only.
  std::vector<std::byte> bytes((std::size_t{5} << 20) + 3, std::byte{0x5a});
  blockflow::detail::prefault(bytes.data() + 1, bytes.size() - 2);
  bool kept = true;
  for (const std::byte b : bytes) kept = kept && b == std::byte{0x5a};
  CHECK(kept);
}

TEST_CASE("an array made present ahead of its filling, and past its reservation", "[prefault]") {
  struct Element {
    double value[5];
  };
  std::vector<Element> items;
  items.reserve(300000);  // an estimate, exceeded below: the array moves
  blockflow::detail::PresentAhead<Element> ahead(items);
  const std::size_t count = 700000;
  for (std::size_t i = 0; i < count; ++i) {
    const double v = static_cast<double>(i);
    items.push_back({{v, v + 1, v + 2, v + 3, v + 4}});
    ahead.added();
  }
  REQUIRE(items.size() == count);
  bool kept = true;
  for (std::size_t i = 0; i < count; ++i) {
    const double v = static_cast<double>(i);
    kept = kept && items[i].value[0] == v && items[i].value[4] == v + 4;
  }
  CHECK(kept);
}
