#include "engine/sim/two_stage_minimise.h"

#include <nlopt.hpp>
#include <string>

namespace bdx {

Status TwoStageMinimise(const std::function<double(const double*)>& cost,
                        const std::vector<double>& lower, const std::vector<double>& upper,
                        const std::vector<double>& x0, double f0, const int* evaluations,
                        const TwoStageOptions& options, TwoStageResult* out) {
  *out = TwoStageResult{};
  out->x = x0;
  out->f = f0;
  const unsigned n = static_cast<unsigned>(x0.size());
  // NLopt takes a C callback: it reaches `cost` through this.
  auto trampoline = [](const std::vector<double>& p, std::vector<double>& /*grad*/, void* data) {
    return (*static_cast<const std::function<double(const double*)>*>(data))(p.data());
  };
  void* data = const_cast<std::function<double(const double*)>*>(&cost);
  try {
    if (options.global_evaluations > 0) {
      nlopt::opt global(nlopt::GN_DIRECT_L, n);
      global.set_lower_bounds(lower);
      global.set_upper_bounds(upper);
      global.set_maxeval(options.global_evaluations);
      global.set_min_objective(static_cast<nlopt::vfunc>(trampoline), data);
      std::vector<double> g = out->x;
      double fg = 0;
      const int before = *evaluations;
      global.optimize(g, fg);
      out->global_evaluations = *evaluations - before;
      if (fg < out->f) out->f = fg, out->x = g, out->moved = true;
    }
    if (options.local_max_evaluations > 0) {
      nlopt::opt local(nlopt::LN_BOBYQA, n);
      local.set_lower_bounds(lower);
      local.set_upper_bounds(upper);
      local.set_maxeval(options.local_max_evaluations);
      local.set_xtol_abs(options.local_xtol_abs);
      if (options.local_ftol_rel > 0) local.set_ftol_rel(options.local_ftol_rel);
      local.set_initial_step(options.local_initial_step);
      local.set_min_objective(static_cast<nlopt::vfunc>(trampoline), data);
      std::vector<double> l = out->x;
      double fl = 0;
      const int before = *evaluations;
      const nlopt::result res = local.optimize(l, fl);
      out->local_evaluations = *evaluations - before;
      // Any stop but the evaluation cap: its tolerances (BOBYQA reports its trust region's
      // final radius as plain SUCCESS).
      out->local_converged =
          res > 0 && res != nlopt::MAXEVAL_REACHED && res != nlopt::MAXTIME_REACHED;
      if (fl < out->f) out->f = fl, out->x = l, out->moved = true;
    }
  } catch (const std::exception& e) {
    return Status::Internal(std::string("NLopt: ") + e.what());
  }
  return Status::Ok();
}

}  // namespace bdx
