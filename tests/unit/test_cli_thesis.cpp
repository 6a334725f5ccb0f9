// The thesis's chapter 5 (and appendix B) as checked outcomes: every
// scenario of assets/scenarios/thesis/ run by the built vsnet executable,
// the way scripts/reproduce runs them, and the outcome the thesis reports
// checked on result.json, trace.csv, path.csv and curve.csv.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <tuple>
#include <vector>

#include "cli_harness.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/runner/json_reader.h"
#include "vsnet/runner/map_setup.h"
#include "vsnet/runner/world_setup.h"
#include "vsnet/scenario/scenario.h"

using namespace cli_harness;

namespace {

const std::string kThesis = kSource + "/assets/scenarios/thesis/";

/// A CSV file with a header: column name -> values.
std::map<std::string, std::vector<double>> read_csv(const fs::path& path) {
  std::map<std::string, std::vector<double>> cols;
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> names;
  if (!std::getline(in, line)) return cols;
  std::stringstream hs(line);
  for (std::string name; std::getline(hs, name, ',');) {
    name.erase(0, name.find_first_not_of(' '));
    names.push_back(name);
  }
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string cell;
    for (std::size_t i = 0; i < names.size() && std::getline(ls, cell, ','); ++i)
      cols[names[i]].push_back(cell.empty() ? std::nan("") : std::stod(cell));
  }
  return cols;
}

std::vector<Eigen::Vector3d> points(const std::map<std::string, std::vector<double>>& csv) {
  std::vector<Eigen::Vector3d> p;
  for (std::size_t i = 0; i < csv.at("x").size(); ++i) p.emplace_back(csv.at("x")[i], csv.at("y")[i], csv.at("z")[i]);
  return p;
}

double distance_to(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& curve) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& c : curve) best = std::min(best, (c - p).norm());
  return best;
}

/// `vsnet compare FILES --variants V --jobs 2`; the case folder of each scenario/variant.
fs::path compare(const std::string& test, const std::string& files, const std::string& variants) {
  const fs::path out = temp_dir("thesis_" + test);
  const Outcome o = run_vsnet("compare " + files + " --variants " + variants + " --jobs 2 --out " + out.string());
  EXPECT_TRUE(o.code == 0 || o.code == 1) << o.out << o.err;
  return out;
}

vsnet::FlatJson result(const fs::path& case_dir) { return vsnet::read_flat_json((case_dir / "result.json").string()); }

void expect_clean_success(const vsnet::FlatJson& r, const std::string& what) {
  EXPECT_EQ(text(r, "status"), "reached") << what << ": " << text(r, "message");
  EXPECT_EQ(text(r, "success"), "true") << what;
  EXPECT_EQ(text(r, "collision_free"), "true") << what;
  for (const char* kind : {"position", "velocity", "acceleration", "jerk"})
    EXPECT_EQ(number(r, std::string("limit_violations.") + kind), 0) << what << ": " << kind;
}

}  // namespace

