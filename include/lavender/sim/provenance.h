// What a run was made from: every file it reads, by role, resolved path and
// SHA-256 of its content (result.json's and summary.json's "inputs"), so
// that a result names the world, robot, plant models and weights behind its
// numbers, and `run --resume` and `merge` can tell when one of them changed.
// Two inputs are the same when their roles and contents are: the same file
// found at another path (another machine's checkout) is the same input.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace lavender::sim {

// Hashes each file once, however many runs read it.
class InputHasher {
 public:
  // {"role": role, "path": absolute path, "sha256": hex}
  nlohmann::json entry(const std::string& role, const std::filesystem::path& file);
  // {"role": role, "path": name, "sha256": hex of text}: an input given as
  // text, not a file (a scenario planned from a string).
  nlohmann::json text_entry(const std::string& role, const std::string& name, const std::string& text);

 private:
  std::map<std::string, std::string> sha256_by_path_;
};

// Why two lists of inputs differ, for a message: "" when they name the same
// contents for the same roles, else e.g. "world (/a/worlds/smoke.yaml)
// changed" or "model (...) is new". `before` may be null (a result written
// before inputs were recorded): "its inputs were not recorded".
std::string changed_inputs(const nlohmann::json& before, const nlohmann::json& now);

// The distinct entries of several runs' input lists, sorted by role and path
// (summary.json's "inputs").
nlohmann::json merged_inputs(const std::vector<nlohmann::json>& lists);

}  // namespace lavender::sim
