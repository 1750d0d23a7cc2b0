#include "blockflow/registry.h"

#include <algorithm>
#include <stdexcept>

namespace blockflow {

void BlockRegistry::add(BlockType type) {
  if (const BlockType* existing = find(type.name)) {
    throw std::invalid_argument("block type '" + type.name + "' is already registered (by " +
                                existing->origin.to_string() + ")");
  }
  types_.push_back(std::move(type));
}

const BlockType* BlockRegistry::find(std::string_view name) const {
  for (const BlockType& t : types_) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

std::vector<const BlockType*> BlockRegistry::types() const {
  std::vector<const BlockType*> out;
  for (const BlockType& t : types_) out.push_back(&t);
  std::sort(out.begin(), out.end(),
            [](const BlockType* a, const BlockType* b) { return a->name < b->name; });
  return out;
}

const BlockOrigin* BlockRegistry::find_origin(std::string_view name) const {
  for (const BlockOrigin& o : origins_) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

}  // namespace blockflow