// 5.1: the same task with and without the obstacles of Figure 5.2's cell in
// front of the robot. Both reach the goal without contact; the 5.1.1 curve
// runs through the 5.1.2 obstacles (the hand would hit them), and the 5.1.2
// curve leaves it exactly there, keeping the planner's clearance.
TEST(Thesis, S5_1_ObstaclesMoveThePathAndBothRunsAreCollisionFree) {
  const fs::path out = compare("5_1", kThesis + "5_1_1_no_obstacles.yaml " + kThesis + "5_1_2_obstacles.yaml", "base");
  const fs::path c1 = out / "thesis_5_1_1_no_obstacles" / "base", c2 = out / "thesis_5_1_2_obstacles" / "base";
  expect_clean_success(result(c1), "5.1.1");
  expect_clean_success(result(c2), "5.1.2");

  const auto curve1 = points(read_csv(c1 / "curve.csv")), curve2 = points(read_csv(c2 / "curve.csv"));
  ASSERT_GT(curve1.size(), 10u);
  ASSERT_GT(curve2.size(), 10u);
  EXPECT_LT((curve1.front() - curve2.front()).norm(), 1e-3) << "same start";
  EXPECT_LT((curve1.back() - curve2.back()).norm(), 1e-3) << "same goal";

  // the distance fields the planner saw
  const auto s1 = vsnet::load_scenario(kThesis + "5_1_1_no_obstacles.yaml");
  const auto s2 = vsnet::load_scenario(kThesis + "5_1_2_obstacles.yaml");
  const auto f1 = vsnet::build_distance_field(s1, vsnet::build_obstacles(s1));
  const auto f2 = vsnet::build_distance_field(s2, vsnet::build_obstacles(s2));
  constexpr double kHand = 0.09;  // [m] the hand's half-width: closer, it touches
  double min11 = 1e9, min12 = 1e9, min22 = 1e9, max_shift = 0, min_shift = 1e9;
  int blocked = 0;
  for (const auto& p : curve1) {
    min11 = std::min(min11, f1.distance(p));
    const double d = f2.distance(p);
    min12 = std::min(min12, d);
    if (d < kHand) {  // where the 5.1.2 obstacles are
      ++blocked;
      const double shift = distance_to(p, curve2);
      max_shift = std::max(max_shift, shift);
      min_shift = std::min(min_shift, shift);
    }
  }
  for (const auto& p : curve2) min22 = std::min(min22, f2.distance(p));
  EXPECT_GE(min11, kHand) << "the 5.1.1 curve keeps clear of its own cell";
  EXPECT_LT(min12, 0.03) << "the 5.1.1 curve runs through the 5.1.2 obstacles";
  EXPECT_GE(min22, kHand) << "the 5.1.2 curve keeps clear of them";
  EXPECT_GT(blocked, 5);
  EXPECT_GT(min_shift, 0.02) << "every blocked point of 5.1.1 is off the 5.1.2 curve";
  EXPECT_GT(max_shift, 0.08);
}

// 5.2: from a start 0.16 rad from joint 2's limit (joint 5 0.3 rad from
// its), the joint term drives joint 2 away first: the cross-track error
// peaks early and is neutralised within 3 s (thesis: within 2.5 s). Without
// the term the early peak is gone: it is the joint term's (Figure 5.12 b).
TEST(Thesis, S5_2_CumbersomeStartCrossTrackPeaksEarlyAndFallsBelow1cmWithin3s) {
  const fs::path out = compare("5_2", kThesis + "5_2_cumbersome_start.yaml", "base,no_joint_term");
  const fs::path base = out / "thesis_5_2_cumbersome_start" / "base";
  const auto r = result(base);
  expect_clean_success(r, "5.2");
  const auto trace = read_csv(base / "trace.csv");
  const auto& t = trace.at("t");
  const auto& ct = trace.at("cross_track_m");
  ASSERT_EQ(t.size(), ct.size());
  const std::size_t peak = std::max_element(ct.begin(), ct.end()) - ct.begin();
  EXPECT_LT(t[peak], 1.0) << "the peak comes early";
  EXPECT_GT(ct[peak], 0.03) << "a noticeable deviation (thesis: almost 14 cm)";
  double late = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= 3.0) late = std::max(late, ct[i]);
  EXPECT_LT(late, 0.01) << "below 1 cm from 3 s on";
  EXPECT_GT(t.back(), 3.0);

  const auto without = result(out / "thesis_5_2_cumbersome_start" / "no_joint_term");
  EXPECT_LT(number(without, "cross_track_error_m.max"), ct[peak] / 5) << "the early peak is the joint term's";
}

// 5.3: the same curve at v_max 0.15 and 0.3 m/s: the faster run leaves the
// curve further, in the high-curvature section of a via point.
TEST(Thesis, S5_3_FasterRunHasTheLargerCrossTrackAtHighCurvature) {
  const fs::path out = compare("5_3", kThesis + "5_3_speed.yaml", "v015,v030");
  const fs::path slow = out / "thesis_5_3_speed" / "v015", fast = out / "thesis_5_3_speed" / "v030";
  const auto rs = result(slow), rf = result(fast);
  expect_clean_success(rs, "v015");
  expect_clean_success(rf, "v030");
  EXPECT_LT(number(rf, "time_to_goal_s"), number(rs, "time_to_goal_s"));
  EXPECT_GT(number(rf, "cross_track_error_m.max"), number(rs, "cross_track_error_m.max"));

  // the fast run's peak lies where the curve bends sharply (> 30 1/m within 3 cm)
  const auto curve = read_csv(fast / "curve.csv");
  const auto pts = points(curve);
  const auto& s = curve.at("s");
  const auto trace = read_csv(fast / "trace.csv");
  const auto& ct = trace.at("cross_track_m");
  const std::size_t peak = std::max_element(ct.begin(), ct.end()) - ct.begin();
  const double s_peak = trace.at("s_star")[peak];
  double bend = 0;
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
    if (std::abs(s[i] - s_peak) > 0.03 || curve.at("task")[i - 1] != curve.at("task")[i + 1]) continue;
    const Eigen::Vector3d t0 = (pts[i] - pts[i - 1]) / (s[i] - s[i - 1]), t1 = (pts[i + 1] - pts[i]) / (s[i + 1] - s[i]);
    bend = std::max(bend, (t1 - t0).norm() / (0.5 * (s[i + 1] - s[i - 1])));
  }
  EXPECT_GT(bend, 30.0) << "curvature near s* = " << s_peak;
}

