/* TestLag: a first-order lag, x' = (u - x)/tau, y = x, as an FMU for both model exchange and
 * co-simulation; test material for blockflow's FMU import, written for the project. One source
 * for FMI 2.0 and 3.0 (FMI_VERSION = 2 or 3); MODEL_GUID, the GUID or instantiation token, is
 * given by the build, which reads it from the modelDescription. Co-simulation steps are the
 * exact solution with u held, x(t+h) = u + (x - u) exp(-h/tau), so that a test can check a
 * closed form; `steps` counts doStep calls, `positive` is y > 0 (updated at each step), `label`
 * is the constant "lag". Setting the parameter fail_at >= 0 makes doStep (co-simulation) or the
 * derivatives (model exchange) fail from that time on, logging "failure requested at t = ...".
 * Value references: see the enum below (the same in both versions; 0, time, is FMI 3.0's). */
#include "fmu_common.h"

#include <math.h>

#ifndef MODEL_GUID
#error "MODEL_GUID must be defined: the build takes it from the modelDescription"
#endif

enum {
  VR_TIME = 0, /* FMI 3.0's independent variable; FMI 2.0 has no variable for time */
  VR_TAU,
  VR_X0,
  VR_U,
  VR_Y,
  VR_X,
  VR_DER_X,
  VR_STEPS,
  VR_POSITIVE,
  VR_LABEL,
  VR_FAIL_AT,
  VR_COUNT
};

static const char* const names[VR_COUNT] = {
    "time", "tau", "x0", "u", "y", "x", "der(x)", "steps", "positive", "label", "fail_at",
};

#if FMI_VERSION == 2
#define REAL "Real"
#define INTEGER "Integer"
#else
#define REAL "Float64"
#define INTEGER "Int32"
#endif

typedef struct {
  FmuBase base; /* first, so that fmu_common.c sees the instance as an FmuBase */
  bool co_simulation;
  double time;
  double tau, x0, fail_at; /* parameters */
  double u;                /* input */
  double x;                /* the state; y is x */
  int steps;
  bool positive; /* co-simulation: y > 0 after the last step */
} Lag;

static void apply_x0(Lag* m) {
  m->x = m->x0;
  m->positive = m->x > 0;
}

static void set_start_values(Lag* m) {
  m->time = 0;
  m->tau = 0.5;
  m->x0 = 1;
  m->fail_at = -1;
  m->u = 0;
  m->steps = 0;
  apply_x0(m);
}

/* Fixed parameters may be set only until the end of initialization. */
static bool configurable(const Lag* m) {
  return m->base.mode == FMU_INSTANTIATED || m->base.mode == FMU_INITIALIZATION;
}

static double derivative(const Lag* m) {
  return (m->u - m->x) / m->tau;
}

/* In model exchange `positive` follows x (the model has no event indicator for it). */
static bool positive(const Lag* m) {
  return m->co_simulation ? m->positive : m->x > 0;
}

static bool failure_requested(const Lag* m, double t) {
  if (m->fail_at < 0) return false;
  /* The tolerance lets a time reached by adding steps up (0.1 ten times) count as fail_at. */
  if (t < m->fail_at - 1e-9 * fmax(1.0, m->fail_at)) return false;
  fmu_error(&m->base, "failure requested at t = %g", t);
  return true;
}

static bool get_real(const Lag* m, FmuValueReference vr, double* value) {
  switch (vr) {
#if FMI_VERSION == 3
    case VR_TIME:
      *value = m->time;
      return true;
#endif
    case VR_TAU:
      *value = m->tau;
      return true;
    case VR_X0:
      *value = m->x0;
      return true;
    case VR_U:
      *value = m->u;
      return true;
    case VR_Y:
    case VR_X:
      *value = m->x;
      return true;
    case VR_DER_X:
      *value = derivative(m);
      return true;
    case VR_FAIL_AT:
      *value = m->fail_at;
      return true;
    default:
      return false;
  }
}

static FmuStatus set_real(Lag* m, const char* function, FmuValueReference vr, double value) {
  double* parameter;
  switch (vr) {
    case VR_U:
      m->u = value;
      return FMU_OK;
    case VR_TAU:
      parameter = &m->tau;
      break;
    case VR_X0:
      parameter = &m->x0;
      break;
    case VR_FAIL_AT:
      parameter = &m->fail_at;
      break;
    default: {
      double ignored;
      if (!get_real(m, vr, &ignored)) return fmu_unknown(&m->base, function, REAL, vr);
      return fmu_error(&m->base, "%s: %s (value reference %u) cannot be set", function, names[vr],
                       (unsigned)vr);
    }
  }
  if (!configurable(m))
    return fmu_error(&m->base,
                     "%s: %s is a fixed parameter: it can be set only before the end "
                     "of initialization",
                     function, names[vr]);
  if (vr == VR_TAU && !(value > 0))
    return fmu_error(&m->base, "%s: tau must be > 0, not %g", function, value);
  *parameter = value;
  if (vr == VR_X0) apply_x0(m); /* so that initialization mode sees the new x */
  return FMU_OK;
}

