// What the README and docs promise about the blocks, read from the files themselves: every
// block they list is registered, every registered block is listed, and `blockflow blocks
// TYPE` shows the ports a block of that type really has.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "blockflow/expression.h"
#include "library.h"
#include "routing.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

using Names = std::set<std::string>;

std::string read_source(const std::string& relative) {
  std::ifstream in(source_path(relative));
  REQUIRE(in.good());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The words that look like type names (Saturation, LuGreFriction's) in the passage of
// `file` from `begin` (excluded) to the first `end` after it. A passage that is gone fails:
// a reworded doc must move this test along, not silently escape it.
Names names_in(const std::string& file, const std::string& begin, const std::string& end) {
  const std::string text = read_source(file);
  const std::size_t from = text.find(begin);
  INFO(file << " has no passage starting '" << begin << "'");
  REQUIRE(from != std::string::npos);
  const std::size_t to = text.find(end, from + begin.size());
  REQUIRE(to != std::string::npos);
  const std::string passage = text.substr(from + begin.size(), to - from - begin.size());
  Names names;
  const std::regex word("[A-Z][A-Za-z0-9]+");
  for (auto it = std::sregex_iterator(passage.begin(), passage.end(), word);
       it != std::sregex_iterator(); ++it) {
    names.insert(it->str());
  }
  return names;
}

Names registered(const BlockRegistry& registry) {
  Names names;
  for (const BlockType* type : registry.types()) names.insert(type->name);
  return names;
}

// Values for the parameters a type requires, by parameter name: a type with a required
// parameter not listed here fails the tests below until it is added.
const std::map<std::string, std::string> kRequiredExamples = {
    {"sample_time", "0.1"},
    {"J", "0.01"},
    {"indices", "2, 1"},
    {"file", BLOCKFLOW_SOURCE_DIR "/tests/data/from_file_pwl.csv"},
    {"column", "u"}};
// Where a type needs its own example of a parameter another type also requires.
const std::map<std::pair<std::string, std::string>, std::string> kTypeExamples = {
    {{"FMU", "file"}, BLOCKFLOW_TEST_FMUS "/TestLag2.fmu"}};

// A block of `type` built from its defaults (and the examples above), as the compiler
// builds one.
std::unique_ptr<Block> make_block(const BlockType& type) {
  ExpressionScope scope;
  ParameterValues values;
  for (const ParameterSpec& p : type.parameters) {
    ParameterValues::Value v;
    v.kind = p.kind;
    if (p.default_value) {
      v.text = *p.default_value;
    } else {
      INFO(type.name << " requires '" << p.name << "': give it an example in kRequiredExamples");
      const auto own = kTypeExamples.find({type.name, p.name});
      REQUIRE((own != kTypeExamples.end() || kRequiredExamples.count(p.name) == 1));
      v.text = own != kTypeExamples.end() ? own->second : kRequiredExamples.at(p.name);
    }
    if (p.kind == ParameterKind::kVector) v.numbers = scope.vector(v.text);
    if (p.kind == ParameterKind::kScalar) v.numbers.setConstant(1, 1, scope.scalar(v.text));
    if (p.kind == ParameterKind::kMatrix) v.numbers = scope.matrix(v.text, &v.has_rows);
    values.set(p.name, v);
  }
  return type.factory(values);
}

// The types whose blocks declare zero crossings, with inputs of width 2 where the width is
// free (Demux's default splits its input in two).
Names with_zero_crossings(const BlockRegistry& registry) {
  Names names;
  for (const BlockType* type : registry.types()) {
    const std::unique_ptr<Block> block = make_block(*type);
    std::vector<int> in, out;
    for (const PortDeclaration& p : block->inputs()) {
      in.push_back(p.width == kInheritedWidth ? 2 : p.width);
    }
    for (const PortDeclaration& p : block->outputs()) out.push_back(p.width);
    block->infer_output_widths(in, out);
    for (int& w : out) w = w == kInheritedWidth ? 2 : w;
    Configuration config(in, out);
    block->configure(config);
    if (config.zero_crossing_count() > 0) names.insert(type->name);
  }
  return names;
}

// What `command` prints on standard output; fails the test on a non-zero exit.
std::string output_of(const std::string& command) {
  std::FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string text;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) text.append(buffer, n);
  INFO(command);
  REQUIRE(pclose(pipe) == 0);
  return text;
}

// The port names a `blockflow blocks TYPE` page lists under `heading` ("inputs:"), one a
// line: a name, or "1, 2, ..." for ports numbered from 1 whose count is a parameter's.
// The ports a type's page lists under `heading`; `with_conditional`: also those whose doc
// begins "(CONDITION)", declared only under some parameter values.
std::vector<std::string> page_ports(const std::string& page, const std::string& heading,
                                    bool with_conditional = false) {
  std::istringstream lines(page);
  std::vector<std::string> ports;
  bool inside = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("  ", 0) == 0 && line.rfind("    ", 0) != 0) {  // a heading
      inside = line == "  " + heading;
      continue;
    }
    if (!inside || line.rfind("    ", 0) != 0) continue;
    const std::string entry = line.substr(4);
    if (entry == "(none)") continue;
    // "NAME  (CONDITION) doc": a port that only some parameter values declare.
    const std::size_t doc = entry.find_first_not_of(' ', entry.find(' '));
    if (doc != std::string::npos && entry[doc] == '(' && !with_conditional) continue;
    ports.push_back(entry.rfind("1, 2, ...", 0) == 0 ? "1, 2, ..."
                                                     : entry.substr(0, entry.find(' ')));
  }
  return ports;
}

