#include "sweep/config.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "io/sha256.h"

namespace heavekit::sweep {

std::vector<double> Axis::values() const {
  std::vector<double> out;
  for (int i = 0; i < count; ++i) {
    const double t = count == 1 ? 0.0 : double(i) / (count - 1);
    out.push_back(log_spacing ? std::exp(std::log(min) + t * (std::log(max) - std::log(min))) : min + t * (max - min));
  }
  if (count > 1) {  // exactly the configured edges
    out.front() = min;
    out.back() = max;
  }
  return out;
}

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& field, const std::string& problem) {
  throw std::invalid_argument("config: " + field + ": " + problem);
}

void only_keys(const json& j, const std::string& where, std::set<std::string> allowed) {
  if (!j.is_object()) fail(where, "must be an object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!allowed.count(it.key())) fail(where + "." + it.key(), "unknown field");
}

const json& required(const json& j, const std::string& where, const std::string& key) {
  if (!j.contains(key)) fail(where + "." + key, "missing");
  return j.at(key);
}

double number(const json& j, const std::string& field) {
  if (!j.is_number()) fail(field, "must be a number, got " + j.dump());
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(field, "must be finite");
  return v;
}

int integer(const json& j, const std::string& field) {
  if (!j.is_number_integer()) fail(field, "must be an integer, got " + j.dump());
  return j.get<int>();
}

template <class T, class Get>
void optional(const json& parent, const std::string& where, const char* key, T& target, Get get) {
  if (parent.contains(key)) target = get(parent.at(key), where + "." + key);
}

void file_name(const json& parent, const std::string& where, const char* key, std::string& target) {
  if (!parent.contains(key)) return;
  const std::string field = where + "." + key;
  if (!parent[key].is_string()) fail(field, "must be a string");
  target = parent[key].get<std::string>();
  if (target.empty() || target.find('/') != std::string::npos || target[0] == '.')
    fail(field, "must be a plain file name (no folders), got \"" + target + "\"");
}

Axis parse_axis(const json& axes, const std::string& name, double lowest, double highest) {
  const std::string where = "axes." + name;
  const json& a = required(axes, "axes", name);
  only_keys(a, where, {"min", "max", "count", "spacing"});
  Axis axis;
  axis.name = name;
  axis.min = number(required(a, where, "min"), where + ".min");
  axis.max = number(required(a, where, "max"), where + ".max");
  axis.count = integer(required(a, where, "count"), where + ".count");
  const json& spacing = required(a, where, "spacing");
  if (!spacing.is_string() || (spacing != "log" && spacing != "linear"))
    fail(where + ".spacing", "must be \"log\" or \"linear\", got " + spacing.dump());
  axis.log_spacing = spacing == "log";
  std::ostringstream range;
  range << "must be in [" << lowest << ", " << highest << "], got ";
  if (!(axis.min > 0 && axis.min >= lowest && axis.min <= highest)) fail(where + ".min", range.str() + std::to_string(axis.min));
  if (!(axis.max >= lowest && axis.max <= highest)) fail(where + ".max", range.str() + std::to_string(axis.max));
  if (axis.count < 1 || axis.count > 200) fail(where + ".count", "must be in [1, 200], got " + std::to_string(axis.count));
  if (axis.count == 1 ? axis.max != axis.min : !(axis.max > axis.min))
    fail(where, "range is empty or reversed (min " + std::to_string(axis.min) + ", max " + std::to_string(axis.max) + ")");
  return axis;
}

}  // namespace

