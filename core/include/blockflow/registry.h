// Block types by name. Built-in blocks and plugins register through the same add() call.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "blockflow/block.h"
#include "blockflow/parameters.h"
#include "blockflow/text.h"

namespace blockflow {

struct PortDoc {
  std::string name;
  std::string doc;
};

struct BlockType {
  using Factory = std::function<std::unique_ptr<Block>(const ParameterValues&)>;

  std::string name;     // the XML `type` attribute
  std::string summary;  // one line
  std::vector<ParameterSpec> parameters;
  std::vector<PortDoc> inputs;  // the spec sheet shown by `blockflow blocks`
  std::vector<PortDoc> outputs;
  Factory factory;  // throws BlockError on bad parameter values
  std::string origin = "built-in";
};

class BlockRegistry {
 public:
  // Throws std::invalid_argument when the name is taken.
  void add(BlockType type);
  const BlockType* find(std::string_view name) const;
  // Sorted by name.
  std::vector<const BlockType*> types() const;

 private:
  std::vector<BlockType> types_;
};

}  // namespace blockflow
