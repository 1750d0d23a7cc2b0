// The FMI functions of an exported FMU's binary (libblockflow_fmu.so), called as a master
// calls them: parameters and inputs set, steps taken, outputs read against the closed form;
// and each way a call can fail. tests/fmu_export_test.sh runs whole exported FMUs.
#include <dlfcn.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "fmi/export/exported_description.h"
#include "fmi/export/exported_model.h"
#include "fmi/fmi2_api.h"
#include "fmi/fmi3_api.h"

namespace fs = std::filesystem;

namespace {

// A first-order lag y' = (u - y) / tau (its bandwidth a calculated parameter) and a direct
// path 2u, as an FMU's resources.
constexpr const char* kLag = R"(<diagram name="lag" format="1">
  <parameters>
    <parameter name="tau" value="0.5"/>
    <parameter name="bandwidth" value="1 / tau"/>
  </parameters>
  <simulation stop="2" solver="dopri5" rtol="1e-11" atol="1e-13"/>
  <inport name="u"/>
  <outport name="y"/>
  <outport name="direct"/>
  <block type="Sum" name="error" signs="+-"/>
  <block type="Gain" name="rate" gain="bandwidth"/>
  <block type="Integrator" name="lag"/>
  <block type="Gain" name="twice" gain="2"/>
  <connect from="u" to="error.1"/>
  <connect from="lag" to="error.2"/>
  <connect from="error" to="rate"/>
  <connect from="rate" to="lag"/>
  <connect from="lag" to="y"/>
  <connect from="u" to="twice"/>
  <connect from="twice" to="direct"/>
</diagram>
)";
// Value references: time 0, then the inputs, the outputs and the parameters.
constexpr unsigned kU = 1, kY = 2, kDirect = 3, kTau = 4, kBandwidth = 5;

struct Resources {
  fs::path directory;
  std::string token;
  explicit Resources(const std::string& diagram = kLag) {
    char name[] = "/tmp/blockflow-fmu-export-XXXXXX";
    directory = fs::path(mkdtemp(name)) / "resources";
    fs::create_directories(directory / "model");
    std::ofstream(directory / blockflow::fmi::kExportedDiagramIndex) << "model/lag.xml\n";
    std::ofstream(directory / "model" / "lag.xml") << diagram;
    token = blockflow::fmi::instantiation_token(diagram);
  }
  ~Resources() { fs::remove_all(directory.parent_path()); }
};

struct Library {
  void* handle = dlopen(BLOCKFLOW_FMU_LIBRARY, RTLD_NOW | RTLD_LOCAL);
  ~Library() {
    if (handle != nullptr) dlclose(handle);
  }
  template <typename F>
  F get(const char* name) const {
    void* f = dlsym(handle, name);
    REQUIRE(f != nullptr);
    return reinterpret_cast<F>(f);
  }
};

std::string logged;  // what the FMU logged last

void log_fmi2(void*, const char*, blockflow::fmi2::Status, const char*, const char* message, ...) {
  va_list args;
  va_start(args, message);
  char text[1024];
  std::vsnprintf(text, sizeof text, message, args);
  va_end(args);
  logged = text;
}

void log_fmi3(void*, blockflow::fmi3::Status, const char*, const char* message) {
  logged = message;
}

double lag_after(double y0, double u, double tau, double t) {
  return u + (y0 - u) * std::exp(-t / tau);
}

}  // namespace

