// A YAML configuration document: where it came from, and which key paths
// were set on the command line with `--set key.path=value`.
//
// Overrides are applied to the document before it is read, so they are
// validated by exactly the same rules as the file; messages about a key that
// came from `--set` name `--set` instead of the file.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace lavender::config {

struct Document {
  YAML::Node root;                   // always a map after loading
  std::string source;                // file name, or a label for in-memory text
  // Key paths set by overrides, and the origin to name for each (`--set`,
  // or where in a scenario the override was written).
  std::map<std::string, std::string> overridden;

  // The name to put before a key path in a message: the file, or the override's origin.
  std::string origin_of(const std::string& key_path) const;
};

// Loads a YAML file whose top level is a map. Throws InputError naming the
// file when it is missing, a folder (`what` says what it should be, e.g.
// "world file"), unreadable, empty or only comments, malformed, or not a map.
Document load_file(const std::filesystem::path& file, std::string_view what = "YAML file");

// Parses YAML text, by the same rules; `source` names it in messages.
Document from_string(const std::string& text, const std::string& source);

// Applies one "key.path=value" assignment; the value is parsed as YAML, so
// `--set a.b=[1,2]` gives a list. Throws InputError on a malformed assignment.
void apply_override(Document& doc, const std::string& assignment, const std::string& origin = "--set");
void apply_overrides(Document& doc, const std::vector<std::string>& assignments);

// Returns the node at a dotted key path, or an undefined node.
YAML::Node find(const YAML::Node& root, const std::string& key_path);

}  // namespace lavender::config
