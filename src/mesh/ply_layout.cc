#include "ply_layout.h"

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <sstream>
#include <vector>

#include "lavender/common/error.h"

namespace lavender::mesh {
namespace {

struct Type {
  int bytes = 0;
  bool integer = false;
  bool is_signed = false;
};

std::optional<Type> scalar_type(const std::string& t) {
  if (t == "char" || t == "int8") return Type{1, true, true};
  if (t == "uchar" || t == "uint8") return Type{1, true, false};
  if (t == "short" || t == "int16") return Type{2, true, true};
  if (t == "ushort" || t == "uint16") return Type{2, true, false};
  if (t == "int" || t == "int32") return Type{4, true, true};
  if (t == "uint" || t == "uint32") return Type{4, true, false};
  if (t == "float" || t == "float32") return Type{4, false, true};
  if (t == "double" || t == "float64") return Type{8, false, true};
  return std::nullopt;
}

struct Property {
  std::string name;
  Type type;                 // the value's type (a list's items)
  std::optional<Type> count; // set for a list: the type of its length
};

struct Element {
  std::string name;
  long long count = 0;
  std::vector<Property> properties;
};

enum class Format { kAscii, kLittle, kBig };

class Checker {
 public:
  Checker(std::string_view bytes, const std::string& name) : bytes_(bytes), name_(name) {}

