// The results' CSV cells (lavender/io/csv.h), as sim::csv.
#pragma once

#include "lavender/io/csv.h"

namespace lavender::sim {
namespace csv = io::csv;
}  // namespace lavender::sim
