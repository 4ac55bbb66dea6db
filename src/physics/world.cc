#include "lavender/physics/world.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <mutex>
#include <string>

#include <btBulletDynamicsCommon.h>
#include <BulletCollision/CollisionDispatch/btCompoundCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCompoundCompoundCollisionAlgorithm.h>
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <Eigen/Eigenvalues>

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
// Core tiles: about a row's width across, a few plants along.
constexpr double kCoreTileX_m = 3.0;
constexpr double kCoreTileY_m = 1.0;
// Canopy lookup grid.
constexpr double kCanopyCell_m = 1.0;

// Shape tags (btCollisionShape::getUserIndex()) for the child-pair filter:
// a wheel touches the ground with a sphere of its radius and everything else
// with its URDF cylinder. Cylinder-vs-heightfield runs GJK against every
// triangle under the wheel (~20 us a wheel a step at 0.1 m cells), the sphere
// is analytic; on ground the two touch at the same point.
constexpr int kShapeAny = 0;
constexpr int kShapeGroundContact = 1;  // wheel sphere: terrain only
constexpr int kShapeNotGround = 2;      // wheel cylinder: everything but the terrain
constexpr int kShapeTerrain = 3;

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

btVector3 bt(const Eigen::Vector3d& v) { return {btScalar(v.x()), btScalar(v.y()), btScalar(v.z())}; }
Eigen::Vector3d eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

btTransform bt(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  return btTransform(btMatrix3x3(btScalar(r(0, 0)), btScalar(r(0, 1)), btScalar(r(0, 2)), btScalar(r(1, 0)),
                                 btScalar(r(1, 1)), btScalar(r(1, 2)), btScalar(r(2, 0)), btScalar(r(2, 1)),
                                 btScalar(r(2, 2))),
                     bt(t.translation()));
}

Eigen::Isometry3d eig(const btTransform& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btMatrix3x3& b = t.getBasis();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.linear()(i, j) = b[i][j];
  }
  out.translation() = eig(t.getOrigin());
  return out;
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

  std::unique_ptr<btCollisionShape> terrain_shape;
  std::unique_ptr<btCollisionObject> terrain;
  struct CoreTile {
    std::unique_ptr<btCompoundShape> compound;
    std::unique_ptr<btCollisionObject> object;
    std::vector<CoreContact> core_of_child;  // per compound child: which instance
  };
  std::deque<btCylinderShapeZ> core_shapes;
  std::deque<CoreTile> core_tiles;

  std::vector<int> body_of_link;
  std::vector<Eigen::Isometry3d> anchor_from_link;
  std::vector<Body> bodies;  // bodies[0] holds the base
  std::vector<std::unique_ptr<btHingeConstraint>> hinges;
  std::vector<Drive> drives;

  // Canopies: circles in a grid of kCanopyCell_m cells, ids index `canopies`.
  struct Canopy {
    double x, y, r;
  };
  std::vector<Canopy> canopies;      // plants, then weeds
  std::vector<std::vector<std::int32_t>> grid;
  double grid_x0 = 0, grid_y0 = 0, max_canopy_r = 0;
  int grid_nx = 0, grid_ny = 0;

  ~Bullet() {
    for (auto& h : hinges) world.removeConstraint(h.get());
    for (auto& b : bodies) world.removeRigidBody(b.body.get());
    for (auto& t : core_tiles) world.removeCollisionObject(t.object.get());
    if (terrain) world.removeCollisionObject(terrain.get());
  }
};

