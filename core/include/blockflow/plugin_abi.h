/* The plugin boundary: plain C99, so that a plugin built with any compiler, standard library
 * or version of Eigen runs in any blockflow of the same major ABI version (as FMI, CLAP and
 * Simulink's S-functions cross theirs). Nothing of C++ crosses it: no exception, no class,
 * no allocation freed on the other side. C++ plugins write blocks with blockflow/plugin.h,
 * a header-only layer over this one; C plugins use it directly (docs/plugins.md).
 *
 * A plugin is a shared library that exports one function, blockflow_plugin(), returning a
 * descriptor. The host (blockflow) checks the descriptor's abi_version and struct_size
 * before it calls anything else, then calls open() once per process (a second registry
 * loading the plugin hears the first call's result), then reads the block types. The
 * descriptor, its block types, their vtables and arrays must stay valid while the plugin
 * is loaded (static data).
 *
 * Threads: create() and every run-time function may be called on several threads at once
 * (a sweep compiles and runs a model per thread), each call with its own handle. A plugin
 * keeps nothing it changes in static data; the host pointer it is given is the same for
 * the whole process (keep it from open(), or in each block).
 *
 * Every function of the plugin returns a status: BF_OK, or BF_ERROR after saying why with
 * host->error(call, message), where `call` is the handle the function was given. The host
 * adds whose block failed, where and when.
 *
 * Versions: the major version changes when a plugin built for the old one could misbehave
 * (a field moved or removed, a meaning changed); the minor version when something is added
 * at the end of a struct (whose struct_size tells the reader how much of it there is).
 * A plugin of another major version is refused; one of a newer minor version is accepted,
 * the host reading the part of each struct it knows, and never calling a vtable entry it
 * does not know. A plugin that uses a host function, an enum value or a flag added after
 * 1.0 checks host->abi_version (or host->struct_size) first. bf_parameter_spec and
 * bf_port_doc are arrays without a struct_size: they stay as they are in major version 1
 * (what they lack would come as a new array). */
#ifndef BLOCKFLOW_PLUGIN_ABI_H
#define BLOCKFLOW_PLUGIN_ABI_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define BF_ABI_MAJOR 1
#define BF_ABI_MINOR 0
#define BF_ABI_VERSION ((uint32_t)((BF_ABI_MAJOR << 16) | BF_ABI_MINOR))
#define BF_ABI_MAJOR_OF(version) ((uint32_t)(version) >> 16)
#define BF_ABI_MINOR_OF(version) ((uint32_t)(version)&0xffffu)

/* The name of the one symbol a plugin exports. */
#define BF_PLUGIN_ENTRY "blockflow_plugin"

#if defined(__GNUC__)
#define BF_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define BF_PLUGIN_EXPORT
#endif

enum {
  BF_OK = 0,
  BF_ERROR = 1,     /* the function failed and said why with host->error() */
  BF_EXCEPTION = 2, /* an exception of the plugin's language escaped its code (said why) */
};

/* A port width inherited from what drives the port (or, for an output, from the inputs). */
#define BF_INHERITED_WIDTH (-1)
/* declare_output's depends_on_count for "every direct-feedthrough input" (the default). */
#define BF_DIRECT_INPUTS (-1)
/* In a partial derivative (add_partial): the block's continuous state instead of a port. */
#define BF_STATE (-1)

enum bf_parameter_kind {
  BF_SCALAR = 0, /* one expression: gain="1/tau" */
  BF_VECTOR = 1, /* comma-separated expressions: initial="0, 0, 1" */
  BF_MATRIX = 2, /* rows separated by ';': gain="1, 2; 3, 4" */
  BF_TEXT = 3,   /* taken as written: signs="+-" */
};

enum bf_sample_time_kind {
  BF_CONTINUOUS = 0,
  BF_DISCRETE = 1, /* hits at k * period + offset */
  BF_INHERITED = 2,
  BF_CONSTANT = 3,
};

/* The run vectors of a block (host->vector). */
enum bf_vector {
  BF_CONTINUOUS_STATE = 0, /* writable in initialize() and reset() only: else NULL */
  BF_DERIVATIVES = 1,      /* in derivatives() */
  BF_DISCRETE_STATE = 2,
  BF_MODES = 3,
  BF_SCRATCH = 4,
};

/* What configure() declares: sizes (host->set_size) and flags (host->set_flag), with the
 * meanings of blockflow::Configuration (block.h). */
