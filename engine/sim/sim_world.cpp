#include "vsnet/sim/sim_world.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletDynamics/Featherstone/btMultiBodyMLCPConstraintSolver.h>
#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>

namespace vsnet {
namespace {

btVector3 to_bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }

btTransform to_bt(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  return btTransform(btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                 R(2, 1), R(2, 2)),
                     to_bt(T.translation()));
}

Eigen::Isometry3d to_eigen(const btTransform& T) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btMatrix3x3& R = T.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = R[r][c];
  out.translation() = Eigen::Vector3d(T.getOrigin().x(), T.getOrigin().y(), T.getOrigin().z());
  return out;
}

// Bullet's boxes and cylinders keep their outer size but round their edges by
// the collision margin: keep it small against the shape, yet non-zero for
// the robustness of GJK/EPA in the dynamics.
double margin_for(double smallest_half_extent) {
  return std::min(1e-3, 0.1 * smallest_half_extent);  // [m]
}

std::unique_ptr<btCollisionShape> make_bt_shape(const Shape& s) {
  switch (s.type) {
    case Shape::Type::Sphere: return std::make_unique<btSphereShape>(s.radius);
    case Shape::Type::Capsule: return std::make_unique<btCapsuleShapeZ>(s.radius, s.length);
    case Shape::Type::Box: {
      const Eigen::Vector3d half = 0.5 * s.size;
      auto box = std::make_unique<btBoxShape>(to_bt(half));
      box->setMargin(margin_for(half.minCoeff()));
      return box;
    }
    case Shape::Type::Cylinder: {
      auto cyl = std::make_unique<btCylinderShapeZ>(btVector3(s.radius, s.radius, 0.5 * s.length));
      cyl->setMargin(margin_for(std::min(s.radius, 0.5 * s.length)));
      return cyl;
    }
  }
  throw std::logic_error("unknown shape type");
}

void set_tag(btCollisionObject& object, ObjectTag::Kind kind, int index) {
  object.setUserIndex(static_cast<int>(kind));
  object.setUserIndex2(index);
}

}  // namespace

// The broadphase decides every pair: robot-obstacle always, robot-robot only
// for the self-collision bodies, never the base on the ground, never
// obstacle-obstacle.
class PairFilter : public btOverlapFilterCallback {
 public:
  explicit PairFilter(const SimWorld& sim) : sim_(sim) {}
  bool needBroadphaseCollision(btBroadphaseProxy* p0, btBroadphaseProxy* p1) const override {
    const auto* a = static_cast<const btCollisionObject*>(p0->m_clientObject);
    const auto* b = static_cast<const btCollisionObject*>(p1->m_clientObject);
    ObjectTag ta = SimWorld::tag(*a), tb = SimWorld::tag(*b);
    if (ta.kind != ObjectTag::Kind::Robot) std::swap(ta, tb);
    if (ta.kind != ObjectTag::Kind::Robot) return false;
    switch (tb.kind) {
      case ObjectTag::Kind::Robot: return sim_.body_pair_collides(ta.index, tb.index);
      case ObjectTag::Kind::Obstacle: return true;
      case ObjectTag::Kind::Ground: return !sim_.ground_exempt(ta.index);
    }
    return false;
  }

 private:
  const SimWorld& sim_;
};

// Bullet's dispatcher, but a robot body's pass against the ground plane is
// left out while it cannot add, move or drop a contact point: every child
// shape of the body already has its collision algorithm and manifold, every
// manifold is empty, and the body's AABB (which holds each child with its
// margin, so each child's lowest support point) is higher above the plane
// than any manifold's breaking threshold. Bullet's convex-plane algorithm
// would then find each distance above the threshold, add nothing and refresh
// nothing: the manifolds and their order stay exactly what they would be.
// The links far above the floor are the common case: the pass is a compound
// traversal and a support point per capsule for each of up to six bodies.
class GroundAwareDispatcher : public btCollisionDispatcher {
 public:
  GroundAwareDispatcher(btCollisionConfiguration* config, bool skip)
      : btCollisionDispatcher(config) {
    if (skip) setNearCallback(&GroundAwareDispatcher::near_callback);
  }
  std::uint64_t skipped() const { return skipped_; }

