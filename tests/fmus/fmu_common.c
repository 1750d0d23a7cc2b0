/* The part of the test FMUs of tests/fmus/ that does not depend on the model (test material for
 * blockflow's FMU import, written for the project): logging, instantiation, and the FMI
 * functions no test model supports, each of which logs and returns an error. Compiled into
 * every test FMU with the same FMI_VERSION as the model. */
#include "fmu_common.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char* category_of(FmuStatus status) {
  switch (status) {
    case FMU_OK:
      return "logEvents";
    case FMU_WARNING:
      return "logStatusWarning";
    default:
      return "logStatusError";
  }
}

static void log_va(const FmuBase* base, FmuStatus status, const char* format, va_list args) {
  if (status == FMU_OK && !base->logging_on) return;
  char message[1024];
  vsnprintf(message, sizeof message, format, args);
#if FMI_VERSION == 2
  if (!base->callbacks.logger) return;
  /* The FMI 2.0 logger takes a printf format: a '%' in the text itself is doubled. */
  char escaped[2 * sizeof message];
  size_t j = 0;
  for (size_t i = 0; message[i] != '\0'; i++) {
    if (message[i] == '%') escaped[j++] = '%';
    escaped[j++] = message[i];
  }
  escaped[j] = '\0';
  base->callbacks.logger(base->callbacks.componentEnvironment, base->name, status,
                         category_of(status), escaped);
#else
  if (base->log_message) base->log_message(base->environment, status, category_of(status), message);
#endif
}

void fmu_log(const FmuBase* base, FmuStatus status, const char* format, ...) {
  va_list args;
  va_start(args, format);
  log_va(base, status, format, args);
  va_end(args);
}

FmuStatus fmu_error(const FmuBase* base, const char* format, ...) {
  va_list args;
  va_start(args, format);
  log_va(base, FMU_ERROR, format, args);
  va_end(args);
  return FMU_ERROR;
}

FmuStatus fmu_unknown(const FmuBase* base, const char* function, const char* type,
                      FmuValueReference vr) {
  return fmu_error(base, "%s: no %s variable has value reference %u", function, type, (unsigned)vr);
}

FmuStatus fmu_no_variables(void* instance, const char* function, const char* type,
                           const FmuValueReference vrs[], size_t nvr) {
  if (instance == NULL) return FMU_ERROR;
  if (nvr == 0) return FMU_OK;
  return fmu_unknown(instance, function, type, vrs[0]);
}

/* Memory through the importer's functions where FMI 2.0 gives them, else the C library's. */
static void* allocate(const FmuBase* base, size_t size) {
#if FMI_VERSION == 2
  if (base->callbacks.allocateMemory) return base->callbacks.allocateMemory(1, size);
#else
  (void)base;
#endif
  return calloc(1, size);
}

static void release(const FmuBase* base, void* memory) {
#if FMI_VERSION == 2
  if (base->callbacks.freeMemory) {
    base->callbacks.freeMemory(memory);
    return;
  }
#else
  (void)base;
#endif
  free(memory);
}

/* Checks the token with a stack copy of the header (so that the refusal is logged under the
 * instance's name), then allocates the instance and a copy of the name. */
static void* instantiate(size_t size, const char* function, const FmuBase* proto, const char* token,
                         const char* expected) {
  if (token == NULL || strcmp(token, expected) != 0) {
    fmu_error(proto, "%s: %s \"%s\" is not this binary's \"%s\"", function,
              FMI_VERSION == 2 ? "GUID" : "instantiation token", token ? token : "(null)",
              expected);
    return NULL;
  }
  FmuBase* base = allocate(proto, size);
  char* name = allocate(proto, strlen(proto->name) + 1);
  if (base == NULL || name == NULL) {
    fmu_error(proto, "%s: out of memory", function);
    if (base) release(proto, base);
    if (name) release(proto, name);
    return NULL;
  }
  *base = *proto;
  strcpy(name, proto->name);
  base->name = name;
  base->mode = FMU_INSTANTIATED;
  return base;
}

