// Every file a command writes for the user (CSV, sweep, metrics JSON, figure, graph) goes
// through OutputFile: where the bytes go, and how they are committed, decided in one place.
//
//   "-"                  standard output;
//   a symlink            written through: FILE.partial beside the link's final target (the
//                        whole chain followed, relative targets from each link's directory,
//                        a dangling link's target included), renamed onto that target; the
//                        link stays a link;
//   an existing non-regular file (FIFO, device, /dev/stdout, /dev/null)
//                        written directly: no .partial, no rename (a rename would replace
//                        the device or pipe with a regular file);
//   anything else        FILE.partial, renamed onto FILE once complete.
#pragma once

#include <cstdio>
#include <string>

namespace blockflow::runner {

class OutputFile {
 public:
  enum class Kind { kStandardOutput, kDirect, kReplace };

  // Decides where `path` is written; nothing is opened yet. `error()` is set when the path
  // cannot be written at all (a directory, a link loop).
  explicit OutputFile(std::string path);
  ~OutputFile();  // not committed: closes, and removes the .partial unless keep_partial()
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  Kind kind() const { return kind_; }
  bool to_standard_output() const { return kind_ == Kind::kStandardOutput; }
  // Whether the bytes land in a file that can be read back once committed (figures are
  // drawn from the CSV): not standard output, a FIFO or a device.
  bool readable_after() const { return kind_ == Kind::kReplace; }
  const std::string& path() const { return path_; }  // as the user gave it
  // "" or why the path cannot be written.
  const std::string& error() const { return error_; }
  // For messages: "standard output", FILE.partial while being written, then FILE.
  std::string where() const;

  // A stream to write to: standard output, the FIFO or device, or FILE.partial. nullptr
  // (errno set) on failure.
  std::FILE* open();
  std::FILE* stream() const { return file_; }

  // For a program that writes to a path it is given (gnuplot, dot): the .partial, the
  // FIFO or device itself, or for "-" a temporary file that commit() copies to standard
  // output (so that a failing program leaves nothing on it).
  std::string path_for_program();

  // Complete: closes the stream, renames the .partial onto the target (keeping an earlier
  // target's permissions), or copies the temporary file to standard output. false (errno
  // set) on failure, with the .partial removed.
  bool commit();
  // Incomplete, and the partial rows are worth keeping (a run's CSV): closes, leaves
  // FILE.partial.
  void keep_partial();
  // Incomplete: closes and removes the .partial or temporary file (never the target).
  void discard();

  // open, write `text`, commit; false and one line on stderr on failure ("WHAT" names the
  // content: "the sweep's CSV").
  static bool write_whole(const std::string& path, const std::string& text, const char* what);

 private:
  void close_stream();

  std::string path_;     // as given
  std::string target_;   // the file finally written (links resolved)
  std::string partial_;  // kReplace: target_ + ".partial"; "-" via a program: a temporary
  std::string error_;
  Kind kind_ = Kind::kReplace;
  std::FILE* file_ = nullptr;
  bool done_ = false, keep_ = false, committed_ = false;
};

}  // namespace blockflow::runner
