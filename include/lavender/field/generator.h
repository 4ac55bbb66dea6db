// The field generator: a pure function of (world spec, seed, model catalogue).
// The same inputs give the same Field, bit for bit, on every machine: all
// randomness comes from lavender::Rng streams named after what they place.
#pragma once

#include <cstdint>
#include <filesystem>

#include "lavender/field/field.h"
#include "lavender/field/models.h"
#include "lavender/field/spec.h"

namespace lavender::field {

Field generate_field(const WorldSpec& spec, std::uint64_t seed, const ModelCatalog& catalog);

// Loads the catalogue from `assets_dir` first (see models.h).
Field generate_field(const WorldSpec& spec, std::uint64_t seed, const std::filesystem::path& assets_dir);

}  // namespace lavender::field