TEST_CASE("An exported FMU's FMI 2.0 functions: steps, inputs, parameters, the end",
          "[fmu-export]") {
  using namespace blockflow::fmi2;
  const Library lib;
  REQUIRE(lib.handle != nullptr);
  const Resources resources;
  const std::string uri = "file://" + resources.directory.string();
  CallbackFunctions callbacks{log_fmi2, nullptr, nullptr, nullptr, nullptr};
  auto instantiate = lib.get<Instantiate>("fmi2Instantiate");
  auto setup = lib.get<SetupExperiment>("fmi2SetupExperiment");
  auto enter = lib.get<ComponentCall>("fmi2EnterInitializationMode");
  auto exit = lib.get<ComponentCall>("fmi2ExitInitializationMode");
  auto set = lib.get<SetReal>("fmi2SetReal");
  auto get = lib.get<GetReal>("fmi2GetReal");
  auto step = lib.get<DoStep>("fmi2DoStep");
  auto terminated = lib.get<GetBooleanStatus>("fmi2GetBooleanStatus");
  auto free_instance = lib.get<FreeInstance>("fmi2FreeInstance");

  SECTION("a wrong guid is refused at instantiation") {
    logged.clear();
    CHECK(instantiate("lag", kCoSimulation, "{not-it}", uri.c_str(), &callbacks, 0, 0) == nullptr);
    CHECK_THAT(logged, Catch::Contains("fmi2Instantiate: the token '{not-it}' is not this FMU's"));
    CHECK(instantiate("lag", kModelExchange, resources.token.c_str(), uri.c_str(), &callbacks, 0,
                      0) == nullptr);
    CHECK_THAT(logged, Catch::Contains("co-simulation only"));
  }

  Component c =
      instantiate("lag", kCoSimulation, resources.token.c_str(), uri.c_str(), &callbacks, 0, 0);
  REQUIRE(c != nullptr);
  auto value = [&](unsigned vr) {
    double v = std::nan("");
    REQUIRE(get(c, &vr, 1, &v) == kOK);
    return v;
  };
  auto put = [&](unsigned vr, double v) { return set(c, &vr, 1, &v); };
  REQUIRE(setup(c, 0, 0, 0, 1, 2) == kOK);
  REQUIRE(enter(c) == kOK);
  // In Initialization Mode the outputs and calculated parameters follow what is set.
  REQUIRE(put(kU, 2) == kOK);
  CHECK(value(kDirect) == 4);
  CHECK(value(kBandwidth) == 2);
  REQUIRE(put(kTau, 0.25) == kOK);
  CHECK(value(kBandwidth) == 4);
  REQUIRE(put(kU, 1) == kOK);
  CHECK(value(kDirect) == 2);
  REQUIRE(exit(c) == kOK);
  CHECK(value(kDirect) == 2);
  CHECK(value(kY) == 0);
  CHECK(value(kBandwidth) == 4);  // calculated from tau as set

  REQUIRE(step(c, 0, 0.5, 1) == kOK);
  const double y1 = lag_after(0, 1, 0.25, 0.5);
  CHECK(value(kY) == Approx(y1).margin(1e-9));
  REQUIRE(put(kU, 3) == kOK);
  CHECK(value(kDirect) == 6);  // a direct path shows the new input at once
  REQUIRE(step(c, 0.5, 0.5, 1) == kOK);
  const double y2 = lag_after(y1, 3, 0.25, 0.5);
  CHECK(value(kY) == Approx(y2).margin(1e-9));
  REQUIRE(step(c, 1, 1, 1) == kOK);  // to the stop time exactly
  CHECK(value(kY) == Approx(lag_after(y2, 3, 0.25, 1)).margin(1e-9));
  CHECK(value(0) == 2);  // time

  SECTION("past the stop time: discarded, and terminated") {
    CHECK(step(c, 2, 0.5, 1) == kDiscard);
    Boolean ended = 0;
    CHECK(terminated(c, kTerminated, &ended) == kOK);
    CHECK(ended == 1);
  }
  SECTION("a step from elsewhere is an error; then values are read, steps refused, reset allowed") {
    logged.clear();
    CHECK(step(c, 1.5, 0.1, 1) == kError);
    CHECK_THAT(logged, Catch::Contains("fmi2DoStep: the step starts at t = 1.5, but the model "
                                       "is at t = 2"));
    CHECK(value(kY) == Approx(lag_after(y2, 3, 0.25, 1)).margin(1e-9));  // for debugging
    CHECK(step(c, 2, 0.1, 1) == kError);
    CHECK_THAT(logged, Catch::Contains("fmi2DoStep: refused, an earlier call failed"));
    // Reset: instantiated again, the parameters and inputs as the diagram gives them.
    REQUIRE(lib.get<ComponentCall>("fmi2Reset")(c) == kOK);
    REQUIRE(setup(c, 0, 0, 0, 1, 1) == kOK);
    REQUIRE(enter(c) == kOK);
    REQUIRE(put(kU, 1) == kOK);
    REQUIRE(exit(c) == kOK);
    REQUIRE(step(c, 0, 1, 1) == kOK);
    CHECK(value(kY) == Approx(lag_after(0, 1, 0.5, 1)).margin(1e-9));  // tau 0.5 again
  }
  SECTION("a step of negative or no finite size is an error") {
    CHECK(step(c, 2, -0.1, 1) == kError);
    CHECK_THAT(logged, Catch::Contains("the step size must be finite and not negative: -0.1"));
  }
  SECTION("calls out of the standard's order are errors") {
    CHECK(setup(c, 0, 0, 0, 1, 3) == kError);
    CHECK_THAT(logged, Catch::Contains(
                           "fmi2SetupExperiment: setting up the experiment is not allowed after "
                           "initialization"));
  }
  SECTION("after Terminate, no step") {
    REQUIRE(lib.get<ComponentCall>("fmi2Terminate")(c) == kOK);
    CHECK(value(0) == 2);
    CHECK(step(c, 2, 0.1, 1) == kError);
    CHECK_THAT(logged, Catch::Contains("fmi2DoStep: a step is not allowed after termination"));
  }
  SECTION("a status the FMU cannot give is discarded, the instance unharmed") {
    Status status = kFatal;
    CHECK(lib.get<Status (*)(Component, StatusKind, Status*)>("fmi2GetStatus")(
              c, kPendingStatus, &status) == kDiscard);
    Boolean ended = 1;
    CHECK(terminated(c, kDoStepStatus, &ended) == kDiscard);
    CHECK(terminated(c, kTerminated, &ended) == kOK);
    CHECK(ended == 0);
    CHECK(value(kY) > 0);
  }
  SECTION("a parameter is fixed once the run has started") {
    CHECK(put(kTau, 1) == kError);
    CHECK_THAT(logged, Catch::Contains("parameter 'tau' is fixed once the run has started"));
  }
  SECTION("a calculated parameter cannot be set") {
    CHECK(put(kBandwidth, 1) == kError);
    CHECK_THAT(logged, Catch::Contains("parameter 'bandwidth' is calculated (1 / tau), not set"));
  }
  SECTION("an output cannot be set") {
    CHECK(put(kY, 1) == kError);
    CHECK_THAT(logged, Catch::Contains("'y' is not an input or a parameter"));
  }
  SECTION("no such value reference") {
    CHECK(put(99, 1) == kError);
    CHECK_THAT(logged, Catch::Contains("no variable has value reference 99"));
  }
  free_instance(c);
}

