// The FMI 2.0 C interface, as the standard documents it (FMI 2.0.4, sections 2.1 and 3-4):
// the types and the signatures of the functions an FMU's shared library exports, written
// here as function-pointer types, since blockflow looks each one up by name (dlsym). Only
// what blockflow calls is declared.
#pragma once

#include <cstddef>

namespace blockflow::fmi2 {

using Component = void*;
using ComponentEnvironment = void*;
using ValueReference = unsigned int;
using Real = double;
using Integer = int;
using Boolean = int;  // fmi2True = 1, fmi2False = 0
using String = const char*;

enum Status { kOK, kWarning, kDiscard, kError, kFatal, kPending };
enum Type { kModelExchange, kCoSimulation };

// Section 2.1.5: the callbacks the environment hands to fmi2Instantiate.
extern "C" {
using Logger = void (*)(ComponentEnvironment, String instance_name, Status, String category,
                        String message, ...);
}
struct CallbackFunctions {
  Logger logger;
  void* (*allocate_memory)(std::size_t count, std::size_t size);
  void (*free_memory)(void*);
  void (*step_finished)(ComponentEnvironment, Status);
  ComponentEnvironment component_environment;
};

// Section 3.2.2: what fmi2NewDiscreteStates reports.
struct EventInfo {
  Boolean new_discrete_states_needed;
  Boolean terminate_simulation;
  Boolean nominals_of_continuous_states_changed;
  Boolean values_of_continuous_states_changed;
  Boolean next_event_time_defined;
  Real next_event_time;
};

// Section 2.1: common functions.
using Instantiate = Component (*)(String instance_name, Type, String guid, String resource_location,
                                  const CallbackFunctions*, Boolean visible, Boolean logging_on);
using FreeInstance = void (*)(Component);
using SetupExperiment = Status (*)(Component, Boolean tolerance_defined, Real tolerance,
                                   Real start_time, Boolean stop_time_defined, Real stop_time);
using ComponentCall = Status (*)(Component);  // Enter/ExitInitializationMode, Terminate, …
using GetReal = Status (*)(Component, const ValueReference*, std::size_t, Real*);
using SetReal = Status (*)(Component, const ValueReference*, std::size_t, const Real*);
using GetInteger = Status (*)(Component, const ValueReference*, std::size_t, Integer*);
using SetInteger = Status (*)(Component, const ValueReference*, std::size_t, const Integer*);
using GetBoolean = Status (*)(Component, const ValueReference*, std::size_t, Boolean*);
using SetBoolean = Status (*)(Component, const ValueReference*, std::size_t, const Boolean*);

// Section 3.2: model exchange.
using NewDiscreteStates = Status (*)(Component, EventInfo*);
using CompletedIntegratorStep = Status (*)(Component, Boolean no_set_fmu_state_prior,
                                           Boolean* enter_event_mode,
                                           Boolean* terminate_simulation);
using SetTime = Status (*)(Component, Real);
using SetContinuousStates = Status (*)(Component, const Real*, std::size_t);
using GetVector = Status (*)(Component, Real*, std::size_t);  // derivatives, indicators, x

// Section 4.2: co-simulation.
enum StatusKind { kDoStepStatus, kPendingStatus, kLastSuccessfulTime, kTerminated };
using GetBooleanStatus = Status (*)(Component, StatusKind, Boolean*);
using DoStep = Status (*)(Component, Real current_communication_point, Real communication_step_size,
                          Boolean no_set_fmu_state_prior);

}  // namespace blockflow::fmi2
