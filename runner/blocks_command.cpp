// blockflow blocks [TYPE]: the block types, from their own declarations.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <string>

#include "commands.h"

namespace blockflow::runner {
namespace {

const char* kind_name(ParameterKind kind) {
  switch (kind) {
    case ParameterKind::kScalar:
      return "scalar";
    case ParameterKind::kVector:
      return "vector";
    case ParameterKind::kMatrix:
      return "matrix";
    case ParameterKind::kText:
      return "text";
  }
  return "?";
}

void print_type(const BlockType& t) {
  // The names' column as wide as the longest name (initial_source), at least 12.
  int w = 12;
  for (const PortDoc& p : t.inputs) w = std::max(w, static_cast<int>(p.name.size()));
  for (const PortDoc& p : t.outputs) w = std::max(w, static_cast<int>(p.name.size()));
  for (const ParameterSpec& p : t.parameters) w = std::max(w, static_cast<int>(p.name.size()));
  std::printf("%s — %s  [%s]\n", t.name.c_str(), t.summary.c_str(), t.origin.to_string().c_str());
  std::printf("  inputs:\n");
  if (t.inputs.empty()) std::printf("    (none)\n");
  for (const PortDoc& p : t.inputs) std::printf("    %-*s %s\n", w, p.name.c_str(), p.doc.c_str());
  std::printf("  outputs:\n");
  if (t.outputs.empty()) std::printf("    (none)\n");
  for (const PortDoc& p : t.outputs) std::printf("    %-*s %s\n", w, p.name.c_str(), p.doc.c_str());
  std::printf("  parameters:\n");
  if (t.parameters.empty()) std::printf("    (none)\n");
  for (const ParameterSpec& p : t.parameters) {
    const std::string value = p.default_value ? "= " + *p.default_value : "required";
    std::printf("    %-*s %-7s %-12s %s\n", w, p.name.c_str(), kind_name(p.kind), value.c_str(),
                p.doc.c_str());
  }
  if (!t.zero_crossings.empty()) std::printf("  zero crossings: %s\n", t.zero_crossings.c_str());
}

// Text as Markdown shows it literally: formulas ("2*pi*f*t", "u_1") must not turn into
// emphasis, "&lt;" into "<", nor a '|' (as in "|u|") end a table's cell.
std::string markdown(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&') {
      out += "&amp;";
    } else if (c == '<') {
      out += "&lt;";
    } else {
      if (c == '|' || c == '*' || c == '_' || c == '\\' || c == '`') out += '\\';
      out += c;
    }
  }
  return out;
}

std::string cell(const std::string& text) {
  return text.empty() ? "—" : markdown(text);
}

// A default value, as code; a '|' in it would still end the cell.
std::string code(const std::string& text) {
  std::string out = "`";
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out + "`";
}