 private:
  static void near_callback(btBroadphasePair& pair, btCollisionDispatcher& dispatcher,
                            const btDispatcherInfo& info) {
    auto& self = static_cast<GroundAwareDispatcher&>(dispatcher);
    if (pair.m_algorithm && self.ground_out_of_reach(pair)) {
      ++self.skipped_;
      return;
    }
    btCollisionDispatcher::defaultNearCallback(pair, dispatcher, info);
  }

  bool ground_out_of_reach(const btBroadphasePair& pair) {
    const auto* robot = static_cast<const btCollisionObject*>(pair.m_pProxy0->m_clientObject);
    const auto* ground = static_cast<const btCollisionObject*>(pair.m_pProxy1->m_clientObject);
    if (SimWorld::tag(*robot).kind != ObjectTag::Kind::Robot) std::swap(robot, ground);
    if (SimWorld::tag(*robot).kind != ObjectTag::Kind::Robot ||
        SimWorld::tag(*ground).kind != ObjectTag::Kind::Ground) {
      return false;
    }
    const btCollisionShape* shape = robot->getCollisionShape();
    if (!shape->isCompound() || ground->getCollisionShape()->getShapeType() != STATIC_PLANE_PROXYTYPE)
      return false;
    // the plane as SimWorld builds it: z = c in the world, normal +z
    const auto* plane = static_cast<const btStaticPlaneShape*>(ground->getCollisionShape());
    const btTransform& G = ground->getWorldTransform();
    if (!(plane->getPlaneNormal() == btVector3(0, 0, 1)) || !(G.getBasis() == btMatrix3x3::getIdentity()) ||
        !(G.getOrigin() == btVector3(0, 0, 0))) {
      return false;
    }
    manifolds_.resize(0);
    pair.m_algorithm->getAllContactManifolds(manifolds_);
    if (manifolds_.size() != static_cast<const btCompoundShape*>(shape)->getNumChildShapes())
      return false;  // a child's algorithm is still to be made: Bullet makes it
    btScalar threshold = 0;
    for (int i = 0; i < manifolds_.size(); ++i) {
      if (manifolds_[i]->getNumContacts() != 0) return false;  // Bullet refreshes or drops it
      threshold = std::max(threshold, manifolds_[i]->getContactBreakingThreshold());
    }
    btVector3 lo, hi;
    shape->getAabb(robot->getWorldTransform(), lo, hi);
    // 0.1 mm above the threshold: far beyond the rounding of Bullet's distance
    return lo.z() - plane->getPlaneConstant() > threshold + 1e-4;
  }

  btManifoldArray manifolds_;  // scratch
  std::uint64_t skipped_ = 0;
};

// Bullet's multibody world; with `skip`, without the predicted
// ("interpolation") transforms of the link colliders that
// predictUnconstraintMotion computes each step: in a world without rigid
// bodies nothing reads them (only rigid bodies' continuous collision and
// motion states do), so the motion and the contacts are the same.
class MultiBodyWorld : public btMultiBodyDynamicsWorld {
 public:
  MultiBodyWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase,
                 btMultiBodyConstraintSolver* solver, btCollisionConfiguration* config, bool skip)
      : btMultiBodyDynamicsWorld(dispatcher, broadphase, solver, config), skip_(skip) {}

 protected:
  void predictUnconstraintMotion(btScalar dt) override {
    if (skip_ && m_nonStaticRigidBodies.size() == 0) {
      btDiscreteDynamicsWorld::predictUnconstraintMotion(dt);  // the rigid bodies' part: none
    } else {
      btMultiBodyDynamicsWorld::predictUnconstraintMotion(dt);
    }
  }

 private:
  bool skip_;
};

