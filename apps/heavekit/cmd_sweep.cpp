// heavekit sweep / merge: the whole grid, written atomically as a C++ header and JSON.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <thread>
#include <sstream>

#include "codegen/higher_order_writer.h"
#include "codegen/table_writer.h"
#include "commands.h"
#include "io/atomic_file.h"
#include "sweep/config.h"
#include "sweep/higher_order_sweep.h"

namespace heavekit::cli {
namespace {

using Clock = std::chrono::steady_clock;

// A bar with an ETA on a terminal; a plain line every 5 % otherwise.
std::function<void(std::size_t, std::size_t)> progress_reporter(bool quiet) {
  if (quiet) return {};
  const bool tty = ::isatty(STDERR_FILENO);
  auto start = std::make_shared<Clock::time_point>(Clock::now());
  auto last_step = std::make_shared<int>(-1);
  return [tty, start, last_step](std::size_t done, std::size_t total) {
    const double fraction = total ? double(done) / total : 1.0;
    const double elapsed = std::chrono::duration<double>(Clock::now() - *start).count();
    const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0.0;
    if (tty) {
      const int width = 30, filled = static_cast<int>(fraction * width);
      std::fprintf(stderr, "\r[%s%s] %3.0f%% %zu/%zu  ETA %4.0f s ", std::string(filled, '#').c_str(),
                   std::string(width - filled, ' ').c_str(), 100 * fraction, done, total, eta);
      if (done == total) std::fprintf(stderr, "\n");
    } else {
      const int step = static_cast<int>(fraction * 20);
      if (step != *last_step) {
        *last_step = step;
        std::fprintf(stderr, "sweep: %3.0f%% (%zu/%zu points, %.1f s, ETA %.0f s)\n", 100 * fraction, done, total, elapsed, eta);
      }
    }
  };
}

sweep::SweepConfig load_config(const std::string& path) {
  return sweep::parse_config(io::read_file(path), path);
}

void prepare_out_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir)) throw std::invalid_argument("--out: '" + dir + "' is not a usable folder");
  if (::access(dir.c_str(), W_OK) != 0) throw std::invalid_argument("--out: folder '" + dir + "' is not writable");
}

void write_tables(const sweep::SweepConfig& config, const sweep::SweepResult& result, const std::string& dir,
                  double seconds) {
  const auto t0 = Clock::now();
  const sweep::InterpolationQuality q = sweep::interpolation_quality(config, result);
  const double interp_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const std::string json = codegen::table_json(config, result, q);
  const std::string header = codegen::table_header(config, result);
  io::write_files_atomically({{dir + "/" + config.output.json, json}, {dir + "/" + config.output.header, header}});

  const sweep::SweepSummary s = sweep::summarize(result);
  std::ostringstream out;
  out << std::setprecision(4);
  out << "sweep: " << s.points << " points in " << seconds << " s (" << s.points / std::max(seconds, 1e-9)
      << " points/s), median " << s.median_evaluations << " evaluations per point\n";
  out << "  all designs stable: " << (s.all_stable ? "yes" : "NO") << "; pole-zero within constraints: "
      << (s.all_admissible ? "yes" : "NO") << "; solver ok everywhere: " << (s.all_solver_ok ? "yes" : "NO") << "\n";
  out << "  pole-zero J / standard J: median " << s.median_J_ratio_pole_zero_to_standard << "; worse than standard at "
      << s.pole_zero_worse_than_standard << " points; lead-lag admissible at " << s.lead_lag_admissible
      << " points, pole-zero worse there at " << s.pole_zero_worse_than_lead_lag << "\n";
  out << "  noise variance, Åström vs Lyapunov: max rel diff " << s.max_variance_check_rel_diff << "\n";
  if (s.max_ipopt_rel_diff) out << "  Ipopt cross-check: max |J_ipopt − J_nlopt|/J " << *s.max_ipopt_rel_diff << "\n";
  out << "  interpolation (" << q.samples << " off-grid sea states): J excess max " << 100 * q.max_rel_excess
      << " %, median " << 100 * q.median_rel_excess << " %, within 1 %: " << q.within_one_percent << "/" << q.samples
      << ", unstable " << q.unstable << " (" << interp_s << " s)\n";
  out << "    where the design beats zero output (J < Ap²/2): within 1 %: " << q.useful_within_one_percent << "/"
      << q.useful_samples << ", max " << 100 * q.useful_max_rel_excess << " %\n";
  out << "  wrote " << dir << "/" << config.output.header << " and " << dir << "/" << config.output.json << "\n";
  std::cout << out.str();
}

}  // namespace