// `declared` (a block's ports) as its page should list them: numbered ports 1..N as one
// "1, 2, ..." line.
std::vector<std::string> as_listed(const std::vector<PortDeclaration>& declared) {
  std::vector<std::string> names;
  bool numbered = !declared.empty();
  for (std::size_t i = 0; i < declared.size(); ++i) {
    numbered &= declared[i].name == std::to_string(i + 1);
    names.push_back(declared[i].name);
  }
  if (numbered) return {"1, 2, ..."};
  return names;
}

}  // namespace

TEST_CASE("the README lists exactly the registered block types", "[docs][registry]") {
  const BlockRegistry registry = builtin_registry();
  CHECK(names_in("README.md", "Blocks: ", "\n\n") == registered(registry));
}

TEST_CASE("every block the docs name in a list is registered, and each list is whole",
          "[docs][registry]") {
  const BlockRegistry registry = builtin_registry();
  const Names all = registered(registry);
  // The routing family, as its own registration function registers it.
  BlockRegistry routing;
  blocks::register_routing_blocks(routing);
  CHECK(names_in("docs/diagram-format.md", "Routing blocks: ", "\n\n") == registered(routing));

  // A type's spec sheet says where it switches exactly when its blocks declare crossings.
  const Names crossing = with_zero_crossings(registry);
  CHECK(crossing.count("Abs") == 1);
  for (const BlockType* type : registry.types()) {
    INFO(type->name);
    if (crossing.count(type->name) == 1) {
      CHECK(!type->zero_crossings.empty());
    } else {  // none with its defaults: none at all, or only with some ("with a square ...")
      CHECK((type->zero_crossings.empty() || type->zero_crossings.rfind("with ", 0) == 0));
    }
  }
  // The docs' examples of blocks with a switch: some of them, each real (docs/blocks.md has
  // them all).
  for (const auto& [file, begin, end] :
       {std::tuple{"docs/diagram-format.md", "zero-crossing function changes", ")"},
        {"docs/solvers.md", "functions, for example", ". While"},
        {"docs/writing-blocks.md", "A block with a switch (", ")"}}) {
    const Names examples = names_in(file, begin, end);
    INFO(file);
    CHECK(examples.size() >= 3);
    for (const std::string& name : examples) {
      INFO(name);
      CHECK(crossing.count(name) == 1);
    }
  }

  // The diagrams written out in the README and the format's reference use registered types
  // (docs/plugins.md and docs/writing-blocks.md show blocks that they define themselves).
  for (const char* file : {"README.md", "docs/diagram-format.md", "docs/solvers.md"}) {
    const std::string text = read_source(file);
    const std::regex type("type=\"([A-Za-z0-9]+)\"");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), type);
         it != std::sregex_iterator(); ++it) {
      INFO(file << ": " << it->str());
      CHECK(all.count((*it)[1].str()) == 1);
    }
  }
}

TEST_CASE("every registered type has a `blockflow blocks` page with its blocks' ports",
          "[docs][registry][cli]") {
  const BlockRegistry registry = builtin_registry();
  const std::string blockflow = BLOCKFLOW_BINARY;
  const std::string list = output_of(blockflow + " blocks");
  for (const BlockType* type : registry.types()) {
    INFO(type->name);
    CHECK(list.find("\n  " + type->name + " ") != std::string::npos);
    const std::string page = output_of(blockflow + " blocks " + type->name);
    CHECK(page.rfind(type->name + " — " + type->summary, 0) == 0);
    // A block built from the defaults. Where the number of ports is a parameter's (Sum's
    // signs, Product's ops, Mux's inputs, Demux's outputs or widths) the page says
    // "1, 2, ...", and what is checkable is that the ports are numbered so.
    // Where the ports are a file's (an FMU's variables), the page says so in parentheses.
    if (page_ports(page, "inputs:") == std::vector<std::string>{"(the"}) continue;
    const std::unique_ptr<Block> block = make_block(*type);
    CHECK(page_ports(page, "inputs:") == as_listed(block->inputs()));
    CHECK(page_ports(page, "outputs:") == as_listed(block->outputs()));
  }
  // docs/blocks.md is the reference `blockflow blocks --markdown` writes today.
  INFO("docs/blocks.md is stale: build/bin/blockflow blocks --markdown > docs/blocks.md");
  CHECK(read_source("docs/blocks.md") == output_of(blockflow + " blocks --markdown"));
  // The Integrator's conditional ports, all declared at once.
  const std::unique_ptr<Block> all =
      make_builtin_block("Integrator", {{"lower", "-1"},
                                        {"reset", "rising"},
                                        {"initial_source", "external"},
                                        {"saturation_port", "on"},
                                        {"state_port", "on"}});
  const std::string page = output_of(blockflow + " blocks Integrator");
  CHECK(page_ports(page, "inputs:", true) == as_listed(all->inputs()));
  CHECK(page_ports(page, "outputs:", true) == as_listed(all->outputs()));
  // A port count that follows a parameter is numbered at any count.
  const BlockType* sum = registry.find("Sum");
  REQUIRE(sum != nullptr);
  ParameterValues three;
  three.set("signs", {ParameterKind::kText, {}, false, "+-+"});
  CHECK(as_listed(sum->factory(three)->inputs()) == std::vector<std::string>{"1, 2, ..."});
}
