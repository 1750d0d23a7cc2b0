// The loader's two ways in: a file read straight into the parser's buffer, and text given
// whole (load_diagram_text, and a pipe), must read alike, faults included.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "blockflow/diagram.h"
#include "blockflow/error.h"
#include "support.h"

namespace {

using blockflow::testing::diagram_error;
using blockflow::testing::source_path;

std::string text_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A file of its own for this test, removed at the end.
struct ScratchFile {
  explicit ScratchFile(const std::string& text, const char* name)
      : path((std::filesystem::temp_directory_path() /
              ("blockflow_loader_test_" + std::to_string(::getpid()) + "_" + name))
                 .string()) {
    std::ofstream(path, std::ios::binary) << text;
  }
  ~ScratchFile() { std::remove(path.c_str()); }
  std::string path;
};

}  // namespace

TEST_CASE("a diagram file reads as its text does", "[loader]") {
  // Tags on one line and tags over several (their attributes' lines, a matrix's rows).
  for (const char* name :
       {"diagrams/pid_lugre.xml", "diagrams/servo_lugre.xml", "diagrams/rbf_pid_lugre.xml",
        "examples/models/thermostat.xml", "examples/models/lookup_actuator.xml"}) {
    INFO(name);
    const std::string path = source_path(name);
    const blockflow::DiagramDefinition file = blockflow::load_diagram_file(path);
    const blockflow::DiagramDefinition text = blockflow::load_diagram_text(text_of(path), path);
    REQUIRE(!file.blocks.empty());
    REQUIRE(file.blocks.size() == text.blocks.size());
    for (std::size_t b = 0; b < file.blocks.size(); ++b) {
      const blockflow::BlockDefinition& f = file.blocks[b];
      const blockflow::BlockDefinition& t = text.blocks[b];
      CHECK(f.name == t.name);
      CHECK(f.type == t.type);
      CHECK(f.parameters == t.parameters);
      CHECK(f.parameter_lines == t.parameter_lines);
      CHECK(f.where.to_string() == t.where.to_string());
      REQUIRE(f.sets.size() == t.sets.size());
      for (std::size_t s = 0; s < f.sets.size(); ++s) {
        CHECK(f.sets[s].name == t.sets[s].name);
        CHECK(f.sets[s].expression == t.sets[s].expression);
      }
    }
    REQUIRE(file.connections.size() == text.connections.size());
    for (std::size_t c = 0; c < file.connections.size(); ++c) {
      CHECK(file.connections[c].from == text.connections[c].from);
      CHECK(file.connections[c].to == text.connections[c].to);
      CHECK(file.connections[c].where.line == text.connections[c].where.line);
    }
    CHECK(file.subsystems.size() == text.subsystems.size());
    CHECK(file.logs.size() == text.logs.size());
  }
}

TEST_CASE("a diagram file's faults are its text's", "[loader]") {
  const std::string text =
      "<diagram name=\"d\">\n  <block type=\"Gain\" name=\"g\"/>\n  <block type=\"Gain\" "
      "name=\"h\">\n</diagram>\n";
  const ScratchFile broken(text, "broken.xml");
  const std::string from_file = diagram_error([&] { blockflow::load_diagram_file(broken.path); });
  CHECK(from_file.find(broken.path + ":4: error: malformed XML: mismatched tag") == 0);
  CHECK(from_file == diagram_error([&] { blockflow::load_diagram_text(text, broken.path); }));

  const ScratchFile empty("", "empty.xml");
  const std::string of_empty = diagram_error([&] { blockflow::load_diagram_file(empty.path); });
  CHECK(of_empty.find(empty.path + ":1: error: malformed XML: no element found") == 0);
  CHECK(of_empty == diagram_error([&] { blockflow::load_diagram_text("", empty.path); }));
}

TEST_CASE("a diagram from a pipe reads as from its file", "[loader]") {
  // Its size unknown: read as it comes, not into the parser's buffer at once.
  const std::string path = source_path("diagrams/servo_lugre.xml");
  const std::string fifo = (std::filesystem::temp_directory_path() /
                            ("blockflow_loader_test_" + std::to_string(::getpid()) + ".fifo"))
                               .string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  std::thread writer([&] { std::ofstream(fifo, std::ios::binary) << text_of(path); });
  const blockflow::DiagramDefinition piped = blockflow::load_diagram_file(fifo);
  writer.join();
  std::remove(fifo.c_str());
  const blockflow::DiagramDefinition file = blockflow::load_diagram_file(path);
  REQUIRE(piped.blocks.size() == file.blocks.size());
  for (std::size_t b = 0; b < file.blocks.size(); ++b) {
    CHECK(piped.blocks[b].parameters == file.blocks[b].parameters);
    CHECK(piped.blocks[b].parameter_lines == file.blocks[b].parameter_lines);
    CHECK(piped.blocks[b].where.line == file.blocks[b].where.line);
  }
}
