#include "gltf_refs.h"

#include <cstring>
#include <optional>

#include <nlohmann/json.hpp>

#include "lavender/common/error.h"
#include "texture.h"

namespace lavender::mesh {
namespace {

using nlohmann::json;

// A glb's little-endian 32-bit word at `at` (the caller checked the length).
std::uint32_t word_at(std::string_view bytes, std::size_t at) {
  std::uint32_t w = 0;
  for (int k = 3; k >= 0; --k) w = (w << 8) | static_cast<unsigned char>(bytes[at + k]);
  return w;
}

// The decoded bytes of a base64 text; nullopt when it is not base64.
std::optional<std::string> decode_base64(std::string_view text) {
  std::string out;
  std::uint32_t bits = 0;
  int count = 0;
  while (!text.empty() && text.back() == '=') text.remove_suffix(1);
  for (const char c : text) {
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    if (c >= '0' && c <= '9') v = c - '0' + 52;
    if (c == '+') v = 62;
    if (c == '/') v = 63;
    if (v < 0) return std::nullopt;
    bits = (bits << 6) | static_cast<std::uint32_t>(v);
    if ((count += 6) >= 8) out += static_cast<char>((bits >> (count -= 8)) & 0xFF);
  }
  return out;
}

class Reader {
 public:
  Reader(const std::string& name) : name_(name) {}

  [[noreturn]] void fail(const std::string& what) const { throw InputError(name_ + ": " + what); }

  // A whole number >= 0 at object[key] (`fallback` when absent).
  std::uint64_t count(const json& object, const char* key, const std::string& where,
                      std::optional<std::uint64_t> fallback = std::nullopt) const {
    if (!object.contains(key)) {
      if (!fallback) fail(where + "." + key + " is missing");
      return *fallback;
    }
    const json& v = object[key];
    if (!v.is_number_unsigned()) fail(where + "." + key + " must be a whole number >= 0");
    return v.get<std::uint64_t>();
  }

  // The array at root[key] of objects (empty when absent).
  const json& objects(const json& root, const char* key) const {
    static const json kNone = json::array();
    if (!root.contains(key)) return kNone;
    const json& list = root[key];
    if (!list.is_array()) fail(std::string(key) + " must be a list");
    for (std::size_t k = 0; k < list.size(); ++k) {
      if (!list[k].is_object()) fail(std::string(key) + "[" + std::to_string(k) + "] must be an object");
    }
    return list;
  }

  // A data: URI's bytes, or nullopt for a file's path.
  std::optional<std::string> data_uri(const std::string& uri, const std::string& where) const {
    if (!uri.starts_with("data:")) {
      const std::size_t colon = uri.find(':');
      if (colon != std::string::npos && colon < uri.find('/') && colon > 1) {  // "C:" would be a drive, not a scheme
        fail(where + ": '" + uri + "': only data: URIs and relative file paths are read");
      }
      if (uri.empty()) fail(where + " is empty");
      return std::nullopt;
    }
    const std::size_t comma = uri.find(',');
    if (comma == std::string::npos || !std::string_view(uri).substr(0, comma).ends_with(";base64")) {
      fail(where + ": a data: URI must be base64 (data:<type>;base64,...)");
    }
    auto bytes = decode_base64(std::string_view(uri).substr(comma + 1));
    if (!bytes) fail(where + ": the data: URI is not valid base64");
    return bytes;
  }

  void check_image_bytes(std::string_view bytes, const std::string& where) const {
    if (!is_png_or_jpeg(bytes)) fail(where + ": the image is not PNG or JPEG");
  }

