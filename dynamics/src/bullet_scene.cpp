// The Bullet world of a dynamic grasp execution (see bullet_scene.h).
#include "bullet_scene.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <stdexcept>
#include <utility>

#include <Eigen/Eigenvalues>

#include "bullet_multibody.h"
#include "bullet_shapes.h"
#include "fixup_world.h"
#include "graspx/hands/kinematics.h"
#include "graspx/planner/materials.h"

namespace graspx::dynamics {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

HandMaterials HandMaterialsOf(const hands::HandModel& hand, const std::string& object_material) {
  HandMaterials m;
  m.object = object_material;
  for (const hands::Link& link : hand.links()) {
    m.link.push_back(link.material);
    m.pad.emplace_back();
    for (const hands::TactileSensor& sensor : link.sensors) m.pad.back().push_back(sensor.material);
  }
  return m;
}

std::pair<double, double> JointRange(const hands::HandModel& hand, int j) {
  const hands::Joint& joint = hand.joint(j);
  const hands::Dof& dof = hand.dof(hand.dof_of_joint(j));
  const hands::Coupling& c = dof.joints[hand.coupling_of_joint(j)];
  double a = c.ratio * dof.lower + c.offset, b = c.ratio * dof.upper + c.offset;
  if (a > b) std::swap(a, b);
  const double lower = std::max(joint.lower, a), upper = std::min(joint.upper, b);
  return lower <= upper ? std::make_pair(lower, upper) : std::make_pair(joint.lower, joint.upper);
}

namespace {

constexpr int kGroupTable = 1;
constexpr int kGroupHand = 2;
constexpr int kGroupObject = 4;
constexpr int kTableIndex = -1;   // btCollisionObject user index of the table
constexpr int kObjectIndex = -2;  // ... of the object (hand bodies: their index)

/// Body frame B of a rigid body: origin at the COM, axes the principal axes.
struct MassFrame {
  Isometry3d X_FB = Isometry3d::Identity();  // B in the frame F of the inputs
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

struct HandBody {
  btCollisionObject* co = nullptr;            // the body (rigid bodies) or its collider (multibody)
  btRigidBody* rb = nullptr;                  // rigid bodies only
  Isometry3d X_HB0 = Isometry3d::Identity();  // body frame in H at the start
  std::vector<int> child_links;               // compound child index -> link
  std::vector<int> links;                     // the links of the body
};

/// What the pair cull of one scene needs besides the shapes' bounds.
struct CullRules {
  /// m: Bullet makes no contact point between surfaces (margins included)
  /// farther apart than this: the largest contact breaking threshold of the
  /// scene's manifolds.
  btScalar slack = 0;
  const std::vector<std::vector<bool>>* collide = nullptr;  // per hand link pair
};

/// A conservative bound of one convex shape of the scene (with its margin)
/// in its frame C: the capsule of radius `radius` (m) around the segment
/// a_C..b_C (a sphere when they are equal). The table's record stands for
/// the half-space below its top. Set as the shape's user pointer.
struct ShapeBound {
  static constexpr int kTag = 0x67787062;  // btCollisionShape user index 2 of ours
  const CullRules* rules = nullptr;
  btVector3 a_C{0, 0, 0}, b_C{0, 0, 0};
  btScalar radius = 0;
  int link = -1;  // hand link, -1 for the object and the table
  bool table = false;
  btScalar table_top_W = 0;  // z of the table top (m)
};

/// Squared distance between the segments p0..p1 and q0..q1 (Ericson,
/// Real-Time Collision Detection, 5.1.9).
btScalar SegmentDistance2(const btVector3& p0, const btVector3& p1, const btVector3& q0,
                          const btVector3& q1) {
  const btVector3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const btScalar a = d1.dot(d1), e = d2.dot(d2), f = d2.dot(r);
  constexpr btScalar kTiny = 1e-12f;
  btScalar sc = 0, tc = 0;
  if (a <= kTiny && e <= kTiny) return r.length2();
  if (a <= kTiny) {
    tc = btClamped(f / e, btScalar(0), btScalar(1));
  } else {
    const btScalar c = d1.dot(r);
    if (e <= kTiny) {
      sc = btClamped(-c / a, btScalar(0), btScalar(1));
    } else {
      const btScalar b = d1.dot(d2), denom = a * e - b * b;
      sc = denom > kTiny ? btClamped((b * f - c * e) / denom, btScalar(0), btScalar(1)) : 0;
      tc = (b * sc + f) / e;
      if (tc < 0) {
        tc = 0;
        sc = btClamped(-c / a, btScalar(0), btScalar(1));
      } else if (tc > 1) {
        tc = 1;
        sc = btClamped((b - c) / a, btScalar(0), btScalar(1));
      }
    }
  }
  return (p0 + d1 * sc - (q0 + d2 * tc)).length2();
}

const ShapeBound* BoundOf(const btCollisionObjectWrapper* w) {
  const btCollisionShape* shape = w->getCollisionShape();
  if (shape->getUserIndex2() != ShapeBound::kTag) return nullptr;
  return static_cast<const ShapeBound*>(shape->getUserPointer());
}

/// Whether the pair of convex shapes can make no contact point now: hand
/// links that do not collide with each other (the self-collision rule:
/// their points would be removed before the solver), or bounds farther
/// apart than the contact distance (for the table: the shape's lowest
/// point, by its support mapping, above the top by more than that).
bool CannotTouch(const btCollisionObjectWrapper* w0, const btCollisionObjectWrapper* w1) {
  const ShapeBound* a = BoundOf(w0);
  const ShapeBound* b = BoundOf(w1);
  if (a == nullptr || b == nullptr || a->rules != b->rules) return false;
  if (a->table != b->table) {
    const btCollisionObjectWrapper* w = a->table ? w1 : w0;
    const btTransform& X_WC = w->getWorldTransform();
    const btVector3 down_C = X_WC.getBasis().transpose() * btVector3(0, 0, -1);
    const auto* shape = static_cast<const btConvexShape*>(w->getCollisionShape());
    const btVector3 low_W = X_WC * shape->localGetSupportingVertex(down_C);
    return low_W.z() - (a->table ? a : b)->table_top_W > a->rules->slack;
  }
  if (a->table) return false;
  if (a->link >= 0 && b->link >= 0 && !(*a->rules->collide)[a->link][b->link]) return true;
  const btTransform& X_WA = w0->getWorldTransform();
  const btTransform& X_WB = w1->getWorldTransform();
  const btScalar reach = a->radius + b->radius + a->rules->slack;
  return SegmentDistance2(X_WA * a->a_C, X_WA * a->b_C, X_WB * b->a_C, X_WB * b->b_C) >
         reach * reach;
}

/// Bullet's own algorithm for a pair of convex shapes behind a cull: while
/// the pair CannotTouch, the narrow phase (GJK, EPA, box-box) is skipped and
/// only what it would then do is done, the refresh of the pair's manifold
/// points. The manifold is created by the first call, as without the cull,
/// so that Bullet's manifolds and the solver's rows keep their order: the
/// results are the same, bit for bit.
class CulledAlgorithm : public btCollisionAlgorithm {
 public:
  CulledAlgorithm(const btCollisionAlgorithmConstructionInfo& ci, btCollisionAlgorithm* inner)
      : btCollisionAlgorithm(ci), inner_(inner) {}
  ~CulledAlgorithm() override {
    inner_->~btCollisionAlgorithm();
    m_dispatcher->freeCollisionAlgorithm(inner_);
  }
  void processCollision(const btCollisionObjectWrapper* w0, const btCollisionObjectWrapper* w1,
                        const btDispatcherInfo& info, btManifoldResult* result) override {
    if (!primed_ || !CannotTouch(w0, w1)) {
      inner_->processCollision(w0, w1, info, result);
      primed_ = true;
      return;
    }
    manifolds_.resize(0);
    inner_->getAllContactManifolds(manifolds_);
    for (int i = 0; i < manifolds_.size(); ++i) {
      result->setPersistentManifold(manifolds_[i]);
      result->refreshContactPoints();
    }
  }
  btScalar calculateTimeOfImpact(btCollisionObject* b0, btCollisionObject* b1,
                                 const btDispatcherInfo& info, btManifoldResult* result) override {
    return inner_->calculateTimeOfImpact(b0, b1, info, result);
  }
  void getAllContactManifolds(btManifoldArray& manifolds) override {
    inner_->getAllContactManifolds(manifolds);
  }

