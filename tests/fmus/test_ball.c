/* TestBall: a bouncing ball as a model-exchange FMU, with a state event and a time event; test
 * material for blockflow's FMU import, written for the project. One source for FMI 2.0 and 3.0
 * (FMI_VERSION = 2 or 3); MODEL_GUID, the GUID or instantiation token, is given by the build,
 * which reads it from the modelDescription.
 *   h' = v, v' = -g; h starts at h0, v at 0.
 *   State event: the one event indicator is h. In event mode, with h <= 0 and v < 0, the ball
 *   bounces: h = 0, v = -e v, bounces += 1. A bounce that leaves v < v_min (a parameter,
 *   1e-3 unless set) puts the ball to rest (h = v = 0, derivatives 0, indicator 1), so that the
 *   bounces do not pile up towards a Zeno point.
 *   Time event: ticks += 1 at each multiple of period (> 0; period <= 0 disables the ticks),
 *   reported as the next event time from the first event iteration on.
 * Value references: see the enum below (the same in both versions; 0, time, is FMI 3.0's). */
#include "fmu_common.h"

#include <math.h>

#ifndef MODEL_GUID
#error "MODEL_GUID must be defined: the build takes it from the modelDescription"
#endif

enum {
  VR_TIME = 0, /* FMI 3.0's independent variable; FMI 2.0 has no variable for time */
  VR_H,
  VR_DER_H,
  VR_V,
  VR_DER_V,
  VR_G,
  VR_E,
  VR_H0,
  VR_BOUNCES,
  VR_TICKS,
  VR_PERIOD,
  VR_INDICATOR, /* the event indicator as a variable: FMI 3.0 names it by value reference */
  VR_V_MIN,
  VR_COUNT
};

static const char* const names[VR_COUNT] = {
    "time", "h",       "der(h)", "v",      "der(v)",    "g",     "e",
    "h0",   "bounces", "ticks",  "period", "indicator", "v_min",
};

#if FMI_VERSION == 2
#define REAL "Real"
#define INTEGER "Integer"
#else
#define REAL "Float64"
#define INTEGER "Int32"
#endif

static const double tick_tolerance = 1e-12; /* event mode this close before a tick is the tick */

typedef struct {
  FmuBase base; /* first, so that fmu_common.c sees the instance as an FmuBase */
  double time;
  double g, e, h0, period, v_min; /* parameters */
  double h, v;                    /* the states */
  bool resting;
  int bounces, ticks;
  double next_tick;  /* the time of the next tick, while period > 0 */
  double tick_index; /* next_tick / period, counted, so that no rounding error accumulates */
} Ball;

static void set_start_values(Ball* m) {
  m->time = 0;
  m->g = 9.81;
  m->e = 0.7;
  m->h0 = 1;
  m->period = 0.5;
  m->v_min = 1e-3;
  m->h = m->h0;
  m->v = 0;
  m->resting = false;
  m->bounces = 0;
  m->ticks = 0;
  m->next_tick = 0;
  m->tick_index = 0;
}

/* Fixed parameters (and v's start) may be set only until the end of initialization. */
static bool configurable(const Ball* m) {
  return m->base.mode == FMU_INSTANTIATED || m->base.mode == FMU_INITIALIZATION;
}

static double der_h(const Ball* m) {
  return m->resting ? 0 : m->v;
}
static double der_v(const Ball* m) {
  return m->resting ? 0 : -m->g;
}
static double indicator(const Ball* m) {
  return m->resting ? 1 : m->h;
}

static bool get_real(const Ball* m, FmuValueReference vr, double* value) {
  switch (vr) {
#if FMI_VERSION == 3
    case VR_TIME:
      *value = m->time;
      return true;
#endif
    case VR_H:
      *value = m->h;
      return true;
    case VR_DER_H:
      *value = der_h(m);
      return true;
    case VR_V:
      *value = m->v;
      return true;
    case VR_DER_V:
      *value = der_v(m);
      return true;
    case VR_G:
      *value = m->g;
      return true;
    case VR_E:
      *value = m->e;
      return true;
    case VR_H0:
      *value = m->h0;
      return true;
    case VR_PERIOD:
      *value = m->period;
      return true;
    case VR_INDICATOR:
      *value = indicator(m);
      return true;
    case VR_V_MIN:
      *value = m->v_min;
      return true;
    default:
      return false;
  }
}