#if FMI_VERSION == 2
void* fmu_instantiate(size_t size, const char* function, fmi2String name, fmi2String token,
                      const char* expected, const fmi2CallbackFunctions* functions,
                      fmi2Boolean logging_on) {
  /* The standard requires a logger: without one nobody would hear why this fails. */
  if (functions == NULL || functions->logger == NULL) return NULL;
  FmuBase proto = {0};
  proto.name = name ? name : "";
  proto.logging_on = logging_on != fmi2False;
  proto.callbacks = *functions;
  return instantiate(size, function, &proto, token, expected);
}
#else
void* fmu_instantiate(size_t size, const char* function, fmi3String name, fmi3String token,
                      const char* expected, fmi3Boolean logging_on,
                      fmi3InstanceEnvironment environment, fmi3LogMessageCallback log_message) {
  FmuBase proto = {0};
  proto.name = name ? name : "";
  proto.logging_on = logging_on;
  proto.environment = environment;
  proto.log_message = log_message;
  return instantiate(size, function, &proto, token, expected);
}
#endif

void fmu_free(FmuBase* base) {
  if (base == NULL) return;
  FmuBase copy = *base; /* the callbacks outlive the instance they free */
  release(&copy, (void*)copy.name);
  release(&copy, base);
}

static FmuStatus unsupported(void* instance, const char* function) {
  if (instance == NULL) return FMU_ERROR;
  return fmu_error(instance, "%s is not supported by this FMU", function);
}

/* The functions below refuse whatever they are given, so most of their parameters go unread. */
#if defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wunused-parameter"
#endif

#if FMI_VERSION == 2

const char* fmi2GetTypesPlatform(void) {
  return "default";
}
const char* fmi2GetVersion(void) {
  return "2.0";
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
  if (c == NULL) return fmi2Error;
  ((FmuBase*)c)->logging_on = loggingOn != fmi2False; /* categories are not told apart */
  return fmi2OK;
}

/* No test model has a String variable that can be set (TestLag's label is a constant). */
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[]) {
  return fmu_no_variables(c, "fmi2SetString", "settable String", vr, nvr);
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
  return unsupported(c, "fmi2GetFMUstate");
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
  return unsupported(c, "fmi2SetFMUstate");
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
  return unsupported(c, "fmi2FreeFMUstate");
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t* size) {
  return unsupported(c, "fmi2SerializedFMUstateSize");
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size) {
  return unsupported(c, "fmi2SerializeFMUstate");
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate* FMUstate) {
  return unsupported(c, "fmi2DeSerializeFMUstate");
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[]) {
  return unsupported(c, "fmi2GetDirectionalDerivative");
}

#else /* FMI_VERSION == 3 */

const char* fmi3GetVersion(void) {
  return "3.0";
}

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
  if (instance == NULL) return fmi3Error;
  ((FmuBase*)instance)->logging_on = loggingOn; /* categories are not told apart */
  return fmi3OK;
}

fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
    fmi3LockPreemptionCallback lockPreemption, fmi3UnlockPreemptionCallback unlockPreemption) {
  FmuBase proto = {0};
  proto.name = instanceName ? instanceName : "";
  proto.environment = instanceEnvironment;
  proto.log_message = logMessage;
  fmu_error(&proto, "fmi3InstantiateScheduledExecution: this FMU has no scheduled execution");
  return NULL;
}

/* The types that no test model has a variable of. */
FMU_NO_VARIABLES_OF_TYPE(Float32, fmi3Float32)
FMU_NO_VARIABLES_OF_TYPE(Int8, fmi3Int8)
FMU_NO_VARIABLES_OF_TYPE(UInt8, fmi3UInt8)
FMU_NO_VARIABLES_OF_TYPE(Int16, fmi3Int16)
FMU_NO_VARIABLES_OF_TYPE(UInt16, fmi3UInt16)
FMU_NO_VARIABLES_OF_TYPE(UInt32, fmi3UInt32)
FMU_NO_VARIABLES_OF_TYPE(Int64, fmi3Int64)
FMU_NO_VARIABLES_OF_TYPE(UInt64, fmi3UInt64)