 private:
  btCollisionAlgorithm* inner_;
  bool primed_ = false;
  btManifoldArray manifolds_;
};

/// Creates Bullet's algorithm of a shape-type pair behind a CulledAlgorithm.
struct CulledCreateFunc : btCollisionAlgorithmCreateFunc {
  explicit CulledCreateFunc(btCollisionAlgorithmCreateFunc* inner) : inner(inner) {}
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                 const btCollisionObjectWrapper* w0,
                                                 const btCollisionObjectWrapper* w1) override {
    btCollisionAlgorithm* algorithm = inner->CreateCollisionAlgorithm(ci, w0, w1);
    void* mem = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(CulledAlgorithm));
    return new (mem) CulledAlgorithm(ci, algorithm);
  }
  btCollisionAlgorithmCreateFunc* inner;
};

/// The bound of a convex shape in its frame C: the segment a_C..b_C of a
/// capsule (btCapsuleShape*), the points of a hull (btConvexHullShape)
/// about their box centre, else the sphere around the shape's box (margins
/// included).
void BoundShape(const btCollisionShape* shape, ShapeBound* c) {
  if (shape->getShapeType() == CAPSULE_SHAPE_PROXYTYPE) {
    const auto* cap = static_cast<const btCapsuleShape*>(shape);
    btVector3 half(0, 0, 0);
    half[cap->getUpAxis()] = cap->getHalfHeight();
    c->a_C = -half;
    c->b_C = half;
    c->radius = cap->getRadius();
    return;
  }
  btVector3 lo, hi;
  shape->getAabb(btTransform::getIdentity(), lo, hi);
  c->a_C = c->b_C = 0.5 * (lo + hi);
  c->radius = 0.5 * (hi - lo).length();
  if (shape->getShapeType() != CONVEX_HULL_SHAPE_PROXYTYPE) return;
  const auto* hull = static_cast<const btConvexHullShape*>(shape);
  btScalar r2 = 0;
  for (int i = 0; i < hull->getNumPoints(); ++i)
    r2 = std::max(r2, (hull->getUnscaledPoints()[i] - c->a_C).length2());
  c->radius = std::sqrt(r2) + hull->getMargin();
}

}  // namespace

