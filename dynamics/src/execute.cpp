// Dynamic grasp execution in Bullet with the seed's tactile grasp controller.
// The only translation unit that includes Bullet. See docs/dynamics.md.
#include "graspx/dynamics/execute.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <BulletCollision/CollisionShapes/btShapeHull.h>
#include <btBulletDynamicsCommon.h>
#include <Eigen/Eigenvalues>

#include "graspx/dynamics/decomposition.h"
#include "graspx/hands/kinematics.h"
#include "graspx/planner/materials.h"

namespace graspx::dynamics {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr int kGroupTable = 1;
constexpr int kGroupHand = 2;
constexpr int kGroupObject = 4;
constexpr double kGravity = 9.81;

btVector3 Bt(const Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Vector3d Eg(const btVector3& v) { return Vector3d(v.x(), v.y(), v.z()); }
btTransform Bt(const Isometry3d& X) {
  btMatrix3x3 R;
  const Matrix3d& M = X.linear();
  R.setValue(M(0, 0), M(0, 1), M(0, 2), M(1, 0), M(1, 1), M(1, 2), M(2, 0), M(2, 1), M(2, 2));
  return btTransform(R, Bt(X.translation()));
}
Isometry3d Eg(const btTransform& T) {
  Isometry3d X = Isometry3d::Identity();
  const btMatrix3x3& R = T.getBasis();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) X.linear()(i, j) = R[i][j];
  X.translation() = Eg(T.getOrigin());
  return X;
}

/// Body frame B of a rigid body: origin at the COM, axes the principal axes.
struct MassFrame {
  Isometry3d X_FB = Isometry3d::Identity();  // B in the frame F the inputs are given in
  Vector3d principal = Vector3d::Zero();
  double mass = 0.0;
};

MassFrame PrincipalFrame(double mass, const Vector3d& p_FCm, const Matrix3d& I_F) {
  MassFrame mf;
  mf.mass = mass;
  Eigen::SelfAdjointEigenSolver<Matrix3d> es(0.5 * (I_F + I_F.transpose()));
  Matrix3d R = es.eigenvectors();
  if (R.determinant() < 0) R.col(2) = -R.col(2);
  mf.X_FB.linear() = R;
  mf.X_FB.translation() = p_FCm;
  mf.principal = es.eigenvalues().cwiseMax(1e-9);
  return mf;
}

// Rotation taking z onto `axis` (unit).
Matrix3d ZToAxis(const Vector3d& axis) {
  return Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), axis).toRotationMatrix();
}

/// Owns every Bullet object of one world.
struct World {
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints;

  World() {
    config = std::make_unique<btDefaultCollisionConfiguration>();
    dispatcher = std::make_unique<btCollisionDispatcher>(config.get());
    broadphase = std::make_unique<btDbvtBroadphase>();
    solver = std::make_unique<btSequentialImpulseConstraintSolver>();
    world = std::make_unique<btDiscreteDynamicsWorld>(dispatcher.get(), broadphase.get(),
                                                      solver.get(), config.get());
  }
  ~World() {
    for (auto& c : constraints) world->removeConstraint(c.get());
    for (auto& b : bodies) world->removeRigidBody(b.get());
  }
  template <class S>
  S* Keep(std::unique_ptr<S> s) {
    S* p = s.get();
    shapes.push_back(std::move(s));
    return p;
  }
  btRigidBody* AddBody(double mass, const Vector3d& inertia, btCollisionShape* shape,
                       const Isometry3d& X_WB, int group, int mask) {
    btRigidBody::btRigidBodyConstructionInfo ci(mass, nullptr, shape, Bt(inertia));
    ci.m_startWorldTransform = Bt(X_WB);
    auto body = std::make_unique<btRigidBody>(ci);
    body->setActivationState(DISABLE_DEACTIVATION);
    btRigidBody* p = body.get();
    world->addRigidBody(p, group, mask);
    bodies.push_back(std::move(body));
    return p;
  }
};

// ---------------------------------------------------------------------------
// Object shapes.

/// The convex hull of `points` (in the child frame) with a small margin.
std::unique_ptr<btConvexHullShape> HullShape(const std::vector<btVector3>& points) {
  auto hull = std::make_unique<btConvexHullShape>();
  for (const auto& p : points) hull->addPoint(p, false);
  hull->recalcLocalAabb();
  hull->setMargin(0.0005);  // never Bullet's 4 cm default
  return hull;
}

/// Bullet convex pieces of a shape in its own frame S: one exact shape for
/// the convex kinds (margins at most `max_margin`, m), and for a tube one
/// hull per angular sector (48 sectors: the chord of a sector's inner arc
/// lies 0.07 mm inside a 34 mm bore).
std::vector<std::unique_ptr<btConvexShape>> BulletPieces(const geometry::Shape& shape,
                                                         double max_margin) {
  const Vector3d s = shape.size;
  std::vector<std::unique_ptr<btConvexShape>> pieces;
  switch (shape.kind) {
    case geometry::ShapeKind::kBox:
      pieces.push_back(std::make_unique<btBoxShape>(btVector3(s.x() / 2, s.y() / 2, s.z() / 2)));
      pieces.back()->setMargin(std::min(max_margin, 0.2 * s.minCoeff()));
      break;
    case geometry::ShapeKind::kCylinder:
      pieces.push_back(std::make_unique<btCylinderShapeZ>(btVector3(s.x(), s.x(), s.z() / 2)));
      pieces.back()->setMargin(std::min(max_margin, 0.2 * std::min(s.x(), s.z())));
      break;
    case geometry::ShapeKind::kSphere:
      pieces.push_back(std::make_unique<btSphereShape>(s.x()));
      break;
    case geometry::ShapeKind::kCapsule:
      pieces.push_back(std::make_unique<btCapsuleShapeZ>(s.x(), s.z()));
      break;
    case geometry::ShapeKind::kCone: {
      constexpr int kN = 32;
      std::vector<btVector3> points;
      for (int i = 0; i < kN; ++i) {
        const double a = 2 * M_PI * i / kN;
        points.emplace_back(s.x() * std::cos(a), s.x() * std::sin(a), -s.z() / 2);
        points.emplace_back(s.y() * std::cos(a), s.y() * std::sin(a), s.z() / 2);
      }
      pieces.push_back(HullShape(points));
      break;
    }
    case geometry::ShapeKind::kTube: {
      constexpr int kSectors = 48;
      for (int i = 0; i < kSectors; ++i) {
        std::vector<btVector3> points;
        for (int e = 0; e < 2; ++e) {
          const double a = 2 * M_PI * (i + e) / kSectors;
          for (double r : {s.x(), s.y()}) {
            for (double z : {-s.z() / 2, s.z() / 2})
              points.emplace_back(r * std::cos(a), r * std::sin(a), z);
          }
        }
        pieces.push_back(HullShape(points));
      }
      break;
    }
  }
  return pieces;
}

