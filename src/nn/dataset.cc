#include "lavender/nn/dataset.h"

#include <algorithm>
#include <cstdio>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "lavender/common/error.h"
#include "lavender/io/files.h"
#include "lavender/io/images.h"

namespace lavender::nn {
namespace fs = std::filesystem;

namespace {
constexpr std::string_view kRgbSuffix = "_rgb.png";

std::string condition_text(const nlohmann::json& v) {
  return v.is_string() ? v.get<std::string>() : v.dump();
}

// dataset.json: how lavender dataset made the folder (dataset.h).
void read_provenance(const fs::path& file, Dataset& data) {
  const nlohmann::json j = nlohmann::json::parse(io::read_file(file, "JSON file"), nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("command") || !j["command"].is_string() || !j.contains("seed") ||
      !j["seed"].is_number_unsigned()) {
    throw InputError(file.string() + ": must be {\"command\": string, \"seed\": non-negative integer}");
  }
  data.command = j["command"].get<std::string>();
  data.seed = j["seed"].get<std::uint64_t>();
}

}  // namespace

std::string frame_id(int index) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d", index);
  return buf;
}

fs::path rgb_path(const fs::path& dir, const std::string& id) { return dir / (id + "_rgb.png"); }
fs::path mask_path(const fs::path& dir, const std::string& id) { return dir / (id + "_mask.png"); }
fs::path depth_path(const fs::path& dir, const std::string& id) { return dir / (id + "_depth.png"); }

Dataset scan_dataset(const fs::path& dir) {
  io::check_input_folder(dir, "dataset folder");
  Dataset data;
  data.dir = dir;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= kRgbSuffix.size() || !name.ends_with(kRgbSuffix)) continue;
    FrameRecord f;
    f.id = name.substr(0, name.size() - kRgbSuffix.size());
    f.rgb = entry.path();
    f.mask = mask_path(dir, f.id);
    if (!fs::exists(f.mask)) throw InputError(f.mask.string() + ": missing (the mask of " + name + ")");
    if (fs::exists(depth_path(dir, f.id))) f.depth = depth_path(dir, f.id);
    data.frames.push_back(std::move(f));
  }
  if (data.frames.empty()) throw InputError(dir.string() + ": no frames (NNNNNN_rgb.png + NNNNNN_mask.png)");
  std::sort(data.frames.begin(), data.frames.end(), [](const auto& a, const auto& b) { return a.id < b.id; });

  std::error_code ec;
  if (fs::exists(dir / kProvenanceFile, ec)) read_provenance(dir / kProvenanceFile, data);
  const fs::path index = dir / kIndexFile;
  if (!fs::exists(index, ec)) return data;
  std::istringstream in(io::read_file(index, "frame index"));
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = index.string() + ":" + std::to_string(number) + ": ";
    nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (!j.is_object()) throw InputError(where + "must be one JSON object per line");
    if (!j.contains("frame") || !j["frame"].is_string()) throw InputError(where + "frame: must be a string frame id");
    const std::string id = j["frame"].get<std::string>();
    const auto it = std::lower_bound(data.frames.begin(), data.frames.end(), id,
                                     [](const FrameRecord& f, const std::string& k) { return f.id < k; });
    if (it == data.frames.end() || it->id != id) throw InputError(where + "frame: no frame " + id + " in the folder");
    if (!j.contains("conditions")) continue;
    if (!j["conditions"].is_object()) throw InputError(where + "conditions: must be an object");
    for (const auto& [key, value] : j["conditions"].items()) {
      if (value.is_object() || value.is_array() || value.is_null()) {
        throw InputError(where + "conditions." + key + ": must be a string, number or boolean");
      }
      it->conditions[key] = condition_text(value);
    }
  }
  return data;
}

LoadedFrame load_frame(const FrameRecord& frame, int size) {
  LoadedFrame f;
  f.rgb = io::read_rgb(frame.rgb);
  f.mask = io::read_mask(frame.mask);
  if (f.mask.size() != f.rgb.size()) {
    throw InputError(frame.mask.string() + ": " + std::to_string(f.mask.cols) + "x" + std::to_string(f.mask.rows) +
                     ", but its RGB is " + std::to_string(f.rgb.cols) + "x" + std::to_string(f.rgb.rows));
  }
  if (size > 0 && (f.rgb.rows != size || f.rgb.cols != size)) {
    cv::resize(f.rgb, f.rgb, cv::Size(size, size), 0, 0, cv::INTER_AREA);
    cv::resize(f.mask, f.mask, cv::Size(size, size), 0, 0, cv::INTER_NEAREST);
  }
  return f;
}

}  // namespace lavender::nn
