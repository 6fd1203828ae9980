// fit/fit_report: FitReport's one-line brief and FitProfile's sum.
#include "funcvol/fit/fit_report.h"

#include <sstream>

namespace funcvol {

void FitProfile::add_work(const FitProfile& o) {
  lm_fits += o.lm_fits;
  lm_iterations += o.lm_iterations;
  lm_points += o.lm_points;
  seconds_single += o.seconds_single;
  seconds_add += o.seconds_add;
  seconds_joint_gather += o.seconds_joint_gather;
  seconds_joint_lm += o.seconds_joint_lm;
  seconds_joint_apply += o.seconds_joint_apply;
  seconds_prune += o.seconds_prune;
}

std::string FitReport::brief() const {
  std::ostringstream s;
  s << (status == FitStatus::Converged ? "converged" : "FUNCTION CAP HIT, e_th not met") << ": "
    << functions << " functions (" << spikes << " one-point), e_max " << residual_max << ", "
    << seconds << " s";
  return s.str();
}

}  // namespace funcvol
