#include "library.h"

#include "adaptive.h"
#include "arithmetic.h"
#include "continuous.h"
#include "discrete.h"
#include "mechanical.h"
#include "routing.h"
#include "sources.h"

namespace blockflow {

void register_builtin_blocks(BlockRegistry& registry) {
  blocks::register_source_blocks(registry);
  blocks::register_arithmetic_blocks(registry);
  blocks::register_discrete_blocks(registry);
  blocks::register_continuous_blocks(registry);
  blocks::register_routing_blocks(registry);
  blocks::register_mechanical_blocks(registry);
  blocks::register_adaptive_blocks(registry);
}

BlockRegistry builtin_registry() {
  BlockRegistry registry;
  register_builtin_blocks(registry);
  return registry;
}

}  // namespace blockflow
