// The programs blockflow draws pictures with (gnuplot, Graphviz's dot), found at run time:
// simulating never needs them.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace blockflow::runner {

// The path of `name` on PATH, or the value of the environment variable `override` when
// set; "" when absent.
std::string find_program(const std::string& name, const char* override);

// A program started now and given its standard input later, so that its start-up (gnuplot's
// takes a good part of a small picture's time) overlaps the caller's work meanwhile. Its
// standard output is dropped.
class StartedProgram {
 public:
  // `first_input` goes to it at once: work it can do while it waits for the rest. `meek`:
  // at the lowest priority (nice 19), so that it works on idle cores only, never slowing
  // the caller's work that it overlaps.
  StartedProgram(const std::string& program, const std::vector<std::string>& args,
                 const std::string& first_input = "", bool meek = false);
  ~StartedProgram();  // not finished: its standard input closed, and waited for
  StartedProgram(const StartedProgram&) = delete;
  StartedProgram& operator=(const StartedProgram&) = delete;

  // Writes `input` to it, closes its standard input and waits. Returns its exit status (0:
  // success); `message` gets the last line it printed on its standard error.
  int finish(const std::string& input, std::string& message);

 private:
  std::FILE* pipe_ = nullptr;
  int errors_ = -1;  // its standard error: a temporary file, already unlinked
  std::string failure_;
};

// Runs program with args, `input` on its standard input; its standard output is dropped.
// Returns its exit status (0: success); `message` gets the last line it printed on its
// standard error.
int run_program(const std::string& program, const std::vector<std::string>& args,
                const std::string& input, std::string& message);

}  // namespace blockflow::runner