struct BulletScene::Impl {
  const objects::Object& object;
  const hands::HandModel& hand;
  SceneParams params;
  MovingParts moving;
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> rigid_bodies;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints;
  btRigidBody* table = nullptr;
  btRigidBody* obj = nullptr;
  Isometry3d X_OB_obj = Isometry3d::Identity();  // object body frame in O
  std::vector<HandBody> bodies;                  // [0]: the root (kinematic)
  std::vector<int> link_body;
  std::vector<Isometry3d> X_BL;           // link frame in its body frame
  std::vector<btHingeConstraint*> hinge;  // per joint (moving only)
  Eigen::VectorXd q_lock;                 // joint positions of the preshape
  Isometry3d X_WH = Isometry3d::Identity();
  // Friction: per link against the object and the table, per link and pad
  // against the object, per link pair.
  std::vector<double> mu_object, mu_table;
  std::vector<std::vector<double>> mu_pad_object;
  std::vector<std::vector<double>> mu_links;
  std::vector<std::vector<bool>> collide;  // per link pair
  CullRules cull;
  std::deque<ShapeBound> bounds;  // user pointers of the compound children and the table
  std::vector<std::unique_ptr<CulledCreateFunc>> culled_create;
  // The multibody hand (params.multibody(); last: removed from the world
  // before it is destroyed), its link per body (-1: the base).
  std::vector<int> body_joint;  // per body: the joint that moves it (-1: the root)
  std::unique_ptr<MultiBodyHand> multibody;

  Impl(const objects::Object& o, const hands::HandModel& h, const SceneParams& p)
      : object(o), hand(h), params(p) {}
  ~Impl();

  btRigidBody* AddBody(double mass, const Vector3d& inertia, btCollisionShape* shape,
                       const Isometry3d& X_WB, int group, int mask, int index);
  void BuildTable(const HandMaterials& m);
  void BuildObject();
  void BuildHand(const hands::GraspType& grasp);
  void BuildHinges();
  /// The multibody hand of the bodies BuildHand made (params.multibody()).
  void BuildMultiBody(const std::vector<btCollisionShape*>& body_shapes,
                      const std::vector<double>& body_mass,
                      const std::vector<Vector3d>& body_principal);
  /// Friction tables and the link pairs that collide (validates materials).
  void SetupContactRules(const HandMaterials& m);
  /// Link pairs that penetrate deeper than `depth` (m) at the preshape do
  /// not collide in this execution (the solver would blow them apart).
  void ExcludePairsPenetratingAtStart(double depth);
  /// Hand body pairs without any colliding link pair never meet.
  void IgnoreNonCollidingBodies();
  /// Bounds of every compound child of `body` for the pair cull; `links`:
  /// the child's hand link, empty for the object.
  void BoundChildren(btCollisionObject* body, const std::vector<int>& links);
  void BoundTable();
  /// Puts Bullet's algorithms of the convex shape pairs behind the cull.
  void InstallCull();

  int LinkOf(const btCollisionObject* c, int child) const {
    const int b = c->getUserIndex();
    if (b < 0 || child < 0 || child >= static_cast<int>(bodies[b].child_links.size())) return -1;
    return bodies[b].child_links[child];
  }
  Isometry3d LinkPose(int l) const {
    return Eg(bodies[link_body[l]].co->getWorldTransform()) * X_BL[l];
  }
  /// Friction of link `l` with the object at p_L (link frame): its first pad
  /// holding the point (hands::OnSensorPatch), else the link's own.
  double ObjectFriction(int l, const Vector3d& p_L) const {
    const auto& sensors = hand.link(l).sensors;
    for (std::size_t i = 0; i < sensors.size(); ++i)
      if (hands::OnSensorPatch(sensors[i], p_L)) return mu_pad_object[l][i];
    return mu_object[l];
  }
  /// Fixes up the points of the last collision detection: drops hand-hand
  /// points of links that do not collide, sets every hand point's friction.
  void FixupContacts();
};

namespace {

using GraspWorld = FixupWorld<btDiscreteDynamicsWorld, btConstraintSolver>;

}  // namespace

BulletScene::Impl::~Impl() {
  if (!world) return;
  for (auto& c : constraints) world->removeConstraint(c.get());
  for (auto& b : rigid_bodies) world->removeRigidBody(b.get());
}

btRigidBody* BulletScene::Impl::AddBody(double mass, const Vector3d& inertia,
                                        btCollisionShape* shape, const Isometry3d& X_WB, int group,
                                        int mask, int index) {
  btRigidBody::btRigidBodyConstructionInfo ci(mass, nullptr, shape, Bt(inertia));
  ci.m_startWorldTransform = Bt(X_WB);
  auto body = std::make_unique<btRigidBody>(ci);
  body->setActivationState(DISABLE_DEACTIVATION);
  body->setUserIndex(index);
  body->setRestitution(0.0);
  btRigidBody* p = body.get();
  world->addRigidBody(p, group, mask);
  rigid_bodies.push_back(std::move(body));
  return p;
}

