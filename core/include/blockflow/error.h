// Errors with a place: every message a user sees reads `FILE:LINE: error: ...`.
#pragma once

#include <stdexcept>
#include <string>

namespace blockflow {

// Where something was written: a file and a 1-based line, or command_line() for the
// runner's options, whose faults read `blockflow: error: ...` like its other errors.
struct SourceLocation {
  std::string file;
  int line = 0;

  static SourceLocation command_line() { return {"blockflow", 0}; }

  std::string to_string() const { return line > 0 ? file + ":" + std::to_string(line) : file; }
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