// ---------------------------------------------------------------------------
// The simulated scene.

struct HandBody {
  int parent = -1;  // parent body
  int joint = -1;   // joint connecting it to the parent (-1 for the root)
  btRigidBody* rb = nullptr;
  Isometry3d X_HB0 = Isometry3d::Identity();  // body frame in H at the start
  std::vector<int> child_links;               // compound child index -> link
  double mass = 0.0;
};

struct Finger {
  int sensor_link = -1;
  int body = -1;
  hands::TactileSensor sensor;
  std::string name;
  std::vector<int> dofs;  // closing DOFs on the chain
  bool thumb = false;
  double force = 0.0;  // filtered normal force (N)
  double raw = 0.0;
  double rate_prev = 0.0, accel = 0.0, peak_rate = 0.0;
  double t_contact = -1.0;
  double stall_time = 0.0;
};

struct Scene {
  const objects::Object& object;
  const hands::HandModel& hand;
  const hands::GraspType& grasp;
  const DynamicOptions& opt;
  World w;
  btRigidBody* table = nullptr;
  btRigidBody* obj = nullptr;
  Isometry3d X_OB_obj = Isometry3d::Identity();  // object body frame in O
  std::vector<HandBody> bodies;
  std::vector<int> link_body;
  std::vector<Isometry3d> X_BL;  // link frame in its body frame
  std::vector<bool> joint_moving;
  std::vector<bool> dof_moving;
  std::vector<btHingeConstraint*> hinge;  // per joint (moving only)
  std::vector<bool> broken;               // per DOF (breakaway happened)
  std::vector<double> broken_hold;        // proximal joint angle held after breakaway
  Eigen::VectorXd q_lock;                 // joint positions of the preshape
  std::vector<double> link_mu;
  std::vector<Finger> fingers;
  Isometry3d X_WH = Isometry3d::Identity();

  Scene(const objects::Object& o, const hands::HandModel& h, const hands::GraspType& g,
        const DynamicOptions& op)
      : object(o), hand(h), grasp(g), opt(op) {}

  Isometry3d LinkPose(int l) const {
    return Eg(bodies[link_body[l]].rb->getWorldTransform()) * X_BL[l];
  }
  Isometry3d JointFrameW(int j) const {
    return LinkPose(hand.joint(j).parent_link) * hand.joint(j).X_PJ;
  }
  double JointAngle(int j) const {
    if (!joint_moving[j]) return q_lock(j);
    const Isometry3d X_WJ = JointFrameW(j);
    const Matrix3d R = X_WJ.linear().transpose() * LinkPose(hand.joint(j).child_link).linear();
    const Eigen::Quaterniond qt(R);
    double a = 2.0 * std::atan2(qt.vec().dot(hand.joint(j).axis_J), qt.w());
    if (a > M_PI) a -= 2 * M_PI;
    if (a < -M_PI) a += 2 * M_PI;
    return a;
  }
  Vector3d JointAxisW(int j) const { return JointFrameW(j).linear() * hand.joint(j).axis_J; }
  double JointRate(int j) const {
    if (!joint_moving[j]) return 0.0;
    const auto& jt = hand.joint(j);
    const Vector3d wc = Eg(bodies[link_body[jt.child_link]].rb->getAngularVelocity());
    const Vector3d wp = Eg(bodies[link_body[jt.parent_link]].rb->getAngularVelocity());
    return (wc - wp).dot(JointAxisW(j));
  }
  Isometry3d ObjectPose() const { return Eg(obj->getWorldTransform()) * X_OB_obj.inverse(); }
  bool IsHand(const btCollisionObject* c) const {
    return c->getBroadphaseHandle() &&
           (c->getBroadphaseHandle()->m_collisionFilterGroup & kGroupHand);
  }
  int BodyIndex(const btCollisionObject* c) const {
    for (int b = 0; b < static_cast<int>(bodies.size()); ++b)
      if (bodies[b].rb == c) return b;
    return -1;
  }

  void Build(const Isometry3d& X_OH_start);
};