  void run() {
    read_header();
    check_elements();
    if (format_ == Format::kAscii) {
      read_ascii_body();
    } else {
      read_binary_body();
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw InputError(name_ + ": PLY: " + what); }

  // The next line (without its end of line), or nullopt at the end.
  std::optional<std::string_view> next_line() {
    if (at_ >= bytes_.size()) return std::nullopt;
    const std::size_t end = bytes_.find('\n', at_);
    std::string_view line = bytes_.substr(at_, end == std::string_view::npos ? std::string_view::npos : end - at_);
    at_ = end == std::string_view::npos ? bytes_.size() : end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line;
  }

  static std::vector<std::string> words(std::string_view line) {
    std::vector<std::string> out;
    std::istringstream in{std::string(line)};
    for (std::string w; in >> w;) out.push_back(w);
    return out;
  }

  void read_header() {
    const auto magic = next_line();
    if (!magic || words(*magic) != std::vector<std::string>{"ply"}) fail("the file does not start with 'ply'");
    bool format_seen = false;
    for (int line_number = 2;; ++line_number) {
      const auto line = next_line();
      if (!line) fail("no end_header");
      const auto w = words(*line);
      const std::string where = "header line " + std::to_string(line_number) + ": ";
      if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
      if (w[0] == "end_header") break;
      if (w[0] == "format") {
        if (format_seen || w.size() != 3 || w[2] != "1.0") fail(where + "expected one 'format <kind> 1.0'");
        format_seen = true;
        if (w[1] == "ascii") format_ = Format::kAscii;
        else if (w[1] == "binary_little_endian") format_ = Format::kLittle;
        else if (w[1] == "binary_big_endian") format_ = Format::kBig;
        else fail(where + "unknown format '" + w[1] + "'");
      } else if (w[0] == "element") {
        if (w.size() != 3) fail(where + "expected 'element <name> <count>'");
        char* end = nullptr;
        const long long count = std::strtoll(w[2].c_str(), &end, 10);
        if (*end != '\0' || count < 0) fail(where + "element count must be a whole number >= 0, got " + w[2]);
        for (const auto& e : elements_) {
          if (e.name == w[1]) fail(where + "element '" + w[1] + "' declared twice");
        }
        elements_.push_back({w[1], count, {}});
      } else if (w[0] == "property") {
        if (elements_.empty()) fail(where + "a property before any element");
        Property p;
        if (w.size() == 5 && w[1] == "list") {
          p.count = scalar_type(w[2]);
          const auto item = scalar_type(w[3]);
          if (!p.count || !p.count->integer || !item) fail(where + "expected 'property list <integer type> <type> <name>'");
          p.type = *item;
          p.name = w[4];
        } else if (w.size() == 3 && scalar_type(w[1])) {
          p.type = *scalar_type(w[1]);
          p.name = w[2];
        } else {
          fail(where + "expected 'property <type> <name>' or 'property list <type> <type> <name>'");
        }
        for (const auto& q : elements_.back().properties) {
          if (q.name == p.name) fail(where + "property '" + p.name + "' declared twice");
        }
        elements_.back().properties.push_back(p);
      } else {
        fail(where + "unknown keyword '" + w[0] + "'");
      }
    }
    if (!format_seen) fail("no format line");
  }

  void check_elements() {
    if (elements_.empty() || elements_[0].name != "vertex") fail("the first element must be 'vertex'");
    if (elements_.size() > 2 || (elements_.size() == 2 && elements_[1].name != "face")) {
      fail("only a vertex and a face element are supported");
    }
    vertices_ = elements_[0].count;
    int xyz = 0;
    for (const auto& p : elements_[0].properties) {
      if (p.count) fail("vertex property '" + p.name + "' is a list");
      xyz += p.name == "x" || p.name == "y" || p.name == "z";
    }
    if (xyz != 3) fail("vertex needs the properties x, y and z");
    if (elements_.size() == 2) {
      int lists = 0;
      for (std::size_t i = 0; i < elements_[1].properties.size(); ++i) {
        const Property& p = elements_[1].properties[i];
        if (!p.count) continue;
        if ((p.name != "vertex_indices" && p.name != "vertex_index") || !p.type.integer) {
          fail("face list '" + p.name + "' is not an integer vertex_indices list");
        }
        ++lists;
        index_property_ = i;
      }
      if (lists != 1) fail("face needs exactly one vertex_indices list");
    }
  }

  void check_index(long long index, const Element& e, long long instance) const {
    if (index < 0 || index >= vertices_) {
      fail(e.name + " " + std::to_string(instance) + ": vertex index " + std::to_string(index) + " outside 0.." +
           std::to_string(vertices_ - 1));
    }
  }

  void check_list_length(long long n, const Element& e, long long instance) const {
    if (n < 1) fail(e.name + " " + std::to_string(instance) + ": a list of " + std::to_string(n) + " indices");
  }

  // ascii: each instance is one line of numbers; a list is its length, then its items.
  void read_ascii_body() {
    // assimp ends the body at a NUL byte, and then reads fewer elements than
    // counted (it leaks on that); an ascii body is text and has none.
    if (bytes_.find('\0', at_) != std::string_view::npos) fail("a NUL byte in the ascii body (it is text)");
    for (std::size_t ei = 0; ei < elements_.size(); ++ei) {
      const Element& e = elements_[ei];
      for (long long k = 0; k < e.count; ++k) {
        const auto line = next_line();
        if (!line) fail(e.name + " " + std::to_string(k) + ": the file ends before it");
        const auto w = words(*line);
        std::size_t t = 0;
        auto number = [&](const Type& type) {
          if (t >= w.size()) fail(e.name + " " + std::to_string(k) + ": too few values");
          const std::string& s = w[t++];
          char* end = nullptr;
          if (!type.integer) {
            const double v = std::strtod(s.c_str(), &end);
            if (end == s.c_str() || end != s.c_str() + s.size()) fail(e.name + " " + std::to_string(k) + ": not a number: " + s);
            return v;
          }
          errno = 0;
          const long long v = std::strtoll(s.c_str(), &end, 10);
          if (end == s.c_str() || end != s.c_str() + s.size()) fail(e.name + " " + std::to_string(k) + ": not a number: " + s);
          // Integer types are at most 32 bits, so a value strtoll clamps is out of range too.
          const int bits = 8 * type.bytes;
          const long long lo = type.is_signed ? -(1LL << (bits - 1)) : 0;
          const long long hi = type.is_signed ? (1LL << (bits - 1)) - 1 : (1LL << bits) - 1;
          if (errno == ERANGE || v < lo || v > hi) {
            fail(e.name + " " + std::to_string(k) + ": " + s + " is out of the range of its integer type");
          }
          return static_cast<double>(v);
        };
        for (std::size_t pi = 0; pi < e.properties.size(); ++pi) {
          const Property& p = e.properties[pi];
          if (!p.count) {
            number(p.type);
            continue;
          }
          const auto n = static_cast<long long>(number(*p.count));
          check_list_length(n, e, k);
          if (n > static_cast<long long>(w.size() - t)) fail(e.name + " " + std::to_string(k) + ": too few values");
          for (long long i = 0; i < n; ++i) {
            const double value = number(p.type);
            // The face list's type is an integer one (checked in the header), so the cast is exact.
            if (pi == index_property_ && ei == 1) check_index(static_cast<long long>(value), e, k);
          }
        }
        if (t != w.size()) fail(e.name + " " + std::to_string(k) + ": too many values");
      }
    }
  }

  long long read_binary(const Type& type, const Element& e, long long instance) {
    if (bytes_.size() - at_ < static_cast<std::size_t>(type.bytes)) {
      fail(e.name + " " + std::to_string(instance) + ": the file ends inside it");
    }
    std::uint8_t raw[8];
    for (int i = 0; i < type.bytes; ++i) {
      raw[i] = static_cast<std::uint8_t>(bytes_[at_ + (format_ == Format::kLittle ? i : type.bytes - 1 - i)]);
    }
    at_ += static_cast<std::size_t>(type.bytes);
    if (!type.integer) return 0;
    std::uint64_t v = 0;
    for (int i = type.bytes - 1; i >= 0; --i) v = v << 8 | raw[i];
    if (type.is_signed && type.bytes < 8 && (v >> (8 * type.bytes - 1)) != 0) {
      return static_cast<long long>(v) - (1LL << (8 * type.bytes));
    }
    return static_cast<long long>(v);
  }

  void read_binary_body() {
    for (std::size_t ei = 0; ei < elements_.size(); ++ei) {
      const Element& e = elements_[ei];
      for (long long k = 0; k < e.count; ++k) {
        for (std::size_t pi = 0; pi < e.properties.size(); ++pi) {
          const Property& p = e.properties[pi];
          if (!p.count) {
            read_binary(p.type, e, k);
            continue;
          }
          const long long n = read_binary(*p.count, e, k);
          check_list_length(n, e, k);
          for (long long i = 0; i < n; ++i) {
            const long long index = read_binary(p.type, e, k);
            if (pi == index_property_ && ei == 1) check_index(index, e, k);
          }
        }
      }
    }
  }

  std::string_view bytes_;
  const std::string& name_;
  std::size_t at_ = 0;
  Format format_ = Format::kAscii;
  std::vector<Element> elements_;
  long long vertices_ = 0;
  std::size_t index_property_ = 0;
};

}  // namespace

void check_ply_layout(std::string_view bytes, const std::string& name) { Checker(bytes, name).run(); }

}  // namespace lavender::mesh
