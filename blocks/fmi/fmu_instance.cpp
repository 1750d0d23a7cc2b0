#include "fmi/fmu_instance.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <vector>

#include "fmi/fmi2_api.h"
#include "fmi/fmi3_api.h"

namespace blockflow::fmi {

namespace {

// What the FMU logged through the environment's callback: the last message of a warning or
// worse, for the error that follows it.
struct Environment {
  std::string instance;
  std::string last_message;
};

void keep(Environment* env, int status, const char* category, const char* text) {
  if (env == nullptr || status < 1) return;  // OK: chatter
  std::string message =
      category != nullptr && *category != '\0' ? std::string(category) + ": " : std::string();
  message += text != nullptr ? text : "";
  // One line, as every error of blockflow's is.
  for (char& c : message) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  env->last_message = std::move(message);
}

extern "C" void log_fmi2(void* env, const char* /*instance*/, fmi2::Status status,
                         const char* category, const char* format, ...) {
  char text[2048];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format != nullptr ? format : "", args);
  va_end(args);
  keep(static_cast<Environment*>(env), static_cast<int>(status), category, text);
}

// FMI 2.0's memory callbacks (section 2.1.5), as C functions of the signatures it names.
extern "C" void* allocate_fmi2(std::size_t count, std::size_t size) {
  return std::calloc(count, size);
}
extern "C" void free_fmi2(void* object) {
  std::free(object);
}

// "fmi2DoStep(0.5, 0.1)": which step failed, each time in its shortest exact digits.
std::string step_call(const char* call, double t, double h) {
  char text[80];
  char* end = text + std::snprintf(text, sizeof text, "%s(", call);
  end = std::to_chars(end, text + sizeof text, t).ptr;
  *end++ = ',';
  *end++ = ' ';
  end = std::to_chars(end, text + sizeof text - 2, h).ptr;
  *end++ = ')';
  return std::string(text, end);
}

// A file URI of an absolute path (RFC 8089), each byte outside the unreserved set and '/'
// percent-encoded: the FMI 2.0 fmuResourceLocation.
std::string file_uri(const std::string& path) {
  static const char* hex = "0123456789ABCDEF";
  std::string uri = "file://";
  for (unsigned char c : path) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '.' || c == '_' || c == '~') {
      uri += static_cast<char>(c);
    } else {
      uri += '%';
      uri += hex[c >> 4];
      uri += hex[c & 15];
    }
  }
  return uri;
}

// A number for an integer variable: rounded to the nearest whole number, which must be one
// of the type's (a signal computed as 2.9999999999999996 is 3).
template <typename T>
T whole_number(const Variable& v, double value) {
  const double rounded = std::nearbyint(value);
  if (!(rounded >= static_cast<double>(std::numeric_limits<T>::lowest()) &&
        rounded <= static_cast<double>(std::numeric_limits<T>::max()))) {
    throw FmiCallError("'" + v.name + "' (" + type_name(v.type, FmiVersion::k3) +
                       ") cannot take the value " + std::to_string(value));
  }
  return static_cast<T>(rounded);
}

extern "C" void log_fmi3(void* env, fmi3::Status status, const char* category,
                         const char* message) {
  keep(static_cast<Environment*>(env), static_cast<int>(status), category, message);
}

std::string status_name(int status, bool fmi2) {
  static const char* names[] = {"OK", "Warning", "Discard", "Error", "Fatal", "Pending"};
  const char* name = status >= 0 && status <= 5 ? names[status] : "an unknown status";
  return std::string(fmi2 ? "fmi2" : "fmi3") + name;
}

// The common part: the library, the logged messages, the function lookups and the check of
// every call's status.
class Common : public Instance {
 protected:
  Common(std::shared_ptr<const FmuLibrary> library, bool fmi2, std::string name)
      : library_(std::move(library)), fmi2_(fmi2) {
    env_.instance = std::move(name);
  }

