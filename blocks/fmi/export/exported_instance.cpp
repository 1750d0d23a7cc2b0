#include "exported_instance.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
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

namespace {
std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read the FMU's resource " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}
}  // namespace

void ExportedInstance::load(const std::string& resources, const std::string& token) {
  std::string directory = resources;
  if (!directory.empty() && directory.back() != '/') directory += '/';
  std::string top = file_text(directory + kExportedDiagramIndex);
  while (!top.empty() && (top.back() == '\n' || top.back() == '\r')) top.pop_back();
  const std::string file = directory + top;
  const std::string expected = instantiation_token(file_text(file));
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

void ExportedInstance::start_run() {
  ended_ = false;
  initializing_ = false;
  model().start(start_, stop_);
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
  if (initializing_ && (c == Causality::kOutput || c == Causality::kCalculatedParameter)) {
    model().preview(start_, stop_);
  }
  return model().get(variable);
}

void ExportedInstance::set(unsigned variable, double value) {
  check_reference(model(), variable);
  model().set(variable, value);
}

bool ExportedInstance::do_step(double t, double h) {
  if (ended_) throw std::runtime_error("the run has ended, at t = " + std::to_string(time()));
  const bool reached = model().do_step(t, h);
  ended_ = !reached;
  return reached;
}

double ExportedInstance::time() const {
  return model().time();
}

void ExportedInstance::reset() {
  ended_ = false;
  initializing_ = false;
  model().reset();
}

}  // namespace blockflow::fmi
