#include "lavender/replay/recording.h"

#include <fstream>
#include <map>
#include <set>
#include <regex>

#include <opencv2/imgproc.hpp>

#include "lavender/common/error.h"
#include "lavender/io/files.h"
#include "lavender/io/images.h"

namespace lavender::replay {
namespace fs = std::filesystem;

namespace {

// no_mask.txt's frames; none without the file.
std::set<long long> read_no_mask_list(const fs::path& dir, const std::map<long long, FrameFiles>& frames) {
  const fs::path file = dir / kNoMaskList;
  std::error_code ec;
  if (!fs::exists(file, ec)) return {};
  io::check_input_file(file, "list of frames without a mask");
  std::ifstream in(file);
  std::set<long long> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto at = [&](const std::string& why) {
      return InputError(file.string() + ":" + std::to_string(n) + ": '" + line + "' " + why);
    };
    if (line.empty() || line.find_first_not_of("0123456789") != std::string::npos || line.size() > 18) {
      throw at("is not a frame number (one NNNNNN a line)");
    }
    const long long index = std::stoll(line);
    if (!frames.count(index)) throw at("is not a frame of the folder");
    out.insert(index);
  }
  return out;
}

}  // namespace

std::vector<FrameFiles> scan_recording(const fs::path& dir, const RecordingNeeds& needs) {
  io::check_input_folder(dir, "recording folder");
  static const std::regex kName(R"(^(\d{6,})_(rgb|depth|mask)\.png$)");
  std::map<long long, FrameFiles> frames;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    std::smatch m;
    if (!std::regex_match(name, m, kName)) continue;
    const long long index = std::stoll(m[1].str());
    FrameFiles& f = frames[index];
    f.index = index;
    const std::string kind = m[2].str();
    (kind == "rgb" ? f.rgb : kind == "depth" ? f.depth : f.mask) = entry.path();
  }
  if (frames.empty()) {
    throw InputError(dir.string() + ": no frames (expected files named NNNNNN_rgb.png, NNNNNN_depth.png" +
                     std::string(needs.mask ? ", NNNNNN_mask.png" : "") + ")");
  }
  const std::set<long long> unmasked = read_no_mask_list(dir, frames);
  std::vector<FrameFiles> out;
  for (auto& [index, f] : frames) {
    char stem[32];
    std::snprintf(stem, sizeof stem, "%06lld", index);
    const auto missing = [&](const char* kind) {
      return InputError((dir / (std::string(stem) + "_" + kind + ".png")).string() +
                        ": missing (frame " + stem + " has other files but not this one)");
    };
    if (!f.depth) throw missing("depth");
    if (needs.rgb && !f.rgb) throw missing("rgb");
    if (unmasked.count(index) && f.mask) {
      throw InputError((dir / kNoMaskList).string() + ": lists frame " + stem + ", which has " +
                       f.mask->filename().string());
    }
    if (needs.mask && !f.mask && !unmasked.count(index)) {
      throw InputError((dir / (std::string(stem) + "_mask.png")).string() + ": missing (frame " + stem +
                       " has other files but not this one, and " + kNoMaskList + " does not list it as a frame " +
                       "recorded without a mask)");
    }
    out.push_back(std::move(f));
  }
  return out;
}

namespace {

cv::Mat resized(const cv::Mat& img, int width, int height, int interpolation) {
  if (img.cols == width && img.rows == height) return img;
  cv::Mat out;
  cv::resize(img, out, {width, height}, 0, 0, interpolation);
  return out;
}

}  // namespace

perception::Frame fit_frame(const cv::Mat& rgb, const cv::Mat& depth_m, const cv::Mat& mask, int width, int height) {
  perception::Frame frame;
  if (!rgb.empty()) frame.rgb = resized(rgb, width, height, cv::INTER_AREA);
  if (!mask.empty()) frame.mask = resized(mask, width, height, cv::INTER_NEAREST);
  frame.depth_m = resized(depth_m, width, height, cv::INTER_NEAREST);
  return frame;
}

perception::Frame load_frame(const FrameFiles& files, const RecordingNeeds& needs, int width, int height) {
  const cv::Mat depth = io::read_depth_mm_png(*files.depth);
  const auto same_size = [&](const cv::Mat& img, const fs::path& file) {
    if (img.size() != depth.size()) {
      throw InputError(file.string() + ": is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                       " but its depth image " + files.depth->filename().string() + " is " +
                       std::to_string(depth.cols) + "x" + std::to_string(depth.rows));
    }
  };
  cv::Mat rgb, mask;
  if (files.rgb) {
    rgb = io::read_rgb(*files.rgb);
    same_size(rgb, *files.rgb);
  }
  if (needs.mask && files.mask) {
    mask = io::read_mask(*files.mask);
    same_size(mask, *files.mask);
  }
  return fit_frame(rgb, depth, mask, width, height);
}

void write_no_mask_list(const fs::path& dir, const std::vector<long long>& indices) {
  if (indices.empty()) return;
  std::string text;
  for (const long long i : indices) {
    char line[32];
    std::snprintf(line, sizeof line, "%06lld\n", i);
    text += line;
  }
  io::write_file_atomic(dir / kNoMaskList, text);
}

}  // namespace lavender::replay
