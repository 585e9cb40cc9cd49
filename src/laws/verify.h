#pragma once
// heavekit verify: every closed form of the paper against its numeric counterpart.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace heavekit::laws {

struct VerifyOptions {
  double tolerance = 1e-6;  // relative, for the verdicts
  double ratio_min = 0.01;  // ωc/ωp range for the pointwise identities
  double ratio_max = 0.9;
  int ratio_count = 30;
  double omega_p_min_rad_s = 0.2;
  double omega_p_max_rad_s = 2.0;
  int omega_p_count = 5;
  std::vector<double> amplitudes_m{0.1, 0.5, 2.0, 8.0};
  std::vector<double> sigma2{1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2};
  std::vector<double> drift{1e-11, 1e-9, 1e-7};  // q = qb + Δb²/T [(m/s²)²/s] for the extended laws
  double jonswap_gamma = 3.3;  // for the error scale factor R
  std::optional<double> error_scale_factor;  // the user's R for (21), (22); computed when empty
  // Empty when valid, else a message naming the field and the value.
  std::string validate() const;
};

enum class CheckKind {
  exact,      // the closed form claims equality with its counterpart
  asymptote,  // claims equality in the limit ωc/ωp → 0
  claim       // a statement of the text, with its own stated criterion
};
const char* to_string(CheckKind k);

struct Check {
  std::string equation;  // the paper's number, "7" ... "29"
  std::string quantity;
  std::string compared_with;
  CheckKind kind = CheckKind::exact;
  double max_rel_error = 0.0;
  double tolerance = 0.0;  // the one this verdict used
  std::map<std::string, double> where;  // grid point of the largest deviation
  bool agree = false;
  std::string reason;                       // why, for every disagree; a note otherwise
  std::optional<double> holds_below_ratio;  // asymptotes: within tolerance for ωc/ωp below this
  std::optional<double> convergence_order;  // asymptotes: deviation ∝ (ωc/ωp)^order
  std::vector<std::pair<double, double>> deviations;  // every point: (ωc/ωp, relative error), by ratio
};

struct FilterProperty {
  std::string filter;
  std::string law;
  bool stable = true;
  bool minimum_phase = true;
  std::string note;
};

struct VerifyReport {
  double tolerance = 0.0;
  std::vector<Check> checks;
  std::vector<FilterProperty> properties;
};

VerifyReport verify_laws(const VerifyOptions& options);

namespace detail {
// The grids and verdict rules shared by the per-family verifications.
struct RatioPoint {
  double ratio, omega_p, omega_c;
};
struct SeaPoint {
  double omega_p, amplitude, sigma2;
};
std::vector<RatioPoint> ratio_grid(const VerifyOptions& o);
std::vector<SeaPoint> sea_grid(const VerifyOptions& o);

// Collects deviations and produces one Check with its verdict.
class CheckBuilder {
 public:
  CheckBuilder(std::string equation, std::string quantity, std::string compared_with, CheckKind kind);
  // ratio = ωc/ωp at that point (for asymptote verdicts)
  void add(double rel_error, double ratio, std::map<std::string, double> where);
  Check finish(double tolerance, const std::string& reason_if_disagree, const std::string& note = "") const;

 private:
  Check check_;
  std::vector<std::pair<double, double>> ratio_and_error_;
};

double rel_error(double value, double reference);
std::map<std::string, double> where_ratio(const RatioPoint& p);
std::map<std::string, double> where_sea(const SeaPoint& p, double ratio);

void verify_standard(const VerifyOptions& o, VerifyReport& report);
void verify_lead_lag(const VerifyOptions& o, VerifyReport& report);
void verify_zero_displacement(const VerifyOptions& o, VerifyReport& report);
void verify_drift(const VerifyOptions& o, VerifyReport& report);
}  // namespace detail

}  // namespace heavekit::laws