  template <typename F>
  F function(const std::string& name) const {
    void* f = library_->find(name.c_str());
    if (f == nullptr) throw FmiCallError("the FMU's binary has no function " + name);
    return reinterpret_cast<F>(f);
  }
  template <typename F>
  F optional_function(const std::string& name) const {
    return reinterpret_cast<F>(library_->find(name.c_str()));
  }
  // Warnings pass; a discard, an error or worse is the run's end, with what the FMU logged
  // during the call.
  void check(int status, const char* call) {
    std::string logged = std::move(env_.last_message);
    env_.last_message.clear();
    if (status == 0 || status == 1) return;
    std::string message = std::string(call) + " returned " + status_name(status, fmi2_);
    if (!logged.empty()) message += ": " + logged;
    // After an error only freeing it (or a reset) is allowed (FMI 2.0 section 2.1.3).
    if (status >= 3) terminable_ = false;
    throw FmiCallError(message);
  }

  std::shared_ptr<const FmuLibrary> library_;
  bool fmi2_;
  Environment env_;
  // Initialized, and no error since: fmi2Terminate / fmi3Terminate may be called.
  bool terminable_ = false;
};

// --- FMI 2.0 -------------------------------------------------------------------------------

class Fmi2Instance final : public Common {
 public:
  Fmi2Instance(const ModelDescription& m, std::shared_ptr<const FmuLibrary> library,
               InterfaceKind kind, const std::string& name, const std::string& directory)
      : Common(std::move(library), true, name) {
    free_ = function<fmi2::FreeInstance>("fmi2FreeInstance");
    setup_ = function<fmi2::SetupExperiment>("fmi2SetupExperiment");
    enter_init_ = function<fmi2::ComponentCall>("fmi2EnterInitializationMode");
    exit_init_ = function<fmi2::ComponentCall>("fmi2ExitInitializationMode");
    terminate_ = function<fmi2::ComponentCall>("fmi2Terminate");
    get_real_ = function<fmi2::GetReal>("fmi2GetReal");
    set_real_ = function<fmi2::SetReal>("fmi2SetReal");
    get_integer_ = function<fmi2::GetInteger>("fmi2GetInteger");
    set_integer_ = function<fmi2::SetInteger>("fmi2SetInteger");
    get_boolean_ = function<fmi2::GetBoolean>("fmi2GetBoolean");
    set_boolean_ = function<fmi2::SetBoolean>("fmi2SetBoolean");
    if (kind == InterfaceKind::kModelExchange) {
      enter_event_ = function<fmi2::ComponentCall>("fmi2EnterEventMode");
      new_discrete_ = function<fmi2::NewDiscreteStates>("fmi2NewDiscreteStates");
      enter_continuous_ = function<fmi2::ComponentCall>("fmi2EnterContinuousTimeMode");
      completed_ = function<fmi2::CompletedIntegratorStep>("fmi2CompletedIntegratorStep");
      set_time_ = function<fmi2::SetTime>("fmi2SetTime");
      set_states_ = function<fmi2::SetContinuousStates>("fmi2SetContinuousStates");
      get_states_ = function<fmi2::GetVector>("fmi2GetContinuousStates");
      get_derivatives_ = function<fmi2::GetVector>("fmi2GetDerivatives");
      get_indicators_ = function<fmi2::GetVector>("fmi2GetEventIndicators");
    } else {
      do_step_ = function<fmi2::DoStep>("fmi2DoStep");
      boolean_status_ = optional_function<fmi2::GetBooleanStatus>("fmi2GetBooleanStatus");
    }
    auto instantiate = function<fmi2::Instantiate>("fmi2Instantiate");
    callbacks_ = {log_fmi2, allocate_fmi2, free_fmi2, nullptr, &env_};
    const std::string location =
        file_uri(std::filesystem::absolute(directory).string() + "/resources");
    component_ = instantiate(
        name.c_str(),
        kind == InterfaceKind::kModelExchange ? fmi2::kModelExchange : fmi2::kCoSimulation,
        m.token.c_str(), location.c_str(), &callbacks_, 0, 0);
    if (component_ == nullptr) {
      throw FmiCallError("fmi2Instantiate returned no instance" +
                         (env_.last_message.empty() ? std::string(" (a GUID the binary does not "
                                                                  "know?)")
                                                    : ": " + env_.last_message));
    }
  }
  ~Fmi2Instance() override {
    if (terminable_) terminate_(component_);
    free_(component_);
  }

