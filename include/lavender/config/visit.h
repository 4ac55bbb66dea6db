// Parameter structs list their fields once, in a `visit` member; the same list
// reads them from YAML (with validation and unknown-key detection) and writes
// them as JSON (the configuration "as used", defaults filled in).
//
//   struct WindowParams {
//     int window = 3;          // masks OR-ed, the current one included
//     template <class V> void visit(V& v) {
//       v("window", window, int_at_least(1));
//     }
//     // Optional: rules that tie several fields together.
//     void validate(const Checker& c) const;
//   };
//
// Field types: double, int, bool, std::string, std::uint64_t, std::vector of
// those, nested structs with a `visit`, std::vector of such structs, and
// std::optional of a struct: an optional block (absent from the YAML, it
// stays empty and is left out of the JSON; present, even as `{}`, it is read
// with its defaults filled in). A key absent from the YAML keeps the
// struct's default.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "lavender/config/document.h"
#include "lavender/config/rules.h"

namespace lavender::config {

std::string describe(const YAML::Node& node);  // the value as a user wrote it
template <class T>
std::string describe(const T& value) {
  std::ostringstream out;
  if constexpr (std::is_same_v<T, std::string>) {
    out << '"' << value << '"';
  } else if constexpr (requires { value.begin(); value.end(); }) {
    out << '[';
    bool first = true;
    for (const auto& x : value) out << (first ? "" : ", ") << x, first = false;
    out << ']';
  } else {
    out << value;
  }
  return out.str();
}

// Raises an InputError "<origin>: <path>: <rule>, got <value>".
[[noreturn]] void fail_at(const Document& doc, const std::string& path, const std::string& rule,
                          const std::string& got);

std::string join_path(const std::string& parent, const std::string& key);

// Handed to a struct's `validate` to report a rule that ties fields together.
class Checker {
 public:
  Checker(const Document& doc, std::string path) : doc_(doc), path_(std::move(path)) {}
  template <class T>
  [[noreturn]] void fail(const std::string& key, const std::string& rule, const T& got) const {
    fail_at(doc_, join_path(path_, key), rule, describe(got));
  }
  const std::string& path() const { return path_; }
  // Another key a rule compares with, for its message: "rows.length_m (0.3 m)",
  // plus where that key was set when an override set it, so that a rule broken
  // by a --set names the --set and not only the file.
  std::string other(const std::string& key, const std::string& shown) const;

 private:
  const Document& doc_;
  std::string path_;
};

template <class T>
concept Visitable = requires(T& t) { &T::template visit<struct ProbeVisitor>; };

template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {
  using Element = T;
};

template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {
  using Element = T;
};

// Reads visitable structs from a Document; records every key path it asked
// for so that `finish()` can reject the keys nobody asked for.
class Reader {
 public:
  explicit Reader(const Document& doc);

  template <Visitable T>
  void read_root(T& value) {
    read_struct(doc_.root, "", value);
  }
  // Reads the struct at a key path (e.g. "controller") of the document.
  template <Visitable T>
  void read_at(const std::string& key, T& value) {
    mark(key);
    YAML::Node node = find(doc_.root, key);
    if (node.IsDefined() && !node.IsNull()) convert(node, key, value);
  }
  // Throws for the first key in the document that no visit asked for.
  void finish() const;

  template <class T>
  void operator()(const char* key, T& value) {
    field(key, value, static_cast<const Rule<T>*>(nullptr));
  }
  template <class T, class R>
  void operator()(const char* key, T& value, const Rule<R>& rule) {
    field(key, value, &rule);
  }

 private:
  template <class T, class R>
  void field(const char* key, T& value, const Rule<R>* rule) {
    const std::string path = join_path(path_, key);
    mark(path);
    const YAML::Node& node = node_;  // const: a lookup must not insert the key
    const YAML::Node child = node[key];
    if (!child.IsDefined() || child.IsNull()) return;
    convert(child, path, value);
    if (rule != nullptr && rule->holds && !rule->holds(value)) {
      fail_at(doc_, path, rule->text, describe(child));
    }
  }