TEST_CASE("An exported FMU's FMI 3.0 functions: steps, inputs, the end", "[fmu-export]") {
  using namespace blockflow::fmi3;
  const Library lib;
  REQUIRE(lib.handle != nullptr);
  const Resources resources;
  const std::string path = resources.directory.string() + "/";
  auto instantiate = lib.get<InstantiateCoSimulation>("fmi3InstantiateCoSimulation");
  auto enter = lib.get<EnterInitializationMode>("fmi3EnterInitializationMode");
  auto exit = lib.get<InstanceCall>("fmi3ExitInitializationMode");
  auto set = lib.get<Set<Float64>>("fmi3SetFloat64");
  auto get = lib.get<Get<Float64>>("fmi3GetFloat64");
  auto step = lib.get<DoStep>("fmi3DoStep");
  auto free_instance = lib.get<FreeInstance>("fmi3FreeInstance");

  Instance c = instantiate("lag", resources.token.c_str(), path.c_str(), false, false, false, false,
                           nullptr, 0, nullptr, log_fmi3, nullptr);
  REQUIRE(c != nullptr);
  auto value = [&](ValueReference vr) {
    double v = std::nan("");
    REQUIRE(get(c, &vr, 1, &v, 1) == kOK);
    return v;
  };
  auto put = [&](ValueReference vr, double v) { return set(c, &vr, 1, &v, 1); };
  REQUIRE(enter(c, false, 0, 0, true, 1) == kOK);
  REQUIRE(put(kU, 2) == kOK);
  REQUIRE(exit(c) == kOK);
  CHECK(value(kDirect) == 4);
  bool event = true, terminate = true, early = true;
  double reached = 0;
  REQUIRE(step(c, 0, 1, true, &event, &terminate, &early, &reached) == kOK);
  CHECK_FALSE(terminate);
  CHECK(reached == 1);
  CHECK(value(kY) == Approx(lag_after(0, 2, 0.5, 1)).margin(1e-9));
  // Past the stop time (1): the master is asked to stop, where the run ended.
  REQUIRE(step(c, 1, 1, true, &event, &terminate, &early, &reached) == kOK);
  CHECK(terminate);
  CHECK(reached == 1);
  double two[2];
  ValueReference vr = kY;
  CHECK(get(c, &vr, 1, two, 2) == kError);  // every variable is a scalar
  free_instance(c);

  logged.clear();
  CHECK(instantiate("lag", "{not-it}", path.c_str(), false, false, false, false, nullptr, 0,
                    nullptr, log_fmi3, nullptr) == nullptr);
  CHECK_THAT(logged, Catch::Contains("the token '{not-it}' is not this FMU's"));
}

