#include "codegen/design_json.h"

#include <cmath>

namespace heavekit::codegen {
namespace {
nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json to_json(const design::Design& d) {
  nlohmann::json j;
  j["omega_c_rad_s"] = number(d.omega_c_rad_s);
  switch (d.family) {
    case Family::standard: break;
    case Family::lead_lag:
      j["v"] = number(d.v);
      j["w"] = number(d.w_rad_s);
      break;
    case Family::zero_displacement: j["a"] = number(d.a_rad_s); break;
    case Family::pole_zero:
      j["gain"] = number(d.gain);
      j["zero"] = number(d.zero_rad_s);
      j["pole"] = number(d.pole_rad_s);
      break;
  }
  j["J"] = number(d.J);
  j["errors"] = {{"at_omega_p", number(d.errors[0])}, {"at_omega_2", number(d.errors[1])}, {"at_omega_3", number(d.errors[2])}};
  j["noise_std_m"] = number(d.noise_std_m);
  j["drift_std_m"] = number(d.drift_std_m);
  j["variance_check_rel_diff"] = number(d.variance_check_rel_diff);
  j["settling_time_s"] = number(d.settling_time_s);
  j["stable"] = d.stable;
  j["admissible"] = d.admissible;
  if (!d.note.empty()) j["note"] = d.note;
  return j;
}

nlohmann::json to_json(const design::PointDesign& p) {
  nlohmann::json j;
  j["sea_state"] = {{"omega_p_rad_s", p.sea.omega_p_rad_s}, {"amplitude_m", p.sea.amplitude_m}, {"sigma2", p.sea.sigma2},
                    {"drift_m2_s5", p.sea.drift_m2_s5}};
  for (const design::Design* d : {&p.standard, &p.lead_lag, &p.zero_displacement, &p.pole_zero})
    j["families"][json_name(d->family)] = to_json(*d);
  j["families"]["lead_lag"]["R"] = p.lead_lag_R;
  if (p.has_spectral)
    for (const design::Design* d : {&p.spectral_standard, &p.spectral_lead_lag, &p.spectral_zero_displacement, &p.spectral_pole_zero}) {
      nlohmann::json f = to_json(*d);
      f["spectral_rms_m"] = number(d->spectral_rms_m);
      j["families"][std::string("spectral_") + json_name(d->family)] = f;
    }
  j["solver"] = {{"status", p.solve.status},
                 {"evaluations", p.solve.evaluations},
                 {"local_solves", p.solve.local_solves},
                 {"min_constraint_margin", number(p.solve.min_constraint_margin)}};
  j["checks"] = {{"pole_zero_J_over_standard", number(p.pole_zero.J / p.standard.J)},
                 {"pole_zero_not_worse_than_standard", p.pole_zero.J <= p.standard.J * (1 + 1e-9)},
                 {"pole_zero_not_worse_than_lead_lag",
                  !p.lead_lag.admissible || p.pole_zero.J <= p.lead_lag.J * (1 + 1e-9)}};
  return j;
}

}  // namespace heavekit::codegen
