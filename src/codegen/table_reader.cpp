#include "codegen/table_reader.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace heavekit::codegen {

runtime::DesignTableView LoadedTables::view() const {
  runtime::DesignTableView v;
  for (int k = 0; k < 3; ++k) v.grid.axes[k] = {axes[k].data(), axes[k].size(), log_spacing[k]};
  v.zeta = zeta;
  runtime::ColumnView* targets[10] = {&v.standard_omega_c_rad_s, &v.lead_lag_omega_c_rad_s, &v.lead_lag_v,
                                &v.lead_lag_w_rad_s, &v.zero_displacement_omega_c_rad_s, &v.zero_displacement_a_rad_s,
                                &v.pole_zero_omega_c_rad_s, &v.pole_zero_gain, &v.pole_zero_zero_rad_s,
                                &v.pole_zero_pole_rad_s};
  for (int i = 0; i < 10; ++i) *targets[i] = columns[i].data();
  if (!spectral_columns[0].empty())
    for (int i = 0; i < 10; ++i) v.spectral[i] = spectral_columns[i].data();
  return v;
}

LoadedTables load_tables(const std::string& text, const std::string& name) {
  LoadedTables t;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    t.generated = j.at("generated").get<std::string>();
    const char* axis_names[3] = {"omega_p_rad_s", "amplitude_m", "sigma2_m2_s3"};
    for (int k = 0; k < 3; ++k) {
      t.axes[k] = j.at("axes").at(axis_names[k]).get<std::vector<double>>();
      t.log_spacing[k] = j.at("axes").at("spacing").at(k) == "log";
    }
    t.zeta = j.at("zeta").get<double>();
    t.drift_m2_s5 = j.at("sensor").at("drift_m2_s5").get<double>();
    const std::pair<const char*, const char*> fields[10] = {
        {"standard", "omega_c_rad_s"}, {"lead_lag", "omega_c_rad_s"},  {"lead_lag", "v"},
        {"lead_lag", "w"},             {"zero_displacement", "omega_c_rad_s"}, {"zero_displacement", "a"},
        {"pole_zero", "omega_c_rad_s"}, {"pole_zero", "gain"},         {"pole_zero", "zero"},
        {"pole_zero", "pole"}};
    for (const auto& point : j.at("points")) {
      const auto& families = point.at("families");
      for (int i = 0; i < 10; ++i) t.columns[i].push_back(families.at(fields[i].first).at(fields[i].second).get<double>());
      if (families.contains("spectral_pole_zero"))
        for (int i = 0; i < 10; ++i)
          t.spectral_columns[i].push_back(families.at(std::string("spectral_") + fields[i].first).at(fields[i].second).get<double>());
    }
    if (!t.spectral_columns[0].empty() && t.spectral_columns[0].size() != t.columns[0].size())
      throw std::invalid_argument(name + ": the spectral variants are missing at some points");
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(name + ": not a heavekit table file: " + e.what());
  }
  if (t.columns[0].size() != t.axes[0].size() * t.axes[1].size() * t.axes[2].size())
    throw std::invalid_argument(name + ": the number of points does not match the axes");
  return t;
}

}  // namespace heavekit::codegen
