/* A blockflow plugin in plain C99: a room heated by an on-off thermostat with hysteresis,
 *
 *   tau T' = ambient + gain * heater - T
 *   heater switches on when T falls to `low`, off when T rises to `high`, and holds between.
 *
 * One block with a continuous state (T), a mode (the heater, remembered between steps),
 * two zero crossings (T = low, T = high, where the heater switches) and parameters it
 * checks. Built with any C compiler:
 *
 *   cc -std=c99 -Wall -Wextra -pedantic -shared -fPIC -I INCLUDE thermostat.c -o thermostat.so
 *   blockflow run examples/plugins/thermostat_room.xml --plugin ./thermostat.so
 *
 * docs/plugins.md walks through it. */
#include <blockflow/plugin_abi.h>
#include <stdlib.h>

typedef struct Thermostat {
  const bf_host* host;
  double tau, gain, low, high, T0;
} Thermostat;

enum { AMBIENT = 0 };   /* the input */
enum { T = 0, HEATER }; /* the outputs */

/* The heater's state after `on` at temperature `t`: the hysteresis. */
static double heater_after(const Thermostat* b, double on, double t) {
  if (t <= b->low) return 1;
  if (t >= b->high) return 0;
  return on;
}

static int number(const bf_host* host, bf_setup* setup, const char* name, double* value) {
  bf_parameter_value v;
  v.struct_size = sizeof v;
  if (host->parameter(setup, name, &v) != BF_OK) return BF_ERROR; /* the host said why */
  *value = v.numbers[0];
  return BF_OK;
}

static int create(const bf_host* host, const bf_block_type* type, bf_setup* setup, void** out) {
  Thermostat b;
  (void)type;
  b.host = host;
  if (number(host, setup, "tau", &b.tau) || number(host, setup, "gain", &b.gain) ||
      number(host, setup, "low", &b.low) || number(host, setup, "high", &b.high) ||
      number(host, setup, "T0", &b.T0)) {
    return BF_ERROR;
  }
  /* A parameter error: the host prints it at the attribute's line, naming the block. */
  if (!(b.tau > 0)) {
    host->parameter_error(setup, "tau", "tau must be positive");
    return BF_ERROR;
  }
  if (!(b.low < b.high)) {
    host->parameter_error(setup, "high", "needs low < high (the hysteresis band)");
    return BF_ERROR;
  }
  /* Neither output reads the input at the same instant: no direct feedthrough, and the
   * heater depends on no input (0 of them; BF_DIRECT_INPUTS would say "the direct ones"). */
  if (host->declare_input(setup, "ambient", 1, 0) < 0 ||
      host->declare_state_output(setup, "T", 0, 1) < 0 ||
      host->declare_output(setup, "heater", 1, NULL, 0) < 0 ||
      host->declare_sample_time(setup, BF_CONTINUOUS, 0, 0) != BF_OK) {
    return BF_ERROR;
  }
  *out = malloc(sizeof b);
  if (*out == NULL) {
    host->error(setup, "out of memory");
    return BF_ERROR;
  }
  *(Thermostat*)*out = b;
  return BF_OK;
}

static void destroy(void* block) {
  free(block);
}

static int configure(void* block, bf_configuration* c) {
  const bf_host* host = ((Thermostat*)block)->host;
  host->set_size(c, BF_CONTINUOUS_STATE_SIZE, 1);
  host->set_size(c, BF_MODE_COUNT, 1);   /* the heater, as chosen at the last major step */
  host->set_size(c, BF_SCRATCH_SIZE, 1); /* the heater output() chose, for derivatives() */
  host->set_size(c, BF_ZERO_CROSSING_COUNT, 2);
  return BF_OK;
}

static int initialize(const void* block, bf_context* c) {
  const Thermostat* b = block;
  double* x = b->host->vector(c, BF_CONTINUOUS_STATE, NULL);
  double* mode = b->host->vector(c, BF_MODES, NULL);
  x[0] = b->T0;
  mode[0] = b->T0 < b->high ? 1 : 0; /* a cold room starts heating */
  return BF_OK;
}

static int output(const void* block, bf_context* c) {
  const Thermostat* b = block;
  const bf_host* host = b->host;
  const double t = host->continuous_state(c, NULL)[0];
  double* mode = host->vector(c, BF_MODES, NULL);
  const int flags = host->flags(c);
  /* Inside a step the heater is held: the solver integrates a smooth function, and the
   * zero crossings end the step where it switches. */
  const double on = (flags & BF_HOLD_MODE) ? mode[0] : heater_after(b, mode[0], t);
  if (flags & BF_MAJOR_STEP) mode[0] = on;
  host->output(c, HEATER, NULL)[0] = on;
  host->vector(c, BF_SCRATCH, NULL)[0] = on;
  return BF_OK;
}

static int derivatives(const void* block, bf_context* c) {
  const Thermostat* b = block;
  const bf_host* host = b->host;
  const double t = host->continuous_state(c, NULL)[0];
  const double ambient = host->input(c, AMBIENT, NULL)[0];
  const double on = host->vector(c, BF_SCRATCH, NULL)[0];
  host->vector(c, BF_DERIVATIVES, NULL)[0] = (ambient + b->gain * on - t) / b->tau;
  return BF_OK;
}

static int zero_crossings(const void* block, bf_context* c, double* g, int count) {
  const Thermostat* b = block;
  const double t = b->host->continuous_state(c, NULL)[0];
  (void)count; /* 2, as configure() declared */
  g[0] = t - b->low;
  g[1] = t - b->high;
  return BF_OK;
}

static const bf_block_vtable thermostat_vtable = {
    sizeof(bf_block_vtable),
    create,
    destroy,
    output,
    NULL, /* infer_output_widths: every port is scalar */
    configure,
    initialize,
    NULL, /* update: no discrete state */
    derivatives,
    zero_crossings,
    NULL, /* reset */
    NULL, /* jacobian: blockflow differentiates numerically */
};

static const bf_parameter_spec thermostat_parameters[] = {
    {"tau", BF_SCALAR, "600", "the room's time constant [s]"},
    {"gain", BF_SCALAR, "20", "the heater's temperature rise at steady state [K]"},
    {"low", BF_SCALAR, "19", "the heater switches on at or below [degC]"},
    {"high", BF_SCALAR, "21", "the heater switches off at or above [degC]"},
    {"T0", BF_SCALAR, "15", "the initial temperature [degC]"},
};
static const bf_port_doc thermostat_inputs[] = {{"ambient", "outside temperature [degC]"}};
static const bf_port_doc thermostat_outputs[] = {{"T", "room temperature [degC]"},
                                                 {"heater", "1 while heating, else 0"}};

static const bf_block_type thermostat_type = {
    sizeof(bf_block_type),
    "Thermostat",
    "a room heated by an on-off thermostat with hysteresis: tau T' = ambient + gain*heater - T",
    "T - low, T - high (where the heater switches)",
    5,
    thermostat_parameters,
    1,
    thermostat_inputs,
    2,
    thermostat_outputs,
    &thermostat_vtable,
    NULL,
};

static int type_count(void) {
  return 1;
}
static const bf_block_type* type_at(int index) {
  return index == 0 ? &thermostat_type : NULL;
}

static const bf_plugin plugin = {
    BF_ABI_VERSION, sizeof(bf_plugin), "thermostat", "1.0", NULL, type_count, type_at,
};

BF_PLUGIN_EXPORT const bf_plugin* blockflow_plugin(void) {
  return &plugin;
}