void BulletScene::Impl::BuildTable(const HandMaterials& m) {
  // A static 4 m x 4 m x 0.2 m slab with its top at z = 0 (a box, not a
  // plane: a plane's infinite bounds would test every piece of a decomposed
  // object against it).
  auto slab = std::make_unique<btBoxShape>(btVector3(2.0, 2.0, 0.1));
  slab->setMargin(0.002);
  Isometry3d X_WT = Isometry3d::Identity();
  X_WT.translation() = Vector3d(0, 0, -0.1);
  table = AddBody(0, Vector3d::Zero(), slab.get(), X_WT, kGroupTable, kGroupHand | kGroupObject,
                  kTableIndex);
  shapes.push_back(std::move(slab));
  // The object's friction is 1, so Bullet's product rule gives the table's.
  table->setFriction(planner::FrictionCoefficient(m.object, m.table));
}

void BulletScene::Impl::BuildObject() {
  const auto& mp = object.mass_properties();
  const MassFrame mf = PrincipalFrame(mp.mass, mp.p_OScm, mp.I_SScm_O);
  X_OB_obj = mf.X_FB;
  auto compound = std::make_unique<btCompoundShape>();
  for (PlacedShape& ps : ObjectShapes(object, X_OB_obj.inverse())) {
    compound->addChildShape(Bt(ps.X_BS), ps.shape.get());
    shapes.push_back(std::move(ps.shape));
  }
  obj = AddBody(mf.mass, mf.principal, compound.get(), X_OB_obj, kGroupObject,
                kGroupHand | kGroupTable, kObjectIndex);
  shapes.push_back(std::move(compound));
  obj->setFriction(1.0);
}

