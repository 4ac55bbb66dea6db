#include "lavender/physics/static_scene.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "bullet_scene.h"
#include "lavender/common/error.h"

namespace lavender::physics {

namespace {

// Core tiles: about a row's width across, a few plants along.
constexpr double kCoreTileX_m = 3.0;
constexpr double kCoreTileY_m = 1.0;

// A heightfield over the field's grid, or the plane z = 0 when the field has
// none.
void build_terrain(const field::Field& field, StaticScene::Shapes& shapes) {
  const field::Terrain& t = field.terrain;
  if (t.nx == 0 && t.ny == 0) {
    shapes.terrain = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0);
  } else {
    if (t.nx < 2 || t.ny < 2 || !(t.cell_m > 0) ||
        t.height_m.size() != static_cast<std::size_t>(t.nx) * static_cast<std::size_t>(t.ny)) {
      throw InputError("field \"" + field.name + "\": terrain: needs nx, ny >= 2, cell_m > 0 and nx * ny heights");
    }
    shapes.heights = t.height_m;
    const auto [lo, hi] = std::minmax_element(shapes.heights.begin(), shapes.heights.end());
    const float min_h = *lo, max_h = std::max(*hi, *lo + 1e-3f);
    auto hf = std::make_unique<btHeightfieldTerrainShape>(t.nx, t.ny, shapes.heights.data(), min_h, max_h, 2, false);
    hf->setLocalScaling(btVector3(btScalar(t.cell_m), btScalar(t.cell_m), 1));
    shapes.terrain = std::move(hf);
    // Bullet centres a heightfield on its bounding box.
    shapes.world_from_terrain.setOrigin(btVector3(btScalar(t.origin_x_m + 0.5 * (t.nx - 1) * t.cell_m),
                                                  btScalar(t.origin_y_m + 0.5 * (t.ny - 1) * t.cell_m),
                                                  btScalar(0.5 * (min_h + max_h))));
  }
  shapes.terrain->setUserIndex(kShapeTerrain);
}

// Woody cores: static compounds of cylinders, one per tile of the field.
// A separate object per core costs every step in Bullet's per-object loops
// (activation, AABBs, kinematic state) even asleep, and one compound for the
// whole field overlaps every robot part all the time; a tile's compound is
// only visited when the robot is near its cores.
void build_cores(const field::Field& field, StaticScene::Shapes& shapes) {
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
    StaticScene::Shapes::CoreTile& tile = shapes.core_tiles.emplace_back();
    tile.compound = std::make_unique<btCompoundShape>(true, int(members.size()));
    for (const auto& [in, contact] : members) {
      const double height = in->core_height_m > 0 ? in->core_height_m : in->height_m;  // 0: the plant's (field.h)
      btCylinderShapeZ& core = shapes.cores.emplace_back(
          btVector3(btScalar(in->core_radius_m), btScalar(in->core_radius_m), btScalar(0.5 * height)));
      core.setMargin(btScalar(std::min(0.01, 0.5 * in->core_radius_m)));
      btTransform at;
      at.setIdentity();
      at.setOrigin(bt(Eigen::Vector3d(in->position + Eigen::Vector3d(0, 0, 0.5 * height))));
      tile.compound->addChildShape(at, &core);
      tile.core_of_child.push_back(contact);
    }
  }
}

}  // namespace

StaticScene::StaticScene() : shapes_(std::make_unique<Shapes>()) {}
StaticScene::~StaticScene() = default;

std::shared_ptr<const StaticScene> StaticScene::build(const field::Field& field) {
  std::shared_ptr<StaticScene> scene(new StaticScene());
  build_terrain(field, *scene->shapes_);
  build_cores(field, *scene->shapes_);
  scene->canopies_ = CanopyGrid::of_field(field);
  return scene;
}

}  // namespace lavender::physics
