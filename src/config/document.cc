#include "lavender/config/document.h"

#include <sstream>

#include "lavender/common/error.h"
#include "lavender/io/files.h"

namespace lavender::config {
namespace {

std::vector<std::string> split_path(const std::string& key_path) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(key_path);
  while (std::getline(in, part, '.')) parts.push_back(part);
  return parts;
}

// True for text of blank lines, comments and document markers only (yaml-cpp
// reads it as null, as it reads `~`).
bool holds_no_document(const std::string& text) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string rest = line.substr(first, line.find_last_not_of(" \t\r") + 1 - first);
    if (rest != "---" && rest != "...") return false;
  }
  return true;
}

Document parse(const std::string& text, const std::string& source) {
  Document doc;
  doc.source = source;
  try {
    doc.root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": not valid YAML: " + e.what());
  }
  // Nothing but blanks and comments is no document: "all defaults" is `{}`,
  // said on purpose, never a file that came out empty.
  if (doc.root.IsNull() && holds_no_document(text)) throw InputError(source + ": the file is empty");
  if (!doc.root.IsMap()) throw InputError(source + ": the top level must be a map of keys");
  return doc;
}

}  // namespace

std::string Document::origin_of(const std::string& key_path) const {
  // A path is overridden when it, or a map above it, was set with --set.
  for (std::string p = key_path;;) {
    if (const auto it = overridden.find(p); it != overridden.end()) return it->second;
    const auto cut = p.find_last_of(".[");
    if (cut == std::string::npos) return source;
    p.resize(cut);
  }
}

Document load_file(const std::filesystem::path& file, std::string_view what) {
  return parse(io::read_file(file, what), file.string());
}

Document from_string(const std::string& text, const std::string& source) { return parse(text, source); }

YAML::Node find(const YAML::Node& root, const std::string& key_path) {
  // yaml-cpp nodes are handles: assigning one to another would alias them,
  // so each level is kept in its own element.
  std::vector<YAML::Node> chain{root};
  for (const auto& part : split_path(key_path)) {
    const YAML::Node& current = chain.back();
    if (!current.IsMap() || !current[part]) return YAML::Node(YAML::NodeType::Undefined);
    chain.push_back(current[part]);
  }
  return chain.back();
}

void apply_override(Document& doc, const std::string& assignment, const std::string& origin) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(origin + " " + assignment + ": must have the form key.path=value");
  }
  const std::string key_path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  // YAML reads "" as null, which every key takes as "not set": the default.
  if (text.find_first_not_of(" \t") == std::string::npos) {
    throw InputError(origin + " " + key_path + ": needs a value after '=' (an empty one would silently be the default)");
  }
  const auto parts = split_path(key_path);
  for (const auto& part : parts) {
    if (part.empty()) throw InputError(origin + " " + assignment + ": empty key in the key path");
  }
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(origin + " " + key_path + ": value is not valid YAML: " + e.what());
  }
  // Walk down, creating maps where the path does not exist yet. yaml-cpp
  // nodes are reference handles, so keep each level in its own variable.
  std::vector<YAML::Node> chain{doc.root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node parent = chain.back();
    YAML::Node child = parent[parts[i]];
    if (!child.IsDefined() || child.IsNull() || !child.IsMap()) {
      if (child.IsDefined() && !child.IsNull()) {
        std::string prefix;
        for (std::size_t k = 0; k <= i; ++k) prefix += (k ? "." : "") + parts[k];
        throw InputError(origin + " " + key_path + ": " + prefix + " is not a map of keys");
      }
      parent[parts[i]] = YAML::Node(YAML::NodeType::Map);
      child.reset(parent[parts[i]]);
    }
    chain.push_back(child);
  }
  YAML::Node parent = chain.back();
  parent[parts.back()] = value;
  // A later override replaces everything below its path.
  for (auto it = doc.overridden.lower_bound(key_path + "."); it != doc.overridden.end() && it->first.rfind(key_path + ".", 0) == 0;) {
    it = doc.overridden.erase(it);
  }
  doc.overridden[key_path] = origin;
}

void apply_overrides(Document& doc, const std::vector<std::string>& assignments) {
  for (const auto& a : assignments) apply_override(doc, a);
}

}  // namespace lavender::config
