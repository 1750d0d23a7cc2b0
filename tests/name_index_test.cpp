// The flattener's index of block names (core/src/name_index.h).
#include <algorithm>
#include <deque>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "name_index.h"

namespace {

using blockflow::detail::NameIndex;

struct NameIn {
  const std::deque<std::string>* names = nullptr;
  std::string_view operator()(int i) const { return (*names)[static_cast<std::size_t>(i)]; }
};

// Every name hashed alike, to the last slot: each lookup walks the run of slots from there,
// round the end of the table.
struct SameHash {
  std::size_t operator()(std::string_view) const { return ~std::size_t{0}; }  // the last slot
};

}  // namespace

TEST_CASE("the name index finds every name it was given, through its growth", "[name-index]") {
  std::deque<std::string> names;
  NameIndex<NameIn> index(NameIn{&names});
  CHECK(index.find("y0") == -1);  // empty
  // (Appended: GCC 12 warns, wrongly, of "y" + std::string.)
  auto name = [](int i) { return std::string("y").append(std::to_string(i)); };
  for (int i = 0; i < 5000; ++i) {
    names.push_back(name(i));
    REQUIRE(index.try_add(names.back(), i) == i);
  }
  for (int i = 0; i < 5000; ++i) REQUIRE(index.find(name(i)) == i);
  CHECK(index.find("y5000") == -1);
  CHECK(index.find("") == -1);
  CHECK(index.find("y") == -1);

  // A name already there keeps its index, and says which.
  names.push_back("y17");
  CHECK(index.try_add(names.back(), 5000) == 17);
  CHECK(index.find("y17") == 17);

  std::vector<std::string> listed = index.names();
  std::sort(listed.begin(), listed.end());
  std::vector<std::string> given(names.begin(), names.end() - 1);
  std::sort(given.begin(), given.end());
  CHECK(listed == given);
}

TEST_CASE("the name index tells apart names that share a slot", "[name-index]") {
  // One hash for all, reserved small and filled past it: each name is found by comparing
  // it, probing on (around the table's end too), through the table's growth.
  std::deque<std::string> names = {"a", "b", "c", "d", "e", "f", "g", "h", "i", "j",
                                   "k", "l", "m", "n", "o", "p", "q", "r", "s", "t"};
  NameIndex<NameIn, SameHash> index(NameIn{&names});
  index.reserve(2);
  for (int i = 0; i < static_cast<int>(names.size()); ++i) {
    REQUIRE(index.try_add(names[static_cast<std::size_t>(i)], i) == i);
  }
  for (int i = 0; i < static_cast<int>(names.size()); ++i) {
    CHECK(index.find(names[static_cast<std::size_t>(i)]) == i);
  }
  CHECK(index.find("u") == -1);
}
