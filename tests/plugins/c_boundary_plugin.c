/* The C boundary as the plugin tests probe it, in C99:
 *   "Reporting": fails, saying why through host->error(), in the function its `phase`
 *     parameter names (create, parameter, configure, initialize, output, update,
 *     derivatives, zero_crossings, reset, jacobian), or "silent" (BF_ERROR unexplained),
 *     or "misuse" (asks configure() for a size of no kind);
 *     else it integrates its input (x' = u, y = x).
 *   "Grown": a passthrough whose descriptor, type and vtable are larger than this ABI's (as a
 *     newer minor version's would be) and whose optional functions are all NULL.
 * The descriptor itself is a newer minor version's, and larger. */
#include <blockflow/plugin_abi.h>
#include <stdlib.h>
#include <string.h>

static const bf_host* host; /* from open(): the same for the whole process */

typedef struct Reporting {
  char phase[32];
} Reporting;

static int fails_in(const void* block, const void* call, const char* phase) {
  if (strcmp(((const Reporting*)block)->phase, "silent") == 0) return BF_ERROR;
  if (strcmp(((const Reporting*)block)->phase, phase) != 0) return BF_OK;
  host->error(call, phase);
  host->error(call, "the block was told to fail here"); /* the last message counts */
  return BF_ERROR;
}

static int reporting_create(const bf_host* h, const bf_block_type* type, bf_setup* setup,
                            void** out) {
  bf_parameter_value phase;
  Reporting* b;
  (void)type;
  phase.struct_size = sizeof phase;
  if (h->parameter(setup, "phase", &phase) != BF_OK) return BF_ERROR;
  if (strcmp(phase.text, "create") == 0) {
    h->error(setup, "create() was told to fail");
    return BF_ERROR;
  }
  if (strcmp(phase.text, "parameter") == 0) {
    h->parameter_error(setup, "phase", "this phase is a parameter error");
    return BF_ERROR;
  }
  if (h->parameter(setup, "no_such_parameter", &phase) == BF_OK) return BF_ERROR;
  if (h->declare_input(setup, "u", 1, 1) < 0 || h->declare_state_output(setup, "y", 0, 1) < 0 ||
      h->declare_output(setup, "crossed", 1, NULL, 0) < 0) { /* on its state alone */
    return BF_ERROR;
  }
  b = malloc(sizeof *b);
  if (b == NULL) return BF_ERROR;
  strncpy(b->phase, phase.text, sizeof b->phase - 1);
  b->phase[sizeof b->phase - 1] = '\0';
  *out = b;
  return BF_OK;
}

static void reporting_destroy(void* block) {
  free(block);
}

static int reporting_configure(void* block, bf_configuration* c) {
  if (strcmp(((const Reporting*)block)->phase, "configure") == 0) {
    return fails_in(block, c, "configure");
  }
  if (strcmp(((const Reporting*)block)->phase, "misuse") == 0) {
    host->set_size(c, 42, 1); /* no such size: refused, though configure() says BF_OK */
  }
  host->set_size(c, BF_CONTINUOUS_STATE_SIZE, 1);
  host->set_size(c, BF_DISCRETE_STATE_SIZE, 1);
  host->set_size(c, BF_ZERO_CROSSING_COUNT, 1);
  host->set_flag(c, BF_UPDATED_AT_MAJOR_STEPS);
  host->set_flag(c, BF_RESETS_STATE);
  host->set_flag(c, BF_SUPPLIES_JACOBIAN);
  return BF_OK;
}

static int reporting_initialize(const void* block, bf_context* c) {
  return fails_in(block, c, "initialize");
}

/* The run-time failures come at t >= 0.5, so that rows are written before them. */
static int late(const void* block, bf_context* c, const char* phase) {
  return host->time(c) >= 0.5 ? fails_in(block, c, phase) : BF_OK;
}

static int reporting_output(const void* block, bf_context* c) {
  host->output(c, 1, NULL)[0] = host->vector(c, BF_DISCRETE_STATE, NULL)[0];
  return late(block, c, "output");
}
static int reporting_update(const void* block, bf_context* c) {
  const double x = host->continuous_state(c, NULL)[0];
  double* crossed = host->vector(c, BF_DISCRETE_STATE, NULL);
  if (x >= 0.25) crossed[0] = 1;
  return late(block, c, "update");
}
static int reporting_derivatives(const void* block, bf_context* c) {
  host->vector(c, BF_DERIVATIVES, NULL)[0] = host->input(c, 0, NULL)[0];
  return late(block, c, "derivatives");
}
static int reporting_zero_crossings(const void* block, bf_context* c, double* g, int count) {
  (void)count;
  g[0] = host->continuous_state(c, NULL)[0] - 0.25;
  return late(block, c, "zero_crossings");
}
static int reporting_reset(const void* block, bf_context* c, int* changed) {
  *changed = 0;
  return late(block, c, "reset");
}
static int reporting_jacobian(const void* block, bf_context* c, bf_jacobian* j, int* given) {
  host->add_partial(j, BF_STATE, 0, 0, 0, 1.0);
  *given = 1;
  return late(block, c, "jacobian");
}