  void enter_initialization(double start) override {
    check(setup_(component_, 0, 0.0, start, 0, 0.0), "fmi2SetupExperiment");
    check(enter_init_(component_), "fmi2EnterInitializationMode");
  }
  void exit_initialization() override {
    check(exit_init_(component_), "fmi2ExitInitializationMode");
    terminable_ = true;
  }
  void get(const Variable& v, double* values, std::size_t) override {
    const fmi2::ValueReference vr = v.value_reference;
    switch (v.type) {
      case ValueType::kFloat64:
        check(get_real_(component_, &vr, 1, values), "fmi2GetReal");
        return;
      case ValueType::kBoolean: {
        fmi2::Boolean b = 0;
        check(get_boolean_(component_, &vr, 1, &b), "fmi2GetBoolean");
        *values = b != 0 ? 1.0 : 0.0;
        return;
      }
      default: {
        fmi2::Integer i = 0;
        check(get_integer_(component_, &vr, 1, &i), "fmi2GetInteger");
        *values = i;
        return;
      }
    }
  }
  void set(const Variable& v, const double* values, std::size_t) override {
    const fmi2::ValueReference vr = v.value_reference;
    switch (v.type) {
      case ValueType::kFloat64:
        check(set_real_(component_, &vr, 1, values), "fmi2SetReal");
        return;
      case ValueType::kBoolean: {
        const fmi2::Boolean b = *values != 0 ? 1 : 0;
        check(set_boolean_(component_, &vr, 1, &b), "fmi2SetBoolean");
        return;
      }
      default: {
        const auto i = whole_number<fmi2::Integer>(v, *values);
        check(set_integer_(component_, &vr, 1, &i), "fmi2SetInteger");
        return;
      }
    }
  }
  void enter_event_mode() override { check(enter_event_(component_), "fmi2EnterEventMode"); }
  EventUpdate update_discrete_states(bool& again) override {
    fmi2::EventInfo info{};
    check(new_discrete_(component_, &info), "fmi2NewDiscreteStates");
    again = info.new_discrete_states_needed != 0 && info.terminate_simulation == 0;
    return {info.terminate_simulation != 0, info.values_of_continuous_states_changed != 0,
            info.next_event_time_defined != 0, info.next_event_time};
  }
  void enter_continuous_time_mode() override {
    check(enter_continuous_(component_), "fmi2EnterContinuousTimeMode");
  }
  bool completed_integrator_step(bool& terminate) override {
    fmi2::Boolean event = 0, stop = 0;
    check(completed_(component_, 1, &event, &stop), "fmi2CompletedIntegratorStep");
    terminate = stop != 0;
    return event != 0;
  }
  void set_time(double t) override { check(set_time_(component_, t), "fmi2SetTime"); }
  void set_states(const double* x, std::size_t n) override {
    check(set_states_(component_, x, n), "fmi2SetContinuousStates");
  }
  void get_states(double* x, std::size_t n) override {
    check(get_states_(component_, x, n), "fmi2GetContinuousStates");
  }
  void get_derivatives(double* dx, std::size_t n) override {
    check(get_derivatives_(component_, dx, n), "fmi2GetDerivatives");
  }
  void get_event_indicators(double* g, std::size_t n) override {
    check(get_indicators_(component_, g, n), "fmi2GetEventIndicators");
  }
  bool do_step(double t, double h) override {
    const int status = do_step_(component_, t, h, 1);
    // A discarded step of an FMU that has ended (section 4.2.3: it asks to terminate) ends
    // the run where the FMU stopped; any other discard is a failure.
    fmi2::Boolean terminated = 0;
    if (status == fmi2::kDiscard && boolean_status_ != nullptr &&
        boolean_status_(component_, fmi2::kTerminated, &terminated) == fmi2::kOK &&
        terminated != 0) {
      return true;
    }
    check(status, step_call("fmi2DoStep", t, h).c_str());
    return false;
  }

