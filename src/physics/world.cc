#include "lavender/physics/world.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>

#include <BulletCollision/CollisionDispatch/btCompoundCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCompoundCompoundCollisionAlgorithm.h>
#include <Eigen/Eigenvalues>

#include "bullet_scene.h"
#include "lavender/common/error.h"

namespace lavender::physics {

namespace {

// Collision groups: the robot's parts never collide with each other (their
// joints hold them), the static world never with itself.
constexpr int kRobotGroup = 1 << 6;
constexpr int kTerrainGroup = 1 << 7;
constexpr int kCoreGroup = 1 << 8;

// btCollisionObject::getUserIndex() of each kind of object.
constexpr int kTagOther = 0;
constexpr int kTagCores = 1;

// A core contact closer than this counts as touching; Bullet also keeps
// speculative points a few centimetres apart.
constexpr double kTouchDistance_m = 1e-3;
// Wheels start this far above the terrain and drop onto it.
constexpr double kDropHeight_m = 1e-3;

// The child-pair filter on the shape tags (bullet_scene.h): a wheel touches
// the ground with a sphere of its radius and everything else with its URDF
// cylinder. Cylinder-vs-heightfield runs GJK against every triangle under the
// wheel (~20 us a wheel a step at 0.1 m cells), the sphere is analytic; on
// ground the two touch at the same point.
bool child_pair_filter(const btCollisionShape* a, const btCollisionShape* b) {
  const int ta = a->getUserIndex(), tb = b->getUserIndex();
  const bool terrain = ta == kShapeTerrain || tb == kShapeTerrain;
  if (ta == kShapeGroundContact || tb == kShapeGroundContact) return terrain;
  if (ta == kShapeNotGround || tb == kShapeNotGround) return !terrain;
  return true;
}

void install_child_pair_filter() {
  // Bullet's hook is a process-wide function pointer; the filter is pure.
  static std::once_flag once;
  std::call_once(once, [] {
    gCompoundChildShapePairCallback = child_pair_filter;
    gCompoundCompoundChildShapePairCallback = child_pair_filter;
  });
}

std::unique_ptr<btCollisionShape> make_shape(const Shape& s) {
  switch (s.kind) {
    case ShapeKind::kBox: {
      auto box = std::make_unique<btBoxShape>(bt(Eigen::Vector3d(0.5 * s.size)));
      box->setMargin(btScalar(std::min(0.01, 0.25 * s.size.minCoeff())));
      return box;
    }
    case ShapeKind::kCylinder: {
      // URDF cylinders run along z; btCylinderShape would run along y.
      auto cyl = std::make_unique<btCylinderShapeZ>(btVector3(btScalar(s.size.x()), btScalar(s.size.y()),
                                                              btScalar(0.5 * s.size.z())));
      cyl->setMargin(btScalar(std::min(0.01, 0.25 * std::min(s.size.x(), s.size.z()))));
      return cyl;
    }
    case ShapeKind::kSphere:
      return std::make_unique<btSphereShape>(btScalar(s.size.x()));
    case ShapeKind::kMesh:
      break;  // refused by load_urdf
  }
  return nullptr;
}

}  // namespace

struct PhysicsWorld::Bullet {
  struct Body {
    int anchor = 0;                                     // the link whose frame the group uses
    Eigen::Isometry3d anchor_from_body;                 // body frame = COM, principal axes
    std::unique_ptr<btCompoundShape> shape;
    std::vector<std::unique_ptr<btCollisionShape>> children;
    std::unique_ptr<btRigidBody> body;
  };
  struct Drive {
    btHingeConstraint* hinge = nullptr;
    bool left = false;
    double to_joint_speed = 0;  // hinge target per m/s of surface speed
  };

  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};

  // On the scene's shapes; core_tiles[i] on the scene's core_tiles[i].
  std::unique_ptr<btCollisionObject> terrain;
  std::vector<std::unique_ptr<btCollisionObject>> core_tiles;

  std::vector<int> body_of_link;
  std::vector<Eigen::Isometry3d> anchor_from_link;
  std::vector<Body> bodies;  // bodies[0] holds the base
  std::vector<std::unique_ptr<btHingeConstraint>> hinges;
  std::vector<Drive> drives;

