// The FMI 3.0 functions of an FMU that `blockflow export-fmu --fmi 3` made (FMI 3.0.1,
// sections 2.3 and 4): co-simulation without event mode, each call on an ExportedModel.
// The standard asks an FMU's binary to export every function of the API, so those of the
// interfaces and features it does not offer (model exchange, scheduled execution, clocks,
// FMU state, derivatives) are here too, each refusing with a message.
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "../fmi3_api.h"
#include "exported_instance.h"

using namespace blockflow;
using namespace blockflow::fmi3;
using blockflow::fmi::ExportedInstance;

namespace {

struct Fmi3Instance final : ExportedInstance {
  InstanceEnvironment environment = nullptr;
  LogMessageCallback log_message = nullptr;
  bool logging = false;

  void log(int status, const char* category, const std::string& message) const override {
    if (log_message == nullptr) return;
    if (!logging && status == kOK) return;
    log_message(environment, static_cast<Status>(status), category,
                (name + ": " + message).c_str());
  }
};

Fmi3Instance* instance_of(Instance c) {
  return static_cast<Fmi3Instance*>(c);
}

template <typename Body>
Status guarded(
    Instance c, const char* function, Body&& body,
    ExportedInstance::AfterFailure after_failure = ExportedInstance::AfterFailure::kRefused) {
  if (c == nullptr) return kError;
  return static_cast<Status>(
      instance_of(c)->guarded(function, std::forward<Body>(body), after_failure));
}

Status unsupported(Instance c, const char* function) {
  return guarded(c, function, [&](ExportedInstance&) -> int {
    throw std::runtime_error(std::string(function) + " is not supported by this FMU");
  });
}

// Every variable is a scalar Float64: a variable of another type is none of this FMU's.
Status not_a_type(Instance c, std::size_t n, const char* function) {
  return n == 0 ? kOK : unsupported(c, function);
}

}  // namespace

#define BLOCKFLOW_FMI_EXPORT extern "C" __attribute__((visibility("default")))

BLOCKFLOW_FMI_EXPORT const char* fmi3GetVersion() {
  return "3.0";
}

BLOCKFLOW_FMI_EXPORT Status fmi3SetDebugLogging(Instance c, Boolean on, std::size_t,
                                                const String*) {
  if (c == nullptr) return kError;
  instance_of(c)->logging = on;
  return kOK;
}

BLOCKFLOW_FMI_EXPORT Instance fmi3InstantiateCoSimulation(
    String name, String token, String resource_path, Boolean, Boolean logging_on,
    Boolean event_mode_used, Boolean, const ValueReference*, std::size_t,
    InstanceEnvironment environment, LogMessageCallback log_message, IntermediateUpdateCallback) {
  auto in = std::make_unique<Fmi3Instance>();
  in->name = name != nullptr ? name : "";
  in->environment = environment;
  in->log_message = log_message;
  in->logging = logging_on;
  if (event_mode_used) {
    in->log(kError, "logError", "this FMU has no event mode (hasEventMode is false)");
    return nullptr;
  }
  const int status = in->guarded("fmi3InstantiateCoSimulation", [&](ExportedInstance& self) {
    if (resource_path == nullptr) throw std::invalid_argument("no resource path");
    self.load(resource_path, token != nullptr ? token : "");
    return kOK;
  });
  if (status != kOK) return nullptr;
  return in.release();
}

BLOCKFLOW_FMI_EXPORT Instance fmi3InstantiateModelExchange(String, String, String, Boolean, Boolean,
                                                           InstanceEnvironment env,
                                                           LogMessageCallback log_message) {
  if (log_message != nullptr) {
    log_message(env, kError, "logError", "this FMU offers co-simulation only");
  }
  return nullptr;
}

BLOCKFLOW_FMI_EXPORT Instance fmi3InstantiateScheduledExecution(String, String, String, Boolean,
                                                                Boolean, InstanceEnvironment env,
                                                                LogMessageCallback log_message,
                                                                void*, void*, void*) {
  if (log_message != nullptr) {
    log_message(env, kError, "logError", "this FMU offers co-simulation only");
  }
  return nullptr;
}

BLOCKFLOW_FMI_EXPORT void fmi3FreeInstance(Instance c) {
  delete instance_of(c);
}

BLOCKFLOW_FMI_EXPORT Status fmi3EnterInitializationMode(Instance c, Boolean, Float64,
                                                        Float64 start_time,
                                                        Boolean stop_time_defined,
                                                        Float64 stop_time) {
  return guarded(c, "fmi3EnterInitializationMode", [&](ExportedInstance& in) {
    in.set_experiment(start_time,
                      stop_time_defined ? std::optional<double>(stop_time) : std::nullopt);
    in.enter_initialization();
    return kOK;
  });
}

