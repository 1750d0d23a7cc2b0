// One instance of an FMU's model, over FMI 2.0 or 3.0: the calls the FMU block makes, each
// checked, the version's differences kept inside.
#pragma once

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>

#include "fmi/fmu_archive.h"
#include "fmi/model_description.h"

namespace blockflow::fmi {

enum class InterfaceKind { kModelExchange, kCoSimulation };

// A call that returned an error (or a discard where blockflow cannot retry), or a function
// missing from the binary: "fmi2DoStep returned fmi2Error: what the FMU logged".
class FmiCallError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What leaving event mode reports (fmi2NewDiscreteStates, fmi3UpdateDiscreteStates).
struct EventUpdate {
  bool terminate = false;
  bool values_changed = false;  // of the continuous states
  bool next_time_defined = false;
  double next_time = 0;
};

class Instance {
 public:
  // Instantiates (fmi2Instantiate, fmi3InstantiateModelExchange/CoSimulation); throws
  // FmiCallError when a function is missing or the FMU refuses (a wrong GUID, say).
  static std::unique_ptr<Instance> create(const ModelDescription& model,
                                          std::shared_ptr<const FmuLibrary> library,
                                          InterfaceKind kind, const std::string& name,
                                          const std::string& unpacked_directory);
  // Terminates it if it was initialized, and frees it.
  virtual ~Instance() = default;

  virtual void enter_initialization(double start_time) = 0;
  virtual void exit_initialization() = 0;
  // A number variable's elements as doubles (integers and Booleans converted).
  virtual void get(const Variable& v, double* values, std::size_t n) = 0;
  virtual void set(const Variable& v, const double* values, std::size_t n) = 0;

  // Model exchange.
  virtual void enter_event_mode() = 0;
  // One call of fmi2NewDiscreteStates / fmi3UpdateDiscreteStates; `again` true while the FMU
  // asks for another.
  virtual EventUpdate update_discrete_states(bool& again) = 0;
  virtual void enter_continuous_time_mode() = 0;
  // Returns whether the FMU asks for event mode; `terminate` whether it asks to stop.
  virtual bool completed_integrator_step(bool& terminate) = 0;
  virtual void set_time(double t) = 0;
  virtual void set_states(const double* x, std::size_t n) = 0;
  virtual void get_states(double* x, std::size_t n) = 0;
  virtual void get_derivatives(double* dx, std::size_t n) = 0;
  virtual void get_event_indicators(double* g, std::size_t n) = 0;

  // Co-simulation: returns whether the FMU asks to stop.
  virtual bool do_step(double t, double h) = 0;

 protected:
  Instance() = default;
};

}  // namespace blockflow::fmi