static FmuStatus set_real(Ball* m, const char* function, FmuValueReference vr, double value) {
  double* target;
  switch (vr) {
    case VR_G:
      target = &m->g;
      break;
    case VR_E:
      target = &m->e;
      break;
    case VR_H0:
      target = &m->h0;
      break;
    case VR_PERIOD:
      target = &m->period;
      break;
    case VR_V:
      target = &m->v;
      break;
    case VR_V_MIN:
      target = &m->v_min;
      break;
    default: {
      double ignored;
      if (!get_real(m, vr, &ignored)) return fmu_unknown(&m->base, function, REAL, vr);
      return fmu_error(&m->base, "%s: %s (value reference %u) cannot be set", function, names[vr],
                       (unsigned)vr);
    }
  }
  if (!configurable(m))
    return fmu_error(&m->base, "%s: %s can be set only before the end of initialization", function,
                     names[vr]);
  if ((vr == VR_E || vr == VR_V_MIN) && !(value >= 0))
    return fmu_error(&m->base, "%s: %s must be >= 0, not %g", function, names[vr], value);
  *target = value;
  if (vr == VR_H0) m->h = value; /* so that initialization mode sees the new h */
  return FMU_OK;
}

static bool get_integer(const Ball* m, FmuValueReference vr, int* value) {
  switch (vr) {
    case VR_BOUNCES:
      *value = m->bounces;
      return true;
    case VR_TICKS:
      *value = m->ticks;
      return true;
    default:
      return false;
  }
}

static FmuStatus set_integer(Ball* m, const char* function, FmuValueReference vr) {
  int ignored;
  if (!get_integer(m, vr, &ignored)) return fmu_unknown(&m->base, function, INTEGER, vr);
  return fmu_error(&m->base, "%s: %s (value reference %u) cannot be set", function, names[vr],
                   (unsigned)vr);
}

static FmuStatus exit_initialization(Ball* m, const char* function) {
  if (m->base.mode != FMU_INITIALIZATION)
    return fmu_error(&m->base, "%s: not in initialization mode", function);
  m->h = m->h0;
  /* The first tick is the first multiple of period after the start time. */
  if (m->period > 0) {
    m->tick_index = floor(m->time / m->period + tick_tolerance) + 1;
    m->next_tick = m->tick_index * m->period;
  }
  m->base.mode = FMU_EVENT;
  return FMU_OK;
}

/* Event mode's one update: a bounce, the ticks that are due, and the next time event. */
static void update_discrete_states(Ball* m, bool* values_changed, bool* next_defined,
                                   double* next_time) {
  *values_changed = false;
  if (!m->resting && m->h <= 0 && m->v < 0) {
    m->h = 0;
    m->v = -m->e * m->v;
    m->bounces++;
    if (m->v < m->v_min) {
      m->v = 0;
      m->resting = true;
    }
    *values_changed = true;
    fmu_log(&m->base, FMU_OK, "bounce %d at t = %g%s", m->bounces, m->time,
            m->resting ? ", now at rest" : "");
  }
  *next_defined = m->period > 0;
  *next_time = 0;
  if (!*next_defined) return;
  /* A loop, so that an importer that overshot several ticks still counts each one. */
  while (m->time >= m->next_tick - tick_tolerance) {
    m->ticks++;
    m->tick_index++;
    m->next_tick = m->tick_index * m->period;
  }
  *next_time = m->next_tick;
}

static FmuStatus check_sizes(const Ball* m, const char* function, const char* what, size_t n,
                             size_t expected) {
  if (n == expected) return FMU_OK;
  return fmu_error(&m->base, "%s: the model has %zu %s, not %zu", function, expected, what, n);
}

