// blockflow export-fmu DIAGRAM -o model.fmu: the diagram as an FMI 2.0 or 3.0 co-simulation FMU
// (docs/fmi.md, "Export"). The archive holds modelDescription.xml, the FMU's binary (the
// engine, the built-in blocks and the FMI functions, libblockflow_fmu.so, built with
// blockflow) and the diagram with the subsystem files it includes, as resources.
#include <minizip/zip.h>
#include <stdlib.h>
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
#include "fmi/fmu_archive.h"
#include "output_file.h"

namespace blockflow::runner {
namespace {

namespace fs = std::filesystem;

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
    if (fs::path(s.file).is_absolute()) {
      // The FMU would read it from there, not from its resources.
      throw DiagramError(s.where, "subsystem '" + s.name + "': its file '" + s.file +
                                      "' is named by an absolute path, which an FMU cannot "
                                      "carry: name it relative to the diagram");
    }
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

// Where the FMU's files go, staged as the archive will hold them, and the diagram compiled
// from there, as the FMU's binary will: a file a block names but the FMU does not carry
// (FromFile's CSV, an FMU inside) is found missing now, not on the master's machine.
// Returns the faults found there, as `validate` would print them, or "".
std::string check_self_contained(const std::map<std::string, std::string>& files,
                                 const std::string& top, const fs::path& common) {
  std::string name = (fs::temp_directory_path() / "blockflow-export-XXXXXX").string();
  const char* made = mkdtemp(name.data());
  if (made == nullptr)
    throw std::runtime_error(std::string("cannot stage the FMU: ") + std::strerror(errno));
  const fs::path stage(made);
  struct Remove {
    fs::path path;
    ~Remove() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  } remove{stage};
  for (const auto& [inside, on_disk] : files) {
    fs::create_directories((stage / inside).parent_path());
    fs::copy_file(on_disk, stage / inside);
  }
  const fs::path resources = stage / "resources";
  try {
    const fmi::ExportedModel staged((resources / top).string());
  } catch (const DiagramError& e) {
    // Each fault's file as the user knows it (the staged paths are the diagram's own below
    // `common`); a path inside a message, as the FMU would see it.
    const std::string staged = (resources / "model").string() + "/";
    std::string text;
    std::istringstream lines(e.what());
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind(staged, 0) == 0) line = (common / line.substr(staged.size())).string();
      for (std::size_t at = line.find(staged); at != std::string::npos; at = line.find(staged)) {
        line.replace(at, staged.size(), "resources/model/");
      }
      text += line + "\n";
    }
    while (!text.empty() && text.back() == '\n') text.pop_back();
    return text + " (in the FMU, which carries the diagram and its subsystem files only: " +
           "name other files by absolute paths)";
  }
  return "";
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
    throw std::runtime_error("cannot add " + name + " to the archive");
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
  std::string platform;                      // binaries/PLATFORM/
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
    const std::string missing = check_self_contained(files, top, common);
    if (!missing.empty()) {
      std::fprintf(stderr, "%s\n", missing.c_str());
      return kBadInput;
    }
    id = model_identifier(model.name());
    // Where the FMU block, importing, looks for this platform's binary (fmu_archive.h).
    platform = fmi::platform_directory(version);
    if (platform == "unknown-linux") {
      throw std::runtime_error("FMI " + options.fmi_version +
                               ".0 has no name for this platform's binaries");
    }
    description = fmi::exported_model_description(
        model, version, id, fmi::instantiation_token(fmi::file_bytes(diagram)));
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
      add_to_zip(zip, "binaries/" + platform + "/" + id + ".so", fmi::file_bytes(fmu_library()));
      add_to_zip(zip, std::string("resources/") + fmi::kExportedDiagramIndex, top + "\n");
      for (const auto& [inside, on_disk] : files) add_to_zip(zip, inside, fmi::file_bytes(on_disk));
    } catch (...) {
      zipClose(zip, nullptr);
      throw;
    }
    errno = 0;
    if (zipClose(zip, nullptr) != ZIP_OK) throw std::runtime_error("cannot finish the archive");
    if (!out.commit()) throw std::runtime_error("cannot finish the file");
  } catch (const std::exception& e) {
    const int error = errno;
    out.discard();
    std::fprintf(stderr, "blockflow: error: cannot write the FMU to %s: %s%s%s\n",
                 options.out.c_str(), e.what(), error != 0 ? ": " : "",
                 error != 0 ? std::strerror(error) : "");
    return kSimulationFailed;
  }
  return kSuccess;
}

}  // namespace blockflow::runner
