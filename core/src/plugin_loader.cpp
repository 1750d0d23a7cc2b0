#include "blockflow/plugin_loader.h"

#include <dlfcn.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "blockflow/error.h"
#include "plugin_host.h"

namespace blockflow {
namespace {

[[noreturn]] void fail(const std::string& file, const std::string& message) {
  throw DiagramError({file, 0}, message);
}

std::string where_of(const BlockOrigin& origin) {
  return origin.file.empty() ? origin.name : origin.file;
}

}  // namespace

void register_blocks(BlockRegistry& registry, const BlockOrigin& origin,
                     const std::function<void(BlockRegistry&)>& function) {
  if (const BlockOrigin* loaded = registry.find_origin(origin.name)) {
    fail(where_of(origin), "a library called '" + origin.name + "' is already loaded (" +
                               loaded->to_string() + "); plugin names must be unique");
  }
  // Registered apart first, so that a failure leaves `registry` as it was.
  BlockRegistry staged;
  try {
    function(staged);
  } catch (...) {
    fail(where_of(origin), "registering the library's block types failed: " + describe_exception());
  }
  std::vector<BlockType> types = staged.release_types();
  for (const BlockType& type : types) {
    if (const BlockType* existing = registry.find(type.name)) {
      const BlockOrigin& owner = existing->origin;
      fail(where_of(origin), "the library registers the block type '" + type.name + "', which " +
                                 (owner.file.empty() ? "the built-in library" : owner.to_string()) +
                                 " already has");
    }
  }
  for (BlockType& type : types) {
    type.origin = origin;
    registry.add(std::move(type));
  }
  registry.add_origin(origin);
}

void load_plugin(BlockRegistry& registry, const std::string& file) {
  std::error_code ec;
  const std::filesystem::path path = std::filesystem::canonical(file, ec);
  if (ec) fail(file, "cannot load the plugin: " + ec.message());
  const std::string canonical = path.string();
  for (const BlockOrigin& o : registry.origins()) {
    if (o.file == canonical) return;  // named twice (say by --plugin and the search path)
  }

  // RTLD_NOW: a symbol the plugin lacks is reported here, not as a crash mid-run.
  void* library = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library == nullptr) fail(file, std::string("cannot load the plugin: ") + dlerror());
  dlerror();
  auto entry = reinterpret_cast<bf_plugin_entry>(dlsym(library, BF_PLUGIN_ENTRY));
  if (entry == nullptr) {
    // Plugins built before the C boundary had these entry points instead.
    const bool older = dlsym(library, "blockflow_plugin_abi_version") != nullptr;
    dlclose(library);
    fail(file, older ? "the plugin was built for blockflow's former C++ plugin interface; "
                       "rebuild it against this blockflow's blockflow/plugin.h"
                     : std::string("not a blockflow plugin: it has no entry point '") +
                           BF_PLUGIN_ENTRY +
                           "' (define it with BLOCKFLOW_PLUGIN from blockflow/plugin.h, or "
                           "blockflow/plugin_abi.h's descriptor)");
  }
  const bf_plugin* descriptor = entry();
  if (descriptor == nullptr) {
    dlclose(library);
    fail(file, std::string(BF_PLUGIN_ENTRY) + "() returned NULL");
  }
  // Not closed when registering fails either: its open() may have handed out what it set up.
  detail::register_plugin(registry, {"", canonical}, *descriptor);
  // Never dlclose()d: the registry's factories, and every block they make, are its code.
}

std::vector<std::string> plugins_on_path(std::string_view search_path) {
  std::vector<std::string> files;
  std::size_t begin = 0;
  while (begin <= search_path.size()) {
    std::size_t end = search_path.find(':', begin);
    if (end == std::string_view::npos) end = search_path.size();
    const std::string directory(search_path.substr(begin, end - begin));
    begin = end + 1;
    std::error_code ec;
    if (directory.empty() || !std::filesystem::is_directory(directory, ec)) continue;
    std::vector<std::string> here;
    for (const auto& entry : std::filesystem::directory_iterator(directory, ec)) {
      if (entry.path().extension() == ".so" && entry.is_regular_file(ec)) {
        here.push_back(entry.path().string());
      }
    }
    std::sort(here.begin(), here.end());
    files.insert(files.end(), here.begin(), here.end());
  }
  return files;
}

}  // namespace blockflow