 private:
  fmi2::CallbackFunctions callbacks_{};
  fmi2::Component component_ = nullptr;
  fmi2::FreeInstance free_ = nullptr;
  fmi2::SetupExperiment setup_ = nullptr;
  fmi2::ComponentCall enter_init_ = nullptr, exit_init_ = nullptr, terminate_ = nullptr,
                      enter_event_ = nullptr, enter_continuous_ = nullptr;
  fmi2::GetReal get_real_ = nullptr;
  fmi2::SetReal set_real_ = nullptr;
  fmi2::GetInteger get_integer_ = nullptr;
  fmi2::SetInteger set_integer_ = nullptr;
  fmi2::GetBoolean get_boolean_ = nullptr;
  fmi2::SetBoolean set_boolean_ = nullptr;
  fmi2::NewDiscreteStates new_discrete_ = nullptr;
  fmi2::CompletedIntegratorStep completed_ = nullptr;
  fmi2::SetTime set_time_ = nullptr;
  fmi2::SetContinuousStates set_states_ = nullptr;
  fmi2::GetVector get_states_ = nullptr, get_derivatives_ = nullptr, get_indicators_ = nullptr;
  fmi2::DoStep do_step_ = nullptr;
  fmi2::GetBooleanStatus boolean_status_ = nullptr;
};

// --- FMI 3.0 -------------------------------------------------------------------------------

class Fmi3Instance final : public Common {
 public:
  Fmi3Instance(const ModelDescription& m, std::shared_ptr<const FmuLibrary> library,
               InterfaceKind kind, const std::string& name, const std::string& directory)
      : Common(std::move(library), false, name) {
    free_ = function<fmi3::FreeInstance>("fmi3FreeInstance");
    enter_init_ = function<fmi3::EnterInitializationMode>("fmi3EnterInitializationMode");
    exit_init_ = function<fmi3::InstanceCall>("fmi3ExitInitializationMode");
    terminate_ = function<fmi3::InstanceCall>("fmi3Terminate");
    if (kind == InterfaceKind::kModelExchange) {
      enter_event_ = function<fmi3::InstanceCall>("fmi3EnterEventMode");
      update_ = function<fmi3::UpdateDiscreteStates>("fmi3UpdateDiscreteStates");
      enter_continuous_ = function<fmi3::InstanceCall>("fmi3EnterContinuousTimeMode");
      completed_ = function<fmi3::CompletedIntegratorStep>("fmi3CompletedIntegratorStep");
      set_time_ = function<fmi3::SetTime>("fmi3SetTime");
      set_states_ = function<fmi3::SetContinuousStates>("fmi3SetContinuousStates");
      get_states_ = function<fmi3::GetVector>("fmi3GetContinuousStates");
      get_derivatives_ = function<fmi3::GetVector>("fmi3GetContinuousStateDerivatives");
      get_indicators_ = function<fmi3::GetVector>("fmi3GetEventIndicators");
    } else {
      do_step_ = function<fmi3::DoStep>("fmi3DoStep");
    }
    const std::string resources = directory + "/resources/";
    if (kind == InterfaceKind::kModelExchange) {
      auto instantiate = function<fmi3::InstantiateModelExchange>("fmi3InstantiateModelExchange");
      instance_ = instantiate(name.c_str(), m.token.c_str(), resources.c_str(), false, false, &env_,
                              log_fmi3);
    } else {
      auto instantiate = function<fmi3::InstantiateCoSimulation>("fmi3InstantiateCoSimulation");
      instance_ = instantiate(name.c_str(), m.token.c_str(), resources.c_str(), false, false, false,
                              false, nullptr, 0, &env_, log_fmi3, nullptr);
    }
    if (instance_ == nullptr) {
      throw FmiCallError(std::string(kind == InterfaceKind::kModelExchange
                                         ? "fmi3InstantiateModelExchange"
                                         : "fmi3InstantiateCoSimulation") +
                         " returned no instance" +
                         (env_.last_message.empty()
                              ? std::string(" (an instantiationToken the binary does not know?)")
                              : ": " + env_.last_message));
    }
  }
  ~Fmi3Instance() override {
    if (terminable_) terminate_(instance_);
    free_(instance_);
  }