#if FMI_VERSION == 2

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions* functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
  (void)fmuResourceLocation;
  (void)visible;
  Ball* m = fmu_instantiate(sizeof(Ball), "fmi2Instantiate", instanceName, fmuGUID, MODEL_GUID,
                            functions, loggingOn);
  if (m == NULL) return NULL;
  if (fmuType != fmi2ModelExchange) {
    fmu_error(&m->base, "fmi2Instantiate: TestBall is for model exchange only");
    fmu_free(&m->base);
    return NULL;
  }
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
  ((Ball*)c)->time = startTime;
  return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  Ball* m = c;
  m->base.mode = FMU_INITIALIZATION;
  m->h = m->h0;
  return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  return exit_initialization(c, "fmi2ExitInitializationMode");
}

fmi2Status fmi2Terminate(fmi2Component c) {
  ((Ball*)c)->base.mode = FMU_TERMINATED;
  return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
  Ball* m = c;
  m->base.mode = FMU_INSTANTIATED;
  set_start_values(m);
  return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
  Ball* m = c;
  for (size_t i = 0; i < nvr; i++)
    if (!get_real(m, vr[i], &value[i])) return fmu_unknown(&m->base, "fmi2GetReal", REAL, vr[i]);
  return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[]) {
  Ball* m = c;
  for (size_t i = 0; i < nvr; i++)
    if (!get_integer(m, vr[i], &value[i]))
      return fmu_unknown(&m->base, "fmi2GetInteger", INTEGER, vr[i]);
  return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[]) {
  (void)value;
  return fmu_no_variables(c, "fmi2GetBoolean", "Boolean", vr, nvr);
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[]) {
  (void)value;
  return fmu_no_variables(c, "fmi2GetString", "String", vr, nvr);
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
  return set_integer(c, "fmi2SetInteger", vr[0]);
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
  (void)value;
  return fmu_no_variables(c, "fmi2SetBoolean", "Boolean", vr, nvr);
}

fmi2Status fmi2EnterEventMode(fmi2Component c) {
  ((Ball*)c)->base.mode = FMU_EVENT;
  return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo* eventInfo) {
  bool values_changed, next_defined;
  double next_time;
  update_discrete_states(c, &values_changed, &next_defined, &next_time);
  eventInfo->newDiscreteStatesNeeded = fmi2False; /* one update settles everything */
  eventInfo->terminateSimulation = fmi2False;
  eventInfo->nominalsOfContinuousStatesChanged = fmi2False;
  eventInfo->valuesOfContinuousStatesChanged = values_changed ? fmi2True : fmi2False;
  eventInfo->nextEventTimeDefined = next_defined ? fmi2True : fmi2False;
  eventInfo->nextEventTime = next_time;
  return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
  ((Ball*)c)->base.mode = FMU_CONTINUOUS;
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
  ((Ball*)c)->time = time;
  return fmi2OK;
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
  Ball* m = c;
  if (check_sizes(m, "fmi2SetContinuousStates", "continuous states", nx, 2) != fmi2OK)
    return fmi2Error;
  m->h = x[0];
  m->v = x[1];
  return fmi2OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
  Ball* m = c;
  if (check_sizes(m, "fmi2GetDerivatives", "continuous states", nx, 2) != fmi2OK) return fmi2Error;
  derivatives[0] = der_h(m);
  derivatives[1] = der_v(m);
  return fmi2OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni) {
  Ball* m = c;
  if (check_sizes(m, "fmi2GetEventIndicators", "event indicators", ni, 1) != fmi2OK)
    return fmi2Error;
  eventIndicators[0] = indicator(m);
  return fmi2OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
  Ball* m = c;
  if (check_sizes(m, "fmi2GetContinuousStates", "continuous states", nx, 2) != fmi2OK)
    return fmi2Error;
  x[0] = m->h;
  x[1] = m->v;
  return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
  if (check_sizes(c, "fmi2GetNominalsOfContinuousStates", "continuous states", nx, 2) != fmi2OK)
    return fmi2Error;
  x_nominal[0] = 1;
  x_nominal[1] = 1;
  return fmi2OK;
}

