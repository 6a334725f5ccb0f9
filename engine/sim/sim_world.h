#pragma once
// The Bullet multibody world: a fixed-base btMultiBody built from a
// RobotModel, driven by joint-velocity motors, among static obstacles and an
// optional ground plane.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vsnet/model/robot_model.h"
#include "vsnet/world/obstacle.h"

class btMultiBodyDynamicsWorld;
class btMultiBody;
class btMultiBodyJointMotor;
class btCollisionObject;

namespace vsnet {

/// Pairs of URDF link names whose mutual contact counts as self-collision.
using LinkPairs = std::vector<std::pair<std::string, std::string>>;

/// The pairs Franka itself checks (panda-facts.md): link0/1/2 vs link5/6/7,
/// link3 vs link7, hand vs link0..3, for a model with links `<p>link0` ..
/// `<p>link7` and `<p>hand`; empty for any other robot.
LinkPairs default_self_collision_pairs(const RobotModel& model);

struct SimOptions {
  double dt = 0.001;                                       // [s] one step
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  // [m/s^2] world frame
  bool ground = true;                                      // the plane z = 0, obstacle "ground"
  /// Bullet's constraint solver. Projected Gauss-Seidel converges slowly on
  /// the arm's ill-conditioned joint-space inertia (10 sweeps: 3.7e-3 rad/s
  /// tracking error, 50: 3e-6); the MLCP solver (Dantzig, direct) solves the
  /// motor and limit rows exactly each step.
  enum class Solver { Mlcp, GaussSeidel };
  Solver solver = Solver::Mlcp;
  int solver_iterations = 10;  // Gauss-Seidel sweeps (also MLCP's fallback)
  /// Self-collision pairs by URDF link name; unset: default_self_collision_pairs.
  std::optional<LinkPairs> self_collision_pairs;
  /// Leave out per-step work of Bullet's that cannot change this world's
  /// motion or contacts (sim_world.cpp): a robot body's narrowphase against
  /// the ground plane while the whole body is farther above it than a
  /// contact point can form (and none is kept), and the predicted collider
  /// transforms that only continuous collision of rigid bodies reads (this
  /// world has none). false: Bullet's full step, the reference the tests
  /// compare q, dq, torques and contact points against, bit for bit.
  bool skip_idle_work = true;
};

/// What a collision object in the Bullet world stands for.
struct ObjectTag {
  enum class Kind { Robot = 1, Obstacle = 2, Ground = 3 };
  Kind kind = Kind::Obstacle;
  int index = 0;  // body index (Robot) or obstacle index (Obstacle)
};

class SimWorld {
 public:
  /// `base` places the robot's root link in the world (world <- root).
  SimWorld(const RobotModel& model, const Eigen::Isometry3d& base,
           const std::vector<Obstacle>& obstacles, const SimOptions& options = {});
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  /// Joint positions set, velocities and motor targets zero, time 0.
  void reset(const Eigen::VectorXd& q);
  /// Sets the motor velocity targets [rad/s] and advances one dt.
  void step(const Eigen::VectorXd& dq_cmd);
  /// Kinematic: places the arm at q (velocities zero) and runs collision
  /// detection afresh, without dynamics; the contact manifolds then describe
  /// exactly this configuration (for re-checking a recorded trajectory).
  void set_configuration(const Eigen::VectorXd& q);

  /// Moves obstacle `obstacle` kinematically to `displacement` [world <- its
  /// t = 0 pose]: its collision object follows, the next step() or
  /// set_configuration() finds its contacts there. Bullet treats it as an
  /// immovable body (a person does not yield to the arm).
  void set_obstacle_pose(int obstacle, const Eigen::Isometry3d& displacement);

  const Eigen::VectorXd& q() const { return q_; }    // [rad] measured
  const Eigen::VectorXd& dq() const { return dq_; }  // [rad/s] measured
  /// Motor torques of the last step [Nm]: the solver's impulse / dt.
  const Eigen::VectorXd& joint_torques() const { return tau_; }
  double time() const { return time_; }  // [s] since reset
  /// Robot-ground narrowphase passes left out (SimOptions::skip_idle_work)
  /// since construction.
  std::uint64_t ground_passes_skipped() const;
  double dt() const { return options_.dt; }

  /// World pose of any URDF link (merged ones included) from Bullet's state.
  Eigen::Isometry3d link_pose(int link) const;
  void link_poses(Poses& poses) const;

  const RobotModel& model() const { return model_; }
  const Eigen::Isometry3d& base() const { return base_; }
  const SimOptions& options() const { return options_; }
  const std::vector<std::string>& obstacle_names() const { return obstacle_names_; }
  const std::string& link_name(int link) const { return model_.links()[link].name; }

  /// Rigid bodies: fixed URDF joints merged into their parent. Body 0 is the base.
  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  const std::string& body_name(int body) const { return link_name(bodies_[body].root_link); }
  int body_of_link(int link) const { return link_body_[link]; }

  // --- for the monitors
  btMultiBodyDynamicsWorld& bullet_world() { return *world_; }
  /// The tag of a collision object of this world.
  static ObjectTag tag(const btCollisionObject& object);
  /// The URDF link owning child `child` of a robot body's compound shape.
  int shape_link(int body, int child) const { return bodies_[body].child_links[child]; }
  /// Whether contact between these two URDF links is checked as self-collision.
  bool self_pair(int link_a, int link_b) const {
    return self_pairs_[static_cast<std::size_t>(link_a) * model_.links().size() + link_b];
  }
  /// Bodies never tested against the ground: the base, and every body moved
  /// from it only by joints about vertical axes (their heights are a fact of
  /// the mounting, not an event: the Panda's link1 capsule reaches z = 0).
  bool ground_exempt(int body) const { return ground_exempt_[body] != 0; }
  bool body_pair_collides(int body_a, int body_b) const {
    return body_pairs_[static_cast<std::size_t>(body_a) * bodies_.size() + body_b];
  }

 private:
  struct Body {
    int root_link = 0;                       // URDF link whose joint moves the body
    int bullet_link = -1;                    // -1: the multibody's base
    Eigen::Isometry3d inertial = Eigen::Isometry3d::Identity();  // root link frame <- principal inertia frame
    double mass = 0.0;                       // [kg]
    Eigen::Vector3d principal_inertia = Eigen::Vector3d::Ones();  // [kg m^2]
    std::vector<int> child_links;            // compound child index -> URDF link
  };
  struct Bullet;  // Bullet's objects, in destruction order

  void build_bodies();
  void build_multibody();
  void build_collision();
  void read_state();
  void update_transforms();

  RobotModel model_;
  Eigen::Isometry3d base_;
  SimOptions options_;
  std::vector<Obstacle> obstacles_;
  std::vector<std::string> obstacle_names_;
  std::vector<Body> bodies_;
  std::vector<int> link_body_;                   // URDF link -> body
  Poses link_in_body_;                           // body root frame <- URDF link frame
  std::vector<char> self_pairs_, body_pairs_;    // square matrices over links / bodies
  std::vector<char> ground_exempt_;              // per body

  std::unique_ptr<Bullet> bt_;
  btMultiBodyDynamicsWorld* world_ = nullptr;    // owned by bt_
  btMultiBody* body_ = nullptr;                  // owned by bt_
  std::vector<btMultiBodyJointMotor*> motors_;   // owned by bt_

  Eigen::VectorXd q_, dq_, tau_;
  double time_ = 0.0;
};

}  // namespace vsnet