/* Integer (Int32), Boolean and String variables are outputs: they can only be read. */
static FmuStatus read_only(Lag* m, const char* function, const char* type, FmuValueReference vr,
                           FmuValueReference variable) {
  if (vr != variable) return fmu_unknown(&m->base, function, type, vr);
  return fmu_error(&m->base, "%s: %s (value reference %u) cannot be set", function, names[vr],
                   (unsigned)vr);
}

static FmuStatus exit_initialization(Lag* m, const char* function) {
  if (m->base.mode != FMU_INITIALIZATION)
    return fmu_error(&m->base, "%s: not in initialization mode", function);
  apply_x0(m);
  m->base.mode = m->co_simulation ? FMU_STEP : FMU_EVENT;
  return FMU_OK;
}

static FmuStatus check_states(const Lag* m, const char* function, size_t n) {
  if (n == 1) return FMU_OK;
  return fmu_error(&m->base, "%s: the model has 1 continuous state, not %zu", function, n);
}

static FmuStatus get_derivatives(Lag* m, const char* function, double derivatives[], size_t n) {
  if (check_states(m, function, n) != FMU_OK) return FMU_ERROR;
  if (failure_requested(m, m->time)) return FMU_ERROR;
  derivatives[0] = derivative(m);
  return FMU_OK;
}

static FmuStatus do_step(Lag* m, const char* function, double t, double h) {
  if (!m->co_simulation)
    return fmu_error(&m->base, "%s: the instance is not for co-simulation", function);
  if (m->base.mode != FMU_STEP)
    return fmu_error(&m->base,
                     "%s: called outside step mode (before the end of "
                     "initialization, or after terminate)",
                     function);
  if (!(h >= 0)) return fmu_error(&m->base, "%s: negative step size %g", function, h);
  if (failure_requested(m, t)) return FMU_ERROR;
  m->x = m->u + (m->x - m->u) * exp(-h / m->tau); /* exact with u held over the step */
  m->time = t + h;
  m->steps++;
  m->positive = m->x > 0;
  return FMU_OK;
}

#if FMI_VERSION == 2

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions* functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
  (void)fmuResourceLocation;
  (void)visible;
  Lag* m = fmu_instantiate(sizeof(Lag), "fmi2Instantiate", instanceName, fmuGUID, MODEL_GUID,
                           functions, loggingOn);
  if (m == NULL) return NULL;
  m->co_simulation = fmuType == fmi2CoSimulation;
  set_start_values(m);
  return m;
}

