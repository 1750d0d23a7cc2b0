// A block that failed without throwing: its plugin's function said so, or the partial
// derivatives it gave were wrong. The run's message says the block "failed", where a block
// whose code threw "threw" (run/faults.cpp).
#pragma once

#include <stdexcept>

namespace blockflow::detail {

class BlockFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace blockflow::detail
