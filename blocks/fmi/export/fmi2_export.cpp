// The FMI 2.0 co-simulation functions of an FMU that `blockflow export-fmu` made (FMI 2.0.4,
// sections 2.1 and 4): what a master calls, each one on an ExportedModel. The only symbols
// the FMU's shared library exports (see fmu_export.map).
#include <exception>
#include <memory>
#include <optional>
#include <string>

#include "../fmi2_api.h"
#include "exported_instance.h"
#include "exported_model.h"

using namespace blockflow;
using namespace blockflow::fmi2;
using blockflow::fmi::ExportedInstance;
using blockflow::fmi::ExportedVariable;

namespace {

struct Fmi2Instance final : ExportedInstance {
  CallbackFunctions callbacks{};
  bool logging = false;

  void log(int status, const char* category, const std::string& message) const override {
    if (callbacks.logger == nullptr) return;
    if (!logging && status == kOK) return;
    callbacks.logger(callbacks.component_environment, name.c_str(), static_cast<Status>(status),
                     category, "%s", message.c_str());
  }
};

Fmi2Instance* instance_of(Component c) {
  return static_cast<Fmi2Instance*>(c);
}

// Runs `body` on the instance: an exception is logged and reported as fmi2Error, and the
// instance refuses every later call but freeing it (the standard's Error state).
template <typename Body>
Status guarded(
    Component c, const char* function, Body&& body,
    ExportedInstance::AfterFailure after_failure = ExportedInstance::AfterFailure::kRefused) {
  if (c == nullptr) return kError;
  return static_cast<Status>(
      instance_of(c)->guarded(function, std::forward<Body>(body), after_failure));
}

template <typename Value, typename Convert>
Status get_values(Component c, const ValueReference* vr, std::size_t n, Value* values,
                  const char* function, Convert convert) {
  return guarded(
      c, function,
      [&](ExportedInstance& in) {
        for (std::size_t i = 0; i < n; ++i) values[i] = convert(in.get(vr[i]));
        return kOK;
      },
      ExportedInstance::AfterFailure::kAllowed);
}

template <typename Value>
Status set_values(Component c, const ValueReference* vr, std::size_t n, const Value* values,
                  const char* function) {
  return guarded(c, function, [&](ExportedInstance& in) {
    for (std::size_t i = 0; i < n; ++i) in.set(vr[i], static_cast<double>(values[i]));
    return kOK;
  });
}

Status unsupported(Component c, const char* function) {
  return guarded(c, function, [&](ExportedInstance&) -> int {
    throw std::runtime_error(std::string(function) + " is not supported by this FMU");
  });
}

}  // namespace

#define BLOCKFLOW_FMI_EXPORT extern "C" __attribute__((visibility("default")))

BLOCKFLOW_FMI_EXPORT const char* fmi2GetTypesPlatform() {
  return "default";
}

BLOCKFLOW_FMI_EXPORT const char* fmi2GetVersion() {
  return "2.0";
}

BLOCKFLOW_FMI_EXPORT Status fmi2SetDebugLogging(Component c, Boolean on, std::size_t,
                                                const String*) {
  if (c == nullptr) return kError;
  instance_of(c)->logging = on != 0;
  return kOK;
}

BLOCKFLOW_FMI_EXPORT Component fmi2Instantiate(String name, Type type, String guid,
                                               String resource_location,
                                               const CallbackFunctions* callbacks, Boolean,
                                               Boolean logging_on) {
  auto in = std::make_unique<Fmi2Instance>();
  in->name = name != nullptr ? name : "";
  if (callbacks != nullptr) in->callbacks = *callbacks;
  in->logging = logging_on != 0;
  if (type != kCoSimulation) {
    in->log(kError, "logError", "this FMU offers co-simulation only");
    return nullptr;
  }
  const int status = in->guarded("fmi2Instantiate", [&](ExportedInstance& self) {
    self.load(fmi::resources_from_uri(resource_location != nullptr ? resource_location : ""),
              guid != nullptr ? guid : "");
    return kOK;
  });
  if (status != kOK) return nullptr;
  return in.release();
}

BLOCKFLOW_FMI_EXPORT void fmi2FreeInstance(Component c) {
  delete instance_of(c);
}

BLOCKFLOW_FMI_EXPORT Status fmi2SetupExperiment(Component c, Boolean, Real, Real start_time,
                                                Boolean stop_time_defined, Real stop_time) {
  return guarded(c, "fmi2SetupExperiment", [&](ExportedInstance& in) {
    in.set_experiment(start_time,
                      stop_time_defined ? std::optional<double>(stop_time) : std::nullopt);
    return kOK;
  });
}

BLOCKFLOW_FMI_EXPORT Status fmi2EnterInitializationMode(Component c) {
  return guarded(c, "fmi2EnterInitializationMode", [](ExportedInstance& in) {
    in.enter_initialization();
    return kOK;
  });
}

BLOCKFLOW_FMI_EXPORT Status fmi2ExitInitializationMode(Component c) {
  return guarded(c, "fmi2ExitInitializationMode", [&](ExportedInstance& in) {
    in.start_run();
    return kOK;
  });
}

BLOCKFLOW_FMI_EXPORT Status fmi2Terminate(Component c) {
  return guarded(c, "fmi2Terminate", [](ExportedInstance& in) {
    in.terminate();
    return kOK;
  });
}

BLOCKFLOW_FMI_EXPORT Status fmi2Reset(Component c) {
  return guarded(
      c, "fmi2Reset",
      [](ExportedInstance& in) {
        in.reset();
        return kOK;
      },
      ExportedInstance::AfterFailure::kAllowed);
}

BLOCKFLOW_FMI_EXPORT Status fmi2GetReal(Component c, const ValueReference* vr, std::size_t n,
                                        Real* values) {
  return get_values(c, vr, n, values, "fmi2GetReal", [](double v) { return v; });
}

