// The FMI 3.0 C interface, as the standard documents it (FMI 3.0.1, sections 2.2, 3 and 4):
// the types and the signatures of the functions an FMU's shared library exports, written
// here as function-pointer types, since blockflow looks each one up by name (dlsym). Only
// what blockflow calls is declared.
#pragma once

#include <cstddef>
#include <cstdint>

namespace blockflow::fmi3 {

using Instance = void*;
using InstanceEnvironment = void*;
using ValueReference = std::uint32_t;
using Float64 = double;
using Boolean = bool;
using String = const char*;

enum Status { kOK, kWarning, kDiscard, kError, kFatal };

// Section 2.3.1: the environment's logger.
using LogMessageCallback = void (*)(InstanceEnvironment, Status, String category, String message);
using IntermediateUpdateCallback = void (*)(
    InstanceEnvironment, Float64 intermediate_time, Boolean intermediate_variable_set_requested,
    Boolean intermediate_variable_get_allowed, Boolean intermediate_step_finished,
    Boolean can_return_early, Boolean* early_return_requested, Float64* early_return_time);

using InstantiateModelExchange = Instance (*)(String instance_name, String instantiation_token,
                                              String resource_path, Boolean visible,
                                              Boolean logging_on, InstanceEnvironment,
                                              LogMessageCallback);
using InstantiateCoSimulation = Instance (*)(String instance_name, String instantiation_token,
                                             String resource_path, Boolean visible,
                                             Boolean logging_on, Boolean event_mode_used,
                                             Boolean early_return_allowed,
                                             const ValueReference* required_intermediate_variables,
                                             std::size_t n_required_intermediate_variables,
                                             InstanceEnvironment, LogMessageCallback,
                                             IntermediateUpdateCallback);
using FreeInstance = void (*)(Instance);
using EnterInitializationMode = Status (*)(Instance, Boolean tolerance_defined, Float64 tolerance,
                                           Float64 start_time, Boolean stop_time_defined,
                                           Float64 stop_time);
using InstanceCall = Status (*)(Instance);  // ExitInitializationMode, Terminate, …

// Section 2.2.6: getters and setters, one pair per type; `n_values` counts the elements of
// the arrays among the variables.
template <typename T>
using Get = Status (*)(Instance, const ValueReference*, std::size_t, T*, std::size_t n_values);
template <typename T>
using Set = Status (*)(Instance, const ValueReference*, std::size_t, const T*,
                       std::size_t n_values);

// Section 2.2.7: leaving event mode.
using UpdateDiscreteStates = Status (*)(Instance, Boolean* discrete_states_need_update,
                                        Boolean* terminate_simulation,
                                        Boolean* nominals_of_continuous_states_changed,
                                        Boolean* values_of_continuous_states_changed,
                                        Boolean* next_event_time_defined, Float64* next_event_time);

// Section 3.2: model exchange.
using CompletedIntegratorStep = Status (*)(Instance, Boolean no_set_fmu_state_prior,
                                           Boolean* enter_event_mode,
                                           Boolean* terminate_simulation);
using SetTime = Status (*)(Instance, Float64);
using SetContinuousStates = Status (*)(Instance, const Float64*, std::size_t);
using GetVector = Status (*)(Instance, Float64*, std::size_t);  // derivatives, indicators, x

// Section 4.2: co-simulation.
using DoStep = Status (*)(Instance, Float64 current_communication_point,
                          Float64 communication_step_size, Boolean no_set_fmu_state_prior,
                          Boolean* event_handling_needed, Boolean* terminate_simulation,
                          Boolean* early_return, Float64* last_successful_time);

}  // namespace blockflow::fmi3