/* No test model has a String variable that can be set (TestLag's label is a constant). */
fmi3Status fmi3SetString(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, const fmi3String values[], size_t nValues) {
  return fmu_no_variables(instance, "fmi3SetString", "settable String", valueReferences,
                          nValueReferences);
}

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, size_t valueSizes[], fmi3Binary values[],
                         size_t nValues) {
  return fmu_no_variables(instance, "fmi3GetBinary", "Binary", valueReferences, nValueReferences);
}
fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues) {
  return fmu_no_variables(instance, "fmi3SetBinary", "Binary", valueReferences, nValueReferences);
}
fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, fmi3Clock values[]) {
  return fmu_no_variables(instance, "fmi3GetClock", "Clock", valueReferences, nValueReferences);
}
fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, const fmi3Clock values[]) {
  return fmu_no_variables(instance, "fmi3SetClock", "Clock", valueReferences, nValueReferences);
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance,
                                               fmi3ValueReference valueReference,
                                               size_t* nDependencies) {
  return unsupported(instance, "fmi3GetNumberOfVariableDependencies");
}
fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[],
                                       fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[],
                                       fmi3DependencyKind dependencyKinds[], size_t nDependencies) {
  return unsupported(instance, "fmi3GetVariableDependencies");
}

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState* FMUState) {
  return unsupported(instance, "fmi3GetFMUState");
}
fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
  return unsupported(instance, "fmi3SetFMUState");
}
fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState* FMUState) {
  return unsupported(instance, "fmi3FreeFMUState");
}
fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t* size) {
  return unsupported(instance, "fmi3SerializedFMUStateSize");
}
fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState,
                                 fmi3Byte serializedState[], size_t size) {
  return unsupported(instance, "fmi3SerializeFMUState");
}
fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[],
                                   size_t size, fmi3FMUState* FMUState) {
  return unsupported(instance, "fmi3DeserializeFMUState");
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                        size_t nUnknowns, const fmi3ValueReference knowns[],
                                        size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                        fmi3Float64 sensitivity[], size_t nSensitivity) {
  return unsupported(instance, "fmi3GetDirectionalDerivative");
}
fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                    size_t nUnknowns, const fmi3ValueReference knowns[],
                                    size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                    fmi3Float64 sensitivity[], size_t nSensitivity) {
  return unsupported(instance, "fmi3GetAdjointDerivative");
}

/* No structural parameters, so nothing to configure. */
fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) {
  return unsupported(instance, "fmi3EnterConfigurationMode");
}
fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) {
  return unsupported(instance, "fmi3ExitConfigurationMode");
}

/* No clocks. */
fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, fmi3Float64 intervals[],
                                  fmi3IntervalQualifier qualifiers[]) {
  return fmu_no_variables(instance, "fmi3GetIntervalDecimal", "Clock", valueReferences,
                          nValueReferences);
}
fmi3Status fmi3GetIntervalFraction(fmi3Instance instance,
                                   const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, fmi3UInt64 counters[],
                                   fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]) {
  return fmu_no_variables(instance, "fmi3GetIntervalFraction", "Clock", valueReferences,
                          nValueReferences);
}
fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, fmi3Float64 shifts[]) {
  return fmu_no_variables(instance, "fmi3GetShiftDecimal", "Clock", valueReferences,
                          nValueReferences);
}
fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, fmi3UInt64 counters[],
                                fmi3UInt64 resolutions[]) {
  return fmu_no_variables(instance, "fmi3GetShiftFraction", "Clock", valueReferences,
                          nValueReferences);
}
fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, const fmi3Float64 intervals[]) {
  return fmu_no_variables(instance, "fmi3SetIntervalDecimal", "Clock", valueReferences,
                          nValueReferences);
}
fmi3Status fmi3SetIntervalFraction(fmi3Instance instance,
                                   const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, const fmi3UInt64 counters[],
                                   const fmi3UInt64 resolutions[]) {
  return fmu_no_variables(instance, "fmi3SetIntervalFraction", "Clock", valueReferences,
                          nValueReferences);
}
fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, const fmi3Float64 shifts[]) {
  return fmu_no_variables(instance, "fmi3SetShiftDecimal", "Clock", valueReferences,
                          nValueReferences);
}
fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, const fmi3UInt64 counters[],
                                const fmi3UInt64 resolutions[]) {
  return fmu_no_variables(instance, "fmi3SetShiftFraction", "Clock", valueReferences,
                          nValueReferences);
}

/* Without clocks there is nothing to evaluate: a no-op, not an error. */
fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) {
  return instance ? fmi3OK : fmi3Error;
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime) {
  return unsupported(instance, "fmi3ActivateModelPartition");
}

#endif