void BulletScene::Impl::BuildHand(const hands::GraspType& grasp) {
  // Links merged into bodies across welded joints; the root body is
  // kinematic (held by the arm).
  const int nl = hand.num_links();
  q_lock = hands::JointPositions(hand, grasp.preshape);
  const auto X_HL = hands::ForwardKinematics(hand, q_lock);
  link_body.assign(nl, 0);
  bodies.assign(1, HandBody{});
  body_joint.assign(1, -1);
  for (int l = 1; l < nl; ++l) {
    const int j = hand.link(l).parent_joint;
    if (j >= 0 && moving.joint[j]) {
      bodies.push_back(HandBody{});
      body_joint.push_back(j);
      link_body[l] = static_cast<int>(bodies.size()) - 1;
    } else {
      link_body[l] = j >= 0 ? link_body[hand.joint(j).parent_link] : 0;
    }
  }
  for (int l = 0; l < nl; ++l) bodies[link_body[l]].links.push_back(l);
  X_BL.assign(nl, Isometry3d::Identity());
  const int mask = kGroupObject | kGroupTable | (params.self_pairs.empty() ? 0 : kGroupHand);
  std::vector<btCollisionShape*> body_shapes;  // multibody: the bodies' made later
  std::vector<double> body_mass;
  std::vector<Vector3d> body_principal;
  for (int b = 0; b < static_cast<int>(bodies.size()); ++b) {
    HandBody& hb = bodies[b];
    double mass = 0;
    Vector3d c = Vector3d::Zero();
    for (int l : hb.links) {
      mass += hand.link(l).mass;
      c += hand.link(l).mass * (X_HL[l] * hand.link(l).p_LLcm);
    }
    Matrix3d I = Matrix3d::Zero();
    if (mass > 1e-6) {
      c /= mass;
      for (int l : hb.links) {
        const auto& lk = hand.link(l);
        const Matrix3d R = X_HL[l].linear();
        const Vector3d d = X_HL[l] * lk.p_LLcm - c;
        I += R * lk.I_LLcm * R.transpose() +
             lk.mass * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
      }
    } else {
      mass = 1e-3;
      c = X_HL[b == 0 ? 0 : hand.joint(body_joint[b]).child_link].translation();
      I = 1e-8 * Matrix3d::Identity();
    }
    if (b > 0 && params.options.joint_armature > 0) {
      // The reflected rotor inertia about the joint axis (the child link
      // frame is the joint frame rotated about it: same axis).
      const hands::Joint& jt = hand.joint(body_joint[b]);
      const Vector3d a_H = X_HL[jt.child_link].linear() * jt.axis_J.normalized();
      I += params.options.joint_armature * a_H * a_H.transpose();
    }
    MassFrame mf = PrincipalFrame(mass, c, I);
    if (b == 0) mf.X_FB = Isometry3d::Identity();
    hb.X_HB0 = mf.X_FB;
    auto compound = std::make_unique<btCompoundShape>();
    for (int l : hb.links) {
      X_BL[l] = hb.X_HB0.inverse() * X_HL[l];
      for (const auto& sh : hand.link(l).collision) {
        for (auto& piece : BulletPieces(sh, 0.0005)) {
          compound->addChildShape(Bt(X_BL[l] * sh.X_FS), piece.get());
          hb.child_links.push_back(l);
          shapes.push_back(std::move(piece));
        }
      }
    }
    if (params.multibody()) {
      body_shapes.push_back(compound.get());
      body_mass.push_back(mass);
      body_principal.push_back(mf.principal);
      shapes.push_back(std::move(compound));
      continue;
    }
    const Isometry3d X_WB = X_WH * hb.X_HB0;
    hb.co = hb.rb = AddBody(b == 0 ? 0.0 : mass, b == 0 ? Vector3d::Zero() : mf.principal,
                            compound.get(), X_WB, kGroupHand, mask, b);
    shapes.push_back(std::move(compound));
    if (b == 0)
      hb.rb->setCollisionFlags(hb.rb->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    hb.rb->setFriction(1.0);  // every hand point's friction is set in FixupContacts
    hb.rb->setDamping(0.0, 0.0);
  }
  if (params.multibody()) BuildMultiBody(body_shapes, body_mass, body_principal);
}

void BulletScene::Impl::BuildMultiBody(const std::vector<btCollisionShape*>& body_shapes,
                                       const std::vector<double>& body_mass,
                                       const std::vector<Vector3d>& body_principal) {
  // Body b >= 1 is the multibody's link b - 1, a revolute joint about the
  // axis of the joint that moves it: B in its parent body P at angle q is
  // X_BL[parent link] * X_PJ * Rot(axis_J, q) * X_BL[child link]^-1 (the
  // child link frame is J rotated by q).
  std::vector<MultiBodyLinkSpec> specs(bodies.size() - 1);
  for (std::size_t b = 1; b < bodies.size(); ++b) {
    const int j = body_joint[b];
    const hands::Joint& jt = hand.joint(j);
    MultiBodyLinkSpec& l = specs[b - 1];
    l.mass = body_mass[b];
    l.principal = body_principal[b];
    l.parent = link_body[jt.parent_link] - 1;
    l.X_PB_zero = X_BL[jt.parent_link] * jt.X_PJ * X_BL[jt.child_link].inverse();
    l.axis_B = X_BL[jt.child_link].linear() * jt.axis_J.normalized();
    l.p_BJ = X_BL[jt.child_link].translation();
    l.q_start = q_lock(j);
    std::tie(l.lower, l.upper) = JointRange(hand, j);
    l.shape = body_shapes[b];
  }
  const int mask = kGroupObject | kGroupTable | (params.self_pairs.empty() ? 0 : kGroupHand);
  multibody = std::make_unique<MultiBodyHand>(world.get(), X_WH * bodies[0].X_HB0, body_shapes[0],
                                              specs, kGroupHand, mask);
  for (std::size_t b = 0; b < bodies.size(); ++b) bodies[b].co = multibody->collider(b);
}

void BulletScene::Impl::BuildHinges() {
  // Hinges for the moving joints (angle = q by construction: at q = 0 the
  // child link frame coincides with J), with the joint limits.
  hinge.assign(hand.num_joints(), nullptr);
  if (params.multibody()) return;  // joints of the multibody
  for (int j = 0; j < hand.num_joints(); ++j) {
    if (!moving.joint[j]) continue;
    const auto& jt = hand.joint(j);
    const int bp = link_body[jt.parent_link], bc = link_body[jt.child_link];
    Isometry3d Rz = Isometry3d::Identity();
    Rz.linear() = ZToAxis(jt.axis_J);
    const Isometry3d frameA = X_BL[jt.parent_link] * jt.X_PJ * Rz;
    const Isometry3d frameB = X_BL[jt.child_link] * Rz;
    auto h = std::make_unique<btHingeConstraint>(*bodies[bp].rb, *bodies[bc].rb, Bt(frameA),
                                                 Bt(frameB), true);
    const auto [lower, upper] = JointRange(hand, j);
    h->setLimit(lower, upper, 0.9, 0.3, 1.0);
    h->setParam(BT_CONSTRAINT_ERP, static_cast<btScalar>(params.options.joint_erp));
    hinge[j] = h.get();
    // Collisions of the two bodies are decided by the self-collision pairs.
    world->addConstraint(h.get(), false);
    constraints.push_back(std::move(h));
  }
}

void BulletScene::Impl::SetupContactRules(const HandMaterials& m) {
  const int nl = hand.num_links();
  mu_object.assign(nl, 0.0);
  mu_table.assign(nl, 0.0);
  mu_pad_object.assign(nl, {});
  mu_links.assign(nl, std::vector<double>(nl, 0.0));
  collide.assign(nl, std::vector<bool>(nl, false));
  for (int l = 0; l < nl; ++l) {
    mu_object[l] = planner::FrictionCoefficient(m.link[l], m.object);
    mu_table[l] = planner::FrictionCoefficient(m.link[l], m.table);
    for (const std::string& pad : m.pad[l])
      mu_pad_object[l].push_back(planner::FrictionCoefficient(pad, m.object));
    for (int k = 0; k < nl; ++k)
      mu_links[l][k] = planner::FrictionCoefficient(m.link[l], m.link[k]);
  }
  for (const auto& [a, b] : params.self_pairs) {
    if (a < 0 || b < 0 || a >= nl || b >= nl || a == b)
      throw std::invalid_argument("BulletScene: bad self-collision pair");
    collide[a][b] = collide[b][a] = true;
  }
}

void BulletScene::Impl::ExcludePairsPenetratingAtStart(double depth) {
  world->performDiscreteCollisionDetection();
  const int nm = dispatcher->getNumManifolds();
  for (int i = 0; i < nm; ++i) {
    btPersistentManifold* man = dispatcher->getManifoldByIndexInternal(i);
    if (man->getBody0()->getUserIndex() < 0 || man->getBody1()->getUserIndex() < 0) continue;
    for (int p = 0; p < man->getNumContacts(); ++p) {
      const btManifoldPoint& cp = man->getContactPoint(p);
      if (cp.getDistance() >= -depth) continue;
      const int la = LinkOf(man->getBody0(), cp.m_index0);
      const int lb = LinkOf(man->getBody1(), cp.m_index1);
      if (la < 0 || lb < 0) continue;
      collide[la][lb] = collide[lb][la] = false;
    }
  }
}

void BulletScene::Impl::IgnoreNonCollidingBodies() {
  if (multibody) {
    const int n = static_cast<int>(bodies.size());
    std::vector<std::vector<bool>> pairs(n, std::vector<bool>(n, false));
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        for (int la : bodies[a].links)
          for (int lb : bodies[b].links) pairs[a][b] = pairs[a][b] || (a != b && collide[la][lb]);
      }
    }
    multibody->SetBodyPairs(std::move(pairs));
    return;
  }
  for (int a = 0; a < static_cast<int>(bodies.size()); ++a) {
    for (int b = a + 1; b < static_cast<int>(bodies.size()); ++b) {
      bool any = false;
      for (int la : bodies[a].links)
        for (int lb : bodies[b].links) any = any || collide[la][lb];
      if (!any) {
        bodies[a].rb->setIgnoreCollisionCheck(bodies[b].rb, true);
        bodies[b].rb->setIgnoreCollisionCheck(bodies[a].rb, true);
      }
    }
  }
}

