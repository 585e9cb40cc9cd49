// heavekit variance: noise variance of num/den driven by white noise of density σn².
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "io/parse.h"
#include "variance/variance.h"

namespace heavekit::cli {

Command add_variance_command(CLI::App& root) {
  struct Options {
    std::string num, den, method = "all";
    double sigma2 = 1.0;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* app = root.add_subcommand(
      "variance", "Noise variance (1/2π)∫|B(iω)/A(iω)|² σn² dω by four independent methods");
  app->add_option("--num", opt->num, "numerator B, comma-separated, highest power first")->required();
  app->add_option("--den", opt->den, "denominator A, comma-separated, highest power first")->required();
  app->add_option("--sigma2", opt->sigma2, "noise density σn² [(m/s²)²·s], Snn(ω) = σn²")->capture_default_str();
  app->add_option("--method", opt->method, "analytic|quadrature|lyapunov|ode|all")->capture_default_str();
  app->add_flag("--json", opt->json, "print one JSON object");

  auto run = [opt]() {
    const auto num = io::parse_number_list(opt->num, "--num");
    const auto den = io::parse_number_list(opt->den, "--den");
    if (!std::isfinite(opt->sigma2) || opt->sigma2 < 0.0)
      throw std::invalid_argument("--sigma2 must be finite and >= 0, got " + std::to_string(opt->sigma2));
    std::vector<VarianceMethod> methods;
    if (opt->method == "all") {
      methods = {VarianceMethod::analytic, VarianceMethod::quadrature, VarianceMethod::lyapunov, VarianceMethod::ode};
    } else {
      try {
        methods = {variance_method_from_string(opt->method)};
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--method: ") + e.what());
      }
    }
    if (Polynomial(den).is_zero()) throw std::invalid_argument("--den: the denominator is zero");
    const TransferFunction h(num, den);

    nlohmann::json out;
    std::string message;
    const VarianceStatus status = classify_for_variance(h, &message);
    out["sigma2"] = opt->sigma2;
    if (status != VarianceStatus::ok) {
      out["status"] = to_string(status);
      out["message"] = message;
      if (opt->json) std::cout << out.dump(2) << "\n";
      else std::cerr << "heavekit variance: " << to_string(status) << ": " << message << "\n";
      return 2;
    }
    double lo = INFINITY, hi = -INFINITY;
    std::string failure;
    for (VarianceMethod m : methods) {
      const VarianceResult r = noise_variance(h, opt->sigma2, m);
      if (!r.ok()) {
        failure = std::string(to_string(m)) + ": " + to_string(r.status) + ": " + r.message;
        continue;
      }
      out["variance"][to_string(m)] = r.value;
      if (m == VarianceMethod::quadrature || m == VarianceMethod::ode) out["error_estimate"][to_string(m)] = r.error_estimate;
      lo = std::min(lo, r.value);
      hi = std::max(hi, r.value);
    }
    out["status"] = failure.empty() ? "ok" : "failed";
    if (!failure.empty()) out["message"] = failure;
    out["max_rel_diff"] = (hi > 0.0) ? (hi - lo) / hi : 0.0;
    if (opt->json) {
      std::cout << out.dump(2) << "\n";
    } else {
      std::ostringstream text;
      text << std::setprecision(17);
      for (auto& [name, value] : out["variance"].items()) text << std::left << std::setw(14) << name << value.get<double>() << "\n";
      text << std::setw(14) << "max_rel_diff" << out["max_rel_diff"].get<double>() << "\n";
      if (!failure.empty()) text << "failed: " << failure << "\n";
      std::cout << text.str();
    }
    return failure.empty() ? 0 : 1;
  };
  return {app, run};
}

}  // namespace heavekit::cli
