// Generating the largest shipped world (tuscania_a: 22 rows x 35 m) must take
// under a second (issue 3). The spec and the model manifest are read once,
// as a batch does; the loop times generate_field alone.
#include <benchmark/benchmark.h>

#include "lavender/field/generator.h"

namespace {

void BM_GenerateTuscaniaA(benchmark::State& state) {
  const std::filesystem::path repo = LAVENDER_SOURCE_DIR;
  const auto spec = lavender::field::load_world(repo / "worlds/tuscania_a.yaml");
  const auto catalog = lavender::field::read_catalogue(repo / "assets" / lavender::field::kShippedCatalogue);
  std::uint64_t seed = 1;
  for (auto _ : state) {
    auto field = lavender::field::generate_field(spec, seed++, catalog);
    benchmark::DoNotOptimize(field.plants.data());
  }
}
BENCHMARK(BM_GenerateTuscaniaA)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
