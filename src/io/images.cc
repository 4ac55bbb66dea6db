#include "lavender/io/images.h"

#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lavender/common/error.h"
#include "lavender/io/files.h"

namespace lavender::io {
namespace {

namespace fs = std::filesystem;

// PNG only, by its signature: OpenCV picks a decoder by the first bytes, and
// some of its decoders abort on damaged input (GDCM's DICOM reader asserts).
cv::Mat read_any(const fs::path& file) {
  check_input_file(file, "PNG image");
  const std::string bytes = read_file(file);
  static constexpr char kSignature[] = "\x89PNG\r\n\x1a\n";
  if (bytes.compare(0, sizeof kSignature - 1, kSignature) != 0) {
    throw InputError(file.string() + ": not a PNG image (no PNG signature)");
  }
  const cv::Mat encoded(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data()));
  cv::Mat img = cv::imdecode(encoded, cv::IMREAD_UNCHANGED);
  if (img.empty()) throw InputError(file.string() + ": not a readable image");
  return img;
}

void write_encoded(const fs::path& file, const cv::Mat& img) {
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", img, bytes)) throw std::runtime_error(file.string() + ": PNG encoding failed");
  write_file_atomic(file, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace

cv::Mat read_rgb(const fs::path& file) {
  cv::Mat img = read_any(file);
  if (img.depth() != CV_8U) throw InputError(file.string() + ": RGB image must be 8-bit per channel");
  cv::Mat rgb;
  switch (img.channels()) {
    case 1: cv::cvtColor(img, rgb, cv::COLOR_GRAY2RGB); break;
    case 3: cv::cvtColor(img, rgb, cv::COLOR_BGR2RGB); break;
    case 4: cv::cvtColor(img, rgb, cv::COLOR_BGRA2RGB); break;
    default: throw InputError(file.string() + ": RGB image has " + std::to_string(img.channels()) + " channels");
  }
  return rgb;
}

cv::Mat depth_m_from_mm(const cv::Mat& mm16) {
  CV_Assert(mm16.type() == CV_16UC1);
  // mm / 1000 rounded once to the nearest float (convertTo's float
  // multiplication by 0.001 can land one ulp off).
  cv::Mat metres(mm16.size(), CV_32FC1);
  for (int i = 0; i < mm16.rows; ++i) {
    const auto* mm = mm16.ptr<std::uint16_t>(i);
    auto* m = metres.ptr<float>(i);
    for (int j = 0; j < mm16.cols; ++j) m[j] = static_cast<float>(mm[j] / 1000.0);
  }
  return metres;
}

cv::Mat depth_mm_from_m(const cv::Mat& depth_m) {
  CV_Assert(depth_m.type() == CV_32FC1);
  cv::Mat mm(depth_m.size(), CV_16UC1);
  for (int i = 0; i < depth_m.rows; ++i) {
    const float* d = depth_m.ptr<float>(i);
    auto* o = mm.ptr<std::uint16_t>(i);
    for (int j = 0; j < depth_m.cols; ++j) {
      const double v = std::isfinite(d[j]) && d[j] > 0 ? std::round(d[j] * 1000.0) : 0.0;
      o[j] = static_cast<std::uint16_t>(std::min(v, 65535.0));
    }
  }
  return mm;
}

cv::Mat read_depth_mm_png(const fs::path& file) {
  cv::Mat img = read_any(file);
  if (img.type() != CV_16UC1) {
    throw InputError(file.string() + ": depth must be a single-channel 16-bit PNG in millimetres");
  }
  return depth_m_from_mm(img);
}

cv::Mat read_mask(const fs::path& file) {
  cv::Mat img = read_any(file);
  if (img.depth() != CV_8U) throw InputError(file.string() + ": mask must be an 8-bit PNG");
  if (img.channels() != 1) {
    cv::Mat gray;
    cv::cvtColor(img, gray, img.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    img = gray;
  }
  cv::Mat mask = img != 0;  // 0 / 255
  return mask / 255;
}

void write_rgb(const fs::path& file, const cv::Mat& rgb) {
  CV_Assert(rgb.type() == CV_8UC3);
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  write_encoded(file, bgr);
}

void write_depth_mm_png(const fs::path& file, const cv::Mat& depth_m) {
  write_encoded(file, depth_mm_from_m(depth_m));
}

void write_gray(const fs::path& file, const cv::Mat& gray8) {
  CV_Assert(gray8.type() == CV_8UC1);
  write_encoded(file, gray8);
}

void write_bgr(const fs::path& file, const cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3);
  write_encoded(file, bgr);
}

cv::Mat colourise_depth(const cv::Mat& depth_m, double max_m) {
  CV_Assert(depth_m.type() == CV_32FC1);
  cv::Mat scaled;
  depth_m.convertTo(scaled, CV_8U, -255.0 / max_m, 255.0);  // near = 255
  cv::Mat out;
  cv::applyColorMap(scaled, out, cv::COLORMAP_TURBO);
  out.setTo(cv::Scalar::all(0), depth_m <= 0);
  return out;
}

}  // namespace lavender::io