  void add_scene(const StaticScene::Shapes& shapes, double friction);
  void add_bodies(const RobotModel& robot);
  void add_hinges(const RobotModel& robot);

  ~Bullet() {
    for (auto& h : hinges) world.removeConstraint(h.get());
    for (auto& b : bodies) world.removeRigidBody(b.body.get());
    for (auto& t : core_tiles) world.removeCollisionObject(t.get());
    if (terrain) world.removeCollisionObject(terrain.get());
  }
};

PhysicsWorld::PhysicsWorld(const field::Field& field, const RobotModel& robot, const PhysicsParams& physics,
                           const RobotParams& robot_params)
    : PhysicsWorld(StaticScene::build(field), robot, physics, robot_params) {}

PhysicsWorld::PhysicsWorld(std::shared_ptr<const StaticScene> scene, const RobotModel& robot,
                           const PhysicsParams& physics, const RobotParams& robot_params)
    : scene_(std::move(scene)),
      robot_(robot),
      physics_(physics),
      robot_params_(robot_params),
      dt_(physics.dt_s()),
      bullet_(std::make_unique<Bullet>()),
      footprint_(robot.collision_bounds.min().head<2>(), robot.collision_bounds.max().head<2>()) {
  if (!scene_) throw std::invalid_argument("PhysicsWorld: no static scene");
  install_child_pair_filter();
  Bullet& b = *bullet_;
  b.world.setGravity(btVector3(0, 0, btScalar(-physics.gravity_mps2)));
  b.world.getSolverInfo().m_numIterations = physics.solver_iterations;
  // Static objects never move: refreshing ~2,000 plant bounding boxes every
  // step would cost more than the robot itself.
  b.world.setForceUpdateAllAabbs(false);

  b.add_scene(*scene_->shapes_, physics.friction);
  b.add_bodies(robot);
  b.add_hinges(robot);
  set_robot_pose({});
}