void Scene::Build(const Isometry3d& X_OH_start) {
  auto& world = *w.world;
  world.setGravity(btVector3(0, 0, -kGravity));
  world.getSolverInfo().m_numIterations = opt.solver_iterations;
  const std::string& mat = object.material();

  // Table: a static 4 m x 4 m x 0.2 m slab with its top at z = 0 (a box,
  // not a plane: a plane's infinite bounds would test every piece of a
  // decomposed object against it).
  {
    auto* slab = w.Keep(std::make_unique<btBoxShape>(btVector3(2.0, 2.0, 0.1)));
    slab->setMargin(0.002);
    Isometry3d X_WT = Isometry3d::Identity();
    X_WT.translation() = Vector3d(0, 0, -0.1);
    table = w.AddBody(0, Vector3d::Zero(), slab, X_WT, kGroupTable, kGroupHand | kGroupObject);
    table->setFriction(planner::FrictionCoefficient(mat, "wood"));
  }

  // Object: dynamic, body frame at the COM with principal axes.
  {
    const auto& mp = object.mass_properties();
    const MassFrame mf = PrincipalFrame(mp.mass, mp.p_OScm, mp.I_SScm_O);
    X_OB_obj = mf.X_FB;
    const Isometry3d X_BO = X_OB_obj.inverse();
    auto* compound = w.Keep(std::make_unique<btCompoundShape>());
    if (!object.is_mesh()) {
      for (const auto& pr : object.primitives()) {
        for (auto& s : BulletPieces(pr, 0.002)) {
          compound->addChildShape(Bt(X_BO * pr.X_FS), s.get());
          w.shapes.push_back(std::move(s));
        }
      }
    } else {
      const Vector3d ext = object.bbox_max() - object.bbox_min();
      const double cell = DefaultCellSize(ext.maxCoeff());
      for (const auto& pts : ConvexPieces(object.mesh(), cell)) {
        btConvexHullShape raw;
        for (const auto& p : pts) raw.addPoint(Bt(X_BO * p), false);
        raw.recalcLocalAabb();
        raw.setMargin(0.0);
        // Reduced hull: the support points along Bullet's 42 sample
        // directions (btShapeHull), so that GJK support queries stay cheap.
        btShapeHull reduced(&raw);
        reduced.buildHull(0.0);
        auto hull = std::make_unique<btConvexHullShape>();
        for (int i = 0; i < reduced.numVertices(); ++i)
          hull->addPoint(reduced.getVertexPointer()[i], false);
        if (reduced.numVertices() == 0)
          for (const auto& p : pts) hull->addPoint(Bt(X_BO * p), false);
        hull->recalcLocalAabb();
        hull->setMargin(0.0005);
        compound->addChildShape(btTransform::getIdentity(), hull.get());
        w.shapes.push_back(std::move(hull));
      }
    }
    obj = w.AddBody(mf.mass, mf.principal, compound, X_OB_obj, kGroupObject,
                    kGroupHand | kGroupTable);
    obj->setFriction(1.0);
    obj->setRestitution(0.0);
  }

  // Hand: links merged into bodies across locked joints (DOFs that do not
  // move in this grasp type); the root body is kinematic (held by the arm).
  const int nl = hand.num_links(), nj = hand.num_joints(), nd = hand.num_dofs();
  dof_moving.assign(nd, false);
  for (int d = 0; d < nd; ++d) dof_moving[d] = grasp.closing_speed(d) > 0;
  joint_moving.assign(nj, false);
  for (int j = 0; j < nj; ++j) joint_moving[j] = dof_moving[hand.dof_of_joint(j)];
  broken.assign(nd, false);
  broken_hold.assign(nd, 0.0);
  q_lock = hands::JointPositions(hand, grasp.preshape);
  const auto X_HL = hands::ForwardKinematics(hand, q_lock);
  link_body.assign(nl, 0);
  bodies.clear();
  bodies.push_back(HandBody{});
  for (int l = 1; l < nl; ++l) {
    const int j = hand.link(l).parent_joint;
    if (j >= 0 && joint_moving[j]) {
      HandBody b;
      b.parent = link_body[hand.joint(j).parent_link];
      b.joint = j;
      bodies.push_back(b);
      link_body[l] = static_cast<int>(bodies.size()) - 1;
    } else {
      link_body[l] = j >= 0 ? link_body[hand.joint(j).parent_link] : 0;
    }
  }
  X_WH = X_OH_start;
  X_BL.assign(nl, Isometry3d::Identity());
  link_mu.assign(nl, 0.5);
  for (int l = 0; l < nl; ++l)
    link_mu[l] = planner::FrictionCoefficient(mat, planner::HandLinkMaterial(hand.link(l).tactile));
  for (int b = 0; b < static_cast<int>(bodies.size()); ++b) {
    HandBody& hb = bodies[b];
    double m = 0;
    Vector3d c = Vector3d::Zero();
    for (int l = 0; l < nl; ++l) {
      if (link_body[l] != b) continue;
      m += hand.link(l).mass;
      c += hand.link(l).mass * (X_HL[l] * hand.link(l).p_LLcm);
    }
    Matrix3d I = Matrix3d::Zero();
    if (m > 1e-6) {
      c /= m;
      for (int l = 0; l < nl; ++l) {
        if (link_body[l] != b) continue;
        const auto& lk = hand.link(l);
        const Matrix3d R = X_HL[l].linear();
        const Vector3d d = X_HL[l] * lk.p_LLcm - c;
        I += R * lk.I_LLcm * R.transpose() +
             lk.mass * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
      }
    } else {
      m = 1e-3;
      c = X_HL[b == 0 ? 0 : hand.joint(hb.joint).child_link].translation();
      I = 1e-8 * Matrix3d::Identity();
    }
    MassFrame mf = PrincipalFrame(m, c, I);
    if (b == 0) mf.X_FB = Isometry3d::Identity();
    hb.X_HB0 = mf.X_FB;
    hb.mass = m;
    auto* compound = w.Keep(std::make_unique<btCompoundShape>());
    for (int l = 0; l < nl; ++l) {
      if (link_body[l] != b) continue;
      X_BL[l] = hb.X_HB0.inverse() * X_HL[l];
      for (const auto& sh : hand.link(l).collision) {
        for (auto& s : BulletPieces(sh, 0.001)) {
          compound->addChildShape(Bt(X_BL[l] * sh.X_FS), s.get());
          hb.child_links.push_back(l);
          w.shapes.push_back(std::move(s));
        }
      }
    }
    const Isometry3d X_WB = X_WH * hb.X_HB0;
    if (b == 0) {
      hb.rb =
          w.AddBody(0, Vector3d::Zero(), compound, X_WB, kGroupHand, kGroupObject | kGroupTable);
      hb.rb->setCollisionFlags(hb.rb->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    } else {
      hb.rb = w.AddBody(m, mf.principal, compound, X_WB, kGroupHand, kGroupObject | kGroupTable);
    }
    // Friction: the body's links share one material (tactile links: rubber).
    bool tactile = false;
    for (int l : hb.child_links) tactile = tactile || hand.link(l).tactile;
    hb.rb->setFriction(planner::FrictionCoefficient(mat, planner::HandLinkMaterial(tactile)));
    hb.rb->setRestitution(0.0);
    hb.rb->setDamping(0.0, 0.0);
  }

  // Hinges for the moving joints (angle = q by construction, verified in
  // the tests), with the joint limits.
  hinge.assign(nj, nullptr);
  for (int j = 0; j < nj; ++j) {
    if (!joint_moving[j]) continue;
    const auto& jt = hand.joint(j);
    const int bp = link_body[jt.parent_link], bc = link_body[jt.child_link];
    const Isometry3d X_BpJ = X_BL[jt.parent_link] * jt.X_PJ;
    Isometry3d Rz = Isometry3d::Identity();
    Rz.linear() = ZToAxis(jt.axis_J);
    // At q = 0 the child link frame coincides with J.
    const Isometry3d frameA = X_BpJ * Rz;
    const Isometry3d frameB = X_BL[jt.child_link] * Rz;
    auto h = std::make_unique<btHingeConstraint>(*bodies[bp].rb, *bodies[bc].rb, Bt(frameA),
                                                 Bt(frameB), true);
    h->setLimit(jt.lower, jt.upper, 0.9, 0.3, 1.0);
    hinge[j] = h.get();
    world.addConstraint(h.get(), true);
    w.constraints.push_back(std::move(h));
  }

  // Fingers: tactile sensors on moving bodies, with the closing DOFs on
  // their chains.
  for (int l = 0; l < nl; ++l) {
    if (link_body[l] == 0) continue;
    for (const auto& s : hand.link(l).sensors) {
      Finger f;
      f.sensor_link = l;
      f.body = link_body[l];
      f.sensor = s;
      f.name = s.name;
      for (int k = l; hand.link(k).parent_joint >= 0;) {
        const int j = hand.link(k).parent_joint;
        const int d = hand.dof_of_joint(j);
        if (dof_moving[d] && std::find(f.dofs.begin(), f.dofs.end(), d) == f.dofs.end())
          f.dofs.push_back(d);
        k = hand.joint(j).parent_link;
      }
      std::sort(f.dofs.begin(), f.dofs.end());
      if (!f.dofs.empty()) fingers.push_back(f);
    }
  }
  // The thumb: the finger whose sensing normal (at the preshape) opposes the
  // mean of the others' the most.
  if (fingers.size() >= 2) {
    int best = -1;
    double best_dot = 1e9;
    for (int i = 0; i < static_cast<int>(fingers.size()); ++i) {
      Vector3d others = Vector3d::Zero();
      for (int k = 0; k < static_cast<int>(fingers.size()); ++k)
        if (k != i)
          others += (X_HL[fingers[k].sensor_link] * fingers[k].sensor.X_LS).linear().col(2);
      const Vector3d n = (X_HL[fingers[i].sensor_link] * fingers[i].sensor.X_LS).linear().col(2);
      const double dot = n.dot(others.normalized());
      if (dot < best_dot - 1e-9) {
        best_dot = dot;
        best = i;
      }
    }
    if (best_dot < 0) fingers[best].thumb = true;
  }
}

/// Collects whether two objects touch (distance below `threshold`).
struct TouchCallback : btCollisionWorld::ContactResultCallback {
  bool touching = false;
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                           const btCollisionObjectWrapper*, int, int) override {
    if (cp.getDistance() < 5e-4) touching = true;
    return 0;
  }
};