struct SimWorld::Bullet {
  std::vector<std::unique_ptr<btCollisionShape>> shapes;  // children of the compounds
  std::vector<std::unique_ptr<btCompoundShape>> compounds;
  std::unique_ptr<btCollisionShape> ground_shape;

  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<GroundAwareDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btDantzigSolver> mlcp;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::unique_ptr<PairFilter> filter;

  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;
  std::vector<std::unique_ptr<btCollisionObject>> statics;

  // scratch for forwardKinematics, sized once
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;

  ~Bullet() {
    if (world) {
      for (auto& c : constraints) world->removeMultiBodyConstraint(c.get());
      if (body) world->removeMultiBody(body.get());
      for (auto& c : colliders) world->removeCollisionObject(c.get());
      for (auto& s : statics) world->removeCollisionObject(s.get());
    }
    constraints.clear();
    world.reset();
    body.reset();
    colliders.clear();
    statics.clear();
  }
};

LinkPairs default_self_collision_pairs(const RobotModel& model) {
  std::string prefix;
  for (const Link& link : model.links()) {
    const std::string& n = link.name;
    if (n.size() >= 5 && n.compare(n.size() - 5, 5, "link0") == 0) {
      prefix = n.substr(0, n.size() - 5);
      break;
    }
  }
  auto name = [&](const std::string& s) { return prefix + s; };
  const char* needed[] = {"link0", "link1", "link2", "link3", "link5", "link6", "link7", "hand"};
  for (const char* n : needed)
    if (model.link_index(name(n)) < 0) return {};
  LinkPairs pairs;
  for (const char* a : {"link0", "link1", "link2"})
    for (const char* b : {"link5", "link6", "link7"}) pairs.emplace_back(name(a), name(b));
  pairs.emplace_back(name("link3"), name("link7"));
  for (const char* a : {"link0", "link1", "link2", "link3"}) pairs.emplace_back(name("hand"), name(a));
  return pairs;
}

SimWorld::SimWorld(const RobotModel& model, const Eigen::Isometry3d& base,
                   const std::vector<Obstacle>& obstacles, const SimOptions& options)
    : model_(model), base_(base), options_(options), obstacles_(obstacles) {
  if (!(options_.dt > 0.0)) throw std::invalid_argument("SimWorld: dt must be positive");
  for (const Obstacle& o : obstacles_) obstacle_names_.push_back(o.name);
  obstacle_names_.push_back("ground");  // the name of ObjectTag::Kind::Ground
  const int n = model_.dof();
  q_ = Eigen::VectorXd::Zero(n);
  dq_ = Eigen::VectorXd::Zero(n);
  tau_ = Eigen::VectorXd::Zero(n);

  build_bodies();

  // self-collision pairs: by URDF link, and the bodies they live on
  const std::size_t nl = model_.links().size(), nb = bodies_.size();
  self_pairs_.assign(nl * nl, 0);
  body_pairs_.assign(nb * nb, 0);
  const LinkPairs pairs = options_.self_collision_pairs ? *options_.self_collision_pairs
                                                        : default_self_collision_pairs(model_);
  for (const auto& [a_name, b_name] : pairs) {
    const int a = model_.link_index(a_name), b = model_.link_index(b_name);
    if (a < 0 || b < 0)
      throw std::invalid_argument("self-collision pair " + a_name + " / " + b_name +
                                  ": no such link in " + model_.name());
    self_pairs_[a * nl + b] = self_pairs_[b * nl + a] = 1;
    const int ba = link_body_[a], bb = link_body_[b];
    if (ba != bb) body_pairs_[ba * nb + bb] = body_pairs_[bb * nb + ba] = 1;
  }

  // ground-exempt bodies: a revolute joint about the world vertical keeps
  // every point's height (checked at q = 0; such a chain keeps its axes vertical)
  ground_exempt_.assign(nb, 0);
  ground_exempt_[0] = 1;
  const Poses zero_pose = model_.forward_kinematics(Eigen::VectorXd::Zero(n));
  for (std::size_t b = 1; b < nb; ++b) {
    const Link& link = model_.links()[bodies_[b].root_link];
    const Eigen::Vector3d axis = base_.linear() * zero_pose[bodies_[b].root_link].linear() * link.axis;
    ground_exempt_[b] = ground_exempt_[link_body_[link.parent]] && !link.prismatic &&
                        std::abs(axis.normalized().z()) > 1.0 - 1e-9;  // the ground normal
  }

  bt_ = std::make_unique<Bullet>();
  bt_->config = std::make_unique<btDefaultCollisionConfiguration>();
  bt_->dispatcher = std::make_unique<GroundAwareDispatcher>(bt_->config.get(), options_.skip_idle_work);
  bt_->broadphase = std::make_unique<btDbvtBroadphase>();
  if (options_.solver == SimOptions::Solver::Mlcp) {
    bt_->mlcp = std::make_unique<btDantzigSolver>();
    bt_->solver = std::make_unique<btMultiBodyMLCPConstraintSolver>(bt_->mlcp.get());
  } else {
    bt_->solver = std::make_unique<btMultiBodyConstraintSolver>();
  }
  bt_->world = std::make_unique<MultiBodyWorld>(bt_->dispatcher.get(), bt_->broadphase.get(),
                                                bt_->solver.get(), bt_->config.get(),
                                                options_.skip_idle_work);
  world_ = bt_->world.get();
  world_->setGravity(to_bt(options_.gravity));
  world_->getSolverInfo().m_numIterations = options_.solver_iterations;
  bt_->filter = std::make_unique<PairFilter>(*this);
  world_->getPairCache()->setOverlapFilterCallback(bt_->filter.get());

  build_multibody();
  build_collision();
  reset(Eigen::VectorXd::Zero(n));
}