  template <class T>
  void read_struct(const YAML::Node& node, const std::string& path, T& value) {
    if (!node.IsMap()) fail_at(doc_, path.empty() ? "(top level)" : path, "must be a map", describe(node));
    // YAML::Node's operator= writes through to the node it refers to;
    // reset() rebinds the handle, which is what is meant here.
    YAML::Node saved_node;
    saved_node.reset(node_);
    const std::string saved_path = path_;
    node_.reset(node);
    path_ = path;
    value.visit(*this);
    node_.reset(saved_node);
    path_ = saved_path;
    if constexpr (requires { value.validate(std::declval<const Checker&>()); }) {
      value.validate(Checker(doc_, path));
    }
  }

  template <class T>
  void convert(const YAML::Node& node, const std::string& path, T& value) {
    if constexpr (Visitable<T>) {
      read_struct(node, path, value);
    } else if constexpr (IsOptional<T>::value) {
      static_assert(Visitable<typename IsOptional<T>::Element>, "std::optional holds a struct with a visit");
      if (!value) value.emplace();
      read_struct(node, path, *value);
    } else if constexpr (IsVector<T>::value) {
      if (!node.IsSequence()) fail_at(doc_, path, "must be a list", describe(node));
      T result(node.size());
      for (std::size_t i = 0; i < node.size(); ++i) {
        const std::string item = path + "[" + std::to_string(i) + "]";
        mark(item);
        convert(node[i], item, result[i]);
      }
      value = std::move(result);
    } else {
      convert_scalar(node, path, value);
    }
  }

  void convert_scalar(const YAML::Node& node, const std::string& path, double& value);
  void convert_scalar(const YAML::Node& node, const std::string& path, int& value);
  void convert_scalar(const YAML::Node& node, const std::string& path, std::uint64_t& value);
  void convert_scalar(const YAML::Node& node, const std::string& path, bool& value);
  void convert_scalar(const YAML::Node& node, const std::string& path, std::string& value);

  void mark(const std::string& path) { used_->insert(path); }

  const Document& doc_;
  YAML::Node node_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> used_;
};

// Writes visitable structs as JSON objects.
class JsonWriter {
 public:
  template <Visitable T>
  static nlohmann::json write(const T& value) {
    JsonWriter writer;
    const_cast<T&>(value).visit(writer);  // visit only reads the fields here
    return writer.out_;
  }

  template <class T>
  void operator()(const char* key, T& value) {
    put(key, value);
  }
  template <class T, class R>
  void operator()(const char* key, T& value, const Rule<R>&) {
    put(key, value);
  }

 private:
  template <class T>
  void put(const char* key, const T& value) {
    if constexpr (IsOptional<T>::value) {
      if (value) out_[key] = write(*value);  // an empty block is left out
    } else {
      out_[key] = to_json(value);
    }
  }

  template <class T>
  static nlohmann::json to_json(const T& value) {
    if constexpr (Visitable<T>) {
      return write(value);
    } else if constexpr (IsVector<T>::value) {
      nlohmann::json array = nlohmann::json::array();
      for (const auto& x : value) array.push_back(to_json(x));
      return array;
    } else {
      return value;
    }
  }
  nlohmann::json out_ = nlohmann::json::object();
};

// Reads a whole document into `value` and rejects unknown keys.
template <Visitable T>
T read_document(const Document& doc) {
  T value;
  Reader reader(doc);
  reader.read_root(value);
  reader.finish();
  return value;
}

template <Visitable T>
nlohmann::json to_json(const T& value) {
  return JsonWriter::write(value);
}

// The document as given, as JSON (for "configuration as given" records).
nlohmann::json yaml_to_json(const YAML::Node& node);

}  // namespace lavender::config