 private:
  const std::string& name_;
};

}  // namespace

std::vector<GltfFile> read_gltf_refs(std::string_view bytes, bool binary, const std::string& name) {
  const Reader r(name);
  std::string_view text = bytes;
  std::optional<std::string_view> bin_chunk;
  if (binary) {
    // Header (magic, version, length), then chunks of (length, type, data): JSON first, then BIN.
    if (bytes.size() < 20 || bytes.substr(0, 4) != "glTF") r.fail("not a binary glTF file (no glTF header)");
    if (word_at(bytes, 4) != 2) r.fail("glb version " + std::to_string(word_at(bytes, 4)) + " (2 is read)");
    if (word_at(bytes, 8) > bytes.size()) r.fail("the file is shorter than its header's length (truncated)");
    bytes = bytes.substr(0, word_at(bytes, 8));
    std::size_t at = 12;
    for (int chunk = 0; at + 8 <= bytes.size() && chunk < 2; ++chunk) {
      const std::uint64_t length = word_at(bytes, at), type = word_at(bytes, at + 4);
      if (length > bytes.size() - at - 8) r.fail("glb chunk " + std::to_string(chunk) + " runs past the file's end");
      const std::string_view data = bytes.substr(at + 8, length);
      if (chunk == 0 && type != 0x4E4F534Au) r.fail("the glb's first chunk is not JSON");
      if (chunk == 0) text = data;
      if (chunk == 1 && type == 0x004E4942u) bin_chunk = data;
      at += 8 + length;
    }
    if (text.data() == bytes.data()) r.fail("the glb has no JSON chunk (truncated)");
  }
  json root;
  try {
    root = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    r.fail(std::string("not valid JSON (") + e.what() + ")");
  }
  if (!root.is_object()) r.fail("not a glTF document (the JSON is not an object)");

  std::vector<GltfFile> files;
  std::vector<std::optional<std::string_view>> embedded;  // each buffer's bytes, when in the file
  std::vector<std::string> decoded;                        // keeps data: buffers alive
  const json& buffers = r.objects(root, "buffers");
  decoded.reserve(buffers.size());
  for (std::size_t k = 0; k < buffers.size(); ++k) {
    const std::string where = "buffers[" + std::to_string(k) + "]";
    const std::uint64_t length = r.count(buffers[k], "byteLength", where);
    if (!buffers[k].contains("uri")) {
      if (k != 0 || !bin_chunk) r.fail(where + " has no uri (only a glb's first buffer may be its BIN chunk)");
      if (bin_chunk->size() < length) r.fail(where + ": the BIN chunk is shorter than its byteLength");
      embedded.push_back(bin_chunk);
      continue;
    }
    if (!buffers[k]["uri"].is_string()) r.fail(where + ".uri must be a text");
    const std::string uri = buffers[k]["uri"].get<std::string>();
    if (auto data = r.data_uri(uri, where + ".uri")) {
      if (data->size() < length) r.fail(where + ": the data: URI holds fewer bytes than its byteLength");
      embedded.push_back(decoded.emplace_back(std::move(*data)));
    } else {
      files.push_back({uri, length, false});
      embedded.push_back(std::nullopt);
    }
  }
  const json& views = r.objects(root, "bufferViews");
  const json& images = r.objects(root, "images");
  for (std::size_t k = 0; k < images.size(); ++k) {
    const std::string where = "images[" + std::to_string(k) + "]";
    const json& image = images[k];
    if (image.contains("mimeType")) {
      const json& type = image["mimeType"];
      if (!type.is_string() || (type != "image/png" && type != "image/jpeg")) {
        r.fail(where + ".mimeType must be image/png or image/jpeg");
      }
    }
    if (image.contains("uri")) {
      if (!image["uri"].is_string()) r.fail(where + ".uri must be a text");
      const std::string uri = image["uri"].get<std::string>();
      if (auto data = r.data_uri(uri, where + ".uri")) {
        r.check_image_bytes(*data, where);
      } else {
        files.push_back({uri, 0, true});
      }
      continue;
    }
    const std::uint64_t v = r.count(image, "bufferView", where);
    if (v >= views.size()) r.fail(where + ".bufferView " + std::to_string(v) + " is not a bufferView");
    const std::string view_where = "bufferViews[" + std::to_string(v) + "]";
    const std::uint64_t buffer = r.count(views[v], "buffer", view_where);
    if (buffer >= buffers.size()) r.fail(view_where + ".buffer " + std::to_string(buffer) + " is not a buffer");
    const std::uint64_t offset = r.count(views[v], "byteOffset", view_where, 0);
    const std::uint64_t length = r.count(views[v], "byteLength", view_where);
    if (!embedded[buffer]) continue;  // in an external file: assimp reads it
    const std::string_view data = *embedded[buffer];
    if (offset > data.size() || length > data.size() - offset) r.fail(view_where + " runs past its buffer's end");
    r.check_image_bytes(data.substr(offset, length), where);
  }
  return files;
}

}  // namespace lavender::mesh