// The scene's objects, terrain first, then the core tiles in the scene's
// order: Bullet's results depend on the order objects enter the world.
void PhysicsWorld::Bullet::add_scene(const StaticScene::Shapes& shapes, double friction) {
  terrain = std::make_unique<btCollisionObject>();
  terrain->setCollisionShape(shapes.terrain.get());
  terrain->setWorldTransform(shapes.world_from_terrain);
  terrain->setFriction(btScalar(friction));
  terrain->setCollisionFlags(terrain->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
  terrain->setUserIndex(kTagOther);
  world.addCollisionObject(terrain.get(), kTerrainGroup, kRobotGroup);
  terrain->setActivationState(ISLAND_SLEEPING);
  for (const auto& tile : shapes.core_tiles) {
    auto& object = core_tiles.emplace_back(std::make_unique<btCollisionObject>());
    object->setCollisionShape(tile.compound.get());
    object->setFriction(0.5);
    object->setCollisionFlags(object->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
    object->setUserIndex(kTagCores);
    object->setUserIndex2(int(core_tiles.size() - 1));
    world.addCollisionObject(object.get(), kCoreGroup, kRobotGroup);
    object->setActivationState(ISLAND_SLEEPING);
  }
}

// Robot: links joined by fixed joints become one rigid body; every other
// joint becomes a hinge between two bodies (add_hinges). Links come parents
// first.
void PhysicsWorld::Bullet::add_bodies(const RobotModel& robot) {
  const std::size_t n_links = robot.links.size();
  body_of_link.assign(n_links, -1);
  anchor_from_link.assign(n_links, Eigen::Isometry3d::Identity());
  for (std::size_t l = 0; l < n_links; ++l) {
    const int j = robot.parent_joint(static_cast<int>(l));
    if (j >= 0 && robot.joints[j].kind == JointKind::kFixed) {
      const int parent = robot.joints[j].parent;
      body_of_link[l] = body_of_link[parent];
      anchor_from_link[l] = anchor_from_link[parent] * robot.joints[j].parent_from_joint;
    } else {
      body_of_link[l] = static_cast<int>(bodies.size());
      bodies.emplace_back().anchor = static_cast<int>(l);
    }
  }
  for (std::size_t bi = 0; bi < bodies.size(); ++bi) {
    Bullet::Body& body = bodies[bi];
    double mass = 0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    for (std::size_t l = 0; l < n_links; ++l) {
      if (body_of_link[l] != int(bi)) continue;
      mass += robot.links[l].mass_kg;
      com += robot.links[l].mass_kg * (anchor_from_link[l] * robot.links[l].com_in_link);
    }
    const std::string anchor_name = robot.links[body.anchor].name;
    if (!(mass > 0)) {
      throw InputError(robot.source.string() + ": link \"" + anchor_name +
                       "\": it and the links fixed to it have no mass");
    }
    com /= mass;
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    for (std::size_t l = 0; l < n_links; ++l) {
      if (body_of_link[l] != int(bi)) continue;
      const Link& link = robot.links[l];
      const Eigen::Matrix3d r = anchor_from_link[l].linear();
      const Eigen::Vector3d d = anchor_from_link[l] * link.com_in_link - com;
      inertia += r * link.inertia_in_link * r.transpose() +
                 link.mass_kg * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(inertia);
    Eigen::Matrix3d axes = eigen.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) *= -1;
    if (!(eigen.eigenvalues().minCoeff() > 0)) {
      throw InputError(robot.source.string() + ": link \"" + anchor_name + "\" <inertial>: inertia must be positive definite");
    }
    body.anchor_from_body = Eigen::Isometry3d::Identity();
    body.anchor_from_body.linear() = axes;
    body.anchor_from_body.translation() = com;

    body.shape = std::make_unique<btCompoundShape>(true, 4);
    const Eigen::Isometry3d body_from_anchor = body.anchor_from_body.inverse();
    const Wheel* wheel = nullptr;
    for (const auto& w : robot.wheels) {
      if (robot.joints[w.joint].child == body.anchor) wheel = &w;
    }
    for (std::size_t l = 0; l < n_links; ++l) {
      if (body_of_link[l] != int(bi)) continue;
      for (const auto& s : robot.links[l].collisions) {
        auto child = make_shape(s);
        child->setUserIndex(wheel ? kShapeNotGround : kShapeAny);
        body.shape->addChildShape(bt(Eigen::Isometry3d(body_from_anchor * anchor_from_link[l] * s.link_from_shape)),
                                  child.get());
        body.children.push_back(std::move(child));
      }
    }
    if (wheel) {
      // The ground-contact sphere at the wheel's centre (the joint origin).
      auto sphere = std::make_unique<btSphereShape>(btScalar(wheel->radius_m));
      sphere->setUserIndex(kShapeGroundContact);
      Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
      at.translation() = body_from_anchor.translation();
      body.shape->addChildShape(bt(at), sphere.get());
      body.children.push_back(std::move(sphere));
    }
    const btVector3 principal = bt(Eigen::Vector3d(eigen.eigenvalues()));
    btRigidBody::btRigidBodyConstructionInfo info(btScalar(mass), nullptr, body.shape.get(), principal);
    info.m_friction = 1;  // Bullet multiplies the two frictions: the terrain's sets the pair's
    info.m_rollingFriction = 0;
    body.body = std::make_unique<btRigidBody>(info);
    body.body->setActivationState(DISABLE_DEACTIVATION);
    body.body->setUserIndex(kTagOther);
    world.addRigidBody(body.body.get(), kRobotGroup, kTerrainGroup | kCoreGroup);
  }
}

void PhysicsWorld::Bullet::add_hinges(const RobotModel& robot) {
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    const Joint& joint = robot.joints[j];
    if (joint.kind == JointKind::kFixed) continue;
    Bullet::Body& a = bodies[body_of_link[joint.parent]];
    Bullet::Body& c = bodies[body_of_link[joint.child]];
    // Hinge frames have their z along the joint axis.
    Eigen::Isometry3d joint_from_hinge = Eigen::Isometry3d::Identity();
    joint_from_hinge.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), joint.axis).toRotationMatrix();
    const Eigen::Isometry3d in_a = a.anchor_from_body.inverse() * anchor_from_link[joint.parent] *
                                   joint.parent_from_joint * joint_from_hinge;
    const Eigen::Isometry3d in_c = c.anchor_from_body.inverse() * anchor_from_link[joint.child] * joint_from_hinge;
    auto hinge = std::make_unique<btHingeConstraint>(*a.body, *c.body, bt(in_a), bt(in_c), false);
    if (joint.kind == JointKind::kRevolute) hinge->setLimit(btScalar(joint.lower_rad), btScalar(joint.upper_rad));
    world.addConstraint(hinge.get(), true);
    for (const auto& w : robot.wheels) {
      if (w.joint != int(j)) continue;
      // The hinge motor drives A relative to B, i.e. the wheel at minus the
      // target relative to the chassis.
      drives.push_back({hinge.get(), w.left, -w.forward_sign / w.radius_m});
    }
    hinges.push_back(std::move(hinge));
  }
}

