#include "fmi/fmu_archive.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <unzip.h>

namespace blockflow::fmi {

namespace {

// Caps, so that a hostile archive gets an error instead of filling the disk.
constexpr std::uint64_t kMaxUnpackedBytes = std::uint64_t{4} << 30;
constexpr std::uint64_t kMaxEntries = 100000;

}  // namespace

// Every path the unpacking made, files first and directories deepest first, as C strings a
// signal handler can unlink without allocating. Linked into a list while its FMU lives.
struct UnpackedFmu::Cleanup {
  std::vector<std::string> files;  // filled before the record is published
  std::vector<std::string> directories;
  std::vector<const char*> paths;  // files, then directories from the deepest
  Cleanup* next = nullptr;
  std::atomic<bool> live{true};
};

namespace {

std::mutex cleanups_mutex;
std::atomic<UnpackedFmu::Cleanup*> cleanups{nullptr};  // pushed, never unlinked while alive

void remove_paths(UnpackedFmu::Cleanup& c) {
  for (const char* p : c.paths) {
    if (unlink(p) != 0) rmdir(p);
  }
}

extern "C" void remove_on_signal(int signal) {
  for (UnpackedFmu::Cleanup* c = cleanups.load(); c != nullptr; c = c->next) {
    if (c->live.load()) remove_paths(*c);
  }
  // Then die of the signal, as the process would have.
  struct sigaction action {};
  action.sa_handler = SIG_DFL;
  sigaction(signal, &action, nullptr);
  raise(signal);
}

extern "C" void remove_at_exit() {
  for (UnpackedFmu::Cleanup* c = cleanups.load(); c != nullptr; c = c->next) {
    if (c->live.load()) remove_paths(*c);
  }
}

void install_signal_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    std::atexit(remove_at_exit);  // a program that exits without destroying its models
    // SIGPIPE too: `blockflow run --out - | head` ends so.
    for (int s : {SIGTERM, SIGINT, SIGHUP, SIGPIPE}) {
      struct sigaction previous {};
      sigaction(s, nullptr, &previous);
      if (previous.sa_handler != SIG_DFL) continue;  // a handler of the program's own
      struct sigaction action {};
      action.sa_handler = remove_on_signal;
      sigemptyset(&action.sa_mask);
      sigaction(s, &action, nullptr);
    }
  });
}

// Refuses a name that would leave the directory: absolute, or with a ".." component.
bool escapes(const std::string& name) {
  if (name.empty() || name.front() == '/' || name.front() == '\\') return true;
  if (name.find('\\') != std::string::npos || name.find(':') != std::string::npos) return true;
  std::istringstream parts(name);
  std::string part;
  while (std::getline(parts, part, '/')) {
    if (part == "..") return true;
  }
  return false;
}

std::string temporary_root() {
  const char* dir = std::getenv("TMPDIR");
  return dir != nullptr && *dir != '\0' ? dir : "/tmp";
}

}  // namespace