void BulletScene::Impl::BoundChildren(btCollisionObject* body, const std::vector<int>& links) {
  auto* compound = static_cast<btCompoundShape*>(body->getCollisionShape());
  for (int i = 0; i < compound->getNumChildShapes(); ++i) {
    ShapeBound& c = bounds.emplace_back();
    c.rules = &cull;
    c.link = links.empty() ? -1 : links[i];
    btCollisionShape* child = compound->getChildShape(i);
    BoundShape(child, &c);
    child->setUserPointer(&c);
    child->setUserIndex2(ShapeBound::kTag);
  }
  if (dispatcher->getDispatcherFlags() &
      btCollisionDispatcher::CD_USE_RELATIVE_CONTACT_BREAKING_THRESHOLD) {
    cull.slack =
        std::max(cull.slack, compound->getContactBreakingThreshold(gContactBreakingThreshold));
  } else {
    cull.slack = gContactBreakingThreshold;
  }
}

void BulletScene::Impl::BoundTable() {
  ShapeBound& c = bounds.emplace_back();
  c.rules = &cull;
  c.table = true;
  btVector3 lo, hi;
  table->getCollisionShape()->getAabb(table->getWorldTransform(), lo, hi);
  c.table_top_W = hi.z();
  table->getCollisionShape()->setUserPointer(&c);
  table->getCollisionShape()->setUserIndex2(ShapeBound::kTag);
}

void BulletScene::Impl::InstallCull() {
  cull.collide = &collide;
  BoundTable();
  BoundChildren(obj, {});
  for (const HandBody& hb : bodies) BoundChildren(hb.co, hb.child_links);
  cull.slack *= 1.01f;  // rounding (single precision)
  const int kinds[] = {BOX_SHAPE_PROXYTYPE, CYLINDER_SHAPE_PROXYTYPE, CAPSULE_SHAPE_PROXYTYPE,
                       SPHERE_SHAPE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE};
  for (int k0 : kinds) {
    for (int k1 : kinds) {
      culled_create.push_back(
          std::make_unique<CulledCreateFunc>(config->getCollisionAlgorithmCreateFunc(k0, k1)));
      dispatcher->registerCollisionCreateFunc(k0, k1, culled_create.back().get());
    }
  }
}

void BulletScene::Impl::FixupContacts() {
  const int nm = dispatcher->getNumManifolds();
  for (int i = 0; i < nm; ++i) {
    btPersistentManifold* man = dispatcher->getManifoldByIndexInternal(i);
    const btCollisionObject* a = man->getBody0();
    const btCollisionObject* b = man->getBody1();
    const int ia = a->getUserIndex(), ib = b->getUserIndex();
    if (ia < 0 && ib < 0) continue;  // object-table: the bodies' product rule
    for (int p = man->getNumContacts() - 1; p >= 0; --p) {
      btManifoldPoint& cp = man->getContactPoint(p);
      const int la = ia >= 0 ? LinkOf(a, cp.m_index0) : -1;
      const int lb = ib >= 0 ? LinkOf(b, cp.m_index1) : -1;
      if (ia >= 0 && ib >= 0) {  // hand-hand
        if (la < 0 || lb < 0 || !collide[la][lb]) {
          man->removeContactPoint(p);
          continue;
        }
        cp.m_combinedFriction = mu_links[la][lb];
        continue;
      }
      const int link = ia >= 0 ? la : lb;
      if (link < 0) continue;
      const int other = ia >= 0 ? ib : ia;
      if (other == kTableIndex) {
        cp.m_combinedFriction = mu_table[link];
        continue;
      }
      const Vector3d p_W = Eg(ia >= 0 ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB());
      cp.m_combinedFriction = ObjectFriction(link, LinkPose(link).inverse() * p_W);
    }
  }
}

