#include "lavender/sim/world.h"

#include <cstdlib>

#include <unistd.h>

#include "lavender/common/error.h"
#include "lavender/field/generator.h"
#include "lavender/field/spec.h"

namespace lavender::sim {
namespace fs = std::filesystem;

namespace {

bool looks_like_root(const fs::path& dir) {
  return fs::is_directory(dir / "worlds") && fs::is_directory(dir / "assets") && fs::is_directory(dir / "scenarios");
}

fs::path search_up(fs::path dir) {
  for (; !dir.empty(); dir = dir.parent_path()) {
    if (looks_like_root(dir)) return dir;
    if (dir == dir.root_path()) break;
  }
  return {};
}

}  // namespace

fs::path repository_root() {
  static const fs::path root = [] {
    if (const char* env = std::getenv("LAVENDER_ROOT"); env != nullptr && *env != '\0') return fs::path(env);
    if (auto found = search_up(fs::current_path()); !found.empty()) return found;
    char exe[4096];
    const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
      exe[n] = '\0';
      if (auto found = search_up(fs::path(exe).parent_path()); !found.empty()) return found;
    }
    return fs::current_path();
  }();
  return root;
}

fs::path resolve(const std::string& path) {
  const fs::path p(path);
  std::error_code ec;  // a path that cannot be looked at is the readers' to report
  if (p.is_absolute() || fs::exists(p, ec)) return p;
  return repository_root() / p;
}

field::Field make_field(const WorldRef& world, std::uint64_t run_seed) {
  const field::WorldSpec spec = field::load_world(resolve(world.file), world.set);
  return field::generate_field(spec, world.seed_per_run ? run_seed : world.seed, repository_root() / "assets");
}

std::shared_ptr<const World> load_world(const WorldRef& world, const physics::RobotParams& robot,
                                        std::uint64_t run_seed, bool with_meshes) {
  auto w = std::make_shared<World>();
  w->field = make_field(world, run_seed);
  w->robot = physics::load_urdf(resolve(robot.urdf));
  if (with_meshes) w->meshes = render::load_model_meshes(w->field);
  return w;
}

}  // namespace lavender::sim