// 5.4.1, 5.4.2, B.1 and the joint-7 pair in place of B.2: without the joint term the run stops at the named
// joint's limit; with it the goal is reached with no violation.
TEST(Thesis, S5_4_JointTermPairsFailWithoutTheTermAtTheNamedJointAndSucceedWithIt) {
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"5_4_1_j1_negative", "joint 1"}, {"5_4_2_j1_positive", "joint 1"}, {"b_1_j3_positive", "joint 3"},
      {"b_2_j7_positive", "joint 7"}};
  std::string files;
  for (const auto& [file, joint] : pairs) files += " " + kThesis + file + ".yaml";
  const fs::path out = compare("5_4", files, "with_joint_term,no_joint_term");
  for (const auto& [file, joint] : pairs) {
    const fs::path dir = out / ("thesis_" + file);
    const auto with = result(dir / "with_joint_term"), without = result(dir / "no_joint_term");
    expect_clean_success(with, file + " with_joint_term");
    const std::string status = text(without, "status"), message = text(without, "message");
    EXPECT_TRUE(status == "limit_violation" || status == "controller_failed") << file << ": " << status;
    EXPECT_NE(message.find(joint + " "), std::string::npos) << file << ": " << message;
    // and no other joint is named
    for (int j = 1; j <= 7; ++j) {
      const std::string other = "joint " + std::to_string(j) + " ";
      if (other != joint + " ") EXPECT_EQ(message.find(other), std::string::npos) << file << ": " << message;
    }
  }
}

