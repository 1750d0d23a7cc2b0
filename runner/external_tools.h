// The programs blockflow draws pictures with (gnuplot, Graphviz's dot), found at run time:
// simulating never needs them.
#pragma once

#include <string>
#include <vector>

namespace blockflow::runner {

// The path of `name` on PATH, or the value of the environment variable `override` when
// set; "" when absent.
std::string find_program(const std::string& name, const char* override);

// Runs program with args, `input` on its standard input; its standard output is dropped.
// Returns its exit status (0: success); `message` gets the last line it printed on its
// standard error.
int run_program(const std::string& program, const std::vector<std::string>& args,
                const std::string& input, std::string& message);

}  // namespace blockflow::runner