TEST_CASE("A Stop block ends an exported FMU's run: discarded, terminated, at its time",
          "[fmu-export]") {
  using namespace blockflow::fmi2;
  const Library lib;
  REQUIRE(lib.handle != nullptr);
  const Resources resources(R"(<diagram name="stops" format="1">
  <simulation stop="10" step="0.01"/>
  <outport name="y"/>
  <block type="Step" name="at" time="0.3"/>
  <block type="Stop" name="stop"/>
  <block type="Clock" name="clock"/>
  <connect from="at" to="stop"/>
  <connect from="clock" to="y"/>
</diagram>
)");
  const std::string uri = "file://" + resources.directory.string();
  CallbackFunctions callbacks{log_fmi2, nullptr, nullptr, nullptr, nullptr};
  Component c = lib.get<Instantiate>("fmi2Instantiate")(
      "stops", kCoSimulation, resources.token.c_str(), uri.c_str(), &callbacks, 0, 0);
  REQUIRE(c != nullptr);
  REQUIRE(lib.get<SetupExperiment>("fmi2SetupExperiment")(c, 0, 0, 0, 0, 0) == kOK);
  REQUIRE(lib.get<ComponentCall>("fmi2EnterInitializationMode")(c) == kOK);
  REQUIRE(lib.get<ComponentCall>("fmi2ExitInitializationMode")(c) == kOK);
  auto step = lib.get<DoStep>("fmi2DoStep");
  CHECK(step(c, 0, 0.2, 1) == kOK);
  CHECK(step(c, 0.2, 0.2, 1) == kDiscard);
  Boolean ended = 0;
  CHECK(lib.get<GetBooleanStatus>("fmi2GetBooleanStatus")(c, kTerminated, &ended) == kOK);
  CHECK(ended == 1);
  using GetRealStatus = Status (*)(Component, StatusKind, Real*);
  Real last = 0;
  CHECK(lib.get<GetRealStatus>("fmi2GetRealStatus")(c, kLastSuccessfulTime, &last) == kOK);
  CHECK(last == Approx(0.3).margin(1e-12));
  lib.get<FreeInstance>("fmi2FreeInstance")(c);
}

TEST_CASE("An exported FMU's model description lists each output's direct feedthrough",
          "[fmu-export]") {
  const Resources resources;
  const blockflow::fmi::ExportedModel model((resources.directory / "model" / "lag.xml").string());
  // y is the lag's state: no input at the same instant; direct is 2u: u (index 2, vr 1).
  const std::string v2 = blockflow::fmi::exported_model_description(model, 2, "lag", "{t}");
  CHECK_THAT(v2, Catch::Contains(R"(<Unknown index="3" dependencies=""/>)"));
  CHECK_THAT(
      v2, Catch::Contains(R"(<Unknown index="4" dependencies="2" dependenciesKind="dependent"/>)"));
  CHECK_THAT(v2, Catch::Contains(R"(name="bandwidth" valueReference="5")"
                                 R"( causality="calculatedParameter")"));
  const std::string v3 = blockflow::fmi::exported_model_description(model, 3, "lag", "{t}");
  CHECK_THAT(v3, Catch::Contains(R"(<Output valueReference="2" dependencies=""/>)"));
  CHECK_THAT(v3,
             Catch::Contains(
                 R"(<Output valueReference="3" dependencies="1" dependenciesKind="dependent"/>)"));
  CHECK_THAT(v3, Catch::Contains(R"(<InitialUnknown valueReference="5"/>)"));
}
