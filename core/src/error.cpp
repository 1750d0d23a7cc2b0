#include "blockflow/error.h"

#include <mutex>
#include <unordered_set>

namespace blockflow {

FileName::FileName(const std::string& name) {
  if (name.empty()) return;
  // A process names few files: they are kept to its end (a node's address never changes).
  static std::mutex mutex;
  static auto* names = new std::unordered_set<std::string>();  // outlives static destructors
  const std::lock_guard<std::mutex> lock(mutex);
  name_ = &*names->insert(name).first;
}

}  // namespace blockflow