std::shared_ptr<UnpackedFmu> UnpackedFmu::unpack(const std::string& fmu) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(fmu, ec)) {
    throw std::runtime_error(std::filesystem::exists(fmu, ec) ? "is not a file" : "no such file");
  }
  unzFile zip = unzOpen64(fmu.c_str());
  if (zip == nullptr) throw std::runtime_error("is not a zip archive (an FMU is one)");
  struct Closer {
    unzFile z;
    ~Closer() { unzClose(z); }
  } closer{zip};

  std::string templ = temporary_root() + "/blockflow-fmu-XXXXXX";
  if (mkdtemp(templ.data()) == nullptr) {
    throw std::runtime_error("cannot make a temporary directory in " + temporary_root() + ": " +
                             std::strerror(errno));
  }
  std::shared_ptr<UnpackedFmu> unpacked(new UnpackedFmu(templ));
  // Owned here until published: a fault before then frees it (the directory itself goes
  // with `unpacked`).
  auto cleanup = std::make_unique<Cleanup>();
  cleanup->directories.push_back(templ);

  std::uint64_t total = 0, entries = 0;
  std::vector<char> buffer(1 << 16);
  for (int status = unzGoToFirstFile(zip); status == UNZ_OK; status = unzGoToNextFile(zip)) {
    if (++entries > kMaxEntries) throw std::runtime_error("holds more than 100000 files");
    unz_file_info64 info{};
    char name_buffer[4096];
    if (unzGetCurrentFileInfo64(zip, &info, name_buffer, sizeof name_buffer, nullptr, 0, nullptr,
                                0) != UNZ_OK) {
      throw std::runtime_error("is a damaged zip archive");
    }
    // minizip leaves a name as long as the buffer unterminated.
    if (info.size_filename >= sizeof name_buffer) {
      throw std::runtime_error("holds a file name longer than 4095 bytes");
    }
    const std::string name(name_buffer, info.size_filename);
    if (escapes(name)) {
      throw std::runtime_error("holds '" + name + "', a path outside the FMU: refused");
    }
    // Its directories, each made once.
    std::string path = templ;
    std::size_t begin = 0;
    for (std::size_t slash; (slash = name.find('/', begin)) != std::string::npos;
         begin = slash + 1) {
      if (slash == begin) continue;
      path.append(1, '/').append(name, begin, slash - begin);
      if (mkdir(path.c_str(), 0700) == 0) {
        cleanup->directories.push_back(path);
      } else if (errno != EEXIST) {
        throw std::runtime_error("cannot unpack '" + name + "': " + std::strerror(errno));
      }
    }
    if (begin == name.size()) continue;  // a directory's entry
    path.append(1, '/').append(name, begin);
    if (unzOpenCurrentFile(zip) != UNZ_OK) {
      throw std::runtime_error("is a damaged zip archive (at '" + name + "')");
    }
    const int out = open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (out < 0) {
      unzCloseCurrentFile(zip);
      throw std::runtime_error("cannot unpack '" + name + "': " + std::strerror(errno));
    }
    cleanup->files.push_back(path);
    bool written = true;
    int read = 0;
    while ((read = unzReadCurrentFile(zip, buffer.data(), static_cast<unsigned>(buffer.size()))) >
           0) {
      total += static_cast<std::uint64_t>(read);
      if (total > kMaxUnpackedBytes) {
        close(out);
        unzCloseCurrentFile(zip);
        throw std::runtime_error("unpacks to more than 4 GiB");
      }
      if (::write(out, buffer.data(), static_cast<std::size_t>(read)) != read) written = false;
    }
    close(out);
    if (unzCloseCurrentFile(zip) != UNZ_OK || read < 0) {
      throw std::runtime_error("is a damaged zip archive (at '" + name + "')");
    }
    if (!written) throw std::runtime_error("cannot unpack '" + name + "': disk full?");
  }
  // Publish what to remove: files, then directories from the deepest.
  for (const std::string& f : cleanup->files) cleanup->paths.push_back(f.c_str());
  for (auto d = cleanup->directories.rbegin(); d != cleanup->directories.rend(); ++d) {
    cleanup->paths.push_back(d->c_str());
  }
  {
    std::lock_guard<std::mutex> lock(cleanups_mutex);
    cleanup->next = cleanups.load();
    unpacked->cleanup_ = cleanup.get();
    cleanups.store(cleanup.release());  // in the list for the process's life
  }
  install_signal_handlers();
  return unpacked;
}

UnpackedFmu::~UnpackedFmu() {
  std::error_code ec;
  std::filesystem::remove_all(directory_, ec);
  // The record stays in the list (a signal handler may be walking it), emptied.
  if (cleanup_ != nullptr) cleanup_->live.store(false);
}

bool UnpackedFmu::has(const std::string& relative) const {
  std::error_code ec;
  return std::filesystem::is_regular_file(directory_ + "/" + relative, ec);
}

std::string UnpackedFmu::read(const std::string& relative, bool& found) const {
  std::ifstream in(directory_ + "/" + relative, std::ios::binary);
  found = static_cast<bool>(in);
  std::ostringstream text;
  if (found) text << in.rdbuf();
  return text.str();
}

std::string platform_directory(int fmi_major) {
#if defined(__x86_64__)
  return fmi_major == 2 ? "linux64" : "x86_64-linux";
#elif defined(__aarch64__)
  return fmi_major == 2 ? "aarch64-linux" : "aarch64-linux";
#elif defined(__i386__)
  return fmi_major == 2 ? "linux32" : "x86-linux";
#else
  return "unknown-linux";
#endif
}

FmuLibrary::FmuLibrary(std::shared_ptr<const UnpackedFmu> fmu, const std::string& platform,
                       const std::string& model_identifier)
    : fmu_(std::move(fmu)) {
  const std::string relative = "binaries/" + platform + "/" + model_identifier + ".so";
  path_ = fmu_->directory() + "/" + relative;
  if (!fmu_->has(relative)) {
    std::string held;
    std::error_code ec;
    for (const auto& entry :
         std::filesystem::directory_iterator(fmu_->directory() + "/binaries", ec)) {
      held += (held.empty() ? "" : ", ") + entry.path().filename().string();
    }
    throw std::runtime_error("has no binary for this platform (" + relative + "); it holds " +
                             (held.empty() ? "no binaries" : "binaries for " + held));
  }
  handle_ = dlopen(path_.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle_ == nullptr) {
    const char* why = dlerror();
    throw std::runtime_error("cannot load " + relative + ": " + (why ? why : "dlopen failed"));
  }
}

FmuLibrary::~FmuLibrary() {
  if (handle_ != nullptr) dlclose(handle_);
}

void* FmuLibrary::find(const char* name) const {
  return dlsym(handle_, name);
}

}  // namespace blockflow::fmi
