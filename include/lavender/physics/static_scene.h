// The static part of the physics: what a field puts into every run's Bullet
// world and never changes. The terrain (a heightfield over the field's grid,
// or the plane z = 0 when it has none), the plants' woody cores (cylinders
// grouped in one compound shape per 3 m x 1 m tile) and the canopies'
// lookup grid (canopy_grid.h).
//
// Built once per field and shared read-only, as std::shared_ptr<const
// StaticScene>, by every PhysicsWorld on that field, from any number of
// threads; each world makes its own Bullet objects on these shapes. The
// scene copies what it needs from the Field: it may outlive it. Contacts with
// its cores name that field's plants and weeds by index.
#pragma once

#include <memory>

#include "lavender/field/field.h"
#include "lavender/physics/canopy_grid.h"

namespace lavender::physics {

class StaticScene {
 public:
  // Throws InputError naming the field when its terrain cannot be used.
  static std::shared_ptr<const StaticScene> build(const field::Field& field);
  ~StaticScene();
  StaticScene(const StaticScene&) = delete;
  StaticScene& operator=(const StaticScene&) = delete;

  const CanopyGrid& canopies() const { return canopies_; }

  // Bullet shapes, kept out of this header: the module's own business.
  struct Shapes;

 private:
  friend class PhysicsWorld;
  StaticScene();

  std::unique_ptr<Shapes> shapes_;
  CanopyGrid canopies_;
};

}  // namespace lavender::physics