/* Co-simulation: fmi2Instantiate refuses it, but an importer may look every function up. */
static fmi2Status no_co_simulation(fmi2Component c, const char* function) {
  return fmu_error(c, "%s: TestBall is for model exchange only", function);
}
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#endif
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
  return no_co_simulation(c, "fmi2SetRealInputDerivatives");
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
  return no_co_simulation(c, "fmi2GetRealOutputDerivatives");
}
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
  return no_co_simulation(c, "fmi2DoStep");
}
fmi2Status fmi2CancelStep(fmi2Component c) {
  return no_co_simulation(c, "fmi2CancelStep");
}
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* value) {
  return no_co_simulation(c, "fmi2GetStatus");
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
  return no_co_simulation(c, "fmi2GetRealStatus");
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer* value) {
  return no_co_simulation(c, "fmi2GetIntegerStatus");
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value) {
  return no_co_simulation(c, "fmi2GetBooleanStatus");
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String* value) {
  return no_co_simulation(c, "fmi2GetStringStatus");
}
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#else /* FMI_VERSION == 3 */

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
  (void)resourcePath;
  (void)visible;
  Ball* m =
      fmu_instantiate(sizeof(Ball), "fmi3InstantiateModelExchange", instanceName,
                      instantiationToken, MODEL_GUID, loggingOn, instanceEnvironment, logMessage);
  if (m != NULL) set_start_values(m);
  return m;
}

/* A common function in FMI 3.0, so it exists; TestBall has no co-simulation. */
fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate) {
  (void)instantiationToken;
  (void)resourcePath;
  (void)visible;
  (void)loggingOn;
  (void)eventModeUsed;
  (void)earlyReturnAllowed;
  (void)requiredIntermediateVariables;
  (void)nRequiredIntermediateVariables;
  (void)intermediateUpdate;
  FmuBase proto = {0};
  proto.name = instanceName ? instanceName : "";
  proto.environment = instanceEnvironment;
  proto.log_message = logMessage;
  fmu_error(&proto, "fmi3InstantiateCoSimulation: TestBall is for model exchange only");
  return NULL;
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
  Ball* m = instance;
  m->time = startTime;
  m->base.mode = FMU_INITIALIZATION;
  m->h = m->h0;
  return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
  return exit_initialization(instance, "fmi3ExitInitializationMode");
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
  ((Ball*)instance)->base.mode = FMU_EVENT;
  return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
  ((Ball*)instance)->base.mode = FMU_TERMINATED;
  return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
  Ball* m = instance;
  m->base.mode = FMU_INSTANTIATED;
  set_start_values(m);
  return fmi3OK;
}

/* Scalar variables only: one value per value reference. */
static bool sizes_agree(const Ball* m, const char* function, size_t nvr, size_t nValues) {
  if (nValues == nvr) return true;
  fmu_error(&m->base, "%s: %zu values for %zu value references of scalar variables", function,
            nValues, nvr);
  return false;
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float64 values[], size_t nValues) {
  Ball* m = instance;
  if (!sizes_agree(m, "fmi3GetFloat64", nValueReferences, nValues)) return fmi3Error;
  for (size_t i = 0; i < nValueReferences; i++)
    if (!get_real(m, valueReferences[i], &values[i]))
      return fmu_unknown(&m->base, "fmi3GetFloat64", REAL, valueReferences[i]);
  return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float64 values[], size_t nValues) {
  Ball* m = instance;
  if (!sizes_agree(m, "fmi3SetFloat64", nValueReferences, nValues)) return fmi3Error;
  for (size_t i = 0; i < nValueReferences; i++)
    if (set_real(m, "fmi3SetFloat64", valueReferences[i], values[i]) != fmi3OK) return fmi3Error;
  return fmi3OK;
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, fmi3Int32 values[], size_t nValues) {
  Ball* m = instance;
  if (!sizes_agree(m, "fmi3GetInt32", nValueReferences, nValues)) return fmi3Error;
  for (size_t i = 0; i < nValueReferences; i++) {
    int value;
    if (!get_integer(m, valueReferences[i], &value))
      return fmu_unknown(&m->base, "fmi3GetInt32", INTEGER, valueReferences[i]);
    values[i] = value;
  }
  return fmi3OK;
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, const fmi3Int32 values[], size_t nValues) {
  (void)values;
  if (!sizes_agree(instance, "fmi3SetInt32", nValueReferences, nValues)) return fmi3Error;
  if (nValueReferences == 0) return fmi3OK;
  return set_integer(instance, "fmi3SetInt32", valueReferences[0]);
}

