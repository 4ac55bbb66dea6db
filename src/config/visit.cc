#include "lavender/config/visit.h"

#include <map>

#include "lavender/common/error.h"

namespace lavender::config {

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  const std::string s = node.Scalar();
  return s.empty() ? "\"\"" : s;
}

void fail_at(const Document& doc, const std::string& path, const std::string& rule,
             const std::string& got) {
  throw InputError(doc.origin_of(path) + ": " + path + ": " + rule + ", got " + got);
}

std::string join_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string Checker::other(const std::string& key, const std::string& shown) const {
  const std::string path = join_path(path_, key);
  const std::string origin = doc_.origin_of(path);
  return path + " (" + shown + (origin == doc_.source ? "" : ", set by " + origin) + ")";
}

Reader::Reader(const Document& doc)
    : doc_(doc), node_(doc.root), used_(std::make_shared<std::set<std::string>>()) {}

namespace {

template <class T>
T scalar_as(const Document& doc, const YAML::Node& node, const std::string& path, const char* rule) {
  if (!node.IsScalar()) fail_at(doc, path, rule, describe(node));
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    fail_at(doc, path, rule, describe(node));
  }
}

// Every map key under `node` must have been asked for by some visit.
void check_known(const Document& doc, const YAML::Node& node, const std::string& path,
                 const std::set<std::string>& used) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      // A YAML key may itself be a map or a list ("? [a, b]: 1"); ours are names.
      if (!kv.first.IsScalar()) {
        fail_at(doc, path.empty() ? "the top level" : path, "keys must be names", describe(kv.first));
      }
      const std::string key = kv.first.Scalar();
      const std::string child = join_path(path, key);
      if (used.count(child) == 0) {
        std::string known;
        for (const auto& u : used) {
          const bool direct_child = path.empty() ? u.find_first_of(".[") == std::string::npos
                                                 : (u.rfind(path + ".", 0) == 0 &&
                                                    u.find_first_of(".[", path.size() + 1) == std::string::npos);
          if (direct_child) known += (known.empty() ? "" : ", ") + u.substr(path.empty() ? 0 : path.size() + 1);
        }
        fail_at(doc, child, "unknown key (known here: " + (known.empty() ? "none" : known) + ")",
                describe(kv.second));
      }
      check_known(doc, kv.second, child, used);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      check_known(doc, node[i], path + "[" + std::to_string(i) + "]", used);
    }
  }
}

}  // namespace

void Reader::finish() const { check_known(doc_, doc_.root, "", *used_); }

void Reader::convert_scalar(const YAML::Node& node, const std::string& path, double& value) {
  const double x = scalar_as<double>(doc_, node, path, "must be a number");
  if (!std::isfinite(x)) fail_at(doc_, path, "must be a finite number", describe(node));
  value = x;
}

void Reader::convert_scalar(const YAML::Node& node, const std::string& path, int& value) {
  value = scalar_as<int>(doc_, node, path, "must be an integer");
}

void Reader::convert_scalar(const YAML::Node& node, const std::string& path, std::uint64_t& value) {
  if (node.IsScalar() && !node.Scalar().empty() && node.Scalar()[0] == '-') {
    fail_at(doc_, path, "must be a non-negative integer", describe(node));
  }
  value = scalar_as<std::uint64_t>(doc_, node, path, "must be a non-negative integer");
}

void Reader::convert_scalar(const YAML::Node& node, const std::string& path, bool& value) {
  value = scalar_as<bool>(doc_, node, path, "must be true or false");
}

void Reader::convert_scalar(const YAML::Node& node, const std::string& path, std::string& value) {
  value = scalar_as<std::string>(doc_, node, path, "must be a text value");
}

nlohmann::json yaml_to_json(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return nullptr;
  if (node.IsMap()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& kv : node) out[kv.first.as<std::string>()] = yaml_to_json(kv.second);
    return out;
  }
  if (node.IsSequence()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& item : node) out.push_back(yaml_to_json(item));
    return out;
  }
  // Scalars keep their type where YAML would give one.
  const std::string& s = node.Scalar();
  if (node.Tag() != "!") {  // unquoted
    long long i;
    double d;
    bool b;
    if (YAML::convert<long long>::decode(node, i)) return i;
    if (YAML::convert<double>::decode(node, d)) return d;
    if (YAML::convert<bool>::decode(node, b)) return b;
  }
  return s;
}

}  // namespace lavender::config
