// What static_scene.cc and world.cc share about Bullet (private to the
// module): the scene's shapes, the tags that tell shapes and objects apart,
// and conversions between Eigen and Bullet.
#pragma once

#include <deque>
#include <memory>
#include <vector>

#include <Eigen/Geometry>
#include <btBulletDynamicsCommon.h>
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>

#include "lavender/physics/static_scene.h"
#include "lavender/physics/world.h"

namespace lavender::physics {

// Shape tags (btCollisionShape::getUserIndex()) for the child-pair filter:
// a wheel touches the ground with a sphere of its radius and everything else
// with its URDF cylinder (see world.cc).
constexpr int kShapeAny = 0;
constexpr int kShapeGroundContact = 1;  // wheel sphere: terrain only
constexpr int kShapeNotGround = 2;      // wheel cylinder: everything but the terrain
constexpr int kShapeTerrain = 3;

inline btVector3 bt(const Eigen::Vector3d& v) { return {btScalar(v.x()), btScalar(v.y()), btScalar(v.z())}; }
inline Eigen::Vector3d eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

inline btTransform bt(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  return btTransform(btMatrix3x3(btScalar(r(0, 0)), btScalar(r(0, 1)), btScalar(r(0, 2)), btScalar(r(1, 0)),
                                 btScalar(r(1, 1)), btScalar(r(1, 2)), btScalar(r(2, 0)), btScalar(r(2, 1)),
                                 btScalar(r(2, 2))),
                     bt(t.translation()));
}

inline Eigen::Isometry3d eig(const btTransform& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btMatrix3x3& b = t.getBasis();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.linear()(i, j) = b[i][j];
  }
  out.translation() = eig(t.getOrigin());
  return out;
}

// The shapes only: every PhysicsWorld makes its own collision objects on them
// (its own friction, broadphase proxies and contacts). Bullet takes shapes by
// non-const pointer, but collision detection only reads these (heightfield,
// plane, compounds of cylinders: their queries are const and keep their
// traversal stacks outside the shape), so many worlds, on any threads, can
// use them at once.
struct StaticScene::Shapes {
  std::vector<float> heights;                     // the heightfield's samples (it points into them)
  std::unique_ptr<btCollisionShape> terrain;      // heightfield, or the plane z = 0
  btTransform world_from_terrain = btTransform::getIdentity();

  // Woody cores: one compound of cylinders per tile of the field, in the
  // order the worlds add them.
  struct CoreTile {
    std::unique_ptr<btCompoundShape> compound;
    std::vector<CoreContact> core_of_child;  // per compound child: which instance (point zero)
  };
  std::deque<btCylinderShapeZ> cores;         // the tiles' children
  std::vector<CoreTile> core_tiles;
};

}  // namespace lavender::physics
