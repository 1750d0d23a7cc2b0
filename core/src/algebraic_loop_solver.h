// The run's side of an algebraic loop (see AlgebraicLoop in model.h): at each evaluation,
// Newton's method on the loop's cut signals. It takes the place of the loop's blocks in the
// Simulation's schedules, as one call, so that no schedule needs to know about loops.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "blockflow/block.h"
#include "blockflow/model.h"

namespace blockflow::detail {

// The model's algebraic variables when a DAE solver gives them (DaeSystem::residuals): z to
// take, not solve for, and where each loop cut at algebraic outputs only leaves their
// residuals g. Both null otherwise.
struct GivenAlgebraic {
  const double* z = nullptr;
  double* g = nullptr;
};

class AlgebraicLoopSolver final : public Block {
 public:
  struct Member {
    const Block* block;
    Context context;
  };
  // `members`: the loop's blocks, in its order, as the run calls them; `faulty`: where the
  // block whose code throws is recorded (the Simulation's), if nothing is yet; `given`: the
  // executor's, read at every evaluation.
  AlgebraicLoopSolver(const CompiledModel& model, const AlgebraicLoop& loop,
                      std::vector<Member> members, double* signals, const Block** faulty,
                      const GivenAlgebraic* given);

  // Solves the loop at the evaluation `context` is part of, from the cut signals' values
  // of the previous evaluation: every block's outputs are then those of the solution.
  void output(Context& context) const override;

  // Before a run: no Jacobian, no counts (the guesses start from the zeroed signals).
  void restart() {
    have_jacobian_ = false;
    solves_ = iterations_ = 0;
  }
  long solves() const { return solves_; }
  long iterations() const { return iterations_; }
  // A loop cut at algebraic outputs only (its unknowns among the model's algebraic
  // variables): their values now, at its place there.
  bool algebraic() const { return loop_.algebraic_offset >= 0; }
  void algebraic_values(double* z) const;

 private:
  // One pass at the guess z: every block in order, each cut output put back to its guess
  // once written (later blocks read the guess); residual = what the pass computed - z, or
  // for an algebraic output the input it drives to zero.
  void pass(const Eigen::VectorXd& z, Eigen::VectorXd& residual) const;
  // The Jacobian of the residual at z (residual: its value there), by forward differences.
  void factor_jacobian(const Eigen::VectorXd& z, const Eigen::VectorXd& residual) const;
  bool converged(const Eigen::VectorXd& z, const Eigen::VectorXd& residual) const;
  [[noreturn]] void fail(const Context& context, const std::string& why,
                         const Eigen::VectorXd& residual, int iterations) const;

  const AlgebraicLoop& loop_;
  mutable std::vector<Member> members_;  // their Contexts, which output() takes non-const
  // Per member: the cut outputs it writes, as [first, end) in cuts_.
  std::vector<std::pair<int, int>> writes_;
  std::vector<SignalSlice> cuts_;  // in members' order
  // Per cut: an algebraic output's residual input; width 0 for a guessed output.
  std::vector<SignalSlice> residuals_;
  double* signals_;
  double tolerance_;
  int max_iterations_;
  const Block** faulty_;
  const GivenAlgebraic* given_;
  // Per run, as the Simulation that owns the solver is.
  mutable Eigen::VectorXd z_, residual_, trial_, trial_residual_, step_;
  mutable Eigen::MatrixXd jacobian_;
  mutable Eigen::FullPivLU<Eigen::MatrixXd> lu_;
  mutable bool have_jacobian_ = false;
  mutable long solves_ = 0;
  mutable long iterations_ = 0;
};

}  // namespace blockflow::detail
