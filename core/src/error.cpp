#include "blockflow/error.h"

#include <mutex>
#include <unordered_set>

namespace blockflow {

FileName::FileName(const std::string& name) {
  if (name.empty()) return;
  // A process names few files: they are kept to its end (a node's address never changes).
  // Destroyed with the library that holds them (not leaked on purpose): an exported FMU's
  // binary holds an engine of its own, which a master unloads.
  static std::mutex mutex;
  static std::unordered_set<std::string> names;
  const std::lock_guard<std::mutex> lock(mutex);
  name_ = &*names.insert(name).first;
}

}  // namespace blockflow
