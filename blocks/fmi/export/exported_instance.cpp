#include "exported_instance.h"

#include "blockflow/text.h"

#include <stdexcept>

namespace blockflow::fmi {

std::string resources_from_uri(const std::string& uri) {
  // file:///p, file://localhost/p or file:/p (section 2.1.5).
  std::string path;
  if (uri.rfind("file:///", 0) == 0) {
    path = uri.substr(7);
  } else if (uri.rfind("file://localhost/", 0) == 0) {
    path = uri.substr(16);
  } else if (uri.rfind("file:/", 0) == 0) {
    path = uri.substr(5);
  } else {
    throw std::invalid_argument("the resource location '" + uri + "' is not a file: URI");
  }
  std::string decoded;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i] == '%' && i + 2 < path.size()) {
      decoded += static_cast<char>(std::stoi(path.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      decoded += path[i];
    }
  }
  return decoded;
}

void ExportedInstance::load(const std::string& resources, const std::string& token) {
  std::string directory = resources;
  if (!directory.empty() && directory.back() != '/') directory += '/';
  std::string top = file_bytes(directory + kExportedDiagramIndex);
  while (!top.empty() && (top.back() == '\n' || top.back() == '\r')) top.pop_back();
  const std::string file = directory + top;
  const std::string expected = instantiation_token(file_bytes(file));
  if (token != expected) {
    throw std::runtime_error("the token '" + token + "' is not this FMU's (" + expected +
                             "): its modelDescription.xml and its resources differ");
  }
  model_ = std::make_unique<ExportedModel>(file);
}

ExportedModel& ExportedInstance::model() const {
  if (model_ == nullptr) throw std::logic_error("the instance has no model");
  return *model_;
}

void ExportedInstance::require(State state, const char* what) const {
  if (state_ == state) return;
  static const char* const names[] = {"after instantiation", "in initialization mode",
                                      "after initialization", "after termination"};
  throw std::logic_error(std::string(what) + " is not allowed " + names[static_cast<int>(state_)]);
}

void ExportedInstance::set_experiment(double start, std::optional<double> stop) {
  require(State::kInstantiated, "setting up the experiment");
  start_ = start;
  stop_ = stop;
}

void ExportedInstance::enter_initialization() {
  require(State::kInstantiated, "entering initialization mode");
  state_ = State::kInitialization;
}

void ExportedInstance::start_run() {
  require(State::kInitialization, "leaving initialization mode");
  ended_ = false;
  model().start(start_, stop_);
  state_ = State::kStepping;
}

void ExportedInstance::terminate() {
  require(State::kStepping, "terminating");
  model().finish();
  state_ = State::kTerminated;
}

namespace {
void check_reference(const ExportedModel& model, unsigned variable) {
  if (variable >= model.variables().size()) {
    throw std::invalid_argument("no variable has value reference " + std::to_string(variable));
  }
}
}  // namespace

double ExportedInstance::get(unsigned variable) {
  check_reference(model(), variable);
  using Causality = ExportedVariable::Causality;
  const Causality c = model().variables()[variable].causality;
  if (state_ == State::kInitialization &&
      (c == Causality::kOutput || c == Causality::kCalculatedParameter)) {
    model().preview(start_, stop_);
  }
  return model().get(variable);
}

void ExportedInstance::set(unsigned variable, double value) {
  check_reference(model(), variable);
  if (state_ == State::kTerminated)
    throw std::logic_error("setting is not allowed after termination");
  model().set(variable, value);
}

bool ExportedInstance::do_step(double t, double h) {
  require(State::kStepping, "a step");
  if (ended_) throw std::runtime_error("the run has ended, at t = " + number_text(time()));
  const bool reached = model().do_step(t, h);
  ended_ = !reached;
  return reached;
}

double ExportedInstance::time() const {
  return model().time();
}

void ExportedInstance::reset() {
  failed_ = false;
  ended_ = false;
  state_ = State::kInstantiated;
  model().reset();
}

}  // namespace blockflow::fmi
