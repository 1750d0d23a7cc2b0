// blockflow blocks [TYPE]: the block types, from their own declarations.
#include <cstdio>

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
  std::printf("%s — %s  [%s]\n", t.name.c_str(), t.summary.c_str(), t.origin.to_string().c_str());
  std::printf("  inputs:\n");
  if (t.inputs.empty()) std::printf("    (none)\n");
  for (const PortDoc& p : t.inputs) std::printf("    %-12s %s\n", p.name.c_str(), p.doc.c_str());
  std::printf("  outputs:\n");
  for (const PortDoc& p : t.outputs) std::printf("    %-12s %s\n", p.name.c_str(), p.doc.c_str());
  std::printf("  parameters:\n");
  if (t.parameters.empty()) std::printf("    (none)\n");
  for (const ParameterSpec& p : t.parameters) {
    const std::string value = p.default_value ? "= " + *p.default_value : "required";
    std::printf("    %-12s %-7s %-12s %s\n", p.name.c_str(), kind_name(p.kind), value.c_str(),
                p.doc.c_str());
  }
}

}  // namespace

void setup_blocks(CLI::App& app, BlocksOptions& options) {
  CLI::App* command = app.add_subcommand("blocks", "list the block types, or describe one");
  command->add_option("type", options.type, "a block type");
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