enum bf_size {
  BF_CONTINUOUS_STATE_SIZE = 0,
  BF_DISCRETE_STATE_SIZE = 1,
  BF_MODE_COUNT = 2,
  BF_SCRATCH_SIZE = 3,
  BF_ZERO_CROSSING_COUNT = 4,
};
enum bf_flag {
  BF_UPDATED_AT_MAJOR_STEPS = 0,
  BF_RESETS_STATE = 1,
  BF_SUPPLIES_JACOBIAN = 2,
};

/* host->flags() of an evaluation (blockflow::Context's major_step(), ...). */
#define BF_MAJOR_STEP 1
#define BF_HOLD_MODE 2
#define BF_AFTER_CROSSING 4

/* The handles the host passes, each valid during the one call it is passed to. */
typedef struct bf_registration bf_registration;   /* open() */
typedef struct bf_setup bf_setup;                 /* create(): parameters and declarations */
typedef struct bf_configuration bf_configuration; /* configure(): widths and sizes */
typedef struct bf_context bf_context;             /* the run-time calls: one evaluation */
typedef struct bf_jacobian bf_jacobian;           /* jacobian(): where the partials go */
typedef struct bf_block_type bf_block_type;       /* below: the plugin's own */

/* A parameter's value (host->parameter). The caller sets struct_size to the size it has;
 * the host fills that much at most and sets struct_size to what it filled. */
typedef struct bf_parameter_value {
  uint32_t struct_size;
  int kind;              /* a bf_parameter_kind */
  int rows, cols;        /* of numbers: scalar 1 x 1, vector n x 1; 0 x 0 for text */
  const double* numbers; /* column by column; valid during create() */
  int has_rows;          /* a matrix written with ';' */
  const char* text;      /* the text as written; valid during create() */
} bf_parameter_value;

/* What blockflow offers a plugin. Valid from open() until the process exits. */
typedef struct bf_host {
  uint32_t abi_version; /* BF_ABI_VERSION of the host */
  uint32_t struct_size; /* sizeof(bf_host) of the host */

  /* Says why the function that got `call` (any handle above) is about to return BF_ERROR.
   * The last message said for a call is the one reported; NULL or "" says nothing. */
  void (*error)(const void* call, const char* message);

  /* --- create() --------------------------------------------------------------------- */
  /* A parameter the block type declared, by name: BF_OK, or BF_ERROR for a name it did not
   * declare. */
  int (*parameter)(const bf_setup* setup, const char* name, bf_parameter_value* value);
  /* Where the block was written: the diagram file (NULL outside a diagram; valid during
   * create()) and its line, for a block that reads a file named relative to the diagram. */
  const char* (*diagram_file)(const bf_setup* setup, int* line);
  /* Says why create() is about to return BF_ERROR, pointing at `parameter`'s attribute. */
  void (*parameter_error)(const bf_setup* setup, const char* parameter, const char* message);
  /* Ports, in order, as blockflow::Block's declare_* (block.h). Each returns the port's
   * 0-based index, or -1 after recording why (return BF_ERROR then). */
  int (*declare_input)(bf_setup* setup, const char* name, int width, int direct_feedthrough);
  /* depends_on: the depends_on_count inputs the output depends on at the same instant (none:
   * 0, depends_on may be NULL), or BF_DIRECT_INPUTS for every direct-feedthrough input. */
  int (*declare_output)(bf_setup* setup, const char* name, int width, const int* depends_on,
                        int depends_on_count);
  int (*declare_state_output)(bf_setup* setup, const char* name, int first_state, int width);
  int (*declare_algebraic_output)(bf_setup* setup, const char* name, int residual, int width);
  /* BF_OK, or BF_ERROR for a bad period or offset (recorded). Default: inherited. */
  int (*declare_sample_time)(bf_setup* setup, int kind, double period, double offset);

  /* --- configure() ------------------------------------------------------------------ */
  int (*input_count)(const bf_configuration* configuration);
  int (*output_count)(const bf_configuration* configuration);
  int (*input_width)(const bf_configuration* configuration, int port);
  int (*output_width)(const bf_configuration* configuration, int port);
  void (*set_size)(bf_configuration* configuration, int size /* bf_size */, int n);
  void (*set_flag)(bf_configuration* configuration, int flag /* bf_flag */);
  /* The default check: every input as wide as output 0, or scalar. BF_ERROR (recorded)
   * otherwise. */
  int (*default_configure)(bf_configuration* configuration);

  /* --- Run time -------------------------------------------------------------------- */
  double (*time)(const bf_context* context);
  int (*flags)(const bf_context* context); /* BF_MAJOR_STEP | BF_HOLD_MODE | ... */
  /* A port's values and width; NULL (width 0) for a port the block does not have. */
  const double* (*input)(const bf_context* context, int port, int* width);
  double* (*output)(const bf_context* context, int port, int* width);
  /* The block's continuous state x, read-only (its size in *size). */
  const double* (*continuous_state)(const bf_context* context, int* size);
  /* One of the block's run vectors (a bf_vector) and its size; NULL where the call may not
   * write it (the continuous state outside initialize() and reset(), the derivatives outside
   * derivatives()). */
  double* (*vector)(const bf_context* context, int which, int* size);
  /* From output() at a major step: ends the run at this instant (Simulink's Stop). */
  void (*stop_run)(const bf_context* context);
  /* Adds a partial derivative: of output `of_port` (or BF_STATE: of the derivative of the
   * state) element `of_element`, by input `by_port` (or BF_STATE) element `by_element`
   * (blockflow::BlockJacobian, block.h). */
  void (*add_partial)(bf_jacobian* jacobian, int of_port, int of_element, int by_port,
                      int by_element, double value);
} bf_host;

