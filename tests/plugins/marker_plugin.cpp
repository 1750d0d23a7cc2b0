// Writes the file named by BLOCKFLOW_TEST_MARKER the moment it is loaded (before any entry
// point is called): proof, when the file is absent, that a library was never loaded.
#include <cstdio>
#include <cstdlib>

#include "broken_plugins.h"

namespace {

__attribute__((constructor)) void leave_marker() {
  if (const char* path = std::getenv("BLOCKFLOW_TEST_MARKER")) {
    if (std::FILE* f = std::fopen(path, "w")) std::fclose(f);
  }
}

void register_nothing(blockflow::BlockRegistry&) {}

}  // namespace

BLOCKFLOW_PLUGIN("marker", register_nothing)
