#ifndef SOFTDOB_BENCHMARKS_REPRODUCE_POLE_CONTACTS_H_
#define SOFTDOB_BENCHMARKS_REPRODUCE_POLE_CONTACTS_H_

// The true contacts of a PCC twin pole run, shared by the detect and twin claim groups so
// that both score their pushes by one rule.

#include <vector>

#include "benchmarks/reproduce/claim_util.h"
#include "estimation/evaluation.h"
#include "estimation/twin_scenarios.h"
#include "problems/twin.h"

namespace softdob::reproduce {

// [N] true ||f_ext|| above which a pole touches the body.
inline constexpr double kPoleOnsetForce = 0.01;

// The pushes of a pole set as the evaluation protocol's true contacts (evaluation.h): a
// push's contact spans its first and last sample with true ||f_ext|| > kPoleOnsetForce
// inside its approach-to-retraction window, at the middle of the pushed segment (s = 0.5,
// the detect group's calibration point), force the mean over the contact's middle half. A
// push that never touched gives no contact; push_of[i] is contact i's push.
inline std::vector<TrueContact> PushContacts(const TwinLog& log, const std::vector<PoleEvent>& pushes,
                                             std::vector<int>* push_of) {
  std::vector<TrueContact> contacts;
  push_of->clear();
  for (size_t e = 0; e < pushes.size(); ++e) {
    Eigen::Index k_on = -1, k_off = -1;
    for (Eigen::Index k = RowAt(log.t, pushes[e].t_start); k <= RowAt(log.t, pushes[e].t_end); ++k) {
      if (log.f_ext.row(k).norm() <= kPoleOnsetForce) continue;
      if (k_on < 0) k_on = k;
      k_off = k;
    }
    if (k_on < 0) continue;
    TrueContact c;
    c.t_on = log.t[k_on];
    c.t_off = log.t[k_off];
    c.segment = pushes[e].segment;
    c.s = 0.5;
    const Eigen::Index a = k_on + (k_off - k_on) / 4, b = k_off - (k_off - k_on) / 4;
    c.force = log.f_ext.middleRows(a, b - a + 1).colwise().mean().transpose();
    c.kind = "pole";
    contacts.push_back(c);
    push_of->push_back(static_cast<int>(e));
  }
  return contacts;
}

}  // namespace softdob::reproduce

#endif  // SOFTDOB_BENCHMARKS_REPRODUCE_POLE_CONTACTS_H_
