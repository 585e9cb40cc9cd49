// heavekit optimize: the four designs at one sea state.
#include <iomanip>
#include <iostream>
#include <sstream>

#include "codegen/design_json.h"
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
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* app = root.add_subcommand("optimize", "Design all four families at one sea state (pole-zero by constrained minimization of (31))");
  opt->design.add_sea_state(*app);
  opt->design.add_design(*app);
  app->add_flag("--json", opt->json, "print JSON");
  auto run = [opt]() {
    opt->design.finalize();
    const design::PointDesign p = design::design_point(opt->design.sea, opt->design.options, nullptr);
    const nlohmann::json j = codegen::to_json(p);
    std::cout << (opt->json ? j.dump(2) + "\n" : design_table(j));
    return 0;
  };
  return {app, run};
}

}  // namespace heavekit::cli