FMU_NO_VARIABLES_OF_TYPE(Boolean, fmi3Boolean)

fmi3Status fmi3GetString(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, fmi3String values[], size_t nValues) {
  (void)values;
  (void)nValues;
  return fmu_no_variables(instance, "fmi3GetString", "String", valueReferences, nValueReferences);
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean* discreteStatesNeedUpdate,
                                    fmi3Boolean* terminateSimulation,
                                    fmi3Boolean* nominalsOfContinuousStatesChanged,
                                    fmi3Boolean* valuesOfContinuousStatesChanged,
                                    fmi3Boolean* nextEventTimeDefined, fmi3Float64* nextEventTime) {
  update_discrete_states(instance, valuesOfContinuousStatesChanged, nextEventTimeDefined,
                         nextEventTime);
  *discreteStatesNeedUpdate = false; /* one update settles everything */
  *terminateSimulation = false;
  *nominalsOfContinuousStatesChanged = false;
  return fmi3OK;
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
  ((Ball*)instance)->base.mode = FMU_CONTINUOUS;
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
  ((Ball*)instance)->time = time;
  return fmi3OK;
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
  Ball* m = instance;
  if (check_sizes(m, "fmi3SetContinuousStates", "continuous states", nContinuousStates, 2) !=
      fmi3OK)
    return fmi3Error;
  m->h = continuousStates[0];
  m->v = continuousStates[1];
  return fmi3OK;
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates) {
  Ball* m = instance;
  if (check_sizes(m, "fmi3GetContinuousStateDerivatives", "continuous states", nContinuousStates,
                  2) != fmi3OK)
    return fmi3Error;
  derivatives[0] = der_h(m);
  derivatives[1] = der_v(m);
  return fmi3OK;
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[],
                                  size_t nEventIndicators) {
  Ball* m = instance;
  if (check_sizes(m, "fmi3GetEventIndicators", "event indicators", nEventIndicators, 1) != fmi3OK)
    return fmi3Error;
  eventIndicators[0] = indicator(m);
  return fmi3OK;
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
  Ball* m = instance;
  if (check_sizes(m, "fmi3GetContinuousStates", "continuous states", nContinuousStates, 2) !=
      fmi3OK)
    return fmi3Error;
  continuousStates[0] = m->h;
  continuousStates[1] = m->v;
  return fmi3OK;
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[],
                                             size_t nContinuousStates) {
  if (check_sizes(instance, "fmi3GetNominalsOfContinuousStates", "continuous states",
                  nContinuousStates, 2) != fmi3OK)
    return fmi3Error;
  nominals[0] = 1;
  nominals[1] = 1;
  return fmi3OK;
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t* nEventIndicators) {
  (void)instance;
  *nEventIndicators = 1;
  return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t* nContinuousStates) {
  (void)instance;
  *nContinuousStates = 2;
  return fmi3OK;
}

/* Co-simulation: fmi3InstantiateCoSimulation refuses it, but an importer may look every
 * function up (fmusim does). */
static fmi3Status no_co_simulation(fmi3Instance instance, const char* function) {
  return fmu_error(instance, "%s: TestBall is for model exchange only", function);
}
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#endif
fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
  return no_co_simulation(instance, "fmi3EnterStepMode");
}
fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance,
                                    const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 orders[],
                                    fmi3Float64 values[], size_t nValues) {
  return no_co_simulation(instance, "fmi3GetOutputDerivatives");
}
fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean* eventHandlingNeeded, fmi3Boolean* terminateSimulation,
                      fmi3Boolean* earlyReturn, fmi3Float64* lastSuccessfulTime) {
  return no_co_simulation(instance, "fmi3DoStep");
}
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#endif