static const bf_block_vtable reporting_vtable = {
    sizeof(bf_block_vtable),
    reporting_create,
    reporting_destroy,
    reporting_output,
    NULL,
    reporting_configure,
    reporting_initialize,
    reporting_update,
    reporting_derivatives,
    reporting_zero_crossings,
    reporting_reset,
    reporting_jacobian,
};
static const bf_parameter_spec reporting_parameters[] = {
    {"phase", BF_TEXT, "none", "where to fail"}};
static const bf_port_doc one_input[] = {{"u", "scalar"}};
static const bf_port_doc reporting_outputs[] = {{"y", "the integral of u"},
                                                {"crossed", "1 once y reached 0.25"}};

/* --- Grown: every struct larger than this version's, as a newer minor version's. --- */
static int grown_create(const bf_host* h, const bf_block_type* type, bf_setup* setup, void** out) {
  (void)type;
  *out = NULL; /* nothing of its own to keep: destroy() is not called */
  return h->declare_input(setup, "u", BF_INHERITED_WIDTH, 1) < 0 ||
                 h->declare_output(setup, "y", BF_INHERITED_WIDTH, NULL, BF_DIRECT_INPUTS) < 0
             ? BF_ERROR
             : BF_OK;
}
static void grown_destroy(void* block) {
  (void)block;
  abort(); /* never called: create() made no instance */
}
static int grown_output(const void* block, bf_context* c) {
  int width = 0, i;
  const double* u = host->input(c, 0, &width);
  double* y = host->output(c, 0, NULL);
  (void)block;
  for (i = 0; i < width; ++i) y[i] = u[i];
  return BF_OK;
}
static void from_the_future(void) {
  abort();
}

typedef struct {
  bf_block_vtable known;
  void (*added_later)(void);
} grown_vtable_t;
static const grown_vtable_t grown_vtable = {
    {sizeof(grown_vtable_t), grown_create, grown_destroy, grown_output, NULL, NULL, NULL, NULL,
     NULL, NULL, NULL, NULL},
    from_the_future};
static const bf_port_doc one_output[] = {{"y", "u"}};

typedef struct {
  bf_block_type known;
  double added_later[4];
} grown_type_t;
static grown_type_t types[2];

static int type_count(void) {
  return 2;
}
static const bf_block_type* type_at(int index) {
  return index >= 0 && index < 2 ? &types[index].known : NULL;
}

typedef struct {
  bf_plugin known;
  const char* added_later;
} grown_plugin_t;

static int open_plugin(const bf_host* h, bf_registration* call) {
  static int opened;
  bf_block_type* t;
  host = h;
  if (opened++) { /* blockflow calls it once per process, however many registries load it */
    h->error(call, "open() was called twice");
    return BF_ERROR;
  }
  t = &types[0].known;
  t->struct_size = sizeof(bf_block_type);
  t->name = "Reporting";
  t->summary = "fails where told";
  t->parameter_count = 1;
  t->parameters = reporting_parameters;
  t->input_count = 1;
  t->inputs = one_input;
  t->output_count = 2;
  t->outputs = reporting_outputs;
  t->vtable = &reporting_vtable;
  t = &types[1].known;
  t->struct_size = sizeof(grown_type_t);
  t->name = "Grown";
  t->summary = "a passthrough of a newer minor version";
  t->input_count = 1;
  t->inputs = one_input;
  t->output_count = 1;
  t->outputs = one_output;
  t->vtable = &grown_vtable.known;
  return BF_OK;
}

static const grown_plugin_t plugin = {{BF_ABI_VERSION + 1, sizeof(grown_plugin_t), "c_boundary",
                                       "0.1", open_plugin, type_count, type_at},
                                      "a field this blockflow does not know"};

BF_PLUGIN_EXPORT const bf_plugin* blockflow_plugin(void) {
  return &plugin.known;
}
