// The FMU block: a Functional Mock-up Unit (FMI 2.0 or 3.0) as a block, in model exchange
// (its states integrated by blockflow's solver, its event indicators located as zero
// crossings, its time events stepped to) or co-simulation (its own solver, one doStep per
// hit of sample_time, its outputs held between).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "blockflow/block.h"
#include "blockflow/registry.h"
#include "fmi/fmu_instance.h"

namespace blockflow::blocks {

// One FMU file, unpacked and loaded once per block; every run makes its own instance.
struct LoadedFmu {
  std::string file;  // as the diagram names it, for messages
  std::string path;  // canonical: what tells two blocks of one FMU file apart from others
  std::shared_ptr<fmi::UnpackedFmu> unpacked;
  fmi::ModelDescription model;
  std::shared_ptr<fmi::FmuLibrary> library;
};

class FmuBlock final : public Block {
 public:
  // A parameter's value from the diagram (<set>), handed to each instance before its
  // initialization.
  struct Setting {
    int variable;
    std::vector<double> values;
  };
  // `inputs` and `outputs` are indices of the model's variables, in port order.
  FmuBlock(std::shared_ptr<const LoadedFmu> fmu, fmi::InterfaceKind kind, double step,
           std::string instance_name, std::vector<int> inputs, std::vector<int> outputs,
           std::vector<Setting> settings);

  void configure(Configuration& config) override;
  std::unique_ptr<RunResource> make_run_resource() const override;
  void initialize(InitialContext& context) const override;
  void output(Context& context) const override;
  void update(Context& context) const override;  // co-simulation: the step's inputs
  void derivatives(Context& context) const override;
  void zero_crossings(Context& context, std::span<double> g) const override;
  double next_time_event(const Context& context) const override;
  bool reset(ResetContext& context) const override;
  // The FMU's variables: ports, parameters (settable with <set>) and the rest.
  std::string describe() const override;

 private:
  struct Run;
  static Run& run_of(const Context& context);
  // Hands the FMU the context's time, states and inputs where they changed since last.
  void synchronize(const Context& context, Run& run) const;
  // Leaves event mode: fmi2NewDiscreteStates / fmi3UpdateDiscreteStates until the FMU asks
  // no more, then continuous-time mode; returns whether the continuous states changed.
  bool finish_event(Run& run, double t) const;

  std::shared_ptr<const LoadedFmu> fmu_;
  fmi::InterfaceKind kind_;
  double step_;
  std::string instance_name_;
  std::vector<int> inputs_, outputs_;
  std::vector<Setting> settings_;
  int states_ = 0;      // elements of the continuous state
  int indicators_ = 0;  // event indicators
};

void register_fmi_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