/* A block type's functions. create, destroy and output are required; a NULL optional one
 * does what blockflow::Block's default does. `block` is what create() made. */
typedef struct bf_block_vtable {
  uint32_t struct_size; /* sizeof(bf_block_vtable) of the plugin */

  /* Makes a block of `type` (the plugin's own descriptor) from its parameters, declaring its
   * ports and sample time, into *block; NULL is a block with nothing of its own to keep
   * (destroy() is then not called for it). */
  int (*create)(const bf_host* host, const bf_block_type* type, bf_setup* setup, void** block);
  void (*destroy)(void* block);
  int (*output)(const void* block, bf_context* context);

  /* Fills the BF_INHERITED_WIDTH entries of `outputs` it can from the input widths known so
   * far (BF_INHERITED_WIDTH where unknown); called until nothing changes. NULL: each output
   * declared inherited as wide as the widest known input, or 1 without inputs. `call` is
   * for host->error only: the widths are not all known yet. */
  int (*infer_output_widths)(const void* block, bf_configuration* call, const int* inputs,
                             int input_count, int* outputs, int output_count);
  int (*configure)(void* block, bf_configuration* configuration);
  int (*initialize)(const void* block, bf_context* context);
  int (*update)(const void* block, bf_context* context);
  int (*derivatives)(const void* block, bf_context* context);
  int (*zero_crossings)(const void* block, bf_context* context, double* g, int count);
  /* Sets *changed to 1 if it changed the state or what the outputs show. */
  int (*reset)(const void* block, bf_context* context, int* changed);
  /* Sets *given to 0 where it cannot give the partials (the engine then differentiates
   * numerically), else adds them with host->add_partial and sets it to 1. */
  int (*jacobian)(const void* block, bf_context* context, bf_jacobian* jacobian, int* given);
} bf_block_vtable;

typedef struct bf_parameter_spec {
  const char* name;
  int kind;                  /* a bf_parameter_kind */
  const char* default_value; /* NULL: the parameter is required */
  const char* doc;           /* one line, with units */
} bf_parameter_spec;

typedef struct bf_port_doc {
  const char* name;
  const char* doc;
} bf_port_doc;

/* A block type: its spec sheet (what `blockflow blocks` shows) and its functions. */
struct bf_block_type {
  uint32_t struct_size;       /* sizeof(bf_block_type) of the plugin */
  const char* name;           /* the XML `type` attribute */
  const char* summary;        /* one line */
  const char* zero_crossings; /* where its output or slope switches; NULL if it has none */
  int parameter_count;
  const bf_parameter_spec* parameters;
  int input_count;
  const bf_port_doc* inputs;
  int output_count;
  const bf_port_doc* outputs;
  const bf_block_vtable* vtable;
  void* data; /* the plugin's own, for create() to find through `type`; may be NULL */
};

/* What blockflow_plugin() returns: static data of the plugin's, valid while it is loaded. */
typedef struct bf_plugin {
  uint32_t abi_version; /* BF_ABI_VERSION the plugin was built with */
  uint32_t struct_size; /* sizeof(bf_plugin) of the plugin */
  const char* name;     /* what diagrams name in <requires plugin="NAME"/> */
  const char* version;  /* the plugin's own version, or NULL (blockflow does not show it yet) */
  /* Called once per process, before the types are read; may be NULL. */
  int (*open)(const bf_host* host, bf_registration* call);
  int (*type_count)(void);
  const bf_block_type* (*type)(int index);
} bf_plugin;

/* The entry point every plugin defines. */
typedef const bf_plugin* (*bf_plugin_entry)(void);

#ifdef __cplusplus
}
#endif

#endif /* BLOCKFLOW_PLUGIN_ABI_H */