Command add_sweep_command(CLI::App& root) {
  struct Options {
    std::string config, out, shard, cross_check;
    int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    bool quiet = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* app = root.add_subcommand("sweep", "Optimize every grid point of a configuration and write the lookup tables");
  app->add_option("--config", opt->config, "sweep configuration (JSON), e.g. tables/default.json")->required();
  app->add_option("--out", opt->out, "output folder")->required();
  app->add_option("--jobs", opt->jobs, "threads (output is identical whatever the number)")->capture_default_str();
  app->add_option("--shard", opt->shard, "K/N: compute shard K of N (1-based), then `heavekit merge`");
  app->add_option("--cross-check", opt->cross_check, "ipopt: solve every point again with Ipopt and report the difference");
  app->add_flag("--quiet", opt->quiet, "no progress output");
  auto run = [opt]() {
    const sweep::SweepConfig config = load_config(opt->config);
    if (opt->jobs < 1 || opt->jobs > 1024) throw std::invalid_argument("--jobs must be in [1, 1024], got " + std::to_string(opt->jobs));
    sweep::RunOptions run;
    run.jobs = opt->jobs;
    if (!opt->cross_check.empty() && opt->cross_check != "ipopt")
      throw std::invalid_argument("--cross-check: only 'ipopt' is supported, got '" + opt->cross_check + "'");
    run.cross_check_ipopt = opt->cross_check == "ipopt";
    if (!opt->shard.empty()) {
      int k = 0, n = 0;
      char extra = 0;
      if (std::sscanf(opt->shard.c_str(), "%d/%d%c", &k, &n, &extra) != 2 || n < 1 || k < 1 || k > n)
        throw std::invalid_argument("--shard must be K/N with 1 <= K <= N, got '" + opt->shard + "'");
      run.shard_index = k;
      run.shard_count = n;
    }
    prepare_out_dir(opt->out);
    run.progress = progress_reporter(opt->quiet);
    const auto start = Clock::now();
    const sweep::SweepResult result = sweep::run_sweep(config, run);
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    if (run.shard_count > 1) {
      const std::string stem = config.output.json.substr(0, config.output.json.rfind('.'));
      const std::string path = opt->out + "/" + stem + ".shard-" + std::to_string(run.shard_index) + "-of-" +
                               std::to_string(run.shard_count) + ".json";
      io::write_file_atomically(path, codegen::shard_json(config, result, run.shard_index, run.shard_count));
      std::cout << "sweep: shard " << opt->shard << " done in " << seconds << " s; wrote " << path << "\n";
    } else {
      write_tables(config, result, opt->out, seconds);
    }
    return 0;
  };
  return {app, run};
}

Command add_merge_command(CLI::App& root) {
  struct Options {
    std::string config, out;
    std::vector<std::string> shards;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* app = root.add_subcommand("merge", "Join the shards of a sweep into the same files a single run writes");
  app->add_option("--config", opt->config, "the configuration the shards were computed from")->required();
  app->add_option("--out", opt->out, "output folder")->required();
  app->add_option("shards", opt->shards, "shard files written by `sweep --shard K/N`")->required();
  auto run = [opt]() {
    const sweep::SweepConfig config = load_config(opt->config);
    sweep::SweepResult result;
    result.points.resize(config.point_count());
    for (const std::string& path : opt->shards) {
      int count = 0;
      codegen::read_shard(config, io::read_file(path), path, result, count);
    }
    for (std::size_t i = 0; i < result.points.size(); ++i)
      if (!result.points[i].computed)
        throw std::invalid_argument("merge: grid point " + std::to_string(i) + " is in none of the shards (missing a shard?)");
    prepare_out_dir(opt->out);
    write_tables(config, result, opt->out, 0.0);
    return 0;
  };
  return {app, run};
}

Command add_sweep_higher_order_command(CLI::App& root) {
  struct Options {
    std::string config, out;
    int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    bool quiet = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* app = root.add_subcommand(
      "sweep-higher-order", "Design the higher-order family over its dimensionless grid (the config's higher_order section)");
  app->add_option("--config", opt->config, "sweep configuration (JSON), e.g. tables/default.json")->required();
  app->add_option("--out", opt->out, "output folder")->required();
  app->add_option("--jobs", opt->jobs, "threads (output is identical whatever the number)")->capture_default_str();
  app->add_flag("--quiet", opt->quiet, "no progress output");
  auto run = [opt]() {
    const sweep::SweepConfig config = load_config(opt->config);
    if (opt->jobs < 1 || opt->jobs > 1024) throw std::invalid_argument("--jobs must be in [1, 1024], got " + std::to_string(opt->jobs));
    sweep::noise_number_axis(config);  // the section's checks, before any work
    prepare_out_dir(opt->out);
    const auto start = Clock::now();
    const sweep::HigherOrderSweepResult r = sweep::run_higher_order_sweep(config, opt->jobs, progress_reporter(opt->quiet));
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    const sweep::HigherOrderSection& h = *config.higher_order;
    io::write_files_atomically({{opt->out + "/" + h.json, codegen::higher_order_json(config, r)},
                                {opt->out + "/" + h.header, codegen::higher_order_header(config, r)}});
    double best = INFINITY, worst = 0.0;
    for (const sweep::HigherOrderPoint& p : r.points) {
      best = std::min(best, p.rms_over_amplitude / p.start_rms_over_amplitude);
      worst = std::max(worst, p.rms_over_amplitude / p.start_rms_over_amplitude);
    }
    const sweep::HigherOrderLookupQuality& q = r.lookup_quality;
    std::ostringstream out;
    out << std::setprecision(4);
    out << "sweep-higher-order: order " << r.order << ", " << r.points.size() << " points (" << r.noise_number.size() << " ν × "
        << r.drift_number.size() << " β) in " << seconds << " s\n";
    out << "  √E against the spectral pole-zero start: " << best << " to " << worst << "\n";
    out << "  nearest-point lookup (" << q.samples << " off-grid points): E excess max " << 100 * q.max_rel_excess << " %, median "
        << 100 * q.median_rel_excess << " %; where √E < 0.1 Ap (" << q.useful_samples << "): max "
        << 100 * q.useful_max_rel_excess << " %, median " << 100 * q.useful_median_rel_excess << " %\n";
    out << "  wrote " << opt->out << "/" << h.header << " and " << opt->out << "/" << h.json << "\n";
    std::cout << out.str();
    return 0;
  };
  return {app, run};
}

}  // namespace heavekit::cli