void fmi2FreeInstance(fmi2Component c) {
  fmu_free(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
  (void)toleranceDefined;
  (void)tolerance;
  (void)stopTimeDefined;
  (void)stopTime;
  ((Lag*)c)->time = startTime;
  return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  Lag* m = c;
  m->base.mode = FMU_INITIALIZATION;
  apply_x0(m);
  return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  return exit_initialization(c, "fmi2ExitInitializationMode");
}

fmi2Status fmi2Terminate(fmi2Component c) {
  ((Lag*)c)->base.mode = FMU_TERMINATED;
  return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
  Lag* m = c;
  m->base.mode = FMU_INSTANTIATED;
  set_start_values(m);
  return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
  Lag* m = c;
  for (size_t i = 0; i < nvr; i++)
    if (!get_real(m, vr[i], &value[i])) return fmu_unknown(&m->base, "fmi2GetReal", REAL, vr[i]);
  return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[]) {
  Lag* m = c;
  for (size_t i = 0; i < nvr; i++) {
    if (vr[i] != VR_STEPS) return fmu_unknown(&m->base, "fmi2GetInteger", INTEGER, vr[i]);
    value[i] = m->steps;
  }
  return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[]) {
  Lag* m = c;
  for (size_t i = 0; i < nvr; i++) {
    if (vr[i] != VR_POSITIVE) return fmu_unknown(&m->base, "fmi2GetBoolean", "Boolean", vr[i]);
    value[i] = positive(m) ? fmi2True : fmi2False;
  }
  return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[]) {
  Lag* m = c;
  for (size_t i = 0; i < nvr; i++) {
    if (vr[i] != VR_LABEL) return fmu_unknown(&m->base, "fmi2GetString", "String", vr[i]);
    value[i] = "lag";
  }
  return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
  for (size_t i = 0; i < nvr; i++)
    if (set_real(c, "fmi2SetReal", vr[i], value[i]) != fmi2OK) return fmi2Error;
  return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
  (void)value;
  if (nvr == 0) return fmi2OK;
  return read_only(c, "fmi2SetInteger", INTEGER, vr[0], VR_STEPS);
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
  (void)value;
  if (nvr == 0) return fmi2OK;
  return read_only(c, "fmi2SetBoolean", "Boolean", vr[0], VR_POSITIVE);
}

/* Model exchange: no event indicators, no time events, so event mode has nothing to do. */
fmi2Status fmi2EnterEventMode(fmi2Component c) {
  ((Lag*)c)->base.mode = FMU_EVENT;
  return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo* eventInfo) {
  (void)c;
  eventInfo->newDiscreteStatesNeeded = fmi2False;
  eventInfo->terminateSimulation = fmi2False;
  eventInfo->nominalsOfContinuousStatesChanged = fmi2False;
  eventInfo->valuesOfContinuousStatesChanged = fmi2False;
  eventInfo->nextEventTimeDefined = fmi2False;
  eventInfo->nextEventTime = 0;
  return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
  ((Lag*)c)->base.mode = FMU_CONTINUOUS;
  return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c,
                                       fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean* enterEventMode,
                                       fmi2Boolean* terminateSimulation) {
  (void)c;
  (void)noSetFMUStatePriorToCurrentPoint;
  *enterEventMode = fmi2False;
  *terminateSimulation = fmi2False;
  return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
  ((Lag*)c)->time = time;
  return fmi2OK;
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
  Lag* m = c;
  if (check_states(m, "fmi2SetContinuousStates", nx) != fmi2OK) return fmi2Error;
  m->x = x[0];
  return fmi2OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
  return get_derivatives(c, "fmi2GetDerivatives", derivatives, nx);
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni) {
  (void)eventIndicators;
  if (ni == 0) return fmi2OK;
  return fmu_error(c, "fmi2GetEventIndicators: the model has no event indicators, not %zu", ni);
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
  Lag* m = c;
  if (check_states(m, "fmi2GetContinuousStates", nx) != fmi2OK) return fmi2Error;
  x[0] = m->x;
  return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
  if (check_states(c, "fmi2GetNominalsOfContinuousStates", nx) != fmi2OK) return fmi2Error;
  x_nominal[0] = 1;
  return fmi2OK;
}

/* Co-simulation. */
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
  (void)noSetFMUStatePriorToCurrentPoint;
  return do_step(c, "fmi2DoStep", currentCommunicationPoint, communicationStepSize);
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
  (void)vr;
  (void)nvr;
  (void)order;
  (void)value;
  return fmu_error(c, "fmi2SetRealInputDerivatives: the FMU cannot interpolate inputs");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
  (void)vr;
  (void)nvr;
  (void)order;
  (void)value;
  return fmu_error(c, "fmi2GetRealOutputDerivatives: the FMU provides no output derivatives");
}

/* doStep never returns fmi2Pending, so there is no step to cancel or ask about... */
fmi2Status fmi2CancelStep(fmi2Component c) {
  return fmu_error(c, "fmi2CancelStep: doStep is never asynchronous");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* value) {
  (void)s;
  (void)value;
  return fmu_error(c, "fmi2GetStatus: doStep is never asynchronous");
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer* value) {
  (void)s;
  (void)value;
  return fmu_error(c, "fmi2GetIntegerStatus: there is no integer status");
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String* value) {
  (void)s;
  (void)value;
  return fmu_error(c, "fmi2GetStringStatus: doStep is never asynchronous");
}

/* ...except for what an importer may ask after a failed step. */
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
  if (s != fmi2LastSuccessfulTime)
    return fmu_error(c, "fmi2GetRealStatus: only fmi2LastSuccessfulTime is known");
  *value = ((Lag*)c)->time;
  return fmi2OK;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value) {
  if (s != fmi2Terminated)
    return fmu_error(c, "fmi2GetBooleanStatus: only fmi2Terminated is known");
  *value = fmi2False;
  return fmi2OK;
}

#else /* FMI_VERSION == 3 */

