#pragma once
// Each subcommand lives in its own cmd_*.cpp: it declares its options on `root` and
// returns the function that runs it. Runners return the exit status; they throw
// std::invalid_argument for bad input (exit 2) and anything else for internal failure (1).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <functional>
#include <string>
#include <vector>

namespace heavekit::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command add_variance_command(CLI::App& root);
Command add_response_command(CLI::App& root);
Command add_verify_command(CLI::App& root);
Command add_optimize_command(CLI::App& root);
Command add_sweep_command(CLI::App& root);
Command add_merge_command(CLI::App& root);
Command add_sweep_higher_order_command(CLI::App& root);
Command add_lookup_command(CLI::App& root);
Command add_simulate_command(CLI::App& root);
Command add_replay_command(CLI::App& root);
Command add_limit_command(CLI::App& root);
Command add_observe_command(CLI::App& root);
std::string design_table(const nlohmann::json& point);

// Writes to stdout when path is empty or "-", else atomically to the file.
void emit(const std::string& content, const std::string& path);

// `points` frequencies from `from` to `to`, evenly spaced in log ω: the grid of `response`,
// and of `observe`/`lookup --response` (0.01-10 rad/s, 300 points).
std::vector<double> log_spaced(double from, double to, int points);

}  // namespace heavekit::cli
