// The flattener's index of block names (core/src/name_index.h), and the loader's two ways
// in: a file read into the parser's buffer and text given whole must read the same.
#include <algorithm>
#include <cstdio>
#include <deque>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "blockflow/diagram.h"
#include "blockflow/error.h"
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

std::string text_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string error_of(auto&& load) {
  try {
    load();
  } catch (const blockflow::DiagramError& e) {
    return e.what();
  }
  return "";
}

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

TEST_CASE("a diagram file reads as its text does, faults included", "[loader]") {
  const std::string dir = BLOCKFLOW_SOURCE_DIR;
  for (const char* name : {"/diagrams/pid_lugre.xml", "/examples/fmu/mass_spring_damper.xml"}) {
    const std::string path = dir + name;
    const blockflow::DiagramDefinition from_file = blockflow::load_diagram_file(path);
    const blockflow::DiagramDefinition from_text =
        blockflow::load_diagram_text(text_of(path), path);
    REQUIRE(from_file.blocks.size() == from_text.blocks.size());
    REQUIRE(!from_file.blocks.empty());
    for (std::size_t b = 0; b < from_file.blocks.size(); ++b) {
      CHECK(from_file.blocks[b].name == from_text.blocks[b].name);
      CHECK(from_file.blocks[b].parameters == from_text.blocks[b].parameters);
      CHECK(from_file.blocks[b].where.to_string() == from_text.blocks[b].where.to_string());
    }
    CHECK(from_file.connections.size() == from_text.connections.size());
  }

  const std::string broken = "/tmp/blockflow_name_index_test_broken.xml";
  const std::string text =
      "<diagram name=\"d\">\n  <block type=\"Gain\" name=\"g\"/>\n  <block type=\"Gain\" "
      "name=\"h\">\n</diagram>\n";
  std::ofstream(broken, std::ios::binary) << text;
  const std::string from_file = error_of([&] { blockflow::load_diagram_file(broken); });
  CHECK(from_file.find(broken + ":4: error: malformed XML: mismatched tag") == 0);
  CHECK(from_file == error_of([&] { blockflow::load_diagram_text(text, broken); }));
  std::remove(broken.c_str());

  const std::string empty = "/tmp/blockflow_name_index_test_empty.xml";
  std::ofstream(empty, std::ios::binary).flush();
  const std::string of_empty = error_of([&] { blockflow::load_diagram_file(empty); });
  CHECK(of_empty.find(empty + ":1: error: malformed XML: no element found") == 0);
  std::remove(empty.c_str());
}
