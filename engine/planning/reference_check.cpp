#include "vsnet/planning/reference_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vsnet::planning {

namespace {

constexpr double kLimitSlack = 1e-6;  // relative: rounding in the reference's own acceleration

std::string at_time(const char* what, double t) {
  char text[64];
  std::snprintf(text, sizeof(text), "%s at t = %.3f s", what, t);
  return text;
}

// The stray [m per s^2 of chord]: sum_i a_i max_c reach(i, c) / 8, doubled
// for the self pairs; +inf when a joint has no finite acceleration limit.
double stray_per_h2(const ArmChecker& checker, const std::vector<JointLimits>& limits) {
  const ArmKinematics& kin = checker.kinematics();
  double sum = 0.0;
  for (int i = 0; i < kin.dof(); ++i) {
    double reach = 0.0;
    for (int c = 0; c < kin.capsule_count(); ++c) reach = std::max(reach, kin.reach(i, c));
    sum += limits[i].acceleration * reach;
  }
  return std::isfinite(sum) ? 2.0 * sum / 8.0 : sum;
}

struct Chords {
  ArmChecker& checker;
  const JointReference& reference;
  const std::vector<JointLimits>& limits;
  double margin, stray;
  Eigen::VectorXd dq, ddq;

  bool accelerations_kept(double t, Eigen::VectorXd& q) {
    reference.evaluate(t, q, dq, ddq);
    for (int i = 0; i < ddq.size(); ++i)
      if (!(std::abs(ddq[i]) <= limits[i].acceleration * (1.0 + kLimitSlack))) return false;
    return true;
  }
  // [ta, tb] certified, halving it up to `splits` times; `failed_at` where not
  bool certify(double ta, double tb, const Eigen::VectorXd& qa, const Eigen::VectorXd& qb, int splits,
               double& failed_at) {
    const double h = tb - ta;
    if (checker.motion_free(qa, qb, margin + stray * h * h)) return true;
    Eigen::VectorXd qm;
    const double tm = 0.5 * (ta + tb);
    if (splits == 0 || !accelerations_kept(tm, qm)) {
      failed_at = tm;
      return false;
    }
    return certify(ta, tm, qa, qm, splits - 1, failed_at) && certify(tm, tb, qm, qb, splits - 1, failed_at);
  }
};

}  // namespace

std::string uncertified_reference(ArmChecker& checker, const JointReference& reference,
                                  const std::vector<JointLimits>& limits, const ReferenceCheckOptions& options) {
  if (reference.parameter() != JointReference::Parameter::Time) return "the joint reference is not timed";
  const double stray = stray_per_h2(checker, limits);
  if (!std::isfinite(stray)) return "the joint reference cannot be certified: a joint has no acceleration limit";
  const double end = reference.end();
  // chords of at most first_stray off the reference (stray > 0 for any arm that moves)
  const double h_max = stray > 0.0 ? std::sqrt(options.first_stray / stray) : end;
  const int chords = std::max(1, static_cast<int>(std::ceil(end / h_max)));
  Chords check{checker, reference, limits, options.margin, stray, {}, {}};
  Eigen::VectorXd qa, qb;
  if (!check.accelerations_kept(0.0, qa)) return at_time("the joint reference exceeds an acceleration limit", 0.0);
  for (int k = 1; k <= chords; ++k) {
    const double ta = end * (k - 1) / chords, tb = end * k / chords;
    if (!check.accelerations_kept(tb, qb))
      return at_time("the joint reference exceeds an acceleration limit", tb);
    double failed_at = tb;
    if (!check.certify(ta, tb, qa, qb, options.splits, failed_at)) {
      Eigen::VectorXd q, dq, ddq;
      reference.evaluate(failed_at, q, dq, ddq);
      return at_time("the joint reference", failed_at) + " is not certified free (nearest " +
             checker.closest_pair(q) + ")";
    }
    qa = qb;
  }
  return "";
}

}  // namespace vsnet::planning
