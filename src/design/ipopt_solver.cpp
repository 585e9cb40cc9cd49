#include "design/ipopt_solver.h"

#include <Eigen/Core>
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <unsupported/Eigen/AutoDiff>


namespace heavekit::design {
namespace {

using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 4, 1>>;
using Ipopt::Index;
using Ipopt::Number;

class PoleZeroNlp : public Ipopt::TNLP {
 public:
  PoleZeroNlp(const SeaState& sea, const DesignOptions& options, PoleZeroVariables start, double scale)
      : sea_(sea), options_(options), start_(start), scale_(scale) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = 4;
    m = 1;  // the in-band gain constraint
    nnz_jac = 4;
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    g_l[0] = -1e19;
    g_u[0] = 0.0;
    PoleZeroVariables lo, hi;
    variable_bounds(options_.constraints, lo, hi);
    std::copy(lo.begin(), lo.end(), x_l);
    std::copy(hi.begin(), hi.end(), x_u);
    return true;
  }
  bool get_starting_point(Index, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    std::copy(start_.begin(), start_.end(), x);
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    double J = 0.0;
    if (!pole_zero_cost(x, sea_, options_.cost, options_.zeta, J)) return false;
    f = J / scale_;
    return true;
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* g) override {
    AD u[4];
    for (int i = 0; i < 4; ++i) u[i] = AD(x[i], 4, i);
    AD J;
    if (!pole_zero_cost(u, sea_, options_.cost, options_.zeta, J)) return false;
    for (int i = 0; i < 4; ++i) g[i] = J.derivatives()(i) / scale_;
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    g[0] = band_gain_constraint(x, options_.constraints.band_gain_min, nullptr);
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* rows, Index* cols, Number* values) override {
    if (!values) {
      for (Index i = 0; i < 4; ++i) {
        rows[i] = 0;
        cols[i] = i;
      }
      return true;
    }
    band_gain_constraint(x, options_.constraints.band_gain_min, values);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    std::copy(x, x + 4, solution_.begin());
    objective_ = obj * scale_;
  }

  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
  PoleZeroVariables solution_{};
  double objective_ = INFINITY;

 private:
  SeaState sea_;
  DesignOptions options_;
  PoleZeroVariables start_;
  double scale_;
};

}  // namespace

IpoptResult solve_pole_zero_ipopt(const SeaState& sea, const DesignOptions& options) {
  // Debian's Ipopt uses the sequential MUMPS, which is not thread-safe: one solve at a time.
  static std::mutex ipopt_mutex;
  std::lock_guard<std::mutex> lock(ipopt_mutex);
  PoleZeroVariables lo, hi;
  variable_bounds(options.constraints, lo, hi);
  // Ipopt is serialized, so it gets three starts: the standard filter moved off the flat
  // z = p manifold (an interior-point method stalls on it), and the first two Halton points.
  std::vector<PoleZeroVariables> starts = global_starts(sea, options, nullptr);
  starts.resize(std::min<std::size_t>(starts.size(), 3));
  starts[0][2] = -2.0;
  starts[0][3] = -0.5;
  const double scale = std::max(standard_reference_cost(sea, options), 1e-300);
  IpoptResult best;
  best.J = INFINITY;
  for (PoleZeroVariables s : starts) {
    for (int i = 0; i < 4; ++i) s[i] = std::clamp(s[i], lo[i] + 1e-9 * (hi[i] - lo[i]), hi[i] - 1e-9 * (hi[i] - lo[i]));
    Ipopt::SmartPtr<PoleZeroNlp> nlp = new PoleZeroNlp(sea, options, s, scale);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("hessian_approximation", "limited-memory");
    app->Options()->SetNumericValue("tol", 1e-10);
    app->Options()->SetIntegerValue("max_iter", 500);
    if (app->Initialize() != Ipopt::Solve_Succeeded) continue;
    const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
    if (nlp->objective_ < best.J) {
      best.J = nlp->objective_;
      best.variables = nlp->solution_;
      best.status = (status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level)
                        ? "ok"
                        : "ipopt_status_" + std::to_string(static_cast<int>(status));
      best.iterations = Ipopt::IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
    }
  }
  return best;
}

}  // namespace heavekit::design