  void enter_initialization(double start) override {
    check(enter_init_(instance_, false, 0.0, start, false, 0.0), "fmi3EnterInitializationMode");
  }
  void exit_initialization() override {
    check(exit_init_(instance_), "fmi3ExitInitializationMode");
    terminable_ = true;
  }
  void get(const Variable& v, double* values, std::size_t n) override {
    switch (v.type) {
      case ValueType::kFloat64: {
        const std::string call = "fmi3GetFloat64";
        auto get = typed<fmi3::Get<double>>(getters_, v.type, call);
        check(get(instance_, &v.value_reference, 1, values, n), call.c_str());
        return;
      }
      case ValueType::kFloat32:
        return get_as<float>(v, values, n);
      case ValueType::kInt8:
        return get_as<std::int8_t>(v, values, n);
      case ValueType::kUInt8:
        return get_as<std::uint8_t>(v, values, n);
      case ValueType::kInt16:
        return get_as<std::int16_t>(v, values, n);
      case ValueType::kUInt16:
        return get_as<std::uint16_t>(v, values, n);
      case ValueType::kInt32:
        return get_as<std::int32_t>(v, values, n);
      case ValueType::kUInt32:
        return get_as<std::uint32_t>(v, values, n);
      case ValueType::kInt64:
        return get_as<std::int64_t>(v, values, n);
      case ValueType::kUInt64:
        return get_as<std::uint64_t>(v, values, n);
      case ValueType::kBoolean:
        return get_as<bool>(v, values, n);
      default:
        throw FmiCallError(std::string("'") + v.name + "' is not a number");
    }
  }
  void set(const Variable& v, const double* values, std::size_t n) override {
    switch (v.type) {
      case ValueType::kFloat64: {
        const std::string call = "fmi3SetFloat64";
        auto set = typed<fmi3::Set<double>>(setters_, v.type, call);
        check(set(instance_, &v.value_reference, 1, values, n), call.c_str());
        return;
      }
      case ValueType::kFloat32:
        return set_as<float>(v, values, n);
      case ValueType::kInt8:
        return set_as<std::int8_t>(v, values, n);
      case ValueType::kUInt8:
        return set_as<std::uint8_t>(v, values, n);
      case ValueType::kInt16:
        return set_as<std::int16_t>(v, values, n);
      case ValueType::kUInt16:
        return set_as<std::uint16_t>(v, values, n);
      case ValueType::kInt32:
        return set_as<std::int32_t>(v, values, n);
      case ValueType::kUInt32:
        return set_as<std::uint32_t>(v, values, n);
      case ValueType::kInt64:
        return set_as<std::int64_t>(v, values, n);
      case ValueType::kUInt64:
        return set_as<std::uint64_t>(v, values, n);
      case ValueType::kBoolean:
        return set_as<bool>(v, values, n);
      default:
        throw FmiCallError(std::string("'") + v.name + "' is not a number");
    }
  }
  void enter_event_mode() override { check(enter_event_(instance_), "fmi3EnterEventMode"); }
  EventUpdate update_discrete_states(bool& again) override {
    fmi3::Boolean need = false, terminate = false, nominals = false, values = false,
                  defined = false;
    double next = 0;
    check(update_(instance_, &need, &terminate, &nominals, &values, &defined, &next),
          "fmi3UpdateDiscreteStates");
    again = need && !terminate;
    return {terminate, values, defined, next};
  }
  void enter_continuous_time_mode() override {
    check(enter_continuous_(instance_), "fmi3EnterContinuousTimeMode");
  }
  bool completed_integrator_step(bool& terminate) override {
    fmi3::Boolean event = false, stop = false;
    check(completed_(instance_, true, &event, &stop), "fmi3CompletedIntegratorStep");
    terminate = stop;
    return event;
  }
  void set_time(double t) override { check(set_time_(instance_, t), "fmi3SetTime"); }
  void set_states(const double* x, std::size_t n) override {
    check(set_states_(instance_, x, n), "fmi3SetContinuousStates");
  }
  void get_states(double* x, std::size_t n) override {
    check(get_states_(instance_, x, n), "fmi3GetContinuousStates");
  }
  void get_derivatives(double* dx, std::size_t n) override {
    check(get_derivatives_(instance_, dx, n), "fmi3GetContinuousStateDerivatives");
  }
  void get_event_indicators(double* g, std::size_t n) override {
    check(get_indicators_(instance_, g, n), "fmi3GetEventIndicators");
  }
  bool do_step(double t, double h) override {
    fmi3::Boolean event = false, terminate = false, early = false;
    double last = t;
    check(do_step_(instance_, t, h, true, &event, &terminate, &early, &last),
          step_call("fmi3DoStep", t, h).c_str());
    return terminate;
  }