PhysicsWorld::PhysicsWorld(const field::Field& field, const RobotModel& robot, const PhysicsParams& physics,
                           const RobotParams& robot_params)
    : field_(field),
      robot_(robot),
      physics_(physics),
      robot_params_(robot_params),
      dt_(physics.dt_s()),
      bullet_(std::make_unique<Bullet>()) {
  install_child_pair_filter();
  Bullet& b = *bullet_;
  b.world.setGravity(btVector3(0, 0, btScalar(-physics.gravity_mps2)));
  b.world.getSolverInfo().m_numIterations = physics.solver_iterations;
  // Static objects never move: refreshing ~2,000 plant bounding boxes every
  // step would cost more than the robot itself.
  b.world.setForceUpdateAllAabbs(false);

  // Terrain: a heightfield over the field's grid, or the plane z = 0 when the
  // field has none.
  const field::Terrain& t = field.terrain;
  if (t.nx == 0 && t.ny == 0) {
    b.terrain_shape = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0);
  } else {
    if (t.nx < 2 || t.ny < 2 || !(t.cell_m > 0) ||
        t.height_m.size() != static_cast<std::size_t>(t.nx) * static_cast<std::size_t>(t.ny)) {
      throw InputError("field \"" + field.name + "\": terrain: needs nx, ny >= 2, cell_m > 0 and nx * ny heights");
    }
    const auto [lo, hi] = std::minmax_element(t.height_m.begin(), t.height_m.end());
    const float min_h = *lo, max_h = std::max(*hi, *lo + 1e-3f);
    auto hf = std::make_unique<btHeightfieldTerrainShape>(t.nx, t.ny, t.height_m.data(), min_h, max_h, 2, false);
    hf->setLocalScaling(btVector3(btScalar(t.cell_m), btScalar(t.cell_m), 1));
    b.terrain_shape = std::move(hf);
  }
  b.terrain_shape->setUserIndex(kShapeTerrain);
  b.terrain = std::make_unique<btCollisionObject>();
  b.terrain->setCollisionShape(b.terrain_shape.get());
  if (t.nx > 0) {
    // Bullet centres a heightfield on its bounding box.
    const auto [lo, hi] = std::minmax_element(t.height_m.begin(), t.height_m.end());
    const float max_h = std::max(*hi, *lo + 1e-3f);
    btTransform at;
    at.setIdentity();
    at.setOrigin(btVector3(btScalar(t.origin_x_m + 0.5 * (t.nx - 1) * t.cell_m),
                           btScalar(t.origin_y_m + 0.5 * (t.ny - 1) * t.cell_m), btScalar(0.5 * (*lo + max_h))));
    b.terrain->setWorldTransform(at);
  }
  b.terrain->setFriction(btScalar(physics.friction));
  b.terrain->setCollisionFlags(b.terrain->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
  b.terrain->setUserIndex(kTagOther);
  b.world.addCollisionObject(b.terrain.get(), kTerrainGroup, kRobotGroup);
  b.terrain->setActivationState(ISLAND_SLEEPING);

  // Woody cores: static compounds of cylinders, one per tile of the field.
  // A separate object per core costs every step in Bullet's per-object loops
  // (activation, AABBs, kinematic state) even asleep, and one compound for
  // the whole field overlaps every robot part all the time; a tile's compound
  // is only visited when the robot is near its cores.
  std::map<std::pair<int, int>, std::vector<std::pair<const field::Instance*, CoreContact>>> tiles;
  auto add_core = [&](const field::Instance& in, field::InstanceKind kind, int index) {
    if (!(in.core_radius_m > 0) || !(in.height_m > 0)) return;
    const std::pair<int, int> key(int(std::floor(in.position.x() / kCoreTileX_m)),
                                  int(std::floor(in.position.y() / kCoreTileY_m)));
    tiles[key].push_back({&in, {kind, index, Eigen::Vector3d::Zero()}});
  };
  for (std::size_t i = 0; i < field.plants.size(); ++i) add_core(field.plants[i], field::InstanceKind::kLavender, int(i));
  for (std::size_t i = 0; i < field.weeds.size(); ++i) {
    if (field.weeds[i].blocking) add_core(field.weeds[i], field::InstanceKind::kWeed, int(i));
  }
  for (const auto& [key, members] : tiles) {
    Bullet::CoreTile& tile = b.core_tiles.emplace_back();
    tile.compound = std::make_unique<btCompoundShape>(true, int(members.size()));
    for (const auto& [in, contact] : members) {
      btCylinderShapeZ& shape = b.core_shapes.emplace_back(
          btVector3(btScalar(in->core_radius_m), btScalar(in->core_radius_m), btScalar(0.5 * in->height_m)));
      shape.setMargin(btScalar(std::min(0.01, 0.5 * in->core_radius_m)));
      btTransform at;
      at.setIdentity();
      at.setOrigin(bt(Eigen::Vector3d(in->position + Eigen::Vector3d(0, 0, 0.5 * in->height_m))));
      tile.compound->addChildShape(at, &shape);
      tile.core_of_child.push_back(contact);
    }
    tile.object = std::make_unique<btCollisionObject>();
    tile.object->setCollisionShape(tile.compound.get());
    tile.object->setFriction(0.5);
    tile.object->setCollisionFlags(tile.object->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
    tile.object->setUserIndex(kTagCores);
    tile.object->setUserIndex2(int(b.core_tiles.size() - 1));
    b.world.addCollisionObject(tile.object.get(), kCoreGroup, kRobotGroup);
    tile.object->setActivationState(ISLAND_SLEEPING);
  }

  // Canopy grid.
  for (const auto* list : {&field.plants, &field.weeds}) {
    for (const auto& in : *list) b.canopies.push_back({in.position.x(), in.position.y(), in.canopy_radius_m});
  }
  if (!b.canopies.empty()) {
    double x1 = -1e300, y1 = -1e300;
    b.grid_x0 = b.grid_y0 = 1e300;
    for (const auto& c : b.canopies) {
      b.grid_x0 = std::min(b.grid_x0, c.x);
      b.grid_y0 = std::min(b.grid_y0, c.y);
      x1 = std::max(x1, c.x);
      y1 = std::max(y1, c.y);
      b.max_canopy_r = std::max(b.max_canopy_r, c.r);
    }
    b.grid_nx = static_cast<int>((x1 - b.grid_x0) / kCanopyCell_m) + 1;
    b.grid_ny = static_cast<int>((y1 - b.grid_y0) / kCanopyCell_m) + 1;
    b.grid.resize(static_cast<std::size_t>(b.grid_nx) * b.grid_ny);
    for (std::size_t id = 0; id < b.canopies.size(); ++id) {
      const int ix = static_cast<int>((b.canopies[id].x - b.grid_x0) / kCanopyCell_m);
      const int iy = static_cast<int>((b.canopies[id].y - b.grid_y0) / kCanopyCell_m);
      b.grid[static_cast<std::size_t>(iy) * b.grid_nx + ix].push_back(static_cast<std::int32_t>(id));
    }
  }

  // Robot: links joined by fixed joints become one rigid body; every other
  // joint becomes a hinge between two bodies. Links come parents first.
  const std::size_t n_links = robot.links.size();
  b.body_of_link.assign(n_links, -1);
  b.anchor_from_link.assign(n_links, Eigen::Isometry3d::Identity());
  for (std::size_t l = 0; l < n_links; ++l) {
    const int j = robot.parent_joint(static_cast<int>(l));
    if (j >= 0 && robot.joints[j].kind == JointKind::kFixed) {
      const int parent = robot.joints[j].parent;
      b.body_of_link[l] = b.body_of_link[parent];
      b.anchor_from_link[l] = b.anchor_from_link[parent] * robot.joints[j].parent_from_joint;
    } else {
      b.body_of_link[l] = static_cast<int>(b.bodies.size());
      b.bodies.emplace_back().anchor = static_cast<int>(l);
    }
  }
  for (std::size_t bi = 0; bi < b.bodies.size(); ++bi) {
    Bullet::Body& body = b.bodies[bi];
    double mass = 0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    for (std::size_t l = 0; l < n_links; ++l) {
      if (b.body_of_link[l] != int(bi)) continue;
      mass += robot.links[l].mass_kg;
      com += robot.links[l].mass_kg * (b.anchor_from_link[l] * robot.links[l].com_in_link);
    }
    const std::string anchor_name = robot.links[body.anchor].name;
    if (!(mass > 0)) {
      throw InputError(robot.source.string() + ": link \"" + anchor_name +
                       "\": it and the links fixed to it have no mass");
    }
    com /= mass;
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    for (std::size_t l = 0; l < n_links; ++l) {
      if (b.body_of_link[l] != int(bi)) continue;
      const Link& link = robot.links[l];
      const Eigen::Matrix3d r = b.anchor_from_link[l].linear();
      const Eigen::Vector3d d = b.anchor_from_link[l] * link.com_in_link - com;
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
      if (b.body_of_link[l] != int(bi)) continue;
      for (const auto& s : robot.links[l].collisions) {
        auto child = make_shape(s);
        child->setUserIndex(wheel ? kShapeNotGround : kShapeAny);
        body.shape->addChildShape(bt(Eigen::Isometry3d(body_from_anchor * b.anchor_from_link[l] * s.link_from_shape)),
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
    b.world.addRigidBody(body.body.get(), kRobotGroup, kTerrainGroup | kCoreGroup);
  }

  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    const Joint& joint = robot.joints[j];
    if (joint.kind == JointKind::kFixed) continue;
    Bullet::Body& a = b.bodies[b.body_of_link[joint.parent]];
    Bullet::Body& c = b.bodies[b.body_of_link[joint.child]];
    // Hinge frames have their z along the joint axis.
    Eigen::Isometry3d joint_from_hinge = Eigen::Isometry3d::Identity();
    joint_from_hinge.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), joint.axis).toRotationMatrix();
    const Eigen::Isometry3d in_a = a.anchor_from_body.inverse() * b.anchor_from_link[joint.parent] *
                                   joint.parent_from_joint * joint_from_hinge;
    const Eigen::Isometry3d in_c = c.anchor_from_body.inverse() * b.anchor_from_link[joint.child] * joint_from_hinge;
    auto hinge = std::make_unique<btHingeConstraint>(*a.body, *c.body, bt(in_a), bt(in_c), false);
    if (joint.kind == JointKind::kRevolute) hinge->setLimit(btScalar(joint.lower_rad), btScalar(joint.upper_rad));
    b.world.addConstraint(hinge.get(), true);
    for (const auto& w : robot.wheels) {
      if (w.joint != int(j)) continue;
      // The hinge motor drives A relative to B, i.e. the wheel at minus the
      // target relative to the chassis.
      b.drives.push_back({hinge.get(), w.left, -w.forward_sign / w.radius_m});
    }
    b.hinges.push_back(std::move(hinge));
  }

  set_robot_pose({});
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
  touching_.clear();
  update_state();
  // Starting inside a canopy is not a brush.
  const std::int64_t brushes = total_brushes_;
  update_brushes();
  total_brushes_ = brushes;
  events_.new_brushes = 0;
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
      const auto& tile = b.core_tiles[(core0 ? o0 : o1)->getUserIndex2()];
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
  update_brushes();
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
}

void PhysicsWorld::update_brushes() {
  const Bullet& b = *bullet_;
  events_.new_brushes = 0;
  events_.canopies_touching = 0;
  if (b.canopies.empty() || !state_.finite) return;
  const Eigen::Vector2d lo = robot_.collision_bounds.min().head<2>();
  const Eigen::Vector2d hi = robot_.collision_bounds.max().head<2>();
  const double c = std::cos(state_.pose.yaw), s = std::sin(state_.pose.yaw);
  // Radius of the footprint about the base origin, plus the largest canopy.
  const double reach = std::max({lo.norm(), hi.norm(), Eigen::Vector2d(lo.x(), hi.y()).norm(),
                                 Eigen::Vector2d(hi.x(), lo.y()).norm()}) + b.max_canopy_r;
  const int ix0 = std::max(0, int(std::floor((state_.pose.x - reach - b.grid_x0) / kCanopyCell_m)));
  const int iy0 = std::max(0, int(std::floor((state_.pose.y - reach - b.grid_y0) / kCanopyCell_m)));
  const int ix1 = std::min(b.grid_nx - 1, int(std::floor((state_.pose.x + reach - b.grid_x0) / kCanopyCell_m)));
  const int iy1 = std::min(b.grid_ny - 1, int(std::floor((state_.pose.y + reach - b.grid_y0) / kCanopyCell_m)));
  std::vector<std::int32_t> now;
  for (int iy = iy0; iy <= iy1; ++iy) {
    for (int ix = ix0; ix <= ix1; ++ix) {
      for (const std::int32_t id : b.grid[static_cast<std::size_t>(iy) * b.grid_nx + ix]) {
        const auto& canopy = b.canopies[id];
        // The circle's centre in the base frame, against the footprint box.
        const double dx = canopy.x - state_.pose.x, dy = canopy.y - state_.pose.y;
        const Eigen::Vector2d p(c * dx + s * dy, -s * dx + c * dy);
        const Eigen::Vector2d nearest = p.cwiseMax(lo).cwiseMin(hi);
        if ((p - nearest).squaredNorm() < canopy.r * canopy.r) now.push_back(id);
      }
    }
  }
  std::sort(now.begin(), now.end());
  for (const std::int32_t id : now) {
    if (!std::binary_search(touching_.begin(), touching_.end(), id)) ++events_.new_brushes;
  }
  events_.canopies_touching = static_cast<int>(now.size());
  total_brushes_ += events_.new_brushes;
  touching_ = std::move(now);
}

Eigen::Isometry3d PhysicsWorld::world_from_link(int link) const {
  const Bullet::Body& body = bullet_->bodies[bullet_->body_of_link[link]];
  return eig(body.body->getWorldTransform()) * body.anchor_from_body.inverse() * bullet_->anchor_from_link[link];
}

}  // namespace lavender::physics