BLOCKFLOW_FMI_EXPORT Status fmi3ExitInitializationMode(Instance c) {
  return guarded(c, "fmi3ExitInitializationMode", [](ExportedInstance& in) {
    in.start_run();
    return kOK;
  });
}

BLOCKFLOW_FMI_EXPORT Status fmi3Terminate(Instance c) {
  return guarded(c, "fmi3Terminate", [](ExportedInstance& in) {
    in.terminate();
    return kOK;
  });
}

BLOCKFLOW_FMI_EXPORT Status fmi3Reset(Instance c) {
  return guarded(
      c, "fmi3Reset",
      [](ExportedInstance& in) {
        in.reset();
        return kOK;
      },
      ExportedInstance::AfterFailure::kAllowed);
}

BLOCKFLOW_FMI_EXPORT Status fmi3GetFloat64(Instance c, const ValueReference* vr, std::size_t n,
                                           Float64* values, std::size_t n_values) {
  return guarded(
      c, "fmi3GetFloat64",
      [&](ExportedInstance& in) {
        if (n_values != n)
          throw std::invalid_argument("every variable is a scalar: nValues != nvr");
        for (std::size_t i = 0; i < n; ++i) values[i] = in.get(vr[i]);
        return kOK;
      },
      ExportedInstance::AfterFailure::kAllowed);
}

BLOCKFLOW_FMI_EXPORT Status fmi3SetFloat64(Instance c, const ValueReference* vr, std::size_t n,
                                           const Float64* values, std::size_t n_values) {
  return guarded(c, "fmi3SetFloat64", [&](ExportedInstance& in) {
    if (n_values != n) throw std::invalid_argument("every variable is a scalar: nValues != nvr");
    for (std::size_t i = 0; i < n; ++i) in.set(vr[i], values[i]);
    return kOK;
  });
}