 private:
  // The typed getters and setters, looked up when first used (per type).
  template <typename F>
  F typed(void* (&table)[16], ValueType type, const std::string& name) {
    void*& f = table[static_cast<int>(type)];
    if (f == nullptr) f = reinterpret_cast<void*>(function<F>(name));
    return reinterpret_cast<F>(f);
  }
  template <typename T>
  void get_as(const Variable& v, double* values, std::size_t n) {
    const std::string call = std::string("fmi3Get") + type_name(v.type, FmiVersion::k3);
    auto get = typed<fmi3::Get<T>>(getters_, v.type, call);
    buffer_of<T>().resize(n);
    check(get(instance_, &v.value_reference, 1, buffer_of<T>().data(), n), call.c_str());
    for (std::size_t i = 0; i < n; ++i) values[i] = static_cast<double>(buffer_of<T>()[i]);
  }
  template <typename T>
  void set_as(const Variable& v, const double* values, std::size_t n) {
    const std::string call = std::string("fmi3Set") + type_name(v.type, FmiVersion::k3);
    auto set = typed<fmi3::Set<T>>(setters_, v.type, call);
    auto& b = buffer_of<T>();
    b.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      if constexpr (std::is_same_v<T, bool>) {
        b[i] = values[i] != 0;
      } else if constexpr (std::is_integral_v<T>) {
        b[i] = whole_number<T>(v, values[i]);
      } else {
        b[i] = static_cast<T>(values[i]);
      }
    }
    check(set(instance_, &v.value_reference, 1, b.data(), n), call.c_str());
  }
  // A vector<bool> has no data(): Booleans go through a plain array.
  template <typename T>
  auto& buffer_of() {
    if constexpr (std::is_same_v<T, bool>) {
      return booleans_;
    } else {
      static thread_local std::vector<T> buffer;
      return buffer;
    }
  }
  struct BoolBuffer {
    std::unique_ptr<bool[]> data_;
    std::size_t size_ = 0;
    void resize(std::size_t n) {
      if (n > size_) data_.reset(new bool[n]);
      size_ = std::max(size_, n);
    }
    bool* data() { return data_.get(); }
    bool& operator[](std::size_t i) { return data_[i]; }
  } booleans_;

  fmi3::Instance instance_ = nullptr;
  fmi3::FreeInstance free_ = nullptr;
  fmi3::EnterInitializationMode enter_init_ = nullptr;
  fmi3::InstanceCall exit_init_ = nullptr, terminate_ = nullptr, enter_event_ = nullptr,
                     enter_continuous_ = nullptr;
  fmi3::UpdateDiscreteStates update_ = nullptr;
  fmi3::CompletedIntegratorStep completed_ = nullptr;
  fmi3::SetTime set_time_ = nullptr;
  fmi3::SetContinuousStates set_states_ = nullptr;
  fmi3::GetVector get_states_ = nullptr, get_derivatives_ = nullptr, get_indicators_ = nullptr;
  fmi3::DoStep do_step_ = nullptr;
  void* getters_[16] = {};
  void* setters_[16] = {};
};

}  // namespace

std::unique_ptr<Instance> Instance::create(const ModelDescription& model,
                                           std::shared_ptr<const FmuLibrary> library,
                                           InterfaceKind kind, const std::string& name,
                                           const std::string& unpacked_directory) {
  if (model.version == FmiVersion::k2) {
    return std::make_unique<Fmi2Instance>(model, std::move(library), kind, name,
                                          unpacked_directory);
  }
  return std::make_unique<Fmi3Instance>(model, std::move(library), kind, name, unpacked_directory);
}

}  // namespace blockflow::fmi