static Lag* instantiate(const char* function, fmi3String name, fmi3String token,
                        fmi3Boolean loggingOn, fmi3InstanceEnvironment environment,
                        fmi3LogMessageCallback logMessage, bool co_simulation) {
  Lag* m = fmu_instantiate(sizeof(Lag), function, name, token, MODEL_GUID, loggingOn, environment,
                           logMessage);
  if (m == NULL) return NULL;
  m->co_simulation = co_simulation;
  set_start_values(m);
  return m;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
  (void)resourcePath;
  (void)visible;
  return instantiate("fmi3InstantiateModelExchange", instanceName, instantiationToken, loggingOn,
                     instanceEnvironment, logMessage, false);
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate) {
  (void)resourcePath;
  (void)visible;
  (void)earlyReturnAllowed; /* doStep never returns early */
  (void)requiredIntermediateVariables;
  (void)nRequiredIntermediateVariables;
  (void)intermediateUpdate;
  Lag* m = instantiate("fmi3InstantiateCoSimulation", instanceName, instantiationToken, loggingOn,
                       instanceEnvironment, logMessage, true);
  if (m != NULL && eventModeUsed) {
    fmu_error(&m->base,
              "fmi3InstantiateCoSimulation: the FMU has no event mode "
              "(hasEventMode is false)");
    fmu_free(&m->base);
    return NULL;
  }
  return m;
}

void fmi3FreeInstance(fmi3Instance instance) {
  fmu_free(instance);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
  (void)toleranceDefined;
  (void)tolerance;
  (void)stopTimeDefined;
  (void)stopTime;
  Lag* m = instance;
  m->time = startTime;
  m->base.mode = FMU_INITIALIZATION;
  apply_x0(m);
  return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
  return exit_initialization(instance, "fmi3ExitInitializationMode");
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
  Lag* m = instance;
  if (m->co_simulation)
    return fmu_error(&m->base, "fmi3EnterEventMode: the co-simulation has no event mode");
  m->base.mode = FMU_EVENT;
  return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
  ((Lag*)instance)->base.mode = FMU_TERMINATED;
  return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
  Lag* m = instance;
  m->base.mode = FMU_INSTANTIATED;
  set_start_values(m);
  return fmi3OK;
}

/* Scalar variables only: one value per value reference. */
static bool sizes_agree(const Lag* m, const char* function, size_t nvr, size_t nValues) {
  if (nValues == nvr) return true;
  fmu_error(&m->base, "%s: %zu values for %zu value references of scalar variables", function,
            nValues, nvr);
  return false;
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float64 values[], size_t nValues) {
  Lag* m = instance;
  if (!sizes_agree(m, "fmi3GetFloat64", nValueReferences, nValues)) return fmi3Error;
  for (size_t i = 0; i < nValueReferences; i++)
    if (!get_real(m, valueReferences[i], &values[i]))
      return fmu_unknown(&m->base, "fmi3GetFloat64", REAL, valueReferences[i]);
  return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float64 values[], size_t nValues) {
  Lag* m = instance;
  if (!sizes_agree(m, "fmi3SetFloat64", nValueReferences, nValues)) return fmi3Error;
  for (size_t i = 0; i < nValueReferences; i++)
    if (set_real(m, "fmi3SetFloat64", valueReferences[i], values[i]) != fmi3OK) return fmi3Error;
  return fmi3OK;
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, fmi3Int32 values[], size_t nValues) {
  Lag* m = instance;
  if (!sizes_agree(m, "fmi3GetInt32", nValueReferences, nValues)) return fmi3Error;
  for (size_t i = 0; i < nValueReferences; i++) {
    if (valueReferences[i] != VR_STEPS)
      return fmu_unknown(&m->base, "fmi3GetInt32", INTEGER, valueReferences[i]);
    values[i] = m->steps;
  }
  return fmi3OK;
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, const fmi3Int32 values[], size_t nValues) {
  (void)values;
  if (!sizes_agree(instance, "fmi3SetInt32", nValueReferences, nValues)) return fmi3Error;
  if (nValueReferences == 0) return fmi3OK;
  return read_only(instance, "fmi3SetInt32", INTEGER, valueReferences[0], VR_STEPS);
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Boolean values[], size_t nValues) {
  Lag* m = instance;
  if (!sizes_agree(m, "fmi3GetBoolean", nValueReferences, nValues)) return fmi3Error;
  for (size_t i = 0; i < nValueReferences; i++) {
    if (valueReferences[i] != VR_POSITIVE)
      return fmu_unknown(&m->base, "fmi3GetBoolean", "Boolean", valueReferences[i]);
    values[i] = positive(m);
  }
  return fmi3OK;
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Boolean values[], size_t nValues) {
  (void)values;
  if (!sizes_agree(instance, "fmi3SetBoolean", nValueReferences, nValues)) return fmi3Error;
  if (nValueReferences == 0) return fmi3OK;
  return read_only(instance, "fmi3SetBoolean", "Boolean", valueReferences[0], VR_POSITIVE);
}

