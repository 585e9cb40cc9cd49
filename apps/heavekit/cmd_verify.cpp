// heavekit verify: every closed form against its numeric counterpart, with a verdict.
#include <chrono>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "laws/verify.h"

namespace heavekit::cli {
namespace {

nlohmann::json to_json(const laws::VerifyReport& report, bool series) {
  nlohmann::json j;
  j["tolerance"] = report.tolerance;
  j["checks"] = nlohmann::json::array();
  for (const auto& c : report.checks) {
    nlohmann::json item{{"equation", c.equation},
                        {"quantity", c.quantity},
                        {"compared_with", c.compared_with},
                        {"kind", laws::to_string(c.kind)},
                        {"max_rel_error", std::isfinite(c.max_rel_error) ? nlohmann::json(c.max_rel_error) : nlohmann::json("inf")},
                        {"tolerance", c.tolerance},
                        {"where", c.where},
                        {"status", c.agree ? "agree" : "disagree"}};
    if (!c.reason.empty()) item["reason"] = c.reason;
    if (c.holds_below_ratio) item["holds_below_ratio"] = *c.holds_below_ratio;
    if (c.convergence_order) item["convergence_order"] = *c.convergence_order;
    if (series) {
      nlohmann::json ratios = nlohmann::json::array(), errors = nlohmann::json::array();
      for (const auto& [r, e] : c.deviations) {
        ratios.push_back(r);
        errors.push_back(std::isfinite(e) ? nlohmann::json(e) : nlohmann::json("inf"));
      }
      item["series"] = {{"omega_c_over_omega_p", ratios}, {"rel_error", errors}};
    }
    j["checks"].push_back(item);
  }
  for (const auto& p : report.properties)
    j["properties"].push_back(
        {{"filter", p.filter}, {"law", p.law}, {"stable", p.stable}, {"minimum_phase", p.minimum_phase}, {"note", p.note}});
  return j;
}

std::string to_table(const laws::VerifyReport& report, double seconds) {
  std::ostringstream out;
  out << "heavekit verify: tolerance " << report.tolerance << " (relative)\n\n";
  out << std::left << std::setw(5) << "eq" << std::setw(10) << "status" << std::setw(11) << "kind" << std::setw(12)
      << "max rel err" << "quantity\n";
  for (const auto& c : report.checks) {
    out << std::setw(5) << c.equation << std::setw(10) << (c.agree ? "agree" : "DISAGREE") << std::setw(11)
        << laws::to_string(c.kind) << std::setw(12) << std::setprecision(3) << c.max_rel_error << c.quantity << "\n";
    out << std::setw(38) << "" << "vs " << c.compared_with << "\n";
    if (c.holds_below_ratio || c.convergence_order) {
      out << std::setw(38) << "";
      if (c.holds_below_ratio) out << "within tolerance for ωc/ωp ≤ " << *c.holds_below_ratio << "  ";
      if (c.convergence_order) out << "deviation ∝ (ωc/ωp)^" << std::setprecision(2) << *c.convergence_order;
      out << "\n";
    }
    if (!c.reason.empty()) out << std::setw(38) << "" << (c.agree ? "note: " : "why: ") << c.reason << "\n";
  }
  out << "\nfilter properties over the grid:\n";
  for (const auto& p : report.properties)
    out << "  " << p.filter << " (" << p.law << "): " << (p.stable ? "stable" : "UNSTABLE") << ", "
        << (p.minimum_phase ? "minimum phase" : "NON-MINIMUM PHASE") << "; " << p.note << "\n";
  int disagree = 0;
  for (const auto& c : report.checks) disagree += c.agree ? 0 : 1;
  out << "\n" << report.checks.size() - disagree << " agree, " << disagree << " disagree (" << std::setprecision(3)
      << seconds << " s)\n";
  return out.str();
}

}  // namespace

Command add_verify_command(CLI::App& root) {
  struct Options {
    laws::VerifyOptions verify;
    bool json = false, series = false;
    std::string out;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* app = root.add_subcommand("verify", "Check every closed-form law of the paper against its numeric counterpart");
  app->add_option("--tolerance", opt->verify.tolerance, "relative tolerance for the verdicts")->capture_default_str();
  app->add_option("--ratio-count", opt->verify.ratio_count, "points in ωc/ωp over [0.01, 0.9]")->capture_default_str();
  app->add_option("--omega-p-count", opt->verify.omega_p_count, "points in ωp over [0.2, 2] rad/s")->capture_default_str();
  app->add_option("--R", opt->verify.error_scale_factor, "error scale factor R of (21), (22); default: computed (see docs)");
  app->add_option("--gamma", opt->verify.jonswap_gamma, "JONSWAP peak enhancement for computing R")->capture_default_str();
  app->add_option("--drift", opt->verify.drift, "drift intensities q [(m/s²)²/s] for the extended laws (12'), (22'), (29')")
      ->delimiter(',')
      ->capture_default_str();
  app->add_flag("--json", opt->json, "print JSON");
  app->add_flag("--series", opt->series, "with --json: every check's deviation at every grid point, for plotting");
  app->add_option("--out", opt->out, "write to this file (atomically) instead of stdout");
  auto run = [opt]() {
    if (const std::string bad = opt->verify.validate(); !bad.empty()) throw std::invalid_argument(bad);
    const auto start = std::chrono::steady_clock::now();
    const laws::VerifyReport report = laws::verify_laws(opt->verify);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    emit(opt->json ? to_json(report, opt->series).dump(2) + "\n" : to_table(report, seconds), opt->out);
    return 0;
  };
  return {app, run};
}

}  // namespace heavekit::cli
