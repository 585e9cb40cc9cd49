#include "filter_options.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "laws/lead_lag.h"
#include "laws/zero_displacement.h"

namespace heavekit::cli {
namespace {
double need(const std::optional<double>& value, const char* option, Family family) {
  if (!value) throw std::invalid_argument(std::string(option) + " is required for --filter " + cli_name(family));
  return *value;
}
}  // namespace

void FilterOptions::add_to(CLI::App& app) {
  app.add_option("--filter", family, "standard|lead-lag|zero-displacement|pole-zero")->capture_default_str();
  app.add_option("--omega-c", omega_c, "cutoff ωc [rad/s]");
  app.add_option("--zeta", zeta, "damping ζ of each highpass section (default 1/√2)");
  app.add_option("--v", v, "lead-lag v (eq. 15)");
  app.add_option("--w", w, "lead-lag w [rad/s] (eq. 15)");
  app.add_option("--a", a, "zero displacement a [rad/s] (eq. 23)");
  app.add_option("--gain", gain, "pole-zero gain K (eq. 30)");
  app.add_option("--zero", zero, "pole-zero zero z [rad/s] (eq. 30)");
  app.add_option("--pole", pole, "pole-zero pole p [rad/s] (eq. 30)");
  app.add_option("--tune-at", tune_at, "ωp [rad/s]: lead-lag v, w by (19), (20), zero displacement a by (25)");
}

Family FilterOptions::parsed_family() const {
  try {
    return family_from_cli_name(family);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--filter: ") + e.what());
  }
}

TransferFunction FilterOptions::build() const {
  const Family f = parsed_family();
  const double wc = need(omega_c, "--omega-c", f);
  const double z = zeta.value_or(butterworth_zeta);
  if (tune_at) {
    if (!(std::isfinite(*tune_at) && *tune_at > wc))
      throw std::invalid_argument("--tune-at must be finite and above --omega-c, got " + std::to_string(*tune_at));
    if (f == Family::lead_lag && !v && !w) {
      const auto p = laws::lead_lag_parameters_as_printed(wc, *tune_at);
      return transfer_function(LeadLagFilter{wc, p.v, p.w_rad_s, z});
    }
    if (f == Family::zero_displacement && !a)
      return transfer_function(ZeroDisplacementFilter{wc, laws::zd_optimal_a(wc, *tune_at), z});
  }
  switch (f) {
    case Family::standard: return transfer_function(StandardFilter{wc, z});
    case Family::lead_lag: return transfer_function(LeadLagFilter{wc, need(v, "--v", f), need(w, "--w", f), z});
    case Family::zero_displacement: return transfer_function(ZeroDisplacementFilter{wc, need(a, "--a", f), z});
    case Family::pole_zero:
      return transfer_function(
          PoleZeroFilter{wc, need(gain, "--gain", f), need(zero, "--zero", f), need(pole, "--pole", f), z});
  }
  throw std::logic_error("unhandled family");
}

}  // namespace heavekit::cli
