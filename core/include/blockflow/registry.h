// Block types by name. Built-in blocks and plugins register through the same add() call,
// made from a registration function (see plugin.h).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "blockflow/block.h"
#include "blockflow/export.h"
#include "blockflow/parameters.h"
#include "blockflow/text.h"

BLOCKFLOW_API_BEGIN

namespace blockflow {

struct PortDoc {
  std::string name;
  std::string doc;
};

// Where block types came from: the built-in library or a plugin's shared library.
struct BlockOrigin {
  std::string name;  // "built-in", or the plugin's own name
  std::string file;  // the shared library; empty for the built-in library

  // "built-in" or "plugin NAME (FILE)": for messages that must say whose code failed.
  std::string to_string() const {
    return file.empty() ? name : "plugin " + name + " (" + file + ")";
  }
};

struct BlockType {
  using Factory = std::function<std::unique_ptr<Block>(const ParameterValues&)>;

  std::string name;     // the XML `type` attribute
  std::string summary;  // one line
  std::vector<ParameterSpec> parameters;
  std::vector<PortDoc> inputs;  // the spec sheet shown by `blockflow blocks`
  std::vector<PortDoc> outputs;
  Factory factory;  // throws BlockError on bad parameter values
  // Where its output or slope switches: the functions whose sign changes the engine
  // locates in time ("u - lower, u - upper"); empty when it declares none.
  std::string zero_crossings = {};
  // Takes settings: <set name=… value=…/> children (and --set PATH.NAME), whose names its
  // file defines rather than its type (an FMU's parameters); see ParameterValues::settings.
  bool takes_settings = false;
  // Set by register_blocks() (plugin_loader.h), not by the block's author.
  BlockOrigin origin{"built-in", ""};
};

class BlockRegistry {
 public:
  // Throws std::invalid_argument when the name is taken.
  void add(BlockType type);
  const BlockType* find(std::string_view name) const;
  // Sorted by name.
  std::vector<const BlockType*> types() const;
  // The libraries registered so far (register_blocks() records them), in order.
  const std::vector<BlockOrigin>& origins() const { return origins_; }
  const BlockOrigin* find_origin(std::string_view name) const;
  void add_origin(BlockOrigin origin) { origins_.push_back(std::move(origin)); }
  // Empties the registry, handing its types over.
  std::vector<BlockType> release_types() { return std::move(types_); }

 private:
  std::vector<BlockType> types_;
  std::vector<BlockOrigin> origins_;
};

}  // namespace blockflow

BLOCKFLOW_API_END
