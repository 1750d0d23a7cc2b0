/* What the test FMUs of tests/fmus/ (test material for blockflow's FMU import, written for the
 * project) share, for FMI 2.0 and 3.0 alike: an instance header that every model's instance
 * begins with, logging through the importer's callback, instantiation with the GUID /
 * instantiation-token check, and the error every unknown value reference gets. fmu_common.c
 * also defines the FMI functions that no test model supports (FMU state, directional
 * derivatives, clocks, the types no model has...): each exists, and returns an error saying
 * so, since an importer may look every function up. */
#ifndef BLOCKFLOW_TEST_FMU_COMMON_H
#define BLOCKFLOW_TEST_FMU_COMMON_H

#include "fmi_api.h"

#if FMI_VERSION == 2
typedef fmi2Status FmuStatus;
typedef fmi2ValueReference FmuValueReference;
#define FMU_OK fmi2OK
#define FMU_WARNING fmi2Warning
#define FMU_ERROR fmi2Error
#else
typedef fmi3Status FmuStatus;
typedef fmi3ValueReference FmuValueReference;
#define FMU_OK fmi3OK
#define FMU_WARNING fmi3Warning
#define FMU_ERROR fmi3Error
#endif

#if defined(__GNUC__)
#define FMU_PRINTF(format_index) __attribute__((format(printf, format_index, format_index + 1)))
#else
#define FMU_PRINTF(format_index)
#endif

/* The states of the FMI state machines that the models tell apart. */
typedef enum {
  FMU_INSTANTIATED,
  FMU_INITIALIZATION,
  FMU_EVENT,      /* model exchange */
  FMU_CONTINUOUS, /* model exchange */
  FMU_STEP,       /* co-simulation */
  FMU_TERMINATED
} FmuMode;

/* The first member of each model's instance, so that an instance is also an FmuBase*. */
typedef struct FmuBase {
  const char* name; /* owned copy of instanceName */
  bool logging_on;  /* debug messages (errors are always logged) */
  FmuMode mode;
#if FMI_VERSION == 2
  fmi2CallbackFunctions callbacks;
#else
  fmi3InstanceEnvironment environment;
  fmi3LogMessageCallback log_message;
#endif
} FmuBase;

/* Logs through the importer's callback: errors and warnings always, FMU_OK messages (category
 * logEvents) only while debug logging is on. */
void fmu_log(const FmuBase* base, FmuStatus status, const char* format, ...) FMU_PRINTF(3);
/* Logs an error and returns FMU_ERROR, for `return fmu_error(...)`. */
FmuStatus fmu_error(const FmuBase* base, const char* format, ...) FMU_PRINTF(2);
/* The error for a value reference that names no variable of the type asked for. */
FmuStatus fmu_unknown(const FmuBase* base, const char* function, const char* type,
                      FmuValueReference vr);
/* For a type the model has no variable of: OK for an empty list, else fmu_unknown(). */
FmuStatus fmu_no_variables(void* instance, const char* function, const char* type,
                           const FmuValueReference vrs[], size_t nvr);

/* Allocates a zeroed instance of `size` bytes that begins with an FmuBase, after checking that
 * `token` (the GUID in FMI 2.0) is `expected`; otherwise logs why and returns NULL. */
#if FMI_VERSION == 2
void* fmu_instantiate(size_t size, const char* function, fmi2String name, fmi2String token,
                      const char* expected, const fmi2CallbackFunctions* functions,
                      fmi2Boolean logging_on);
#else
void* fmu_instantiate(size_t size, const char* function, fmi3String name, fmi3String token,
                      const char* expected, fmi3Boolean logging_on,
                      fmi3InstanceEnvironment environment, fmi3LogMessageCallback log_message);
#endif
void fmu_free(FmuBase* base);

#if FMI_VERSION == 3
/* Defines fmi3GetT and fmi3SetT for a type the model has no variable of. */
#define FMU_NO_VARIABLES_OF_TYPE(T, CT)                                                     \
  fmi3Status fmi3Get##T(fmi3Instance instance, const fmi3ValueReference valueReferences[],  \
                        size_t nValueReferences, CT values[], size_t nValues) {             \
    (void)values;                                                                           \
    (void)nValues;                                                                          \
    return fmu_no_variables(instance, "fmi3Get" #T, #T, valueReferences, nValueReferences); \
  }                                                                                         \
  fmi3Status fmi3Set##T(fmi3Instance instance, const fmi3ValueReference valueReferences[],  \
                        size_t nValueReferences, const CT values[], size_t nValues) {       \
    (void)values;                                                                           \
    (void)nValues;                                                                          \
    return fmu_no_variables(instance, "fmi3Set" #T, #T, valueReferences, nValueReferences); \
  }
#endif

#endif /* BLOCKFLOW_TEST_FMU_COMMON_H */