PhysicsWorld::~PhysicsWorld() = default;

void PhysicsWorld::set_robot_pose(const geometry::Pose2& pose) {
  Bullet& b = *bullet_;
  Eigen::Isometry3d world_from_base = Eigen::Isometry3d::Identity();
  world_from_base.linear() = Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  world_from_base.translation() = Eigen::Vector3d(pose.x, pose.y, 0);
  // Lift the base so that the lowest wheel bottom clears the terrain under
  // every wheel.
  double z = -1e300;
  for (const auto& w : robot_.wheels) {
    const Eigen::Vector3d c = world_from_base * w.centre_in_base;
    const btVector3 from(btScalar(c.x()), btScalar(c.y()), btScalar(1e4));
    const btVector3 to(btScalar(c.x()), btScalar(c.y()), btScalar(-1e4));
    btCollisionWorld::ClosestRayResultCallback ray(from, to);
    ray.m_collisionFilterGroup = kRobotGroup;
    ray.m_collisionFilterMask = kTerrainGroup;
    b.world.rayTest(from, to, ray);
    const double ground = ray.hasHit() ? double(ray.m_hitPointWorld.z()) : 0.0;
    z = std::max(z, ground - (w.centre_in_base.z() - w.radius_m) + kDropHeight_m);
  }
  world_from_base.translation().z() = z;

  for (auto& body : b.bodies) {
    const btTransform at = bt(Eigen::Isometry3d(world_from_base * robot_.base_from_link(body.anchor) * body.anchor_from_body));
    btRigidBody& rb = *body.body;
    rb.setWorldTransform(at);
    rb.setInterpolationWorldTransform(at);
    rb.setLinearVelocity(btVector3(0, 0, 0));
    rb.setAngularVelocity(btVector3(0, 0, 0));
    rb.setInterpolationLinearVelocity(btVector3(0, 0, 0));
    rb.setInterpolationAngularVelocity(btVector3(0, 0, 0));
    rb.clearForces();
    b.broadphase.getOverlappingPairCache()->cleanProxyFromPairs(rb.getBroadphaseHandle(), &b.dispatcher);
    b.world.updateSingleAabb(&rb);
  }
  for (auto& d : b.drives) d.hinge->enableAngularMotor(true, 0, btScalar(robot_params_.wheel_torque_limit_nm * dt_));
  target_ = {};
  state_.command_applied = {};
  events_ = {};
  brushes_.restart({});
  update_state();
  // Starting inside a canopy is not a brush.
  update_brushes(false);
}

void PhysicsWorld::set_command(const DriveCommand& command) { target_ = command; }

