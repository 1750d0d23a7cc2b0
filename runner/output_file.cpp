#include "output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace blockflow::runner {
namespace {

constexpr int kMostLinks = 40;  // as the kernel's ELOOP limit

std::string directory_of(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// Moves the temporary file `from` into `to`; false (errno set) on failure. Unlinked once
// open: a reader that stops early (`| head`) ends blockflow by SIGPIPE, as it would `cat`,
// and must not leave the file behind.
bool copy_into(const std::string& from, std::FILE* to) {
  std::FILE* in = std::fopen(from.c_str(), "rb");
  if (in == nullptr) return false;
  std::remove(from.c_str());
  char buffer[1 << 16];
  bool ok = true;
  for (std::size_t n; ok && (n = std::fread(buffer, 1, sizeof buffer, in)) > 0;) {
    ok = std::fwrite(buffer, 1, n, to) == n;
  }
  ok = ok && std::ferror(in) == 0;
  const int saved = errno;
  std::fclose(in);
  errno = saved;
  return ok;
}

}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  if (path_ == "-") {
    kind_ = Kind::kStandardOutput;
    return;
  }
  struct stat info {};
  if (stat(path_.c_str(), &info) == 0) {  // through any links
    if (S_ISDIR(info.st_mode)) {
      error_ = "is a directory";
      return;
    }
    if (!S_ISREG(info.st_mode)) {  // a FIFO, a device: renaming onto it would replace it
      kind_ = Kind::kDirect;
      target_ = path_;
      return;
    }
  }
  // A regular file or none: follow the links by hand, so that a dangling link's target
  // is found too (realpath would fail on it).
  std::string current = path_;
  for (int hops = 0;; ++hops) {
    struct stat link {};
    if (lstat(current.c_str(), &link) != 0 || !S_ISLNK(link.st_mode)) break;
    if (hops == kMostLinks) {
      error_ = "too many levels of symbolic links";
      return;
    }
    char text[PATH_MAX];
    const ssize_t n = readlink(current.c_str(), text, sizeof text);
    if (n <= 0 || static_cast<std::size_t>(n) >= sizeof text) {
      error_ = "cannot read the symbolic link " + current;
      return;
    }
    std::string next(text, static_cast<std::size_t>(n));
    if (next.front() != '/') next = directory_of(current) + "/" + next;
    // /dev/stdout -> /proc/self/fd/1: a descriptor of this process, not a file to replace.
    if (next.rfind("/proc/", 0) == 0) {
      kind_ = Kind::kDirect;
      target_ = path_;
      return;
    }
    current = next;
  }
  target_ = current;
  partial_ = current + ".partial";
}

OutputFile::~OutputFile() {
  if (done_) return;
  if (keep_) {
    close_stream();
  } else {
    discard();
  }
}

std::string OutputFile::where() const {
  if (kind_ == Kind::kStandardOutput) return "standard output";
  if (kind_ == Kind::kReplace && !committed_ && error_.empty()) return partial_;
  return path_;
}

std::FILE* OutputFile::open() {
  if (!error_.empty()) {
    errno = EINVAL;
    return nullptr;
  }
  switch (kind_) {
    case Kind::kStandardOutput:
      file_ = stdout;
      break;
    case Kind::kDirect: {
      // No O_CREAT, no O_TRUNC: it exists, and a regular file behind /dev/stdout is
      // appended to as the shell opened it.
      const int fd = ::open(target_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
      file_ = fd < 0 ? nullptr : fdopen(fd, "a");
      if (fd >= 0 && file_ == nullptr) ::close(fd);
      break;
    }
    case Kind::kReplace:
      file_ = std::fopen(partial_.c_str(), "w");
      break;
  }
  return file_;
}

std::string OutputFile::path_for_program() {
  if (kind_ == Kind::kReplace) {
    std::remove(partial_.c_str());  // a stale one must not pass for the program's output
    return partial_;
  }
  // A program's output reaches a pipe or standard output only once it has succeeded.
  std::string pattern =
      (std::filesystem::temp_directory_path() / "blockflow-output-XXXXXX").string();
  const int fd = mkstemp(pattern.data());
  if (fd < 0) return "";
  ::close(fd);
  partial_ = pattern;
  return partial_;
}

void OutputFile::close_stream() {
  if (file_ == nullptr) return;
  if (file_ == stdout) {
    std::fflush(stdout);
  } else {
    std::fclose(file_);
  }
  file_ = nullptr;
}

bool OutputFile::commit() {
  done_ = true;
  bool ok = true;
  if (file_ != nullptr) {
    ok = file_ == stdout ? std::fflush(stdout) == 0 : std::fclose(file_) == 0;
    file_ = nullptr;
  }
  if (kind_ != Kind::kReplace) {
    if (!partial_.empty()) {  // a program wrote to a temporary file: copy it out
      const bool opened = ok && open() != nullptr;
      ok = opened && copy_into(partial_, file_);
      const int saved = errno;
      if (opened) ok = (file_ == stdout ? std::fflush(stdout) : std::fclose(file_)) == 0 && ok;
      file_ = nullptr;
      std::remove(partial_.c_str());
      errno = saved;
    }
    committed_ = ok;
    return ok;
  }
  // A file replaced keeps its permissions (a rename would give the .partial's).
  struct stat info {};
  if (ok && stat(target_.c_str(), &info) == 0) chmod(partial_.c_str(), info.st_mode & 07777);
  ok = ok && std::rename(partial_.c_str(), target_.c_str()) == 0;
  if (!ok) {
    const int saved = errno;
    std::remove(partial_.c_str());
    errno = saved;
  }
  committed_ = ok;
  return ok;
}

void OutputFile::keep_partial() {
  done_ = true;
  close_stream();
}

void OutputFile::discard() {
  done_ = true;
  close_stream();
  if (!partial_.empty()) std::remove(partial_.c_str());
}

bool OutputFile::write_whole(const std::string& path, const std::string& text, const char* what) {
  OutputFile out(path);
  std::FILE* f = out.open();
  bool ok = f != nullptr && std::fwrite(text.data(), 1, text.size(), f) == text.size();
  ok = ok && out.commit();
  if (!ok) {
    const std::string why = !out.error().empty() ? out.error() : std::strerror(errno);
    std::fprintf(stderr, "blockflow: error: cannot write %s to %s: %s\n", what,
                 out.to_standard_output() ? "standard output" : path.c_str(), why.c_str());
  }
  return ok;
}

}  // namespace blockflow::runner
