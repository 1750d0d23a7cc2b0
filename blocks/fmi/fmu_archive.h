// An FMU (a zip archive, FMI 2.0 section 2.3, FMI 3.0 section 2.5) unpacked into a private
// temporary directory, and its shared library loaded from there.
#pragma once

#include <memory>
#include <string>

namespace blockflow::fmi {

// The directory is made with mkdtemp (mode 0700) and removed with everything in it when
// the last holder lets go, at exit, and when the process dies of SIGTERM, SIGINT, SIGHUP or
// SIGPIPE (the handler removes it and dies of the signal; where the program handles one of
// them itself, as `blockflow run` SIGINT and SIGTERM, its own ending removes it).
class UnpackedFmu {
 public:
  // Throws std::runtime_error saying what is wrong with the file: missing, not a zip, an
  // entry whose path leaves the directory ("../x", "/x"), too large.
  static std::shared_ptr<UnpackedFmu> unpack(const std::string& fmu);
  ~UnpackedFmu();
  UnpackedFmu(const UnpackedFmu&) = delete;
  UnpackedFmu& operator=(const UnpackedFmu&) = delete;

  const std::string& directory() const { return directory_; }
  // A file of the archive as text (modelDescription.xml); `found` false if there is none.
  std::string read(const std::string& relative, bool& found) const;
  bool has(const std::string& relative) const;

  struct Cleanup;  // what a signal handler removes (fmu_archive.cpp)

 private:
  explicit UnpackedFmu(std::string directory) : directory_(std::move(directory)) {}
  std::string directory_;
  Cleanup* cleanup_ = nullptr;  // what a signal handler removes, registered while alive
};

// The FMU's shared library for this platform, dlopen'ed from an unpacked FMU; closed when
// the last holder lets go (its instances hold it).
class FmuLibrary {
 public:
  // `platform` is FMI 2.0's "linux64" or FMI 3.0's "x86_64-linux". Throws
  // std::runtime_error naming the path when the binary is missing or does not load.
  FmuLibrary(std::shared_ptr<const UnpackedFmu> fmu, const std::string& platform,
             const std::string& model_identifier);
  ~FmuLibrary();
  FmuLibrary(const FmuLibrary&) = delete;
  FmuLibrary& operator=(const FmuLibrary&) = delete;

  // The function of that name, or null.
  void* find(const char* name) const;
  const std::string& path() const { return path_; }

 private:
  std::shared_ptr<const UnpackedFmu> fmu_;
  std::string path_;
  void* handle_ = nullptr;
};

// This machine's platform directory in an FMU's binaries/ (2: FMI 2.0's, 3: FMI 3.0's).
std::string platform_directory(int fmi_major);

}  // namespace blockflow::fmi
