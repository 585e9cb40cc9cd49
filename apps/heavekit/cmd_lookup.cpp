// heavekit lookup: what the runtime would use at a sea state, through the runtime's own
// table lookup (heavekit/runtime/design_table.h) on a table JSON written by the sweep.
#include <filesystem>
#include <iostream>
#include <sstream>

#include "codegen/design_json.h"
#include "codegen/higher_order_writer.h"
#include "codegen/table_reader.h"
#include "commands.h"
#include "design_options_cli.h"
#include "heavekit/runtime/design_table.h"
#include "io/atomic_file.h"
#include "sweep/higher_order_sweep.h"

namespace heavekit::cli {
namespace {

design::Design from_runtime(const runtime::FilterDesign<double>& r, Family family) {
  design::Design d;
  d.family = family;
  d.omega_c_rad_s = r.omega_c_rad_s;
  d.v = r.v;
  d.w_rad_s = r.w_rad_s;
  d.a_rad_s = r.a_rad_s;
  d.gain = r.gain;
  d.zero_rad_s = r.zero_rad_s;
  d.pole_rad_s = r.pole_rad_s;
  return d;
}

}  // namespace

Command add_lookup_command(CLI::App& root) {
  struct Options {
    DesignCli design;
    std::string tables = "tables/heave_tables.json";
    std::string higher_order_tables = "tables/heave_higher_order.json";
    bool json = false, response = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* app = root.add_subcommand(
      "lookup", "The designs the runtime interpolates from the compiled-in tables at one sea state, and their J");
  opt->design.add_sea_state(*app);
  app->add_option("--tables", opt->tables, "table JSON written by `heavekit sweep`")->capture_default_str();
  auto* higher = app->add_option("--higher-order-tables", opt->higher_order_tables,
                                 "the higher-order family's table JSON (skipped when the default is absent)")
                     ->capture_default_str();
  app->add_flag("--json", opt->json, "print JSON (the shape of optimize --json, plus status)");
  app->add_flag("--response", opt->response,
                "with --json: the higher order's response at 300 log-spaced ω in 0.01-10 rad/s (as `response` gives it)");
  auto run = [opt, higher]() {
    opt->design.finalize();
    const bool with_higher_order = higher->count() || std::filesystem::exists(opt->higher_order_tables);
    const codegen::LoadedDesignTables loaded =
        codegen::load_design_tables(opt->tables, with_higher_order ? opt->higher_order_tables : std::string());
    const codegen::LoadedTables& tables = loaded.tables;
    design::SeaState sea = opt->design.sea;
    sea.drift_m2_s5 = tables.drift_m2_s5;  // J as the tables' designs were scored
    const runtime::DesignTableView view = loaded.view();
    nlohmann::json j;
    j["sea_state"] = {{"omega_p_rad_s", sea.omega_p_rad_s}, {"amplitude_m", sea.amplitude_m}, {"sigma2", sea.sigma2},
                      {"drift_m2_s5", sea.drift_m2_s5}};
    unsigned status = 0;
    for (bool spectral : {false, true}) {
      if (spectral && !view.has_spectral()) break;
      for (Family f : all_families) {
        const auto looked_up = runtime::lookup_design(view, codegen::runtime_family(f), sea.omega_p_rad_s, sea.amplitude_m,
                                                      sea.sigma2, spectral);
        status |= looked_up.status;
        design::Design d = from_runtime(looked_up.design, f);
        design::evaluate_design(d, sea, opt->design.options);
        j["families"][(spectral ? "spectral_" : "") + std::string(json_name(f))] = codegen::to_json(d);
      }
    }
    std::string extra;
    if (loaded.higher_order) {
      const codegen::LoadedHigherOrder& t = *loaded.higher_order;
      const auto looked_up = runtime::lookup_design(view, runtime::FilterFamily::higher_order, sea.omega_p_rad_s,
                                                    sea.amplitude_m, sea.sigma2);
      const design::HigherOrderFilter f = sweep::filter_of(looked_up.design);
      const design::SpectralSea spectral = design::table_point_sea(sea, opt->design.options.lead_lag.jonswap_gamma);
      const design::SpectralError e = design::spectral_error(f.transfer_function(), spectral);
      j["higher_order"] = {{"order", f.order()},
                           {"gain", f.gain},
                           {"pole_omega_rad_s", f.pole_omega_rad_s},
                           {"pole_zeta", f.pole_zeta},
                           {"zero_c_rad_s", f.zero_c_rad_s},
                           {"zero_d_rad2_s2", f.zero_d_rad2_s2},
                           {"settling_scale_omega_c_rad_s", looked_up.design.omega_c_rad_s},
                           {"spectral_rms_m", e.ok ? std::sqrt(e.total_m2()) : NAN},
                           {"lookup", "nearest (ν, β) grid point, frequencies scaled by ωp"},
                           {"tables", t.generated}};
      if (opt->response) {
        const TransferFunction h = f.transfer_function();
        const std::vector<double> omega = log_spaced(0.01, 10.0, 300);
        nlohmann::json& r = j["higher_order"]["response"];
        r["omega_rad_s"] = omega;
        r["phase_deg"] = phase_unwrapped_deg(h, omega);
        for (double w : omega) {
          r["magnitude_db"].push_back(20.0 * std::log10(h.magnitude(w)));
          r["rel_error"].push_back(relative_error(h, w));
        }
      }
      std::ostringstream text;
      text << "higher order " << f.order() << " (nearest table point): spectral rms " << std::sqrt(e.total_m2())
           << " m on the point's JONSWAP sea; pole pairs (ω rad/s, ζ):";
      for (std::size_t k = 0; k < f.pole_omega_rad_s.size(); ++k) text << " (" << f.pole_omega_rad_s[k] << ", " << f.pole_zeta[k] << ")";
      extra = text.str() + "\n";
    }
    j["status"] = nlohmann::json::array();
    if (status == runtime::lookup_ok) j["status"].push_back("ok");
    if (status & runtime::omega_p_out_of_range) j["status"].push_back("omega_p_out_of_range");
    if (status & runtime::amplitude_out_of_range) j["status"].push_back("amplitude_out_of_range");
    if (status & runtime::sigma2_out_of_range) j["status"].push_back("sigma2_out_of_range");
    j["tables"] = tables.generated;
    std::cout << (opt->json ? j.dump(2) + "\n" : design_table(j) + extra + "status: " + j["status"].dump() + "\n");
    return 0;
  };
  return {app, run};
}

}  // namespace heavekit::cli
