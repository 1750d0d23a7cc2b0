// One instance of an exported FMU, as both FMI versions' functions see it: the model, and
// the standard's Error state (after a failed call, only freeing the instance is allowed).
// The statuses are FMI's numbers, the same in 2.0 and 3.0 (OK 0, Discard 2, Error 3).
#pragma once

#include <exception>
#include <memory>
#include <optional>
#include <string>

#include "exported_model.h"

namespace blockflow::fmi {

inline constexpr int kStatusOK = 0;
inline constexpr int kStatusDiscard = 2;
inline constexpr int kStatusError = 3;

// The directory an FMI 2.0 resource location (a file: URI) names, percent-decoding it.
std::string resources_from_uri(const std::string& uri);

class ExportedInstance {
 public:
  virtual ~ExportedInstance() = default;
  std::string name;

  // Tells the master, through its logger; `status` is FMI's number.
  virtual void log(int status, const char* category, const std::string& message) const = 0;

  // What a call may do after one failed (the standard's error state): freeing or resetting
  // the instance, and reading its values (for debugging).
  enum class AfterFailure { kRefused, kAllowed };

  // Calls body(*this), which returns a status; an exception is logged ("FUNCTION: what")
  // and returned as Error, after which every call but those kAllowed is refused.
  template <typename Body>
  int guarded(const char* function, Body&& body,
              AfterFailure after_failure = AfterFailure::kRefused) {
    if (failed_ && after_failure == AfterFailure::kRefused) {
      log(kStatusError, "logStatusError",
          std::string(function) + ": refused, an earlier call failed");
      return kStatusError;
    }
    try {
      return static_cast<int>(body(*this));
    } catch (const std::exception& e) {
      failed_ = true;
      log(kStatusError, "logStatusError", std::string(function) + ": " + e.what());
    } catch (...) {
      failed_ = true;
      log(kStatusError, "logStatusError", std::string(function) + ": an unknown exception");
    }
    return kStatusError;
  }

  // Reads the diagram in `resources`, whose hash must be `token`.
  void load(const std::string& resources, const std::string& token);
  // The standard's states, each call allowed in some (a call in another throws,
  // naming what it needs): instantiated, then initialization (parameters, inputs and
  // outputs at the start), then stepping, then terminated; reset goes back to the first.
  // The experiment's start and stop time (none: as far as the master asks), before
  // initialization.
  void set_experiment(double start, std::optional<double> stop);
  void enter_initialization();
  void start_run();  // leaving initialization
  double get(unsigned variable);
  void set(unsigned variable, double value);
  bool do_step(double t, double h);  // false: the run ended before t + h
  bool ended() const { return ended_; }
  double time() const;
  void terminate();
  void reset();

 private:
  enum class State { kInstantiated, kInitialization, kStepping, kTerminated };
  void require(State state, const char* what) const;
  ExportedModel& model() const;
  std::unique_ptr<ExportedModel> model_;
  double start_ = 0;
  std::optional<double> stop_;
  State state_ = State::kInstantiated;
  bool failed_ = false;
  bool ended_ = false;  // the run ended before a doStep's end
};

}  // namespace blockflow::fmi