void PhysicsWorld::step() {
  Bullet& b = *bullet_;
  state_.command_applied = rate_limit(state_.command_applied, target_, robot_params_, dt_);
  const WheelSpeeds speeds =
      wheel_speeds(state_.command_applied, robot_.track_m, robot_params_.wheel_separation_multiplier);
  // Motor limits are impulses per step.
  const btScalar max_impulse = btScalar(robot_params_.wheel_torque_limit_nm * dt_);
  for (auto& d : b.drives) {
    d.hinge->enableAngularMotor(true, btScalar((d.left ? speeds.left_mps : speeds.right_mps) * d.to_joint_speed),
                                max_impulse);
  }
  b.world.stepSimulation(btScalar(dt_), 0);
  ++state_.tick;
  update_state();

  events_.collisions.clear();
  const int n = b.dispatcher.getNumManifolds();
  for (int i = 0; i < n; ++i) {
    const btPersistentManifold* m = b.dispatcher.getManifoldByIndexInternal(i);
    const btCollisionObject* o0 = m->getBody0();
    const btCollisionObject* o1 = m->getBody1();
    const bool core0 = o0->getUserIndex() == kTagCores;
    if (!core0 && o1->getUserIndex() != kTagCores) continue;
    for (int p = 0; p < m->getNumContacts(); ++p) {
      const btManifoldPoint& pt = m->getContactPoint(p);
      if (pt.getDistance() > btScalar(kTouchDistance_m)) continue;
      // The compound child index on the cores' side names the instance.
      const auto& tile = scene_->shapes_->core_tiles[(core0 ? o0 : o1)->getUserIndex2()];
      CoreContact hit = tile.core_of_child[core0 ? pt.m_index0 : pt.m_index1];
      hit.point = eig(core0 ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
      events_.collisions.push_back(hit);
      break;
    }
  }
  std::sort(events_.collisions.begin(), events_.collisions.end(), [](const CoreContact& x, const CoreContact& y) {
    return std::pair(int(x.kind), x.index) < std::pair(int(y.kind), y.index);
  });
  events_.collisions.erase(std::unique(events_.collisions.begin(), events_.collisions.end(),
                                       [](const CoreContact& x, const CoreContact& y) {
                                         return x.kind == y.kind && x.index == y.index;
                                       }),
                           events_.collisions.end());
  update_brushes(true);
}

void PhysicsWorld::update_state() {
  const Bullet::Body& base = bullet_->bodies[0];
  const btRigidBody& rb = *base.body;
  const Eigen::Isometry3d world_from_body = eig(rb.getWorldTransform());
  state_.world_from_base = world_from_body * base.anchor_from_body.inverse();
  const Eigen::Matrix3d r = state_.world_from_base.linear();
  const Eigen::Vector3d omega = eig(rb.getAngularVelocity());
  const Eigen::Vector3d v_origin =
      eig(rb.getLinearVelocity()) + omega.cross(state_.world_from_base.translation() - world_from_body.translation());
  state_.velocity_in_base = r.transpose() * v_origin;
  state_.angular_velocity_in_base = r.transpose() * omega;
  state_.yaw_rate_radps = omega.z();
  state_.pose = {state_.world_from_base.translation().x(), state_.world_from_base.translation().y(),
                 std::atan2(r(1, 0), r(0, 0))};
  state_.finite = state_.world_from_base.matrix().allFinite() && v_origin.allFinite() && omega.allFinite();
  state_.wheels_measured = measured_wheel_speeds();
}

// The encoders' view: each driven joint's speed (wheel relative to chassis
// about the hinge axis), as a surface speed, averaged over each side.
WheelSpeeds PhysicsWorld::measured_wheel_speeds() const {
  double sum[2] = {0, 0};
  int count[2] = {0, 0};
  for (const auto& d : bullet_->drives) {
    const btRigidBody& a = d.hinge->getRigidBodyA();
    const btRigidBody& b = d.hinge->getRigidBodyB();
    const btVector3 axis = a.getWorldTransform().getBasis() * d.hinge->getAFrame().getBasis().getColumn(2);
    const double joint_speed = double((a.getAngularVelocity() - b.getAngularVelocity()).dot(axis));
    sum[d.left] += joint_speed / d.to_joint_speed;
    ++count[d.left];
  }
  return {count[1] ? sum[1] / count[1] : 0.0, count[0] ? sum[0] / count[0] : 0.0};
}

void PhysicsWorld::update_brushes(bool count) {
  events_.new_brushes = 0;
  events_.canopies_touching = 0;
  const CanopyGrid& canopies = scene_->canopies();
  if (canopies.empty() || !state_.finite) return;
  std::vector<std::int32_t> now = canopies.overlapping(state_.pose, footprint_);
  events_.canopies_touching = static_cast<int>(now.size());
  if (count) {
    events_.new_brushes = brushes_.update(std::move(now));
  } else {
    brushes_.restart(std::move(now));
  }
}

Eigen::Isometry3d PhysicsWorld::world_from_link(int link) const {
  const Bullet::Body& body = bullet_->bodies[bullet_->body_of_link[link]];
  return eig(body.body->getWorldTransform()) * body.anchor_from_body.inverse() * bullet_->anchor_from_link[link];
}

}  // namespace lavender::physics