fmi3Status fmi3GetString(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, fmi3String values[], size_t nValues) {
  Lag* m = instance;
  if (!sizes_agree(m, "fmi3GetString", nValueReferences, nValues)) return fmi3Error;
  for (size_t i = 0; i < nValueReferences; i++) {
    if (valueReferences[i] != VR_LABEL)
      return fmu_unknown(&m->base, "fmi3GetString", "String", valueReferences[i]);
    values[i] = "lag";
  }
  return fmi3OK;
}

/* Model exchange: no event indicators, no time events, so event mode has nothing to do. */
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean* discreteStatesNeedUpdate,
                                    fmi3Boolean* terminateSimulation,
                                    fmi3Boolean* nominalsOfContinuousStatesChanged,
                                    fmi3Boolean* valuesOfContinuousStatesChanged,
                                    fmi3Boolean* nextEventTimeDefined, fmi3Float64* nextEventTime) {
  (void)instance;
  *discreteStatesNeedUpdate = false;
  *terminateSimulation = false;
  *nominalsOfContinuousStatesChanged = false;
  *valuesOfContinuousStatesChanged = false;
  *nextEventTimeDefined = false;
  *nextEventTime = 0;
  return fmi3OK;
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
  ((Lag*)instance)->base.mode = FMU_CONTINUOUS;
  return fmi3OK;
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance,
                                       fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean* enterEventMode,
                                       fmi3Boolean* terminateSimulation) {
  (void)instance;
  (void)noSetFMUStatePriorToCurrentPoint;
  *enterEventMode = false;
  *terminateSimulation = false;
  return fmi3OK;
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
  ((Lag*)instance)->time = time;
  return fmi3OK;
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
  Lag* m = instance;
  if (check_states(m, "fmi3SetContinuousStates", nContinuousStates) != fmi3OK) return fmi3Error;
  m->x = continuousStates[0];
  return fmi3OK;
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates) {
  return get_derivatives(instance, "fmi3GetContinuousStateDerivatives", derivatives,
                         nContinuousStates);
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[],
                                  size_t nEventIndicators) {
  (void)eventIndicators;
  if (nEventIndicators == 0) return fmi3OK;
  return fmu_error(instance, "fmi3GetEventIndicators: the model has no event indicators, not %zu",
                   nEventIndicators);
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
  Lag* m = instance;
  if (check_states(m, "fmi3GetContinuousStates", nContinuousStates) != fmi3OK) return fmi3Error;
  continuousStates[0] = m->x;
  return fmi3OK;
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[],
                                             size_t nContinuousStates) {
  if (check_states(instance, "fmi3GetNominalsOfContinuousStates", nContinuousStates) != fmi3OK)
    return fmi3Error;
  nominals[0] = 1;
  return fmi3OK;
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t* nEventIndicators) {
  (void)instance;
  *nEventIndicators = 0;
  return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t* nContinuousStates) {
  (void)instance;
  *nContinuousStates = 1;
  return fmi3OK;
}

/* Co-simulation. */
fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
  return fmu_error(instance, "fmi3EnterStepMode: the co-simulation has no event mode to leave");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance,
                                    const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 orders[],
                                    fmi3Float64 values[], size_t nValues) {
  (void)valueReferences;
  (void)nValueReferences;
  (void)orders;
  (void)values;
  (void)nValues;
  return fmu_error(instance, "fmi3GetOutputDerivatives: the FMU provides no output derivatives");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean* eventHandlingNeeded, fmi3Boolean* terminateSimulation,
                      fmi3Boolean* earlyReturn, fmi3Float64* lastSuccessfulTime) {
  (void)noSetFMUStatePriorToCurrentPoint;
  Lag* m = instance;
  fmi3Status status = do_step(m, "fmi3DoStep", currentCommunicationPoint, communicationStepSize);
  *eventHandlingNeeded = false;
  *terminateSimulation = false;
  *earlyReturn = false;
  *lastSuccessfulTime = m->time; /* after a failure: where the last good step ended */
  return status;
}

#endif