SimWorld::~SimWorld() = default;

void SimWorld::build_bodies() {
  const std::vector<Link>& links = model_.links();
  const int nl = static_cast<int>(links.size());
  link_body_.assign(nl, -1);
  link_in_body_.assign(nl, Eigen::Isometry3d::Identity());
  std::vector<int> body_of_joint(model_.dof(), -1);
  for (int i = 0; i < nl; ++i) {
    const Link& link = links[i];
    if (link.parent < 0 || link.joint >= 0) {
      Body body;
      body.root_link = i;
      body.bullet_link = link.parent < 0 ? -1 : link.joint;
      link_body_[i] = static_cast<int>(bodies_.size());
      if (link.joint >= 0) body_of_joint[link.joint] = link_body_[i];
      bodies_.push_back(body);
    } else {
      // a fixed joint: rigidly part of the parent's body
      link_body_[i] = link_body_[link.parent];
      link_in_body_[i] = link_in_body_[link.parent] * link.origin;
    }
  }
  if (bodies_.empty() || links[bodies_[0].root_link].parent >= 0)
    throw std::invalid_argument(model_.name() + ": no root link");
  // Bullet wants each link after its parent; joint order is the URDF's tree order
  for (int j = 0; j < model_.dof(); ++j) {
    const Link& link = links[model_.joint_links()[j]];
    const int parent_body = link_body_[link.parent];
    if (bodies_[parent_body].bullet_link >= j)
      throw std::invalid_argument(model_.name() + ": joint " + link.joint_name +
                                  " comes before its parent joint");
  }

  // mass, centre of mass and inertia of each body (parallel-axis theorem)
  for (Body& body : bodies_) {
    const int b = static_cast<int>(&body - bodies_.data());
    double mass = 0.0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (int i = 0; i < nl; ++i) {
      if (link_body_[i] != b || !links[i].has_inertial) continue;
      mass += links[i].inertial.mass;
      moment += links[i].inertial.mass * (link_in_body_[i] * links[i].inertial.com);
    }
    // a massless body would make the articulated inertia singular: give it a
    // negligible one (1 g, a 1 cm ball's inertia order)
    if (mass <= 0.0) {
      body.mass = 1e-3;
      body.principal_inertia = Eigen::Vector3d::Constant(1e-8);
      body.inertial = Eigen::Isometry3d::Identity();
      continue;
    }
    const Eigen::Vector3d com = moment / mass;
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about com, body root axes
    for (int i = 0; i < nl; ++i) {
      if (link_body_[i] != b || !links[i].has_inertial) continue;
      const Inertial& in = links[i].inertial;
      const Eigen::Matrix3d R = link_in_body_[i].linear();
      const Eigen::Vector3d d = link_in_body_[i] * in.com - com;
      inertia += R * in.inertia * R.transpose() +
                 in.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
    // Bullet takes a diagonal inertia in the body's own frame: make that frame
    // the principal axes, a proper rotation
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (inertia + inertia.transpose()));
    Eigen::Matrix3d axes = eig.eigenvectors();
    if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
    body.mass = mass;
    body.principal_inertia = eig.eigenvalues().cwiseMax(1e-12);
    body.inertial = Eigen::Isometry3d::Identity();
    body.inertial.linear() = axes;
    body.inertial.translation() = com;
  }
  // the base is fixed: its frame can stay the root link frame
  bodies_[0].inertial = Eigen::Isometry3d::Identity();
}