// The reference page (docs/blocks.md is this for the built-in library): an index, then a
// section per type with its ports, parameters and zero crossings.
void print_markdown(const BlockRegistry& registry) {
  std::printf("# Block reference\n\n");
  std::printf(
      "Every block type, from its own declarations: `blockflow blocks --markdown` writes this\n"
      "page (with `--plugin FILE.so`, a plugin's types too), and a test checks that it is\n"
      "current. `blockflow blocks TYPE` shows one type. Vector and matrix parameters are\n"
      "written as in `docs/diagram-format.md` (Expressions).\n\n");
  std::printf("| block | what it does | library |\n|---|---|---|\n");
  for (const BlockType* t : registry.types()) {
    std::string anchor;
    for (char c : t->name) anchor += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::printf("| [`%s`](#%s) | %s | %s |\n", t->name.c_str(), anchor.c_str(),
                cell(t->summary).c_str(), cell(t->origin.to_string()).c_str());
  }
  for (const BlockType* t : registry.types()) {
    std::printf("\n## %s\n\n%s\n\n", t->name.c_str(), markdown(t->summary).c_str());
    std::printf("| port | | |\n|---|---|---|\n");
    for (const PortDoc& p : t->inputs) {
      std::printf("| input | `%s` | %s |\n", p.name.c_str(), cell(p.doc).c_str());
    }
    for (const PortDoc& p : t->outputs) {
      std::printf("| output | `%s` | %s |\n", p.name.c_str(), cell(p.doc).c_str());
    }
    if (t->inputs.empty() && t->outputs.empty()) std::printf("| (none) | | |\n");
    if (!t->parameters.empty()) {
      std::printf("\n| parameter | kind | default | meaning |\n|---|---|---|---|\n");
      for (const ParameterSpec& p : t->parameters) {
        const std::string value = !p.default_value           ? std::string("required")
                                  : p.default_value->empty() ? std::string("(empty)")
                                                             : code(*p.default_value);
        std::printf("| `%s` | %s | %s | %s |\n", p.name.c_str(), kind_name(p.kind), value.c_str(),
                    cell(p.doc).c_str());
      }
    }
    std::printf("\nZero crossings: %s.\n",
                t->zero_crossings.empty() ? "none" : markdown(t->zero_crossings).c_str());
  }
}

// `blockflow blocks DIAGRAM`: each block whose ports and settings its file defines (an
// FMU's variables), as the block describes itself.
int describe_diagram(const BlocksOptions& options) {
  DiagramOptions diagram;
  diagram.diagram = options.type;
  diagram.plugins = options.plugins;
  CompiledModel model;
  if (!load_and_compile(diagram, model)) return kBadInput;
  bool any = false;
  for (const CompiledBlock& b : model.blocks) {
    const std::string text = b.block->describe();
    if (text.empty()) continue;
    std::printf("%sblock '%s' (%s):\n%s", any ? "\n" : "", b.name.c_str(), b.type.c_str(),
                text.c_str());
    any = true;
  }
  if (!any) {
    std::printf(
        "%s: no block is built from a file that defines its ports (an FMU); "
        "`blockflow blocks TYPE` shows a type\n",
        options.type.c_str());
  }
  return kSuccess;
}

}  // namespace

void setup_blocks(CLI::App& app, BlocksOptions& options) {
  CLI::App* command = app.add_subcommand("blocks", "list the block types, or describe one");
  command->add_option("type", options.type,
                      "a block type, or a diagram (.xml): what its blocks built from files hold");
  command->add_flag("--markdown", options.markdown,
                    "every type's reference as Markdown (docs/blocks.md is the built-in one)");
  add_plugin_option(*command, options.plugins);
}

int run_blocks(const BlocksOptions& options) {
  BlockRegistry registry;
  try {
    registry = make_registry(options.plugins);
  } catch (const DiagramError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kBadInput;
  }
  if (options.markdown) {
    print_markdown(registry);
    return kSuccess;
  }
  if (options.type.empty()) {
    // By library, so that a plugin's types are seen as its.
    for (const BlockOrigin& origin : registry.origins()) {
      std::printf("%s:\n", origin.to_string().c_str());
      for (const BlockType* t : registry.types()) {
        if (t->origin.name != origin.name) continue;
        std::printf("  %-22s %s\n", t->name.c_str(), t->summary.c_str());
      }
    }
    return kSuccess;
  }
  if (options.type.size() > 4 && options.type.substr(options.type.size() - 4) == ".xml") {
    return describe_diagram(options);
  }
  const BlockType* type = registry.find(options.type);
  if (type == nullptr) {
    std::vector<std::string> names;
    for (const BlockType* t : registry.types()) names.push_back(t->name);
    std::fprintf(stderr, "blockflow: error: unknown block type '%s'%s\n", options.type.c_str(),
                 did_you_mean(options.type, names).c_str());
    return kBadInput;
  }
  print_type(*type);
  return kSuccess;
}

}  // namespace blockflow::runner