// The other types' getters and setters: (instance, vr[], nvr, values[], nValues).
#define BLOCKFLOW_FMI3_NOT_A_TYPE(Type, CType)                                                \
  BLOCKFLOW_FMI_EXPORT Status fmi3Get##Type(Instance c, const ValueReference*, std::size_t n, \
                                            CType*, std::size_t) {                            \
    return not_a_type(c, n, "fmi3Get" #Type " (the FMU has no such variables)");              \
  }                                                                                           \
  BLOCKFLOW_FMI_EXPORT Status fmi3Set##Type(Instance c, const ValueReference*, std::size_t n, \
                                            const CType*, std::size_t) {                      \
    return not_a_type(c, n, "fmi3Set" #Type " (the FMU has no such variables)");              \
  }
BLOCKFLOW_FMI3_NOT_A_TYPE(Float32, float)
BLOCKFLOW_FMI3_NOT_A_TYPE(Int8, std::int8_t)
BLOCKFLOW_FMI3_NOT_A_TYPE(UInt8, std::uint8_t)
BLOCKFLOW_FMI3_NOT_A_TYPE(Int16, std::int16_t)
BLOCKFLOW_FMI3_NOT_A_TYPE(UInt16, std::uint16_t)
BLOCKFLOW_FMI3_NOT_A_TYPE(Int32, std::int32_t)
BLOCKFLOW_FMI3_NOT_A_TYPE(UInt32, std::uint32_t)
BLOCKFLOW_FMI3_NOT_A_TYPE(Int64, std::int64_t)
BLOCKFLOW_FMI3_NOT_A_TYPE(UInt64, std::uint64_t)
BLOCKFLOW_FMI3_NOT_A_TYPE(Boolean, Boolean)
BLOCKFLOW_FMI3_NOT_A_TYPE(String, String)
#undef BLOCKFLOW_FMI3_NOT_A_TYPE

BLOCKFLOW_FMI_EXPORT Status fmi3GetBinary(Instance c, const ValueReference*, std::size_t n,
                                          std::size_t*, const std::uint8_t**, std::size_t) {
  return not_a_type(c, n, "fmi3GetBinary (the FMU has no such variables)");
}
BLOCKFLOW_FMI_EXPORT Status fmi3SetBinary(Instance c, const ValueReference*, std::size_t n,
                                          const std::size_t*, const std::uint8_t* const*,
                                          std::size_t) {
  return not_a_type(c, n, "fmi3SetBinary (the FMU has no such variables)");
}
BLOCKFLOW_FMI_EXPORT Status fmi3GetClock(Instance c, const ValueReference*, std::size_t n,
                                         Boolean*) {
  return not_a_type(c, n, "fmi3GetClock (the FMU has no clocks)");
}
BLOCKFLOW_FMI_EXPORT Status fmi3SetClock(Instance c, const ValueReference*, std::size_t n,
                                         const Boolean*) {
  return not_a_type(c, n, "fmi3SetClock (the FMU has no clocks)");
}

// ModelStructure lists no dependencies: each output may depend on every input.
BLOCKFLOW_FMI_EXPORT Status fmi3GetNumberOfVariableDependencies(Instance c, ValueReference,
                                                                std::size_t*) {
  return unsupported(c, "fmi3GetNumberOfVariableDependencies");
}
BLOCKFLOW_FMI_EXPORT Status fmi3GetVariableDependencies(Instance c, ValueReference, std::size_t*,
                                                        ValueReference*, std::size_t*, int*,
                                                        std::size_t) {
  return unsupported(c, "fmi3GetVariableDependencies");
}

// canGetAndSetFMUState, canSerializeFMUState, providesDirectionalDerivatives and
// providesAdjointDerivatives are false.
BLOCKFLOW_FMI_EXPORT Status fmi3GetFMUState(Instance c, void**) {
  return unsupported(c, "fmi3GetFMUState");
}
BLOCKFLOW_FMI_EXPORT Status fmi3SetFMUState(Instance c, void*) {
  return unsupported(c, "fmi3SetFMUState");
}
BLOCKFLOW_FMI_EXPORT Status fmi3FreeFMUState(Instance c, void**) {
  return unsupported(c, "fmi3FreeFMUState");
}
BLOCKFLOW_FMI_EXPORT Status fmi3SerializedFMUStateSize(Instance c, void*, std::size_t*) {
  return unsupported(c, "fmi3SerializedFMUStateSize");
}
BLOCKFLOW_FMI_EXPORT Status fmi3SerializeFMUState(Instance c, void*, std::uint8_t*, std::size_t) {
  return unsupported(c, "fmi3SerializeFMUState");
}
BLOCKFLOW_FMI_EXPORT Status fmi3DeserializeFMUState(Instance c, const std::uint8_t*, std::size_t,
                                                    void**) {
  return unsupported(c, "fmi3DeserializeFMUState");
}
BLOCKFLOW_FMI_EXPORT Status fmi3GetDirectionalDerivative(Instance c, const ValueReference*,
                                                         std::size_t, const ValueReference*,
                                                         std::size_t, const Float64*, std::size_t,
                                                         Float64*, std::size_t) {
  return unsupported(c, "fmi3GetDirectionalDerivative");
}
BLOCKFLOW_FMI_EXPORT Status fmi3GetAdjointDerivative(Instance c, const ValueReference*, std::size_t,
                                                     const ValueReference*, std::size_t,
                                                     const Float64*, std::size_t, Float64*,
                                                     std::size_t) {
  return unsupported(c, "fmi3GetAdjointDerivative");
}

// No structural parameters, no clocks.
BLOCKFLOW_FMI_EXPORT Status fmi3EnterConfigurationMode(Instance c) {
  return unsupported(c, "fmi3EnterConfigurationMode");
}
BLOCKFLOW_FMI_EXPORT Status fmi3ExitConfigurationMode(Instance c) {
  return unsupported(c, "fmi3ExitConfigurationMode");
}
BLOCKFLOW_FMI_EXPORT Status fmi3GetIntervalDecimal(Instance c, const ValueReference*, std::size_t,
                                                   Float64*, int*) {
  return unsupported(c, "fmi3GetIntervalDecimal");
}
BLOCKFLOW_FMI_EXPORT Status fmi3GetIntervalFraction(Instance c, const ValueReference*, std::size_t,
                                                    std::uint64_t*, std::uint64_t*, int*) {
  return unsupported(c, "fmi3GetIntervalFraction");
}
BLOCKFLOW_FMI_EXPORT Status fmi3GetShiftDecimal(Instance c, const ValueReference*, std::size_t,
                                                Float64*) {
  return unsupported(c, "fmi3GetShiftDecimal");
}
BLOCKFLOW_FMI_EXPORT Status fmi3GetShiftFraction(Instance c, const ValueReference*, std::size_t,
                                                 std::uint64_t*, std::uint64_t*) {
  return unsupported(c, "fmi3GetShiftFraction");
}
BLOCKFLOW_FMI_EXPORT Status fmi3SetIntervalDecimal(Instance c, const ValueReference*, std::size_t,
                                                   const Float64*) {
  return unsupported(c, "fmi3SetIntervalDecimal");
}
BLOCKFLOW_FMI_EXPORT Status fmi3SetIntervalFraction(Instance c, const ValueReference*, std::size_t,
                                                    const std::uint64_t*, const std::uint64_t*) {
  return unsupported(c, "fmi3SetIntervalFraction");
}
BLOCKFLOW_FMI_EXPORT Status fmi3SetShiftDecimal(Instance c, const ValueReference*, std::size_t,
                                                const Float64*) {
  return unsupported(c, "fmi3SetShiftDecimal");
}
BLOCKFLOW_FMI_EXPORT Status fmi3SetShiftFraction(Instance c, const ValueReference*, std::size_t,
                                                 const std::uint64_t*, const std::uint64_t*) {
  return unsupported(c, "fmi3SetShiftFraction");
}
BLOCKFLOW_FMI_EXPORT Status fmi3EvaluateDiscreteStates(Instance c) {
  return unsupported(c, "fmi3EvaluateDiscreteStates");
}
BLOCKFLOW_FMI_EXPORT Status fmi3ActivateModelPartition(Instance c, ValueReference, Float64) {
  return unsupported(c, "fmi3ActivateModelPartition");
}

// Event mode (hasEventMode is false) and model exchange.
BLOCKFLOW_FMI_EXPORT Status fmi3EnterEventMode(Instance c) {
  return unsupported(c, "fmi3EnterEventMode");
}
BLOCKFLOW_FMI_EXPORT Status fmi3UpdateDiscreteStates(Instance c, Boolean*, Boolean*, Boolean*,
                                                     Boolean*, Boolean*, Float64*) {
  return unsupported(c, "fmi3UpdateDiscreteStates");
}
BLOCKFLOW_FMI_EXPORT Status fmi3EnterContinuousTimeMode(Instance c) {
  return unsupported(c, "fmi3EnterContinuousTimeMode");
}
BLOCKFLOW_FMI_EXPORT Status fmi3CompletedIntegratorStep(Instance c, Boolean, Boolean*, Boolean*) {
  return unsupported(c, "fmi3CompletedIntegratorStep");
}
BLOCKFLOW_FMI_EXPORT Status fmi3SetTime(Instance c, Float64) {
  return unsupported(c, "fmi3SetTime");
}
BLOCKFLOW_FMI_EXPORT Status fmi3SetContinuousStates(Instance c, const Float64*, std::size_t) {
  return unsupported(c, "fmi3SetContinuousStates");
}
BLOCKFLOW_FMI_EXPORT Status fmi3GetContinuousStateDerivatives(Instance c, Float64*, std::size_t) {
  return unsupported(c, "fmi3GetContinuousStateDerivatives");
}
BLOCKFLOW_FMI_EXPORT Status fmi3GetEventIndicators(Instance c, Float64*, std::size_t) {
  return unsupported(c, "fmi3GetEventIndicators");
}
BLOCKFLOW_FMI_EXPORT Status fmi3GetContinuousStates(Instance c, Float64*, std::size_t) {
  return unsupported(c, "fmi3GetContinuousStates");
}
BLOCKFLOW_FMI_EXPORT Status fmi3GetNominalsOfContinuousStates(Instance c, Float64*, std::size_t) {
  return unsupported(c, "fmi3GetNominalsOfContinuousStates");
}
BLOCKFLOW_FMI_EXPORT Status fmi3GetNumberOfEventIndicators(Instance c, std::size_t*) {
  return unsupported(c, "fmi3GetNumberOfEventIndicators");
}
BLOCKFLOW_FMI_EXPORT Status fmi3GetNumberOfContinuousStates(Instance c, std::size_t*) {
  return unsupported(c, "fmi3GetNumberOfContinuousStates");
}

// Co-simulation.
BLOCKFLOW_FMI_EXPORT Status fmi3EnterStepMode(Instance c) {
  // Only after event mode, which this FMU has not: it is in step mode already.
  return unsupported(c, "fmi3EnterStepMode");
}

BLOCKFLOW_FMI_EXPORT Status fmi3GetOutputDerivatives(Instance c, const ValueReference*, std::size_t,
                                                     const std::int32_t*, Float64*, std::size_t) {
  return unsupported(c, "fmi3GetOutputDerivatives");  // maxOutputDerivativeOrder is 0
}

BLOCKFLOW_FMI_EXPORT Status fmi3DoStep(Instance c, Float64 t, Float64 h, Boolean,
                                       Boolean* event_handling_needed,
                                       Boolean* terminate_simulation, Boolean* early_return,
                                       Float64* last_successful_time) {
  return guarded(c, "fmi3DoStep", [&](ExportedInstance& in) {
    // Ended before t + h (its stop time, or a block's stop_run()): the master is asked to
    // stop, at the time the run reached.
    const bool reached = in.do_step(t, h);
    if (event_handling_needed != nullptr) *event_handling_needed = false;
    if (terminate_simulation != nullptr) *terminate_simulation = !reached;
    if (early_return != nullptr) *early_return = false;
    if (last_successful_time != nullptr) *last_successful_time = in.time();
    return kOK;
  });
}