void SimWorld::build_multibody() {
  const std::vector<Link>& links = model_.links();
  const int n = model_.dof();
  const Body& base_body = bodies_[0];
  bt_->body = std::make_unique<btMultiBody>(n, base_body.mass, to_bt(base_body.principal_inertia),
                                            /*fixedBase=*/true, /*canSleep=*/false);
  body_ = bt_->body.get();
  body_->setBaseWorldTransform(to_bt(base_ * base_body.inertial));
  for (std::size_t b = 1; b < bodies_.size(); ++b) {
    const Body& body = bodies_[b];
    const Link& link = links[body.root_link];
    const Body& parent = bodies_[link_body_[link.parent]];
    // joint frame in the parent's Bullet (principal) frame, and the child's
    // link frame (= joint frame at q = 0) in its own Bullet frame
    const Eigen::Isometry3d in_parent =
        parent.inertial.inverse() * link_in_body_[link.parent] * link.origin;
    const Eigen::Isometry3d in_child = body.inertial.inverse();
    const btTransform offset_a = to_bt(in_parent), offset_b = to_bt(in_child);
    const btQuaternion rot_parent_to_this = offset_b.getRotation() * offset_a.inverse().getRotation();
    const btVector3 axis = quatRotate(offset_b.getRotation(), to_bt(link.axis));
    if (link.prismatic) {
      body_->setupPrismatic(body.bullet_link, body.mass, to_bt(body.principal_inertia),
                            parent.bullet_link, rot_parent_to_this, axis, offset_a.getOrigin(),
                            -offset_b.getOrigin(), /*disableParentCollision=*/true);
    } else {
      body_->setupRevolute(body.bullet_link, body.mass, to_bt(body.principal_inertia),
                           parent.bullet_link, rot_parent_to_this, axis, offset_a.getOrigin(),
                           -offset_b.getOrigin(), /*disableParentCollision=*/true);
    }
  }
  // no artificial damping: the motors alone shape the motion
  body_->setLinearDamping(0.0);
  body_->setAngularDamping(0.0);
  body_->setUseGyroTerm(true);
  body_->setHasSelfCollision(true);  // the pair filter narrows it to the listed pairs
  body_->finalizeMultiDof();
  world_->addMultiBody(body_);

  for (int j = 0; j < n; ++j) {
    const JointLimits& lim = model_.limits()[j];
    // the motor can push no harder than the joint's effort limit
    const double max_impulse = std::isfinite(lim.effort) ? lim.effort * options_.dt : 1e9;
    auto motor = std::make_unique<btMultiBodyJointMotor>(body_, j, 0.0, max_impulse);
    // Bullet sizes a constraint's impulse storage on its first solve; one the
    // solver skips (a link without colliders can leave its island out) would
    // have none when step() reads getAppliedImpulse(0). Size it now.
    motor->finalizeMultiDof();
    motors_.push_back(motor.get());
    world_->addMultiBodyConstraint(motor.get());
    bt_->constraints.push_back(std::move(motor));
    if (std::isfinite(lim.lower) && std::isfinite(lim.upper)) {
      auto limit = std::make_unique<btMultiBodyJointLimitConstraint>(body_, j, lim.lower, lim.upper);
      world_->addMultiBodyConstraint(limit.get());
      bt_->constraints.push_back(std::move(limit));
    }
  }
  bt_->world_to_local.resize(n + 1);
  bt_->local_origin.resize(n + 1);
}