struct ContactSummary {
  bool hand_object = false;
  bool hand_table = false;
  double max_penetration = 0.0;
};

}  // namespace

DynamicOutcome ExecuteGrasp(const objects::Object& object, const hands::HandModel& hand,
                            const hands::GraspType& grasp, const Eigen::Isometry3d& X_OH_start,
                            double retract, const DynamicOptions& opt, GraspLog* log) {
  const auto wall0 = std::chrono::steady_clock::now();
  // --- Preconditions.
  if (!X_OH_start.matrix().allFinite() ||
      !(X_OH_start.linear().transpose() * X_OH_start.linear()).isIdentity(1e-6) ||
      X_OH_start.linear().determinant() < 0)
    throw std::invalid_argument("ExecuteGrasp: X_OH_start is not a finite rigid transform");
  if (!(retract >= 0) || !std::isfinite(retract))
    throw std::invalid_argument("ExecuteGrasp: retract must be finite and >= 0");
  auto check = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("DynamicOptions: invalid ") + what);
  };
  check(opt.step > 0 && opt.step <= 0.01, "step (must be in (0, 0.01] s)");
  check(opt.approach_speed > 0 && std::isfinite(opt.approach_speed), "approach_speed");
  check(opt.max_approach_time >= 0 && std::isfinite(opt.max_approach_time), "max_approach_time");
  check(opt.close_time >= 0 && opt.close_time < 1e4, "close_time");
  check(opt.settle_time >= 0 && opt.settle_time < 1e4, "settle_time");
  check(opt.ramp_time > 0 && std::isfinite(opt.ramp_time), "ramp_time");
  check(opt.desired_force > 0 && std::isfinite(opt.desired_force), "desired_force");
  check(opt.kp >= 0 && std::isfinite(opt.kp), "kp");
  check(opt.kd >= 0 && std::isfinite(opt.kd), "kd");
  check(opt.ki >= 0 && std::isfinite(opt.ki), "ki");
  check(opt.kv > 0 && std::isfinite(opt.kv), "kv");
  check(opt.fade_time > 0 && std::isfinite(opt.fade_time), "fade_time");
  check(opt.contact_deceleration > 0, "contact_deceleration");
  check(opt.tactile_time_constant >= 0, "tactile_time_constant");
  check(opt.lift_height >= 0 && opt.lift_speed > 0 && opt.lift_hold >= 0, "lift parameters");
  check(opt.solver_iterations >= 1 && opt.solver_iterations <= 1000, "solver_iterations");
  check(opt.cone_edges >= 3 && opt.cone_edges <= 64, "cone_edges");
  if (grasp.preshape.size() != hand.num_dofs() || grasp.closing_speed.size() != hand.num_dofs())
    throw std::invalid_argument("ExecuteGrasp: grasp type '" + grasp.name +
                                "' does not match hand '" + hand.name() + "'");

  DynamicOutcome out;
  const int nj = hand.num_joints(), nd = hand.num_dofs();
  const double dt = opt.step;
  const Vector3d z_P_O = (X_OH_start * hand.X_HP()).linear().col(2);
  auto finish = [&](DynamicOutcome& o) {
    o.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return o;
  };
  if (z_P_O.z() > 1e-5) {  // as the kinematic simulator: 1.5708 counts as horizontal
    out.status = planner::GraspStatus::kUnreachable;
    out.joints = hands::JointPositions(hand, grasp.preshape);
    out.dofs = grasp.preshape;
    out.X_OH = X_OH_start;
    return finish(out);
  }

  Scene sc(object, hand, grasp, opt);
  sc.Build(X_OH_start);
  btDiscreteDynamicsWorld& world = *sc.w.world;
  const Vector3d p_start_cm = Eg(sc.obj->getWorldTransform().getOrigin());

  if (log) {
    log->joint_names.clear();
    log->dof_names.clear();
    log->sensor_names.clear();
    log->rows.clear();
    for (const auto& j : hand.joints()) log->joint_names.push_back(j.name);
    for (const auto& d : hand.dofs()) log->dof_names.push_back(d.name);
    for (const auto& f : sc.fingers) log->sensor_names.push_back(f.name);
  }

  // --- Contact bookkeeping.
  auto scan = [&](bool tactile) {
    ContactSummary s;
    for (auto& f : sc.fingers) f.raw = 0.0;
    const int nm = sc.w.dispatcher->getNumManifolds();
    for (int m = 0; m < nm; ++m) {
      btPersistentManifold* man = sc.w.dispatcher->getManifoldByIndexInternal(m);
      const btCollisionObject* a = man->getBody0();
      const btCollisionObject* b = man->getBody1();
      const bool a_obj = a == sc.obj, b_obj = b == sc.obj;
      const bool a_hand = sc.IsHand(a), b_hand = sc.IsHand(b);
      const bool a_tab = a == sc.table, b_tab = b == sc.table;
      for (int p = 0; p < man->getNumContacts(); ++p) {
        const btManifoldPoint& cp = man->getContactPoint(p);
        const double dist = cp.getDistance();
        if (a_obj || b_obj) s.max_penetration = std::max(s.max_penetration, -dist);
        if (dist > 5e-4) continue;
        if ((a_obj && b_hand) || (b_obj && a_hand)) s.hand_object = true;
        if ((a_tab && b_hand) || (b_tab && a_hand)) s.hand_table = true;
        if (!tactile || !((a_obj && b_hand) || (b_obj && a_hand))) continue;
        const btCollisionObject* hbody = a_hand ? a : b;
        const int bi = sc.BodyIndex(hbody);
        const int child = a_hand ? cp.m_index0 : cp.m_index1;
        if (bi < 0 || child < 0 || child >= static_cast<int>(sc.bodies[bi].child_links.size()))
          continue;
        const int link = sc.bodies[bi].child_links[child];
        const Vector3d p_W = Eg(a_hand ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB());
        const double fn = cp.getAppliedImpulse() / dt;
        for (auto& f : sc.fingers) {
          if (f.sensor_link != link) continue;
          const Isometry3d X_WS = sc.LinkPose(link) * f.sensor.X_LS;
          const Vector3d p_S = X_WS.inverse() * p_W;
          // The pad and its rim: contacts within kMargin of the patch
          // whose normal faces the sensing direction (a pad on a rounded
          // link also senses the force of a contact just past its edge).
          constexpr double kMargin = 0.01;
          const double along = std::abs(Eg(cp.m_normalWorldOnB).dot(X_WS.linear().col(2)));
          if (std::abs(p_S.x()) <= f.sensor.size.x() / 2 + kMargin &&
              std::abs(p_S.y()) <= f.sensor.size.y() / 2 + kMargin && std::abs(p_S.z()) < 0.012 &&
              along > 0.3) {
            f.raw += fn * along;
          }
        }
      }
    }
    return s;
  };

  // Initial collision: the preshaped hand already intersects the object.
  world.performDiscreteCollisionDetection();
  {
    bool deep = false;
    const int nm = sc.w.dispatcher->getNumManifolds();
    for (int m = 0; m < nm; ++m) {
      btPersistentManifold* man = sc.w.dispatcher->getManifoldByIndexInternal(m);
      const bool ho = (man->getBody0() == sc.obj && sc.IsHand(man->getBody1())) ||
                      (man->getBody1() == sc.obj && sc.IsHand(man->getBody0()));
      for (int p = 0; ho && p < man->getNumContacts(); ++p)
        if (man->getContactPoint(p).getDistance() < -1e-4) deep = true;
    }
    if (deep) {
      out.status = planner::GraspStatus::kInitialCollision;
      out.joints = sc.q_lock;
      out.dofs = grasp.preshape;
      out.X_OH = X_OH_start;
      return finish(out);
    }
  }

  // --- State of the controller.
  const double alpha = dt / (opt.tactile_time_constant + dt);
  Eigen::VectorXd q(nj), qd(nj), s(nd), sd(nd), tau(nd);
  std::vector<double> sd_max(nd, 0.0);
  double t = 0.0;
  int steps = 0;
  double max_pen = 0.0;
  double grasp_start = -1.0;  // first finger contact (s)
  double f_start = 0.0;       // f2_act at grasp_start
  double f2_act = 0.0, f2_des = 0.0, force_integral = 0.0;
  double x3_start = 0.0;
  std::vector<double> rel_start;  // stability offsets at grasp_start
  double x2 = 0, x3 = 0, x4 = 0;

  auto read_state = [&]() {
    for (int j = 0; j < nj; ++j) {
      q(j) = sc.JointAngle(j);
      qd(j) = sc.JointRate(j);
    }
    for (int d = 0; d < nd; ++d) {
      const auto& dof = hand.dof(d);
      int k = 0;
      if (sc.broken[d] && dof.joints.size() > 1) k = 1;
      const auto& c = dof.joints[k];
      const double ratio = c.ratio != 0 ? c.ratio : 1.0;  // a zero ratio never drives
      s(d) = (q(c.joint) - c.offset) / ratio;
      sd(d) = qd(c.joint) / ratio;
    }
  };

  const int nf = static_cast<int>(sc.fingers.size());
  auto closure = [&](const Finger& f) {
    double v = 0;
    for (int d : f.dofs) v += s(d);
    return v;
  };
  auto closure_rate = [&](const Finger& f) {
    double v = 0;
    for (int d : f.dofs) v += sd(d);
    return v;
  };

  // Computes the DOF torques of the closing phase (t_close: time since the
  // start of closing).
  auto control = [&](double t_close) {
    tau.setZero();
    // Contact detection per finger from the encoder-derived acceleration.
    for (auto& f : sc.fingers) {
      f.force += alpha * (f.raw - f.force);
      const double rate = closure_rate(f);
      const double acc = (rate - f.rate_prev) / dt;
      f.rate_prev = rate;
      f.accel += 0.2 * (acc - f.accel);  // 5-step smoothing of the derivative
      f.peak_rate = std::max(f.peak_rate, rate);
      double nominal = 0;
      for (int d : f.dofs) nominal += grasp.closing_speed(d);
      if (f.t_contact < 0 && t_close > 0.02) {
        const bool decel = f.peak_rate > 0.3 * nominal && f.accel < -opt.contact_deceleration;
        f.stall_time = rate < 0.1 * nominal ? f.stall_time + dt : 0.0;
        bool at_limit = true;
        for (int d : f.dofs) at_limit = at_limit && s(d) > hand.dof(d).upper - 0.01;
        if ((decel || f.stall_time > 0.1) && !at_limit) f.t_contact = t_close;
      }
    }
    bool any = false;
    for (auto& f : sc.fingers) any = any || f.t_contact >= 0;
    std::vector<int> thumbs, others;
    for (int i = 0; i < nf; ++i) (sc.fingers[i].thumb ? thumbs : others).push_back(i);
    const int n_other = static_cast<int>(others.size());
    // Controller variables x = T q (seed Eqs. 4-6, generalised).
    double q_th = 0, q_ot = 0;
    for (int i : thumbs) q_th += closure(sc.fingers[i]) / thumbs.size();
    for (int i : others) q_ot += closure(sc.fingers[i]) / std::max(1, n_other);
    x2 = q_ot + q_th;
    x3 = q_ot - q_th;
    x4 = n_other >= 2 ? closure(sc.fingers[others[0]]) - closure(sc.fingers[others[1]]) : 0.0;
    // Actual grasp force f2_act = [0 1 0 0] T^{-T} F_act.
    double sum_force = 0;
    for (const auto& f : sc.fingers) sum_force += f.force;
    f2_act = 0.5 * sum_force;
    std::vector<double> F(nf, 0.0);  // finger forces F = T^T f
    if (any) {
      if (grasp_start < 0) {
        grasp_start = t_close;
        f_start = f2_act;
        x3_start = x3;
        rel_start.assign(nf, 0.0);
        for (int i : others) rel_start[i] = q_ot - closure(sc.fingers[i]);
      }
      const double r = std::min(1.0, (t_close - grasp_start) / opt.ramp_time);
      f2_des = f_start + (opt.desired_force - f_start) * r;
      const double x3_des = x3_start * (1 - r);
      const double e2 = f2_des - f2_act;
      // Feed-forward + P (D(1,1) = kp) + integral (removes the steady-state
      // error of the pure P controller; clamped against windup).
      // Integrated once the ramp is done (before that the fingers are still
      // closing onto the object and the error says nothing about a bias).
      if (r >= 1.0 && opt.ki > 0) {
        const double cap = 0.3 * opt.desired_force / opt.ki;
        force_integral = std::clamp(force_integral + e2 * dt, -cap, cap);
      }
      const double f2 = f2_des + opt.kp * e2 + opt.ki * force_integral;
      const double f3 = thumbs.empty() ? 0.0 : 5 * opt.kp * (x3_des - x3);
      for (int i : thumbs) F[i] = (f2 - f3) / thumbs.size();
      for (int i : others) {
        const double rel_des = rel_start[i] * (1 - r);
        const double rel = q_ot - closure(sc.fingers[i]);
        F[i] = (thumbs.empty() ? f2 / n_other : (f2 + f3) / n_other) +
               (n_other >= 2 ? 2 * opt.kp * (rel - rel_des) : 0.0);
      }
    }
    // Finger forces to DOF torques through the sensor lever (J^T n).
    Eigen::VectorXd tau_grasp = Eigen::VectorXd::Zero(nd);
    Eigen::VectorXd w_vel = Eigen::VectorXd::Ones(nd);
    for (int i = 0; i < nf; ++i) {
      const Finger& f = sc.fingers[i];
      const double w = f.t_contact < 0
                           ? 1.0
                           : std::clamp(1.0 - (t_close - f.t_contact) / opt.fade_time, 0.0, 1.0);
      const Isometry3d X_WS = sc.LinkPose(f.sensor_link) * f.sensor.X_LS;
      const Vector3d p_W = X_WS.translation(), n_W = X_WS.linear().col(2);
      for (int d : f.dofs) {
        double lever = 0;
        const auto& dof = hand.dof(d);
        for (size_t k = (sc.broken[d] ? 1 : 0); k < dof.joints.size(); ++k) {
          const int j = dof.joints[k].joint;
          const Isometry3d X_WJ = sc.JointFrameW(j);
          const Vector3d a_W = X_WJ.linear() * hand.joint(j).axis_J;
          lever += dof.joints[k].ratio * n_W.dot(a_W.cross(p_W - X_WJ.translation()));
          if (sc.broken[d]) break;
        }
        lever = std::max(lever, 0.01);
        tau_grasp(d) += lever * F[i] - opt.kd * sd(d);
        w_vel(d) = std::min(w_vel(d), w);
      }
    }
    for (int d = 0; d < nd; ++d) {
      if (!sc.dof_moving[d]) continue;
      const double tv = opt.kv * (grasp.closing_speed(d) - sd(d));
      tau(d) = w_vel(d) * tv + (1 - w_vel(d)) * tau_grasp(d);
    }
  };

  // Gravity feed-forward: minus the gravity torque about each DOF's driving
  // joint of every body downstream of it (slaved joints are held by their
  // coupling constraints), as a DOF torque (tau_joint = tau_dof / ratio).
  auto gravity_ff = [&]() {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(nd);
    const Vector3d grav(0, 0, -kGravity);
    for (int d = 0; d < nd; ++d) {
      if (!sc.dof_moving[d]) continue;
      const auto& dof = hand.dof(d);
      const int k_drive = sc.broken[d] && dof.joints.size() > 1 ? 1 : 0;
      const int jd = dof.joints[k_drive].joint;
      const Isometry3d X_WJ = sc.JointFrameW(jd);
      const Vector3d a_W = X_WJ.linear() * hand.joint(jd).axis_J;
      double tj = 0;
      for (int b = 1; b < static_cast<int>(sc.bodies.size()); ++b) {
        bool downstream = false;
        for (int k = b; k > 0 && !downstream; k = sc.bodies[k].parent)
          downstream = sc.bodies[k].joint == jd;
        if (!downstream) continue;
        const Vector3d p_Wb = Eg(sc.bodies[b].rb->getWorldTransform().getOrigin());
        tj += a_W.dot((p_Wb - X_WJ.translation()).cross(sc.bodies[b].mass * grav));
      }
      g(d) = -tj * dof.joints[k_drive].ratio;
    }
    return g;
  };

  // Applies DOF torques to the driving joints and drives the couplings.
  auto actuate = [&](const Eigen::VectorXd& tau_dof) {
    for (int d = 0; d < nd; ++d) {
      if (!sc.dof_moving[d]) continue;
      const auto& dof = hand.dof(d);
      const int k_drive = sc.broken[d] && dof.joints.size() > 1 ? 1 : 0;
      const int jd = dof.joints[k_drive].joint;
      const double limit = hand.joint(jd).max_effort > 0 ? hand.joint(jd).max_effort : 5.0;
      const double ratio = dof.joints[k_drive].ratio != 0 ? dof.joints[k_drive].ratio : 1.0;
      const double tq = std::clamp(tau_dof(d) / ratio, -limit, limit);
      const Vector3d a_W = sc.JointAxisW(jd);
      const auto& jt = hand.joint(jd);
      sc.bodies[sc.link_body[jt.child_link]].rb->applyTorque(Bt(tq * a_W));
      if (sc.link_body[jt.parent_link] != 0)
        sc.bodies[sc.link_body[jt.parent_link]].rb->applyTorque(Bt(-tq * a_W));
      // Couplings: slaved joints follow ratio * dof + offset (velocity motor
      // with position correction, bounded torque).
      for (size_t k = 0; k < dof.joints.size(); ++k) {
        const auto& c = dof.joints[k];
        btHingeConstraint* h = sc.hinge[c.joint];
        if (static_cast<int>(k) == k_drive || h == nullptr) continue;
        if (sc.broken[d] && k == 0) {
          // Breakaway: the proximal joint is held where it stalled.
          const double v = (sc.broken_hold[d] - q(c.joint)) / (5 * dt);
          h->enableAngularMotor(true, v, 5.0 * dt);
        } else if (!sc.broken[d]) {
          const double target = c.ratio * s(d) + c.offset;
          const double v = c.ratio * sd(d) + (target - q(c.joint)) / (5 * dt);
          h->enableAngularMotor(true, v, 2.0 * dt);
        } else {
          h->enableAngularMotor(false, 0, 0);
        }
      }
    }
  };

  // Breakaway (TorqueSwitch): a proximal link that touches the object and
  // stalls while the actuator torque exceeds breakaway_torque is held, and
  // the distal joint keeps closing with the DOF.
  auto update_breakaway = [&](const Eigen::VectorXd& tau_dof) {
    for (int d = 0; d < nd; ++d) {
      const auto& dof = hand.dof(d);
      if (!sc.dof_moving[d] || !dof.breakaway || sc.broken[d] || dof.joints.size() < 2) continue;
      if (tau_dof(d) < dof.breakaway_torque || std::abs(sd(d)) > 0.05) continue;
      const int prox_body = sc.link_body[hand.joint(dof.joints[0].joint).child_link];
      bool touching = false;
      const int nm = sc.w.dispatcher->getNumManifolds();
      for (int m = 0; m < nm && !touching; ++m) {
        btPersistentManifold* man = sc.w.dispatcher->getManifoldByIndexInternal(m);
        const bool pair =
            (man->getBody0() == sc.obj && man->getBody1() == sc.bodies[prox_body].rb) ||
            (man->getBody1() == sc.obj && man->getBody0() == sc.bodies[prox_body].rb);
        for (int p = 0; pair && p < man->getNumContacts(); ++p)
          if (man->getContactPoint(p).getDistance() < 5e-4) touching = true;
      }
      if (touching) {
        sc.broken[d] = true;
        sc.broken_hold[d] = q(dof.joints[0].joint);
      }
    }
  };

  auto log_row = [&](int phase) {
    if (!log) return;
    GraspLogRow r;
    r.t = t;
    r.phase = phase;
    r.grasp_force = f2_act;
    r.grasp_force_des = f2_des;
    r.x2 = x2;
    r.x3 = x3;
    r.x4 = x4;
    r.joints = q;
    r.dof_torques = tau;
    r.tactile.resize(nf);
    for (int i = 0; i < nf; ++i) r.tactile(i) = sc.fingers[i].force;
    log->rows.push_back(std::move(r));
  };

  auto step_world = [&](const Isometry3d& X_WH_next) {
    sc.bodies[0].rb->setWorldTransform(Bt(X_WH_next * sc.bodies[0].X_HB0));
    sc.X_WH = X_WH_next;
    world.stepSimulation(dt, 0, dt);
    t += dt;
    ++steps;
  };

  // Holds the fingers (velocity 0, gravity compensated) during wrist motion.
  auto hold_fingers = [&]() {
    read_state();
    Eigen::VectorXd tq = Eigen::VectorXd::Zero(nd);
    for (int d = 0; d < nd; ++d)
      if (sc.dof_moving[d]) tq(d) = -opt.kv * sd(d) + opt.kv * 20 * (grasp.preshape(d) - s(d));
    tau = tq;
    actuate(tq + gravity_ff());
  };

  // --- Phase 0: approach along +z_P until contact.
  const Vector3d z_P = (X_OH_start * hand.X_HP()).linear().col(2);
  const Vector3d c_box = 0.5 * (object.bbox_min() + object.bbox_max());
  const Vector3d p_P0 = (X_OH_start * hand.X_HP()).translation();
  const double max_travel = std::min(opt.max_approach_time * opt.approach_speed,
                                     std::max(0.0, (c_box - p_P0).dot(z_P)) + 1e-9);
  double travel = 0.0;
  bool table_hit = false, touched = false;
  while (true) {
    hold_fingers();
    const ContactSummary cs = scan(false);
    max_pen = std::max(max_pen, cs.max_penetration);
    // The arm-held (kinematic) root body never gets contacts with the
    // static table from the pipeline: test that pair explicitly.
    TouchCallback palm_table;
    world.contactPairTest(sc.bodies[0].rb, sc.table, palm_table);
    if (cs.hand_table || palm_table.touching) {
      table_hit = true;
      break;
    }
    if (cs.hand_object) {
      touched = true;
      break;
    }
    if (travel >= max_travel) break;
    travel = std::min(max_travel, travel + opt.approach_speed * dt);
    Isometry3d X = X_OH_start;
    X.translation() += travel * z_P;
    log_row(0);
    step_world(X);
  }
  if (table_hit) {
    read_state();
    out.status = planner::GraspStatus::kTableCollision;
    out.joints = q;
    out.dofs = s;
    out.X_OH = sc.ObjectPose().inverse() * sc.X_WH;
    out.sim_time = t;
    out.steps = steps;
    out.max_penetration = max_pen;
    return finish(out);
  }
  // Precision grasps back off by `retract` after the first contact.
  if (touched && retract > 0) {
    const double back_start = travel;
    while (travel > back_start - retract) {
      hold_fingers();
      travel = std::max(back_start - retract, travel - opt.approach_speed * dt);
      Isometry3d X = X_OH_start;
      X.translation() += travel * z_P;
      log_row(0);
      step_world(X);
      max_pen = std::max(max_pen, scan(false).max_penetration);
    }
  }

  // --- Phase 1: closing under the controller, then settle.
  const Isometry3d X_WH_grasp = sc.X_WH;
  const double t_close0 = t;
  const int n_close = static_cast<int>(std::lround((opt.close_time + opt.settle_time) / dt));
  for (auto& f : sc.fingers) f.rate_prev = 0.0;
  for (int k = 0; k < n_close; ++k) {
    read_state();
    const ContactSummary cs = scan(true);
    max_pen = std::max(max_pen, cs.max_penetration);
    control(t - t_close0);
    update_breakaway(tau);
    actuate(tau + gravity_ff());
    log_row(1);
    step_world(X_WH_grasp);
  }
  read_state();
  scan(true);

  // --- Judgement.
  const Isometry3d X_WO_now = sc.ObjectPose();
  const Isometry3d X_OW_now = X_WO_now.inverse();
  {
    const int nm = sc.w.dispatcher->getNumManifolds();
    for (int m = 0; m < nm; ++m) {
      btPersistentManifold* man = sc.w.dispatcher->getManifoldByIndexInternal(m);
      const btCollisionObject* a = man->getBody0();
      const btCollisionObject* b = man->getBody1();
      const bool a_obj = a == sc.obj;
      if (!((a_obj && sc.IsHand(b)) || (b == sc.obj && sc.IsHand(a)))) continue;
      const btCollisionObject* hb = a_obj ? b : a;
      const int bi = sc.BodyIndex(hb);
      for (int p = 0; p < man->getNumContacts(); ++p) {
        const btManifoldPoint& cp = man->getContactPoint(p);
        if (cp.getDistance() > 5e-4 || cp.getAppliedImpulse() <= 1e-9) continue;
        const int child = a_obj ? cp.m_index1 : cp.m_index0;
        int link = 0;
        if (bi >= 0 && child >= 0 && child < static_cast<int>(sc.bodies[bi].child_links.size()))
          link = sc.bodies[bi].child_links[child];
        // m_normalWorldOnB points from B towards A.
        Vector3d n_W = Eg(cp.m_normalWorldOnB);
        if (!a_obj) n_W = -n_W;  // object is B: into the object is -normal
        const Vector3d p_W = Eg(a_obj ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB());
        planner::GraspContact gc;
        gc.contact.p_OC = X_OW_now * p_W;
        gc.contact.n_OC = (X_OW_now.linear() * n_W).normalized();
        gc.contact.mu = sc.link_mu[link];
        gc.contact.link = hand.link(link).name;
        gc.link = link;
        gc.gap = std::max(0.0, static_cast<double>(cp.getDistance()));
        out.contacts.push_back(gc);
      }
    }
  }
  out.final_grasp_force = f2_act;
  out.joints = q;
  out.dofs = s;
  out.X_OH = X_OW_now * sc.X_WH;
  out.object_displacement = (Eg(sc.obj->getWorldTransform().getOrigin()) - p_start_cm).norm();
  if (out.contacts.empty()) {
    out.status = planner::GraspStatus::kNoContact;
  } else {
    planner::WrenchSpaceParams wp;
    wp.cone_edges = opt.cone_edges;
    wp.p_OCenter = object.mass_properties().p_OScm;
    wp.torque_scale = object.max_radius();
    std::vector<planner::Contact> cs;
    for (const auto& c : out.contacts) cs.push_back(c.contact);
    const planner::QualityResult qr = planner::EvaluateGrasp(cs, wp, opt.metrics);
    out.force_closure = qr.force_closure;
    out.epsilon_l1 = qr.epsilon_l1;
    out.volume_l1 = qr.volume_l1;
    out.status = qr.force_closure ? planner::GraspStatus::kForceClosure
                                  : planner::GraspStatus::kNoForceClosure;
  }

  // --- Phase 2: lift test.
  if (opt.lift_test) {
    const double z0 = Eg(sc.obj->getWorldTransform().getOrigin()).z();
    const int n_up = static_cast<int>(std::ceil(opt.lift_height / (opt.lift_speed * dt)));
    const int n_hold = static_cast<int>(std::lround(opt.lift_hold / dt));
    for (int k = 1; k <= n_up + n_hold; ++k) {
      read_state();
      scan(true);
      control(t - t_close0);
      actuate(tau + gravity_ff());
      log_row(2);
      Isometry3d X = X_WH_grasp;
      X.translation().z() += opt.lift_height * std::min(1.0, static_cast<double>(k) / n_up);
      step_world(X);
    }
    read_state();
    const ContactSummary cs = scan(true);
    const double rise = Eg(sc.obj->getWorldTransform().getOrigin()).z() - z0;
    out.lifted = cs.hand_object && rise > 0.8 * opt.lift_height;
  }
  out.max_penetration = max_pen;
  out.sim_time = t;
  out.steps = steps;
  return finish(out);
}

}  // namespace graspx::dynamics