namespace {

void SetSolverInfo(const SceneParams& p, btContactSolverInfo* info) {
  info->m_numIterations = p.options.solver_iterations;
  // The world's erp is the contacts' (the hinges have their own, joint_erp);
  // erp2 is that of the split-impulse pass.
  info->m_erp = info->m_erp2 = static_cast<btScalar>(p.options.contact_erp);
  if (p.options.split_impulse) {
    info->m_splitImpulse = 1;
    info->m_splitImpulsePenetrationThreshold = 0;
  }
  info->m_warmstartingFactor = static_cast<btScalar>(p.options.warm_starting);
  if (p.options.friction_directions == 2) info->m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  if (p.multibody() && p.options.warm_starting > 0) {
    // Bullet's multibody solver starts its contact and joint rows from zero
    // unless asked (rigid-body rows: m_warmstartingFactor, above); the same
    // factor.
    info->m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
    info->m_articulatedWarmstartingFactor = static_cast<btScalar>(p.options.warm_starting);
  }
}

}  // namespace

BulletScene::BulletScene(const objects::Object& object, const hands::HandModel& hand,
                         const hands::GraspType& grasp, const Isometry3d& X_WH,
                         const HandMaterials& materials, const SceneParams& params)
    : impl_(std::make_unique<Impl>(object, hand, params)) {
  Impl& s = *impl_;
  s.moving = MovingPartsOf(hand, grasp, params.options.drive_all_dofs);
  s.X_WH = X_WH;
  // Pools of 512 manifolds and algorithms instead of Bullet's 4096 each:
  // touching the 4 MB of the default pools (page faults) cost about 3 % of
  // a 5 s Barrett execution; beyond the pools Bullet allocates from the heap.
  btDefaultCollisionConstructionInfo pools;
  pools.m_defaultMaxPersistentManifoldPoolSize = 512;
  pools.m_defaultMaxCollisionAlgorithmPoolSize = 512;
  s.config = std::make_unique<btDefaultCollisionConfiguration>(pools);
  s.dispatcher = std::make_unique<btCollisionDispatcher>(s.config.get());
  s.broadphase = std::make_unique<btDbvtBroadphase>();
  if (params.multibody()) {
    s.world = MakeMultiBodyWorld(
        s.dispatcher.get(), s.broadphase.get(), s.config.get(), [&s] { s.FixupContacts(); },
        &s.solver);
  } else {
    s.solver = std::make_unique<btSequentialImpulseConstraintSolver>();
    s.world = std::make_unique<GraspWorld>(s.dispatcher.get(), s.broadphase.get(), s.solver.get(),
                                           s.config.get(), [&s] { s.FixupContacts(); });
  }
  s.world->setGravity(btVector3(0, 0, -kGravity));
  SetSolverInfo(params, &s.world->getSolverInfo());
  s.SetupContactRules(materials);
  s.BuildTable(materials);
  s.BuildObject();
  s.BuildHand(grasp);
  s.BuildHinges();
  if (params.options.cull_pairs) s.InstallCull();
  if (!params.self_pairs.empty()) s.ExcludePairsPenetratingAtStart(1e-4);
  s.IgnoreNonCollidingBodies();
}

BulletScene::~BulletScene() = default;

const MovingParts& BulletScene::moving() const { return impl_->moving; }

void BulletScene::ReadJoints(Eigen::VectorXd* q, Eigen::VectorXd* qd) const {
  const Impl& s = *impl_;
  const int nj = s.hand.num_joints();
  q->resize(nj);
  qd->resize(nj);
  for (int j = 0; j < nj; ++j) {
    if (!s.moving.joint[j]) {
      (*q)(j) = s.q_lock(j);
      (*qd)(j) = 0.0;
      continue;
    }
    const auto& jt = s.hand.joint(j);
    if (s.multibody) {
      const int link = s.link_body[jt.child_link] - 1;
      (*q)(j) = s.multibody->JointAngle(link);
      (*qd)(j) = s.multibody->JointRate(link);
      continue;
    }
    const Isometry3d X_WJ = s.LinkPose(jt.parent_link) * jt.X_PJ;
    const Matrix3d R = X_WJ.linear().transpose() * s.LinkPose(jt.child_link).linear();
    const Eigen::Quaterniond qt(R);
    double a = 2.0 * std::atan2(qt.vec().dot(jt.axis_J), qt.w());
    if (a > M_PI) a -= 2 * M_PI;
    if (a < -M_PI) a += 2 * M_PI;
    (*q)(j) = a;
    const Vector3d wc = Eg(s.bodies[s.link_body[jt.child_link]].rb->getAngularVelocity());
    const Vector3d wp = Eg(s.bodies[s.link_body[jt.parent_link]].rb->getAngularVelocity());
    (*qd)(j) = (wc - wp).dot(X_WJ.linear() * jt.axis_J);
  }
}

std::vector<Isometry3d> BulletScene::LinkPoses() const {
  std::vector<Isometry3d> X_WL(impl_->hand.num_links());
  for (int l = 0; l < impl_->hand.num_links(); ++l) X_WL[l] = impl_->LinkPose(l);
  return X_WL;
}

Isometry3d BulletScene::ObjectPose() const {
  return Eg(impl_->obj->getWorldTransform()) * impl_->X_OB_obj.inverse();
}

