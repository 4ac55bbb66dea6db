// The field: the immutable world every run drives through, generated from a
// world spec and a seed (see generator.h). It carries the ground truth the
// metrics use: row lines, corridor centerlines and row ends.
//
// World frame (REP-103): rows run along +x from x = 0 (row start) to
// x = row_length_m (row end); row r lies at y = r * row_pitch_m (plus any
// curvature); corridor c lies between rows c and c + 1. z is up, z = 0 is the
// mean ground level.
//
// A Field is built once and shared read-only by any number of runs.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lavender/geometry/polyline.h"
#include "lavender/mesh/mesh.h"

namespace lavender::field {

// kLavender is the crop (a catalogue's `kind: crop`), whatever the species:
// it is what the crop label means.
enum class InstanceKind { kLavender, kWeed };

// A mesh model a plant or weed instance refers to, at three levels of detail,
// as a catalogue lists it (catalogue.h).
struct Model {
  std::string name;                           // e.g. "lavender_mature_0", unique in its field
  InstanceKind kind = InstanceKind::kLavender;
  std::string group;                          // e.g. a growth stage, a weed type
  std::filesystem::path catalogue;            // the catalogue file it comes from
  // Fine, medium, coarse. An empty medium or coarse path: that level is
  // made from the next finer one when the meshes load (mesh::LevelRule).
  std::array<std::filesystem::path, 3> lods;
  mesh::LoadOptions load;                     // the files' unit, up axis and origin
  // Sizes at scale 1, in the model's frame (base at the origin, z up).
  double height_m = 0;
  double canopy_radius_m = 0;
  double core_radius_m = 0;
  double core_height_m = 0;                   // the woody core's cylinder, from the ground; 0: height_m
};

struct Instance {
  InstanceKind kind = InstanceKind::kLavender;
  int model = 0;                 // index into Field::models
  Eigen::Vector3d position;      // base of the plant on the ground, world frame, m
  double yaw_rad = 0;            // rotation about z
  double scale = 1;              // uniform scale applied to the model
  double height_m = 0;           // after scaling
  double canopy_radius_m = 0;    // foliage: brushing it is counted, not a failure
  double core_radius_m = 0;      // woody core: touching it is a collision (failure)
  double core_height_m = 0;      // after scaling: the core's cylinder, from the ground; 0: height_m
  Eigen::Vector3f tint{1, 1, 1}; // multiplies the model's colours (flower colour variation)
  int row = -1;                  // row index for crop, -1 for weeds off the rows
  bool blocking = false;         // weeds: whether their core blocks the robot
};

// Heightfield terrain on a regular grid covering the field and headlands.
struct Terrain {
  double origin_x_m = 0;   // world position of sample (0, 0)
  double origin_y_m = 0;
  double cell_m = 0.1;     // grid spacing
  int nx = 0;              // samples along x
  int ny = 0;              // samples along y
  std::vector<float> height_m;      // nx * ny, index = iy * nx + ix
  std::vector<Eigen::Vector3f> colour;  // soil colour per sample, sRGB-encoded in [0, 1] (the renderer decodes it)

  // Bilinear height at a world point, clamped to the grid.
  double height_at(double x, double y) const;
  // Bilinear soil colour at a world point, clamped to the grid.
  Eigen::Vector3f colour_at(double x, double y) const;
};

struct Row {
  int index = 0;
  geometry::Polyline2 line;      // the plant row's centre line, from row start to row end
};

struct Corridor {
  int index = 0;
  int left_row = 0;              // the row on the +y side
  int right_row = 0;             // the row on the -y side
  geometry::Polyline2 centerline;// midway between the two rows, from row start to row end
  double free_width_m = 0;       // derived: pitch minus the two canopies' mean reach into it
  double narrowest_free_width_m = 0;  // derived: the least free width at any station along the row (gaps aside)
};

struct Field {
  std::uint64_t seed = 0;
  std::string name;              // from the spec
  double row_pitch_m = 0;        // centre to centre
  double row_length_m = 0;
  double headland_m = 0;
  Terrain terrain;
  std::vector<Row> rows;
  std::vector<Corridor> corridors;
  std::vector<Model> models;
  std::vector<Instance> plants;  // crop, along the rows
  std::vector<Instance> weeds;
};

}  // namespace lavender::field
