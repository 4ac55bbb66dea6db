// The field generator: a pure function of (world spec, seed, model catalogue
// (catalogue.h: catalogue_for_world gives a world's)).
// The same inputs give the same Field, bit for bit, on every machine: all
// randomness comes from lavender::Rng streams named after what they place.
#pragma once

#include <cstdint>
#include <filesystem>

#include "lavender/field/field.h"
#include "lavender/field/catalogue.h"
#include "lavender/field/spec.h"

namespace lavender::field {

Field generate_field(const WorldSpec& spec, std::uint64_t seed, const ModelCatalog& catalog);

// The field's geometry alone, without drawing anything: rows, corridor
// centerlines (no widths), pitch, length, headland and the terrain's grid
// (no samples); no plants, weeds or models. The same lines and grid as
// generate_field gives for any seed. For checking plans against a world.
Field generate_layout(const WorldSpec& spec);

// With the world's own catalogue (catalogue_for_world(spec, world_file)).
Field generate_field(const WorldSpec& spec, std::uint64_t seed, const std::filesystem::path& world_file);

}  // namespace lavender::field
