// heavekit optimize: the four designs at one sea state.
#include <iomanip>
#include <iostream>
#include <sstream>

#include "codegen/design_json.h"
#include "design/higher_order.h"
#include "commands.h"
#include "design_options_cli.h"

namespace heavekit::cli {

std::string design_table(const nlohmann::json& point) {
  std::ostringstream out;
  out << std::setprecision(6);
  const auto& sea = point["sea_state"];
  out << "sea state: ωp = " << sea["omega_p_rad_s"].get<double>() << " rad/s, Ap = " << sea["amplitude_m"].get<double>()
      << " m, σn² = " << sea["sigma2"].get<double>() << " (m/s²)²·s\n\n";
  for (const char* name : {"standard", "lead_lag", "zero_displacement", "pole_zero", "spectral_standard", "spectral_lead_lag",
                           "spectral_zero_displacement", "spectral_pole_zero"}) {
    if (!point["families"].contains(name)) continue;
    const auto& f = point["families"][name];
    out << std::left << std::setw(27) << name;
    for (auto& [key, value] : f.items())
      if (value.is_number() && key != "J") out << key << "=" << value.get<double>() << " ";
    out << "\n" << std::setw(27) << "" << "J=" << f["J"] << " errors=" << f["errors"].dump()
        << (f.value("admissible", true) ? "" : " (not admissible)") << "\n";
  }
  if (point.contains("solver")) out << "\nsolver: " << point["solver"].dump() << "\nchecks: " << point["checks"].dump() << "\n";
  return out.str();
}

Command add_optimize_command(CLI::App& root) {
  struct Options {
    DesignCli design;
    std::optional<int> higher_order;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* app = root.add_subcommand("optimize", "Design all four families at one sea state (pole-zero by constrained minimization of (31))");
  opt->design.add_sea_state(*app);
  opt->design.add_design(*app);
  app->add_option("--higher-order", opt->higher_order,
                  "also design the higher-order family of this order (6, 8, 10) for the point's JONSWAP sea (docs/limit.md)")
      ->check(CLI::IsMember({6, 8, 10}));
  app->add_flag("--json", opt->json, "print JSON");
  auto run = [opt]() {
    opt->design.finalize();
    const design::PointDesign p = design::design_point(opt->design.sea, opt->design.options, nullptr);
    nlohmann::json j = codegen::to_json(p);
    std::string extra;
    if (opt->higher_order) {
      design::HigherOrderOptions ho;
      ho.order = *opt->higher_order;
      const design::SpectralSea sea = design::table_point_sea(opt->design.sea, opt->design.options.lead_lag.jonswap_gamma);
      const design::HigherOrderDesign d = design::higher_order_design(sea, opt->design.options, ho);
      nlohmann::json poles = nlohmann::json::array(), zeros = nlohmann::json::array();
      for (const auto& r : d.h.poles()) poles.push_back({r.real(), r.imag()});
      for (const auto& r : d.h.zeros()) zeros.push_back({r.real(), r.imag()});
      j["higher_order"] = {{"order", ho.order},
                           {"numerator", d.h.numerator().coefficients()},
                           {"denominator", d.h.denominator().coefficients()},
                           {"poles", poles},
                           {"zeros", zeros},
                           {"spectral_rms_m", d.spectral_rms_m},
                           {"spectral_pole_zero_rms_m", d.start_rms_m},
                           {"slowest_pole_rad_s", d.slowest_pole_rad_s},
                           {"smallest_damping", d.smallest_damping},
                           {"sea", "JONSWAP, peak ωp, Hs = 2√2 Ap, γ of the lead-lag option, band 0.35–4.8 ωp"}};
      std::ostringstream t;
      t << "\nhigher order " << ho.order << " (spectral error on the point's JONSWAP sea): rms " << d.spectral_rms_m
        << " m against " << d.start_rms_m << " m for its pole-zero start; slowest pole " << d.slowest_pole_rad_s
        << " rad/s, smallest damping " << d.smallest_damping << "\n";
      extra = t.str();
    }
    std::cout << (opt->json ? j.dump(2) + "\n" : design_table(j) + extra);
    return 0;
  };
  return {app, run};
}

}  // namespace heavekit::cli