SweepConfig parse_config(const std::string& text, const std::string& source_name) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers beyond double
    throw std::invalid_argument("config: not valid JSON: " + std::string(e.what()));
  }
  only_keys(j, "(top level)", {"axes", "cost", "sensor", "constraints", "solver", "lead_lag", "output", "interpolation_samples", "higher_order", "comment"});
  SweepConfig c;
  const json& axes = required(j, "(top level)", "axes");
  only_keys(axes, "axes", {"omega_p_rad_s", "amplitude_m", "sigma2_m2_s3"});
  c.omega_p = parse_axis(axes, "omega_p_rad_s", 1e-3, 100.0);
  c.amplitude = parse_axis(axes, "amplitude_m", 1e-4, 100.0);
  c.sigma2 = parse_axis(axes, "sigma2_m2_s3", 1e-14, 10.0);
  if (c.point_count() > 200000) fail("axes", "the grid has " + std::to_string(c.point_count()) + " points, more than 200000");

  auto& d = c.design;
  if (j.contains("cost")) {
    const json& k = j["cost"];
    only_keys(k, "cost", {"weights", "frequency_ratios", "error_power"});
    auto list = [&](const char* key, std::size_t n, double* out) {
      if (!k.contains(key)) return;
      const json& v = k[key];
      const std::string field = std::string("cost.") + key;
      if (!v.is_array() || v.size() != n) fail(field, "must be an array of " + std::to_string(n) + " numbers");
      for (std::size_t i = 0; i < n; ++i) out[i] = number(v[i], field + "[" + std::to_string(i) + "]");
    };
    list("weights", 3, d.cost.weights.data());
    list("frequency_ratios", 2, d.cost.frequency_ratios.data());
    optional(k, "cost", "error_power", d.cost.error_power, integer);
  }
  if (j.contains("sensor")) {
    const json& k = j["sensor"];
    only_keys(k, "sensor", {"bias_random_walk_m2_s5", "bias_step_m_s2", "bias_step_window_s", "comment"});
    optional(k, "sensor", "bias_random_walk_m2_s5", d.sensor.bias_random_walk_m2_s5, number);
    optional(k, "sensor", "bias_step_m_s2", d.sensor.bias_step_m_s2, number);
    optional(k, "sensor", "bias_step_window_s", d.sensor.bias_step_window_s, number);
  }
  if (j.contains("constraints")) {
    const json& k = j["constraints"];
    only_keys(k, "constraints", {"omega_c_ratio_min", "omega_c_ratio_max", "gain_min", "gain_max", "zero_ratio_min",
                                 "zero_ratio_max", "pole_ratio_min", "pole_ratio_max", "band_gain_min", "settling_max_s"});
    auto& s = d.constraints;
    optional(k, "constraints", "omega_c_ratio_min", s.omega_c_ratio_min, number);
    optional(k, "constraints", "omega_c_ratio_max", s.omega_c_ratio_max, number);
    optional(k, "constraints", "gain_min", s.gain_min, number);
    optional(k, "constraints", "gain_max", s.gain_max, number);
    optional(k, "constraints", "zero_ratio_min", s.zero_ratio_min, number);
    optional(k, "constraints", "zero_ratio_max", s.zero_ratio_max, number);
    optional(k, "constraints", "pole_ratio_min", s.pole_ratio_min, number);
    optional(k, "constraints", "pole_ratio_max", s.pole_ratio_max, number);
    optional(k, "constraints", "band_gain_min", s.band_gain_min, number);
    if (k.contains("settling_max_s") && !k["settling_max_s"].is_null())
      s.settling_max_s = number(k["settling_max_s"], "constraints.settling_max_s");
  }
  if (j.contains("solver")) {
    const json& k = j["solver"];
    only_keys(k, "solver", {"local_algorithm", "starts", "max_evaluations", "relative_tolerance"});
    if (k.contains("local_algorithm")) {
      if (!k["local_algorithm"].is_string()) fail("solver.local_algorithm", "must be a string");
      d.solver.local_algorithm = k["local_algorithm"].get<std::string>();
    }
    optional(k, "solver", "starts", d.solver.starts, integer);
    optional(k, "solver", "max_evaluations", d.solver.max_evaluations, integer);
    optional(k, "solver", "relative_tolerance", d.solver.relative_tolerance, number);
  }
  if (j.contains("lead_lag")) {
    const json& k = j["lead_lag"];
    only_keys(k, "lead_lag", {"error_scale_factor", "jonswap_gamma"});
    if (k.contains("error_scale_factor") && !k["error_scale_factor"].is_null())
      d.lead_lag.error_scale_factor = number(k["error_scale_factor"], "lead_lag.error_scale_factor");
    optional(k, "lead_lag", "jonswap_gamma", d.lead_lag.jonswap_gamma, number);
  }
  if (j.contains("output")) {
    const json& k = j["output"];
    only_keys(k, "output", {"header", "json", "families", "spectral", "precision", "comment"});
    file_name(k, "output", "header", c.output.header);
    file_name(k, "output", "json", c.output.json);
    if (k.contains("families")) {
      const json& f = k["families"];
      if (!f.is_array() || f.empty()) fail("output.families", "must be a non-empty array of family names, got " + f.dump());
      OutputNames& o = c.output;
      o.standard = o.lead_lag = o.zero_displacement = o.pole_zero = false;
      for (const json& name : f) {
        bool* flag = !name.is_string() ? nullptr
                     : name == "standard" ? &o.standard
                     : name == "lead_lag" ? &o.lead_lag
                     : name == "zero_displacement" ? &o.zero_displacement
                     : name == "pole_zero" ? &o.pole_zero
                     : nullptr;
        if (!flag) fail("output.families", "unknown family " + name.dump() + " (standard, lead_lag, zero_displacement, pole_zero)");
        if (*flag) fail("output.families", "family " + name.dump() + " named twice");
        *flag = true;
      }
    }
    if (k.contains("spectral")) {
      if (!k["spectral"].is_boolean()) fail("output.spectral", "must be true or false, got " + k["spectral"].dump());
      c.output.spectral = k["spectral"].get<bool>();
    }
    if (k.contains("precision")) {
      const json& p = k["precision"];
      if (p != "double" && p != "float") fail("output.precision", "must be \"double\" or \"float\", got " + p.dump());
      c.output.float_constants = p == "float";
    }
    if (c.output.header == c.output.json) fail("output", "header and json must differ");
  }
  if (j.contains("higher_order")) {
    const json& k = j["higher_order"];
    only_keys(k, "higher_order", {"order", "points_per_decade", "error_gain_max", "interpolation_samples", "header", "json", "comment"});
    HigherOrderSection h;
    optional(k, "higher_order", "order", h.order, integer);
    if (h.order != 6 && h.order != 8 && h.order != 10) fail("higher_order.order", "must be 6, 8 or 10, got " + std::to_string(h.order));
    optional(k, "higher_order", "points_per_decade", h.points_per_decade, number);
    if (!(h.points_per_decade >= 0.5 && h.points_per_decade <= 10))
      fail("higher_order.points_per_decade", "must be in [0.5, 10], got " + std::to_string(h.points_per_decade));
    optional(k, "higher_order", "error_gain_max", h.error_gain_max, number);
    if (!(h.error_gain_max >= 1.0 && h.error_gain_max <= 100.0))
      fail("higher_order.error_gain_max", "must be in [1, 100], got " + std::to_string(h.error_gain_max));
    optional(k, "higher_order", "interpolation_samples", h.interpolation_samples, integer);
    if (h.interpolation_samples < 0 || h.interpolation_samples > 10000)
      fail("higher_order.interpolation_samples", "must be in [0, 10000], got " + std::to_string(h.interpolation_samples));
    file_name(k, "higher_order", "header", h.header);
    file_name(k, "higher_order", "json", h.json);
    if (h.header == h.json) fail("higher_order", "header and json must differ");
    c.higher_order = h;
  }
  optional(j, "", "interpolation_samples", c.interpolation_samples, integer);
  if (c.interpolation_samples < 0 || c.interpolation_samples > 100000)
    fail("interpolation_samples", "must be in [0, 100000], got " + std::to_string(c.interpolation_samples));
  if (const std::string m = d.validate(); !m.empty()) throw std::invalid_argument("config: " + m);
  c.source_sha256 = io::sha256_hex(text);
  c.source_name = source_name;
  return c;
}

}  // namespace heavekit::sweep
