#include "lavender/sim/provenance.h"

#include <set>
#include <tuple>

#include "lavender/io/files.h"

namespace lavender::sim {

using nlohmann::json;

json InputHasher::entry(const std::string& role, const std::filesystem::path& file) {
  const std::string path = std::filesystem::absolute(file).lexically_normal().string();
  auto it = sha256_by_path_.find(path);
  if (it == sha256_by_path_.end()) it = sha256_by_path_.emplace(path, io::sha256_of_file(file)).first;
  return {{"role", role}, {"path", path}, {"sha256", it->second}};
}

json InputHasher::text_entry(const std::string& role, const std::string& name, const std::string& text) {
  return {{"role", role}, {"path", name}, {"sha256", io::sha256_of_text(text)}};
}

namespace {

// role -> (hash, path) of each entry; a role may hold several files (meshes).
std::multimap<std::string, std::pair<std::string, std::string>> by_role(const json& list) {
  std::multimap<std::string, std::pair<std::string, std::string>> out;
  if (!list.is_array()) return out;
  for (const json& e : list) {
    if (!e.is_object() || !e.contains("role") || !e.contains("sha256")) continue;
    out.emplace(e.value("role", ""), std::pair{e.value("sha256", ""), e.value("path", "")});
  }
  return out;
}

std::set<std::string> hashes_of(const std::multimap<std::string, std::pair<std::string, std::string>>& m,
                                const std::string& role) {
  std::set<std::string> out;
  for (auto [it, end] = m.equal_range(role); it != end; ++it) out.insert(it->second.first);
  return out;
}

std::string first_path(const std::multimap<std::string, std::pair<std::string, std::string>>& m, const std::string& role) {
  const auto it = m.find(role);
  return it == m.end() ? "" : it->second.second;
}

}  // namespace

std::string changed_inputs(const json& before, const json& now) {
  if (!before.is_array()) return "its inputs were not recorded";
  const auto a = by_role(before), b = by_role(now);
  std::set<std::string> roles;
  for (const auto& [role, _] : a) roles.insert(role);
  for (const auto& [role, _] : b) roles.insert(role);
  std::string out;
  for (const std::string& role : roles) {
    const auto ha = hashes_of(a, role), hb = hashes_of(b, role);
    if (ha == hb) continue;
    std::string what;
    if (ha.empty()) {
      what = role + " (" + first_path(b, role) + ") is new";
    } else if (hb.empty()) {
      what = role + " (" + first_path(a, role) + ") is no longer read";
    } else {
      what = role + " (" + first_path(b, role) + ") changed";
    }
    out += (out.empty() ? "" : ", ") + what;
  }
  return out;
}

json merged_inputs(const std::vector<json>& lists) {
  std::set<std::tuple<std::string, std::string, std::string>> seen;
  for (const json& list : lists) {
    if (!list.is_array()) continue;
    for (const json& e : list) {
      if (e.is_object()) seen.emplace(e.value("role", ""), e.value("path", ""), e.value("sha256", ""));
    }
  }
  json out = json::array();
  for (const auto& [role, path, sha] : seen) out.push_back({{"role", role}, {"path", path}, {"sha256", sha}});
  return out;
}

}  // namespace lavender::sim