Vector3d BulletScene::ObjectCom() const { return Eg(impl_->obj->getWorldTransform().getOrigin()); }

const Isometry3d& BulletScene::wrist_pose() const { return impl_->X_WH; }

void BulletScene::SetWristPose(const Isometry3d& X_WH) {
  impl_->X_WH = X_WH;
  if (impl_->multibody) {
    impl_->multibody->SetBasePose(X_WH * impl_->bodies[0].X_HB0);
    return;
  }
  impl_->bodies[0].rb->setWorldTransform(Bt(X_WH * impl_->bodies[0].X_HB0));
}

void BulletScene::Apply(const std::vector<JointCommand>& commands) {
  Impl& s = *impl_;
  const double dt = s.params.options.step;
  if (s.multibody) {
    for (int j = 0; j < s.hand.num_joints(); ++j) {
      if (!s.moving.joint[j]) continue;
      const JointCommand& c = commands[j];
      const int link = s.link_body[s.hand.joint(j).child_link] - 1;
      if (c.torque != 0.0) s.multibody->AddJointTorque(link, c.torque);
      s.multibody->SetMotor(link, c.motor, c.motor_velocity, c.motor_torque * dt);
    }
    return;
  }
  for (int j = 0; j < s.hand.num_joints(); ++j) {
    btHingeConstraint* h = s.hinge[j];
    if (h == nullptr) continue;
    const JointCommand& c = commands[j];
    const auto& jt = s.hand.joint(j);
    if (c.torque != 0.0) {
      const Vector3d a_W = (s.LinkPose(jt.parent_link) * jt.X_PJ).linear() * jt.axis_J;
      s.bodies[s.link_body[jt.child_link]].rb->applyTorque(Bt(c.torque * a_W));
      if (s.link_body[jt.parent_link] != 0)
        s.bodies[s.link_body[jt.parent_link]].rb->applyTorque(Bt(-c.torque * a_W));
    }
    if (c.motor)
      h->enableAngularMotor(true, c.motor_velocity, c.motor_torque * dt);
    else
      h->enableAngularMotor(false, 0, 0);
  }
}

void BulletScene::Step() {
  const double dt = impl_->params.options.step;
  if (impl_->multibody) impl_->multibody->UpdateLimitRows(dt);
  impl_->world->stepSimulation(dt, 0, dt);
}

void BulletScene::DetectCollisions() { impl_->world->performDiscreteCollisionDetection(); }

std::vector<ScenePoint> BulletScene::Contacts() const {
  const Impl& s = *impl_;
  std::vector<ScenePoint> out;
  const double dt = s.params.options.step;
  const int nm = s.dispatcher->getNumManifolds();
  for (int i = 0; i < nm; ++i) {
    btPersistentManifold* man = s.dispatcher->getManifoldByIndexInternal(i);
    const btCollisionObject* a = man->getBody0();
    const btCollisionObject* b = man->getBody1();
    int ia = a->getUserIndex(), ib = b->getUserIndex();
    // Canonical order: the hand first, then the object, then the table;
    // `swap` when Bullet's body 1 is our A.
    const bool swap = (ib >= 0 && ia < 0) || (ia == kTableIndex && ib == kObjectIndex);
    for (int p = 0; p < man->getNumContacts(); ++p) {
      const btManifoldPoint& cp = man->getContactPoint(p);
      ScenePoint sp;
      const int la = ia >= 0 ? s.LinkOf(a, cp.m_index0) : -1;
      const int lb = ib >= 0 ? s.LinkOf(b, cp.m_index1) : -1;
      // m_normalWorldOnB points from Bullet's B towards A.
      const Vector3d n = Eg(cp.m_normalWorldOnB);
      sp.link_a = swap ? lb : la;
      sp.link_b = swap ? la : lb;
      sp.p_WA = Eg(swap ? cp.getPositionWorldOnB() : cp.getPositionWorldOnA());
      sp.p_WB = Eg(swap ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB());
      sp.n_W = swap ? n : Vector3d(-n);
      sp.distance = cp.getDistance();
      sp.normal_force = cp.getAppliedImpulse() / dt;
      sp.mu = cp.m_combinedFriction;
      const int other = swap ? ia : ib;
      const int first = swap ? ib : ia;
      if (first >= 0)
        sp.kind = other >= 0             ? PairKind::kHandHand
                  : other == kTableIndex ? PairKind::kHandTable
                                         : PairKind::kHandObject;
      else
        sp.kind = PairKind::kObjectTable;
      out.push_back(sp);
    }
  }
  return out;
}

namespace {

/// Collects whether two objects touch (distance below `threshold`).
struct TouchCallback : btCollisionWorld::ContactResultCallback {
  explicit TouchCallback(double t) : threshold(t) {}
  double threshold;
  bool touching = false;
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                           const btCollisionObjectWrapper*, int, int) override {
    if (cp.getDistance() < threshold) touching = true;
    return 0;
  }
};

}  // namespace

bool BulletScene::RootTouchesTable(double threshold) const {
  TouchCallback cb(threshold);
  impl_->world->contactPairTest(impl_->bodies[0].co, impl_->table, cb);
  return cb.touching;
}

}  // namespace graspx::dynamics
