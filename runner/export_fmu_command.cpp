// blockflow export-fmu DIAGRAM -o model.fmu: the diagram as an FMI 2.0 or 3.0 co-simulation FMU
// (docs/fmi.md, "Export"). The archive holds modelDescription.xml, the FMU's binary (the
// engine, the built-in blocks and the FMI functions, libblockflow_fmu.so, built with
// blockflow) and the diagram with the subsystem files it includes, as resources.
#include <minizip/zip.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "blockflow/error.h"
#include "blockflow/text.h"
#include "commands.h"
#include "fmi/export/exported_description.h"
#include "fmi/export/exported_model.h"
#include "output_file.h"

namespace blockflow::runner {
namespace {

namespace fs = std::filesystem;
using fmi::ExportedVariable;

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw std::runtime_error("cannot read " + path);
  return text.str();
}

// A C identifier from the diagram's name: the binary's file name and the FMU's
// modelIdentifier.
std::string model_identifier(const std::string& name) {
  std::string id;
  for (char c : name) id += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (id.empty() || std::isdigit(static_cast<unsigned char>(id[0]))) id = "m_" + id;
  return id;
}

// The subsystem files a diagram includes, each once, by its absolute path.
void collect_files(const DiagramDefinition& d, std::set<fs::path>& files) {
  for (const SubsystemDefinition& s : d.subsystems) {
    if (s.body) collect_files(*s.body, files);
    if (s.file.empty()) continue;
    const fs::path path =
        fs::absolute(fs::path(s.where.file.str()).parent_path() / s.file).lexically_normal();
    if (!files.insert(path).second) continue;
    collect_files(load_diagram_file(path.string()), files);
  }
}

// The deepest directory that holds every one of `files`.
fs::path common_directory(const std::set<fs::path>& files) {
  fs::path common = files.begin()->parent_path();
  for (const fs::path& f : files) {
    const fs::path directory = f.parent_path();
    fs::path shared;
    auto a = common.begin();
    auto b = directory.begin();
    for (; a != common.end() && b != directory.end() && *a == *b; ++a, ++b) shared /= *a;
    common = shared;
  }
  return common;
}

// The FMU's binary, built with blockflow: beside the runner in a build tree (bin/, lib/),
// or where it is installed.
std::string fmu_library() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  for (const fs::path& candidate : {exe.parent_path() / ".." / "lib" / "libblockflow_fmu.so",
                                    exe.parent_path() / ".." / BLOCKFLOW_INSTALL_LIBDIR /
                                        "blockflow" / "libblockflow_fmu.so"}) {
    if (fs::is_regular_file(candidate, ec)) return candidate.lexically_normal().string();
  }
  throw std::runtime_error("cannot find libblockflow_fmu.so, the FMU's binary, beside " +
                           exe.string());
}

void add_to_zip(zipFile zip, const std::string& name, const std::string& bytes) {
  zip_fileinfo info{};
  // A fixed date (1980-01-01, the format's first): the same diagram makes the same archive.
  info.tmz_date.tm_mday = 1;
  if (zipOpenNewFileInZip64(zip, name.c_str(), &info, nullptr, 0, nullptr, 0, nullptr, Z_DEFLATED,
                            Z_DEFAULT_COMPRESSION, bytes.size() > 0xffffffffu) != ZIP_OK ||
      zipWriteInFileInZip(zip, bytes.data(), static_cast<unsigned>(bytes.size())) != ZIP_OK ||
      zipCloseFileInZip(zip) != ZIP_OK) {
    throw std::runtime_error("cannot write " + name + " into the archive");
  }
}

}  // namespace

void setup_export_fmu(CLI::App& app, ExportFmuOptions& options) {
  CLI::App* command = app.add_subcommand(
      "export-fmu", "Write a diagram with top-level inports and outports as an FMU");
  command->add_option("diagram", options.diagram, "The diagram (XML)")->required();
  command->add_option("-o,--out", options.out, "The FMU to write (.fmu)")->required();
  command->add_option("--fmi", options.fmi_version, "FMI version: 2 or 3 (default 2)")
      ->check(CLI::IsMember({"2", "3"}));
  command->add_option("--interface", options.interface, "cs (co-simulation)")
      ->check(CLI::IsMember({"cs"}));
}

int run_export_fmu(const ExportFmuOptions& options) {
  const int version = options.fmi_version == "3" ? 3 : 2;
  std::string id;
  std::string description;
  std::string top;                           // the diagram's path in the archive
  std::map<std::string, std::string> files;  // in the archive -> on disk
  try {
    const fmi::ExportedModel model(options.diagram);
    const fs::path diagram = fs::absolute(options.diagram).lexically_normal();
    std::set<fs::path> all{diagram};
    collect_files(load_diagram_file(options.diagram), all);
    // The files as they lie below the directory that holds them all, so that the paths the
    // diagrams name one another by still lead there.
    const fs::path common = common_directory(all);
    for (const fs::path& f : all) {
      files["resources/model/" + f.lexically_relative(common).string()] = f.string();
    }
    top = "model/" + diagram.lexically_relative(common).string();
    id = model_identifier(model.name());
    description = fmi::exported_model_description(model, version, id,
                                                  fmi::instantiation_token(read_bytes(diagram)));
  } catch (const DiagramError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "blockflow: error: %s\n", e.what());
    return kBadInput;
  }

  OutputFile out(options.out);
  if (!out.error().empty()) {
    std::fprintf(stderr, "blockflow: error: cannot write %s: %s\n", options.out.c_str(),
                 out.error().c_str());
    return kBadInput;
  }
  try {
    const std::string target = out.path_for_program();
    zipFile zip = zipOpen64(target.c_str(), APPEND_STATUS_CREATE);
    if (zip == nullptr) {
      std::fprintf(stderr, "blockflow: error: cannot write the FMU to %s: %s\n",
                   options.out.c_str(), std::strerror(errno));
      return kBadInput;
    }
    try {
      add_to_zip(zip, "modelDescription.xml", description);
      // The platform's directory: FMI 2.0 section 2.4, FMI 3.0 section 2.5.1.
      const std::string binaries = version == 3 ? "binaries/x86_64-linux/" : "binaries/linux64/";
      add_to_zip(zip, binaries + id + ".so", read_bytes(fmu_library()));
      add_to_zip(zip, std::string("resources/") + fmi::kExportedDiagramIndex, top + "\n");
      for (const auto& [inside, on_disk] : files) add_to_zip(zip, inside, read_bytes(on_disk));
    } catch (...) {
      zipClose(zip, nullptr);
      throw;
    }
    if (zipClose(zip, nullptr) != ZIP_OK) throw std::runtime_error("cannot finish the archive");
    if (!out.commit()) throw std::runtime_error("cannot write " + options.out);
  } catch (const std::exception& e) {
    out.discard();
    std::fprintf(stderr, "blockflow: error: %s\n", e.what());
    return kSimulationFailed;
  }
  return kSuccess;
}

}  // namespace blockflow::runner