void SimWorld::build_collision() {
  const std::vector<Link>& links = model_.links();
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    Body& body = bodies_[b];
    auto compound = std::make_unique<btCompoundShape>();
    const Eigen::Isometry3d bullet_from_root = body.inertial.inverse();
    for (std::size_t i = 0; i < links.size(); ++i) {
      if (link_body_[i] != static_cast<int>(b)) continue;
      for (const Shape& s : links[i].collision) {
        auto shape = make_bt_shape(s);
        compound->addChildShape(to_bt(bullet_from_root * link_in_body_[i] * s.pose), shape.get());
        body.child_links.push_back(static_cast<int>(i));
        bt_->shapes.push_back(std::move(shape));
      }
    }
    if (body.child_links.empty()) continue;  // nothing to collide
    auto collider = std::make_unique<btMultiBodyLinkCollider>(body_, body.bullet_link);
    collider->setCollisionShape(compound.get());
    set_tag(*collider, ObjectTag::Kind::Robot, static_cast<int>(b));
    if (body.bullet_link < 0) {
      collider->setWorldTransform(body_->getBaseWorldTransform());
      // static, yet kept active so that its pairs with static obstacles are
      // still detected (reported, never resolved: both sides are immovable)
      collider->setCollisionFlags(collider->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
      collider->forceActivationState(DISABLE_DEACTIVATION);
      world_->addCollisionObject(collider.get(), btBroadphaseProxy::StaticFilter,
                                 btBroadphaseProxy::AllFilter);
      body_->setBaseCollider(collider.get());
    } else {
      collider->forceActivationState(DISABLE_DEACTIVATION);
      world_->addCollisionObject(collider.get(), btBroadphaseProxy::DefaultFilter,
                                 btBroadphaseProxy::AllFilter);
      body_->getLink(body.bullet_link).m_collider = collider.get();
    }
    bt_->compounds.push_back(std::move(compound));
    bt_->colliders.push_back(std::move(collider));
  }

  for (std::size_t o = 0; o < obstacles_.size(); ++o) {
    // voxel maps make compounds of thousands of boxes: the compound's own
    // AABB tree keeps the narrowphase to the boxes near the arm
    auto compound = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/true,
                                                      static_cast<int>(obstacles_[o].shapes.size()));
    for (const Shape& s : obstacles_[o].shapes) {
      Shape local = s;
      local.pose = Eigen::Isometry3d::Identity();
      auto shape = make_bt_shape(local);
      compound->addChildShape(to_bt(s.pose), shape.get());
      bt_->shapes.push_back(std::move(shape));
    }
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(compound.get());
    object->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT);
    set_tag(*object, ObjectTag::Kind::Obstacle, static_cast<int>(o));
    world_->addCollisionObject(object.get(), btBroadphaseProxy::StaticFilter,
                               btBroadphaseProxy::AllFilter);
    bt_->compounds.push_back(std::move(compound));
    bt_->statics.push_back(std::move(object));
  }

  if (options_.ground) {
    bt_->ground_shape = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0);
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(bt_->ground_shape.get());
    object->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT);
    set_tag(*object, ObjectTag::Kind::Ground, static_cast<int>(obstacles_.size()));
    world_->addCollisionObject(object.get(), btBroadphaseProxy::StaticFilter,
                               btBroadphaseProxy::AllFilter);
    bt_->statics.push_back(std::move(object));
  }
}