// Thesis mode (the scenarios' `thesis*` variants): the same pose in the
// thesis's goal convention. 5.1.1's goal is roll pi (tool down) in the TCP's
// frame and [0, 0, 0] in the thesis's (the tool frame turned pi about x):
// both runs end at the same place, with Table 1.1's limits in the thesis's.
TEST(ThesisMode, S5_1_1_TheThesisConventionNamesTheSameGoalPose) {
  const fs::path out = compare("mode_5_1_1", kThesis + "5_1_1_no_obstacles.yaml", "base,thesis");
  const fs::path base = out / "thesis_5_1_1_no_obstacles" / "base";
  const fs::path thesis = out / "thesis_5_1_1_no_obstacles" / "thesis";
  expect_clean_success(result(base), "5.1.1 base");
  expect_clean_success(result(thesis), "5.1.1 thesis");
  const auto tb = read_csv(base / "trace.csv"), tt = read_csv(thesis / "trace.csv");
  const Eigen::Vector3d pb(tb.at("tool_x").back(), tb.at("tool_y").back(), tb.at("tool_z").back());
  const Eigen::Vector3d pt(tt.at("tool_x").back(), tt.at("tool_y").back(), tt.at("tool_z").back());
  EXPECT_LT((pb - pt).norm(), 0.002) << "the same goal position";
  // the same physical tool orientation: the thesis tool frame is the TCP's turned pi about x
  const Eigen::Quaterniond qb(tb.at("tool_qw").back(), tb.at("tool_qx").back(), tb.at("tool_qy").back(),
                              tb.at("tool_qz").back());
  const Eigen::Quaterniond qt(tt.at("tool_qw").back(), tt.at("tool_qx").back(), tt.at("tool_qy").back(),
                              tt.at("tool_qz").back());
  const Eigen::Quaterniond flip(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  EXPECT_LT((qb * flip).angularDistance(qt), 0.05) << "tool down in both conventions";
  EXPECT_LT(qt.angularDistance(Eigen::Quaterniond::Identity()), 0.05) << "the thesis's goal is [0, 0, 0]";
  std::ifstream eff(thesis / "effective_scenario.yaml");
  const std::string effective((std::istreambuf_iterator<char>(eff)), std::istreambuf_iterator<char>());
  EXPECT_NE(effective.find("panda_limits_thesis.yaml"), std::string::npos) << "Table 1.1's limits";
}

// Section 6.3's wrap, where vsnet's 5.4.1 shows it: the appendix-A guidance
// read as atan2(y, x) (vsnet's earlier reading of eq. A.9; Euler differences)
// is run on a pair that turns the tool through the robot's back. Where the tool's bearing atan2(y, x) crosses
// +-pi, the yaw error jumps by 2 pi and w_ref_z steps by at least w_max (1
// rad/s) in one tick, the wrong way round: joint 7 winds into its limit
// instead of joint 1. vsnet's rotation-vector error has no such step there.
TEST(ThesisMode, S6_3_TheEulerWrapStepsWrefWhereTheBearingCrossesPiIn5_4_1) {
  const fs::path out =
      compare("mode_5_4_1", kThesis + "5_4_1_j1_negative.yaml", "no_joint_term,thesis_atan2_no_joint_term");
  const fs::path base = out / "thesis_5_4_1_j1_negative" / "no_joint_term";
  const fs::path thesis = out / "thesis_5_4_1_j1_negative" / "thesis_atan2_no_joint_term";
  const auto rb = result(base), rt = result(thesis);
  EXPECT_EQ(text(rb, "status"), "limit_violation");
  EXPECT_NE(text(rb, "message").find("joint 1 "), std::string::npos) << text(rb, "message");
  EXPECT_EQ(text(rt, "status"), "limit_violation");
  EXPECT_NE(text(rt, "message").find("joint 7 "), std::string::npos) << text(rt, "message");

  const auto largest_step = [](const std::map<std::string, std::vector<double>>& tr, std::size_t& at) {
    const auto& w = tr.at("w_ref_z");
    double best = 0.0;
    for (std::size_t i = 1; i < w.size(); ++i)
      if (std::abs(w[i] - w[i - 1]) > best) best = std::abs(w[i] - w[i - 1]), at = i;
    return best;
  };
  const auto tt = read_csv(thesis / "trace.csv"), tb = read_csv(base / "trace.csv");
  std::size_t step = 0, unused = 0;
  EXPECT_GT(largest_step(tt, step), 1.0) << "a step of at least w_max";
  EXPECT_LT(largest_step(tb, unused), 0.1) << "no step with the rotation-vector error";
  // the step comes where the bearing crosses +-pi (sign change at |bearing| near pi)
  const auto bearing = [&](std::size_t i) { return std::atan2(tt.at("tool_y")[i], tt.at("tool_x")[i]); };
  bool crossed = false;
  for (std::size_t i = step > 50 ? step - 50 : 1; i < std::min(step + 50, tt.at("t").size()); ++i)
    if (std::abs(bearing(i)) > 2.5 && bearing(i) * bearing(i - 1) < 0) crossed = true;
  EXPECT_TRUE(crossed) << "the bearing crosses +-pi within 50 ms of the step at t = " << tt.at("t")[step];
}

namespace {

using Csv = std::map<std::string, std::vector<double>>;

/// Each rise of the cross-track error by more than rise_m above the valley before it:
/// (index of the valley, index of the top).
std::vector<std::pair<std::size_t, std::size_t>> cross_track_rises(const std::vector<double>& ct, double rise_m) {
  std::vector<std::pair<std::size_t, std::size_t>> rises;
  std::size_t valley = 0, top = 0;
  bool rising = false;
  for (std::size_t i = 0; i < ct.size(); ++i) {
    if (!rising) {
      if (ct[i] < ct[valley]) valley = i;
      if (ct[i] > ct[valley] + rise_m) rising = true, top = i;
    } else if (ct[i] > ct[top]) {
      top = i;
    } else if (ct[i] < ct[top] - rise_m) {
      rises.emplace_back(valley, top);
      rising = false, valley = i;
    }
  }
  if (rising) rises.emplace_back(valley, top);
  return rises;
}

/// Roll of the tool frame (ZYX Euler angles, the thesis's and los's roll_pitch_yaw) per tick.
std::vector<double> tool_roll(const Csv& tr) {
  std::vector<double> roll;
  for (std::size_t i = 0; i < tr.at("t").size(); ++i) {
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(tr.at("tool_qw")[i], tr.at("tool_qx")[i], tr.at("tool_qy")[i], tr.at("tool_qz")[i])
            .normalized()
            .toRotationMatrix();
    roll.push_back(std::atan2(R(2, 1), R(2, 2)));
  }
  return roll;
}

/// The largest exponential joint-limit term |g_j| (eq. 4.42, lambda 8) over the ticks [from, to],
/// in units of c dt: exp(-lambda (q_max - q)) - exp(-lambda (q - q_min)).
double joint_term_max(const Csv& tr, const vsnet::RobotModel& model, std::size_t from, std::size_t to) {
  constexpr double kLambda = 8.0;
  double best = 0.0;
  for (std::size_t i = from; i <= to; ++i)
    for (int j = 0; j < 7; ++j) {
      const double q = tr.at("q" + std::to_string(j + 1))[i];
      const auto& lim = model.limits()[static_cast<std::size_t>(j)];
      best = std::max(best, std::abs(std::exp(-kLambda * (lim.upper - q)) - std::exp(-kLambda * (q - lim.lower))));
    }
  return best;
}

}  // namespace

// 5.2 in thesis mode (section 6.3): two cross-track deviations, the second
// from the Euler wrap. The start's yaw in the thesis frame is beyond pi/2, so
// the roll error, used as an angular velocity, turns roll the wrong way until
// it wraps at +-pi: w_ref_x then steps by more than 1 rad/s (its largest
// one-tick change of the run) and the cross-track error rises again from its
// valley as the step comes. The second rise is not the joint term's: every
// joint is far from its limits then (the thesis: "the second deviation is
// not"). Without the joint term joint 5 runs into its limit (the thesis: joints
// 5 and 2 are at risk); in the x-turned frame roll takes the short way: one
// deviation, no wrap.
TEST(ThesisMode, S5_2_TwoDeviationsTheSecondStartsAtTheRollWrapNotFromTheJointTerm) {
  const fs::path out =
      compare("mode_5_2", kThesis + "5_2_cumbersome_start.yaml", "thesis,thesis_no_joint_term,thesis_tool_x");
  const fs::path dir = out / "thesis_5_2_cumbersome_start";
  expect_clean_success(result(dir / "thesis"), "5.2 thesis");
  const Csv tr = read_csv(dir / "thesis" / "trace.csv");
  const auto& t = tr.at("t");
  const auto rises = cross_track_rises(tr.at("cross_track_m"), 0.01);
  ASSERT_EQ(rises.size(), 2u) << "two deviations (thesis: almost 14 cm and almost 6 cm)";
  const auto [valley2, top2] = rises[1];
  const auto [valley1, top1] = rises[0];

  // the ticks where roll wraps (it may chatter across +-pi a few times before
  // pitch passes pi/2 and the angles switch branch)
  const std::vector<double> roll = tool_roll(tr);
  std::vector<std::size_t> wraps;
  for (std::size_t i = 1; i < roll.size(); ++i)
    if (std::abs(roll[i] - roll[i - 1]) > 3.0) wraps.push_back(i);
  ASSERT_FALSE(wraps.empty()) << "roll wraps at +-pi";
  const std::size_t wrap = wraps.front();
  const auto& wx = tr.at("w_ref_x");
  std::size_t step = 1;
  for (std::size_t i = 1; i < wx.size(); ++i)
    if (std::abs(wx[i] - wx[i - 1]) > std::abs(wx[step] - wx[step - 1])) step = i;
  EXPECT_GT(std::abs(wx[wrap] - wx[wrap - 1]), 1.0) << "w_ref_x steps at the first wrap";
  EXPECT_TRUE(std::any_of(wraps.begin(), wraps.end(), [&](std::size_t w) { return w == step || w + 1 == step; }))
      << "the largest one-tick change of w_ref_x (at " << t[step] << " s) is a wrap's";
  EXPECT_LT(std::abs(t[wrap] - t[valley2]), 0.05)
      << "the second rise starts at the wrap: wrap " << t[wrap] << " s, valley " << t[valley2] << " s";
  EXPECT_LT(t[wrap], t[top2]);

  vsnet::RobotModel model = vsnet::RobotModel::load_urdf(kSource + "/assets/robots/panda.urdf");
  model.load_limits_yaml(kSource + "/assets/robots/panda_limits_thesis.yaml");
  EXPECT_LT(joint_term_max(tr, model, valley2, top2), joint_term_max(tr, model, valley1, top1) / 10)
      << "the first deviation is the joint term's, the second is not";

  const auto without = result(dir / "thesis_no_joint_term");
  EXPECT_EQ(text(without, "status"), "limit_violation");
  EXPECT_NE(text(without, "message").find("joint 5 "), std::string::npos) << text(without, "message");

  const Csv tx = read_csv(dir / "thesis_tool_x" / "trace.csv");
  expect_clean_success(result(dir / "thesis_tool_x"), "5.2 thesis_tool_x");
  EXPECT_EQ(cross_track_rises(tx.at("cross_track_m"), 0.01).size(), 1u);
  const std::vector<double> roll_x = tool_roll(tx);
  for (std::size_t i = 1; i < roll_x.size(); ++i) ASSERT_LT(std::abs(roll_x[i] - roll_x[i - 1]), 3.0) << "no wrap";
}

namespace {

/// Per joint, the largest |q_a - q_b| over the two runs' common ticks [rad].
std::vector<double> joint_departures(const Csv& a, const Csv& b) {
  const std::size_t n = std::min(a.at("t").size(), b.at("t").size());
  std::vector<double> dev(7, 0.0);
  for (int j = 0; j < 7; ++j)
    for (std::size_t i = 0; i < n; ++i) {
      const std::string q = "q" + std::to_string(j + 1);
      dev[static_cast<std::size_t>(j)] = std::max(dev[static_cast<std::size_t>(j)], std::abs(a.at(q)[i] - b.at(q)[i]));
    }
  return dev;
}

/// The joint (1-7) other than `except` that departs most.
int largest_other(const std::vector<double>& dev, int except) {
  int best = except == 1 ? 2 : 1;
  for (int j = 1; j <= 7; ++j)
    if (j != except && dev[static_cast<std::size_t>(j - 1)] > dev[static_cast<std::size_t>(best - 1)]) best = j;
  return best;
}

double max_abs_joint_speed(const Csv& tr) {
  double best = 0.0;
  for (int j = 1; j <= 7; ++j)
    for (double v : tr.at("dq" + std::to_string(j))) best = std::max(best, std::abs(v));
  return best;
}

}  // namespace

// 5.4.2 in thesis mode, its own experiment (not 5.4.1's mirror): from a wound
// start (joint 1 0.6 rad from its positive limit, joint 3 turned back, their
// axes aligned) to a goal further round. Without the term joint 1 reaches its
// limit; with it joint 1 turns away from its limit, joint 3 is the joint that
// compensates most (the thesis: "joints 3 and 4 perform the largest
// adjustments"), and the joint speeds rise markedly (the thesis: "somewhat
// large increases in joint velocities").
TEST(ThesisMode, S5_4_2_OwnExperimentJoint3CompensatesForJoint1WithFasterJoints) {
  const fs::path out =
      compare("mode_5_4_2", kThesis + "5_4_2_j1_positive.yaml", "thesis_with_joint_term,thesis_no_joint_term");
  const fs::path dir = out / "thesis_5_4_2_j1_positive";
  const auto without = result(dir / "thesis_no_joint_term");
  EXPECT_EQ(text(without, "status"), "limit_violation");
  // joint 1 driven onto its upper limit (the reflex trips on the stop there)
  EXPECT_EQ(text(without, "why.limit_violation.joint"), "1") << text(without, "message");
  EXPECT_EQ(text(without, "why.joint_limit.joint"), "1") << text(without, "message");
  EXPECT_EQ(text(without, "why.joint_limit.side"), "upper");
  EXPECT_EQ(text(without, "why.joint_limit.at_limit"), "true");
  expect_clean_success(result(dir / "thesis_with_joint_term"), "5.4.2 thesis with the term");

  const Csv tw = read_csv(dir / "thesis_with_joint_term" / "trace.csv");
  const Csv tn = read_csv(dir / "thesis_no_joint_term" / "trace.csv");
  const auto& q1 = tw.at("q1");
  EXPECT_LE(*std::max_element(q1.begin(), q1.end()), q1.front() + 0.01) << "joint 1 never turns towards its limit";
  const std::vector<double> dev = joint_departures(tw, tn);
  EXPECT_EQ(largest_other(dev, 1), 3) << "joint 3 compensates most; departures 1-7: " << ::testing::PrintToString(dev);
  EXPECT_GT(max_abs_joint_speed(tw), 1.5 * max_abs_joint_speed(tn)) << "markedly faster joints with the term";
}

// B.2 in thesis mode, at joint 4 (the base pair is at joint 7): joint 4 sets
// the shoulder-wrist distance, largest at about -0.45 rad; an arm started on
// the straight side of that maximum straightens further as the wrist comes
// closer. Without the term joint 4 reaches Table 1.1's upper limit (0.0175 rad,
// the thesis limits file's position row, not the URDF's -0.0698); with it
// joint 4 folds the other way and the goal is reached. Joint 5 departs least
// (the thesis: "all joints except joint 5 are adjusted to compensate") and the
// fastest joint is about as fast as without (the thesis: "only minor velocity
// adjustments are required in terms of magnitude").
TEST(ThesisMode, B_2_Joint4ReachesTable1_1sLimitWithoutTheTermAndFoldsAwayWithItJoint5Still) {
  const fs::path out =
      compare("mode_b_2", kThesis + "b_2_j7_positive.yaml", "thesis_with_joint_term,thesis_no_joint_term");
  const fs::path dir = out / "thesis_b_2_j7_positive";
  const auto without = result(dir / "thesis_no_joint_term");
  EXPECT_EQ(text(without, "status"), "limit_violation");
  // joint 4 driven onto Table 1.1's soft upper limit (the reflex trips on the stop there)
  EXPECT_EQ(text(without, "why.limit_violation.joint"), "4") << text(without, "message");
  EXPECT_EQ(text(without, "why.joint_limit.joint"), "4") << text(without, "message");
  EXPECT_EQ(text(without, "why.joint_limit.side"), "upper");
  EXPECT_EQ(text(without, "why.joint_limit.at_limit"), "true");
  const Csv stopped = read_csv(dir / "thesis_no_joint_term" / "trace.csv");
  const auto& q4_without = stopped.at("q4");
  EXPECT_GT(*std::max_element(q4_without.begin(), q4_without.end()), 0.0175 - 1e-3) << "Table 1.1's 0.0175 rad, not the URDF's -0.0698";
  expect_clean_success(result(dir / "thesis_with_joint_term"), "B.2 thesis with the term");

  const Csv tw = read_csv(dir / "thesis_with_joint_term" / "trace.csv");
  const Csv tn = read_csv(dir / "thesis_no_joint_term" / "trace.csv");
  const auto& q4 = tw.at("q4");
  EXPECT_LE(*std::max_element(q4.begin(), q4.end()), q4.front() + 0.01) << "joint 4 never straightens further";
  EXPECT_LT(q4.back(), -0.45) << "it folds through the shoulder-wrist maximum";
  const std::vector<double> dev = joint_departures(tw, tn);
  EXPECT_EQ(std::min_element(dev.begin(), dev.end()) - dev.begin(), 4) << "joint 5 departs least: "
                                                                        << ::testing::PrintToString(dev);
  EXPECT_LT(max_abs_joint_speed(tw), 1.2 * max_abs_joint_speed(tn)) << "minor velocity adjustments";
}

// 5.4/B with vsnet's guidance (the base pairs): which joints compensate, where
// the thesis names them. 5.4.1: "joints 3, 5, and 2 correct for most of the
// necessary adjustment" -- here joints 2 and 5 are the two compensating
// joints that depart most (joint 3 comes after joint 7); B.1: "joint 5 might
// be compensating for joint 3" -- here joint 5 departs more than every joint
// but joint 1 (which turns the arm) and joint 3 itself. Joint 4 departs least
// in both (the reach along the same path fixes it).
TEST(Thesis, S5_4_1_AndB_1_TheCompensatingJointsTheThesisNames) {
  const fs::path out = compare("compensate", kThesis + "5_4_1_j1_negative.yaml " + kThesis + "b_1_j3_positive.yaml",
                               "with_joint_term,no_joint_term");
  const auto departures = [&](const std::string& scenario) {
    const fs::path dir = out / scenario;
    return joint_departures(read_csv(dir / "with_joint_term" / "trace.csv"), read_csv(dir / "no_joint_term" / "trace.csv"));
  };
  const std::vector<double> d541 = departures("thesis_5_4_1_j1_negative");
  std::vector<int> others = {2, 3, 4, 5, 6, 7};
  std::sort(others.begin(), others.end(), [&](int a, int b) { return d541[a - 1] > d541[b - 1]; });
  EXPECT_EQ(std::vector<int>(others.begin(), others.begin() + 2), (std::vector<int>{2, 5}))
      << "5.4.1 departures 1-7: " << ::testing::PrintToString(d541);
  EXPECT_EQ(std::min_element(d541.begin(), d541.end()) - d541.begin(), 3) << "joint 4 departs least";

  const std::vector<double> db1 = departures("thesis_b_1_j3_positive");
  for (int j : {2, 4, 6, 7}) EXPECT_GT(db1[4], db1[j - 1]) << "B.1: joint 5 over joint " << j;
  EXPECT_EQ(std::min_element(db1.begin(), db1.end()) - db1.begin(), 3) << "joint 4 departs least";
}

// 5.4.1 and B.1 in thesis mode, with eq. A.9's yaw as printed, arctan(y / x):
// behind the base it is continuous (the tool faces the base there), so the
// pairs that turn the tool through the robot's back see no yaw wrap. Without
// the term the run ends at the named joint's limit (joint 1 lower, joint 3
// upper), not at joint 7's; with it the goal is reached without contact.
// Which joints take over: 5.4.1, "joints 3, 5, and 2 correct for most of the
// necessary adjustment" -- here 2, 3 and 5 are the three compensating joints
// that depart most; B.1, "joint 5 might be compensating for joint 3" -- joint
// 5 departs more than every joint but 1 (which turns the arm) and 3 itself.
// Along the whole run w_ref_z never steps by w_max in one tick (no wrap).
TEST(ThesisMode, S5_4_1_AndB_1_TheArctanYawReachesWithTheTermAndStopsAtTheNamedJointWithout) {
  const fs::path out = compare("mode_5_4_1_b_1", kThesis + "5_4_1_j1_negative.yaml " + kThesis + "b_1_j3_positive.yaml",
                               "thesis_with_joint_term,thesis_no_joint_term");
  const std::vector<std::tuple<std::string, std::string, std::string>> pairs = {
      {"thesis_5_4_1_j1_negative", "1", "lower"}, {"thesis_b_1_j3_positive", "3", "upper"}};
  std::map<std::string, std::vector<double>> departures;
  for (const auto& [scenario, joint, side] : pairs) {
    const fs::path dir = out / scenario;
    const auto without = result(dir / "thesis_no_joint_term");
    EXPECT_EQ(text(without, "status"), "limit_violation") << scenario << ": " << text(without, "message");
    EXPECT_EQ(text(without, "why.limit_violation.joint"), joint) << scenario << ": " << text(without, "message");
    EXPECT_EQ(text(without, "why.joint_limit.joint"), joint) << scenario << ": " << text(without, "message");
    EXPECT_EQ(text(without, "why.joint_limit.side"), side) << scenario;
    expect_clean_success(result(dir / "thesis_with_joint_term"), scenario + " thesis with the term");
    const Csv tw = read_csv(dir / "thesis_with_joint_term" / "trace.csv");
    const Csv tn = read_csv(dir / "thesis_no_joint_term" / "trace.csv");
    for (const Csv* tr : {&tw, &tn}) {
      const auto& wz = tr->at("w_ref_z");
      for (std::size_t i = 1; i < wz.size(); ++i)
        ASSERT_LT(std::abs(wz[i] - wz[i - 1]), 0.5) << scenario << ": w_ref_z steps at t = " << tr->at("t")[i];
      const auto& x = tr->at("tool_x");
      EXPECT_LT(*std::max_element(x.begin(), x.end()), 0.0) << scenario << ": the whole pair is behind the base";
    }
    departures[scenario] = joint_departures(tw, tn);
  }
  const std::vector<double>& d541 = departures["thesis_5_4_1_j1_negative"];
  std::vector<int> others = {2, 3, 4, 5, 6, 7};
  std::sort(others.begin(), others.end(), [&](int a, int b) { return d541[a - 1] > d541[b - 1]; });
  std::vector<int> top3(others.begin(), others.begin() + 3);
  std::sort(top3.begin(), top3.end());
  EXPECT_EQ(top3, (std::vector<int>{2, 3, 5})) << "5.4.1 departures 1-7: " << ::testing::PrintToString(d541);
  const std::vector<double>& db1 = departures["thesis_b_1_j3_positive"];
  for (int j : {2, 4, 6, 7}) EXPECT_GT(db1[4], db1[j - 1]) << "B.1: joint 5 over joint " << j << ": "
                                                          << ::testing::PrintToString(db1);
}
