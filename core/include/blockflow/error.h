// Errors with a place: every message a user sees reads `FILE:LINE: error: ...`.
#pragma once

#include <compare>
#include <stdexcept>
#include <string>

#include "blockflow/export.h"

BLOCKFLOW_API_BEGIN

namespace blockflow {

// A file's name, kept once per process however many places name it: a 300 000-block
// diagram has a location per element, and a copy of its name in each would be 40 MB.
// Reads as the std::string it stands for; two are equal when their names are.
class FileName {
 public:
  FileName() = default;               // ""
  FileName(const std::string& name);  // NOLINT(google-explicit-constructor): as a string
  FileName(const char* name) : FileName(std::string(name)) {}  // NOLINT

  const std::string& str() const {
    static const std::string none;
    return name_ != nullptr ? *name_ : none;
  }
  operator const std::string&() const { return str(); }  // NOLINT
  const char* c_str() const { return str().c_str(); }
  bool empty() const { return str().empty(); }

  // Kept once: the same name is the same pointer.
  friend bool operator==(const FileName& a, const FileName& b) { return a.name_ == b.name_; }
  friend bool operator==(const FileName& a, const std::string& b) { return a.str() == b; }
  friend std::strong_ordering operator<=>(const FileName& a, const FileName& b) {
    return a.str() <=> b.str();
  }
  friend std::string operator+(const FileName& a, const std::string& b) { return a.str() + b; }
  friend std::string operator+(const FileName& a, const char* b) { return a.str() + b; }
  friend std::string operator+(const std::string& a, const FileName& b) { return a + b.str(); }
  friend std::string operator+(const char* a, const FileName& b) { return a + b.str(); }

 private:
  const std::string* name_ = nullptr;  // interned; null for ""
};

// Where something was written: a file and a 1-based line, or command_line() for the
// runner's options, whose faults read `blockflow: error: ...` like its other errors.
struct SourceLocation {
  FileName file;
  int line = 0;

  static SourceLocation command_line() {
    static const SourceLocation kCommandLine{"blockflow", 0};  // its name interned once
    return kCommandLine;
  }

  std::string to_string() const {
    return line > 0 ? file + ":" + std::to_string(line) : file.str();
  }
};

// A fault in a diagram or its options, found before the simulation starts (exit status 2).
// compile() throws one for every fault it found: what() is then a `FILE:LINE: error: ...`
// line per fault, in file order; where() is the first's, message() the text after it.
class DiagramError : public std::runtime_error {
 public:
  DiagramError(SourceLocation where, const std::string& message)
      : std::runtime_error(where.to_string() + ": error: " + message),
        where_(std::move(where)),
        message_(message) {}

  const SourceLocation& where() const { return where_; }
  // The message without the location prefix.
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

// A fault found while the simulation runs, e.g. a NaN in a signal (exit status 1).
class SimulationError : public std::runtime_error {
 public:
  SimulationError(SourceLocation where, const std::string& message, double time)
      : std::runtime_error(where.to_string() + ": error: " + message), time_(time) {}
  double time() const { return time_; }

 private:
  double time_;
};

// The simulation stopped because Simulation::request_stop() was called (say on SIGTERM).
class SimulationStopped : public SimulationError {
 public:
  using SimulationError::SimulationError;
};

// Thrown by a block (from its constructor or configure()) about its own parameters or
// ports. The compiler adds the block's name, type and location: that of the attribute
// `parameter`, when the fault is in one.
class BlockError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  BlockError(const std::string& message, std::string parameter)
      : std::runtime_error(message), parameter_(std::move(parameter)) {}
  const std::string& parameter() const { return parameter_; }

 private:
  std::string parameter_;
};

// Inside a catch handler: the message of the exception being handled, whatever its type
// (code from a plugin may throw anything).
inline std::string describe_exception() {
  try {
    throw;
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "an exception that is not a std::exception";
  }
}

}  // namespace blockflow

BLOCKFLOW_API_END
