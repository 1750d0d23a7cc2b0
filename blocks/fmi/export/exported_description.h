// The modelDescription.xml of an exported FMU (FMI 2.0 section 2.2, FMI 3.0 section 2.4):
// co-simulation, every variable a scalar real, each output depending on every input (no
// dependencies listed), the diagram's stop time and step as the default experiment.
#pragma once

#include <string>

#include "exported_model.h"

namespace blockflow::fmi {

// `fmi_version` 2 or 3; `id` the modelIdentifier (the binary's name), `token` the guid or
// instantiationToken (instantiation_token of the diagram).
std::string exported_model_description(const ExportedModel& model, int fmi_version,
                                       const std::string& id, const std::string& token);

}  // namespace blockflow::fmi
