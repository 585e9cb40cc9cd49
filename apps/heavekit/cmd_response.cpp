// heavekit response: frequency response and relative error e(ω) of one filter design,
// the data behind the paper's Figs. 3 and 5.
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "filter_options.h"

namespace heavekit::cli {

Command add_response_command(CLI::App& root) {
  struct Options {
    FilterOptions filter;
    double from = 0.01, to = 10.0;
    int points = 200;
    bool json = false;
    std::string out;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* app = root.add_subcommand("response", "Bode data and relative error e(ω) = |1 - (iω)² H(iω)| of a filter");
  opt->filter.add_to(*app);
  app->add_option("--from", opt->from, "lowest ω [rad/s]")->capture_default_str();
  app->add_option("--to", opt->to, "highest ω [rad/s]")->capture_default_str();
  app->add_option("--points", opt->points, "number of log-spaced frequencies")->capture_default_str();
  app->add_flag("--json", opt->json, "JSON instead of CSV");
  app->add_option("--out", opt->out, "write to this file (atomically) instead of stdout");

  auto run = [opt]() {
    if (!(std::isfinite(opt->from) && opt->from > 0.0))
      throw std::invalid_argument("--from must be finite and > 0 rad/s, got " + std::to_string(opt->from));
    if (!(std::isfinite(opt->to) && opt->to > opt->from))
      throw std::invalid_argument("--to must be finite and > --from, got " + std::to_string(opt->to));
    if (opt->points < 2 || opt->points > 1000000)
      throw std::invalid_argument("--points must be in [2, 1000000], got " + std::to_string(opt->points));
    const TransferFunction h = opt->filter.build();

    const std::vector<double> omega = log_spaced(opt->from, opt->to, opt->points);
    const std::vector<double> phase = phase_unwrapped_deg(h, omega);

    std::ostringstream text;
    text << std::setprecision(17);
    if (opt->json) {
      nlohmann::json j;
      j["filter"] = json_name(opt->filter.parsed_family());
      j["numerator"] = h.numerator().coefficients();
      j["denominator"] = h.denominator().coefficients();
      for (std::size_t i = 0; i < omega.size(); ++i) {
        j["omega_rad_s"].push_back(omega[i]);
        j["magnitude_db"].push_back(20.0 * std::log10(h.magnitude(omega[i])));
        j["phase_deg"].push_back(phase[i]);
        j["rel_error"].push_back(relative_error(h, omega[i]));
      }
      text << j.dump(2) << "\n";
    } else {
      text << "omega_rad_s,magnitude_db,phase_deg,rel_error\n";
      for (std::size_t i = 0; i < omega.size(); ++i)
        text << omega[i] << ',' << 20.0 * std::log10(h.magnitude(omega[i])) << ',' << phase[i] << ','
             << relative_error(h, omega[i]) << '\n';
    }
    emit(text.str(), opt->out);
    return 0;
  };
  return {app, run};
}

}  // namespace heavekit::cli