std::uint64_t SimWorld::ground_passes_skipped() const { return bt_->dispatcher->skipped(); }

ObjectTag SimWorld::tag(const btCollisionObject& object) {
  return ObjectTag{static_cast<ObjectTag::Kind>(object.getUserIndex()), object.getUserIndex2()};
}

void SimWorld::update_transforms() {
  body_->forwardKinematics(bt_->world_to_local, bt_->local_origin);
  body_->updateCollisionObjectWorldTransforms(bt_->world_to_local, bt_->local_origin);
}

void SimWorld::set_obstacle_pose(int obstacle, const Eigen::Isometry3d& displacement) {
  if (obstacle < 0 || obstacle >= static_cast<int>(obstacles_.size()))
    throw std::out_of_range("SimWorld::set_obstacle_pose: no obstacle " + std::to_string(obstacle));
  btCollisionObject& object = *bt_->statics[static_cast<std::size_t>(obstacle)];
  object.setWorldTransform(to_bt(displacement));
  world_->updateSingleAabb(&object);
}

void SimWorld::set_configuration(const Eigen::VectorXd& q) {
  if (q.size() != model_.dof()) throw std::invalid_argument("SimWorld: q has the wrong size");
  for (int j = 0; j < q.size(); ++j) {
    body_->setJointPos(j, q[j]);
    body_->setJointVel(j, 0.0);
  }
  update_transforms();
  // forget contact points of earlier configurations: the manifolds must
  // describe this one alone
  btDispatcher* dispatcher = world_->getDispatcher();
  for (int i = 0; i < dispatcher->getNumManifolds(); ++i)
    dispatcher->getManifoldByIndexInternal(i)->clearManifold();
  world_->performDiscreteCollisionDetection();
  read_state();
}

void SimWorld::reset(const Eigen::VectorXd& q) {
  for (btMultiBodyJointMotor* motor : motors_) motor->setVelocityTarget(0.0);
  body_->clearForcesAndTorques();
  set_configuration(q);
  tau_.setZero();
  time_ = 0.0;
}

void SimWorld::step(const Eigen::VectorXd& dq_cmd) {
  for (std::size_t j = 0; j < motors_.size(); ++j) motors_[j]->setVelocityTarget(dq_cmd[j]);
  world_->stepSimulation(options_.dt, 0, options_.dt);
  time_ += options_.dt;
  read_state();
  for (std::size_t j = 0; j < motors_.size(); ++j)
    tau_[j] = motors_[j]->getAppliedImpulse(0) / options_.dt;
}

void SimWorld::read_state() {
  for (int j = 0; j < model_.dof(); ++j) {
    q_[j] = body_->getJointPos(j);
    dq_[j] = body_->getJointVel(j);
  }
}

Eigen::Isometry3d SimWorld::link_pose(int link) const {
  const Body& body = bodies_[link_body_[link]];
  // the colliders follow every step and every set_configuration
  const btMultiBodyLinkCollider* collider =
      body.bullet_link < 0 ? body_->getBaseCollider() : body_->getLink(body.bullet_link).m_collider;
  const btTransform bullet_frame =
      collider ? collider->getWorldTransform()
               : (body.bullet_link < 0 ? body_->getBaseWorldTransform()
                                       : body_->getLink(body.bullet_link).m_cachedWorldTransform);
  return to_eigen(bullet_frame) * body.inertial.inverse() * link_in_body_[link];
}

void SimWorld::link_poses(Poses& poses) const {
  poses.resize(model_.links().size());
  for (std::size_t i = 0; i < poses.size(); ++i) poses[i] = link_pose(static_cast<int>(i));
}

}  // namespace vsnet