BLOCKFLOW_FMI_EXPORT Status fmi2SetReal(Component c, const ValueReference* vr, std::size_t n,
                                        const Real* values) {
  return set_values(c, vr, n, values, "fmi2SetReal");
}

// The FMU's variables are all reals: an integer, boolean or string reference is not one.
#define BLOCKFLOW_FMI2_NOT_A_TYPE(Type, CType)                                                 \
  BLOCKFLOW_FMI_EXPORT Status fmi2Get##Type(Component c, const ValueReference*, std::size_t n, \
                                            CType*) {                                          \
    return n == 0 ? kOK : unsupported(c, "fmi2Get" #Type " (the FMU has no such variables)");  \
  }                                                                                            \
  BLOCKFLOW_FMI_EXPORT Status fmi2Set##Type(Component c, const ValueReference*, std::size_t n, \
                                            const CType*) {                                    \
    return n == 0 ? kOK : unsupported(c, "fmi2Set" #Type " (the FMU has no such variables)");  \
  }
BLOCKFLOW_FMI2_NOT_A_TYPE(Integer, Integer)
BLOCKFLOW_FMI2_NOT_A_TYPE(Boolean, Boolean)
BLOCKFLOW_FMI2_NOT_A_TYPE(String, String)
#undef BLOCKFLOW_FMI2_NOT_A_TYPE

// canGetAndSetFMUstate, canSerializeFMUstate, providesDirectionalDerivative are false.
BLOCKFLOW_FMI_EXPORT Status fmi2GetFMUstate(Component c, void**) {
  return unsupported(c, "fmi2GetFMUstate");
}
BLOCKFLOW_FMI_EXPORT Status fmi2SetFMUstate(Component c, void*) {
  return unsupported(c, "fmi2SetFMUstate");
}
BLOCKFLOW_FMI_EXPORT Status fmi2FreeFMUstate(Component c, void**) {
  return unsupported(c, "fmi2FreeFMUstate");
}
BLOCKFLOW_FMI_EXPORT Status fmi2SerializedFMUstateSize(Component c, void*, std::size_t*) {
  return unsupported(c, "fmi2SerializedFMUstateSize");
}
BLOCKFLOW_FMI_EXPORT Status fmi2SerializeFMUstate(Component c, void*, char*, std::size_t) {
  return unsupported(c, "fmi2SerializeFMUstate");
}
BLOCKFLOW_FMI_EXPORT Status fmi2DeSerializeFMUstate(Component c, const char*, std::size_t, void**) {
  return unsupported(c, "fmi2DeSerializeFMUstate");
}
BLOCKFLOW_FMI_EXPORT Status fmi2GetDirectionalDerivative(Component c, const ValueReference*,
                                                         std::size_t, const ValueReference*,
                                                         std::size_t, const Real*, Real*) {
  return unsupported(c, "fmi2GetDirectionalDerivative");
}

// canInterpolateInputs is false, maxOutputDerivativeOrder 0: inputs are held over a step.
BLOCKFLOW_FMI_EXPORT Status fmi2SetRealInputDerivatives(Component c, const ValueReference*,
                                                        std::size_t, const Integer*, const Real*) {
  return unsupported(c, "fmi2SetRealInputDerivatives");
}
BLOCKFLOW_FMI_EXPORT Status fmi2GetRealOutputDerivatives(Component c, const ValueReference*,
                                                         std::size_t, const Integer*, Real*) {
  return unsupported(c, "fmi2GetRealOutputDerivatives");
}

BLOCKFLOW_FMI_EXPORT Status fmi2DoStep(Component c, Real t, Real h, Boolean) {
  return guarded(c, "fmi2DoStep", [&](ExportedInstance& in) {
    // Ended before t + h (its stop time, or a block's stop_run()): the master may stop
    // there (fmi2Terminated, fmi2LastSuccessfulTime).
    return in.do_step(t, h) ? kOK : kDiscard;
  });
}

BLOCKFLOW_FMI_EXPORT Status fmi2CancelStep(Component c) {
  return unsupported(c, "fmi2CancelStep");  // doStep never returns fmi2Pending
}

// Section 4.2.3: a status the FMU cannot give is fmi2Discard (not a failure of the instance).
BLOCKFLOW_FMI_EXPORT Status fmi2GetStatus(Component c, StatusKind kind, Status* value) {
  if (c == nullptr || value == nullptr) return kError;
  if (kind != kDoStepStatus) return kDiscard;
  *value = kOK;  // doStep never returns fmi2Pending
  return kOK;
}

BLOCKFLOW_FMI_EXPORT Status fmi2GetRealStatus(Component c, StatusKind kind, Real* value) {
  if (c == nullptr || value == nullptr) return kError;
  if (kind != kLastSuccessfulTime) return kDiscard;
  return guarded(
      c, "fmi2GetRealStatus",
      [&](ExportedInstance& in) {
        *value = in.time();
        return kOK;
      },
      ExportedInstance::AfterFailure::kAllowed);
}

BLOCKFLOW_FMI_EXPORT Status fmi2GetIntegerStatus(Component c, StatusKind, Integer*) {
  return c == nullptr ? kError : kDiscard;
}

BLOCKFLOW_FMI_EXPORT Status fmi2GetBooleanStatus(Component c, StatusKind kind, Boolean* value) {
  if (c == nullptr || value == nullptr) return kError;
  if (kind != kTerminated) return kDiscard;
  *value = instance_of(c)->ended() ? 1 : 0;
  return kOK;
}

BLOCKFLOW_FMI_EXPORT Status fmi2GetStringStatus(Component c, StatusKind, String*) {
  return c == nullptr ? kError : kDiscard;
}
