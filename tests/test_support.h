#pragma once
// Helpers shared by tests: relative differences, and running the CLI.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace heavekit::test {

inline double rel_diff(double a, double b) {
  const double scale = std::max(std::abs(a), std::abs(b));
  return scale == 0.0 ? 0.0 : std::abs(a - b) / scale;
}

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs `command` through the shell (verbatim), from `cwd` when given.
inline CommandResult run_command(const std::string& command, const std::string& cwd = "") {
  char err_template[] = "/tmp/heavekit_cli_stderr_XXXXXX";
  const int fd = ::mkstemp(err_template);
  if (fd >= 0) ::close(fd);
  const std::string err_file = err_template;
  const std::string cmd =
      (cwd.empty() ? "" : "cd '" + cwd + "' && ") + command + " 2>" + err_file;
  CommandResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (FILE* f = std::fopen(err_file.c_str(), "r")) {
    while ((n = std::fread(buffer.data(), 1, buffer.size(), f)) > 0) r.err.append(buffer.data(), n);
    std::fclose(f);
  }
  std::remove(err_file.c_str());
  return r;
}

// Runs `heavekit <args>` through the shell (args verbatim), from `cwd` when given.
inline CommandResult run_cli(const std::string& args, const std::string& cwd = "") {
  return run_command(std::string(HEAVEKIT_BINARY) + " " + args, cwd);
}

}  // namespace heavekit::test
