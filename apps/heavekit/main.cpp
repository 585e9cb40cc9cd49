// heavekit: one program, one subcommand per cmd_*.cpp. Exit status: 0 success, 2 bad
// usage or bad input, 1 internal failure.
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <iostream>
#include <stdexcept>
#include <vector>

#include "commands.h"
#include "io/atomic_file.h"

namespace heavekit::cli {
std::vector<double> log_spaced(double from, double to, int points) {
  std::vector<double> omega(static_cast<std::size_t>(points));
  const double ratio = std::log(to / from);
  for (int i = 0; i < points; ++i) omega[static_cast<std::size_t>(i)] = from * std::exp(ratio * i / (points - 1));
  return omega;
}

void emit(const std::string& content, const std::string& path) {
  if (path.empty() || path == "-") {
    std::cout << content << std::flush;
  } else {
    io::write_file_atomically(path, content);
  }
}
}  // namespace heavekit::cli

namespace {
// SIGINT/SIGTERM: say so, remove a temporary file being written, and exit 128 + signal;
// outputs are only ever replaced by a rename, so every existing one stays as it was.
extern "C" void on_interrupt(int signal_number) {
  heavekit::io::remove_pending_temporary();
  const char message[] = "heavekit: interrupted; no output was replaced\n";
  [[maybe_unused]] const auto written = ::write(STDERR_FILENO, message, sizeof message - 1);
  ::_exit(128 + signal_number);
}
}  // namespace

int main(int argc, char** argv) {
  using namespace heavekit::cli;
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  std::signal(SIGXFSZ, SIG_IGN);  // a file-size limit (ulimit -f) fails the write with EFBIG instead
  CLI::App root{"heavekit: design, verify and ship adaptive heave filters (Richter et al., IFAC 2014)"};
  root.set_version_flag("--version", std::string("heavekit ") + HEAVEKIT_VERSION);
  root.require_subcommand(1);
  const std::vector<Command> commands{add_variance_command(root), add_response_command(root), add_verify_command(root), add_optimize_command(root),
                                     add_sweep_command(root),    add_merge_command(root),
                                     add_sweep_higher_order_command(root),
                                     add_lookup_command(root),   add_simulate_command(root), add_replay_command(root),
                                     add_limit_command(root), add_observe_command(root)};
  try {
    root.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForVersion&) {
    std::cout << "heavekit " << HEAVEKIT_VERSION << "\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    root.exit(e);
    return 2;
  }
  for (const Command& c : commands) {
    if (!c.app->parsed()) continue;
    try {
      return c.run();
    } catch (const std::invalid_argument& e) {
      std::cerr << "heavekit " << c.app->get_name() << ": error: " << e.what() << "\n";
      return 2;
    } catch (const heavekit::io::OutputError& e) {  // disk full, file-size limit, unwritable folder
      std::cerr << "heavekit " << c.app->get_name() << ": error: " << e.what() << "\n";
      return 1;
    } catch (const std::exception& e) {
      std::cerr << "heavekit " << c.app->get_name() << ": internal error: " << e.what() << "\n";
      return 1;
    }
  }
  return 2;
}
