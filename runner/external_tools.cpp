#include "external_tools.h"

#include <pthread.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace blockflow::runner {
namespace {

std::string shell_quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

}  // namespace

std::string find_program(const std::string& name, const char* override) {
  if (const char* chosen = std::getenv(override); chosen != nullptr && *chosen != '\0') {
    return access(chosen, X_OK) == 0 ? chosen : "";
  }
  const char* path = std::getenv("PATH");
  std::stringstream directories(path != nullptr ? path : "/usr/bin:/bin");
  std::string directory;
  while (std::getline(directories, directory, ':')) {
    const std::string candidate = (directory.empty() ? "." : directory) + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

StartedProgram::StartedProgram(const std::string& program, const std::vector<std::string>& args,
                               const std::string& first_input, bool meek) {
  // Its standard error goes to a file unlinked at once: nothing is left behind, whatever
  // ends blockflow (a reader that stops early on `plot -o - | head`).
  char errors[] = "/tmp/blockflow-tool-XXXXXX";
  errors_ = mkstemp(errors);
  if (errors_ < 0) {
    failure_ = "cannot make a temporary file";
    return;
  }
  std::remove(errors);
  std::string command = (meek ? "exec nice -n 19 " : "exec ") + shell_quoted(program);
  for (const std::string& arg : args) {
    command += ' ';  // appended, not " " + ...: g++ 12 warns wrongly on that
    command += shell_quoted(arg);
  }
  command += " >/dev/null 2>&";
  command += std::to_string(errors_);
  pipe_ = popen(command.c_str(), "we");  // "e": no other child inherits this pipe
  if (pipe_ == nullptr) {
    failure_ = "cannot start " + program;
    return;
  }
  if (!first_input.empty()) {
    // Less than a pipe's buffer: written without waiting for the program to read it.
    std::fwrite(first_input.data(), 1, first_input.size(), pipe_);
    std::fflush(pipe_);
  }
}

StartedProgram::~StartedProgram() {
  if (pipe_ != nullptr) pclose(pipe_);
  if (errors_ >= 0) close(errors_);
}

int StartedProgram::finish(const std::string& input, std::string& message) {
  message = failure_;
  if (pipe_ == nullptr) return -1;
  // A program that died early (started before a long run, killed meanwhile) must fail
  // this picture, not kill blockflow with SIGPIPE: blocked here, and consumed if raised.
  sigset_t pipe_signal, previous;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, &previous);
  std::fwrite(input.data(), 1, input.size(), pipe_);
  std::fflush(pipe_);
  const int status = pclose(pipe_);
  const timespec now{0, 0};
  while (sigtimedwait(&pipe_signal, nullptr, &now) == SIGPIPE) {
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  pipe_ = nullptr;
  message.clear();
  std::string text;
  char buffer[4096];
  lseek(errors_, 0, SEEK_SET);
  for (ssize_t n; (n = read(errors_, buffer, sizeof buffer)) > 0;) {
    text.append(buffer, static_cast<std::size_t>(n));
  }
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.find_first_not_of(" \t^") != std::string::npos) message = line;
  }
  return status;
}

int run_program(const std::string& program, const std::vector<std::string>& args,
                const std::string& input, std::string& message) {
  StartedProgram started(program, args);
  return started.finish(input, message);
}

}  // namespace blockflow::runner
