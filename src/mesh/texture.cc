#include "texture.h"

#include <algorithm>
#include <optional>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lavender/common/error.h"

namespace lavender::mesh {
namespace {

// Width and height as a PNG's IHDR or a JPEG's start-of-frame gives them;
// nullopt when the header is cut short (the decoder then refuses it).
std::optional<cv::Size2l> header_size(std::string_view b) {
  const auto at = [&](std::size_t i) { return static_cast<long>(static_cast<unsigned char>(b[i])); };
  const auto be16 = [&](std::size_t i) { return (at(i) << 8) | at(i + 1); };
  if (b.starts_with("\x89PNG")) {
    if (b.size() < 24) return std::nullopt;
    return cv::Size2l((be16(16) << 16) | be16(18), (be16(20) << 16) | be16(22));
  }
  // JPEG: markers FF xx, each segment after the first two bytes led by its length.
  for (std::size_t i = 2; i + 9 <= b.size();) {
    if (at(i) != 0xFF) return std::nullopt;
    const long marker = at(i + 1);
    if (marker == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
      return cv::Size2l(be16(i + 7), be16(i + 5));  // SOFn: length, precision, height, width
    }
    i += 2 + static_cast<std::size_t>(be16(i + 2));
  }
  return std::nullopt;
}

// The image as OpenCV decodes it (any channels, 8 bits); only PNG and JPEG
// reach OpenCV, so no other decoder sees the bytes.
cv::Mat decode(std::string_view bytes, const std::string& source) {
  if (!is_png_or_jpeg(bytes)) throw InputError(source + ": the image is not PNG or JPEG");
  if (const auto size = header_size(bytes); size && (size->width > kMaxTextureSide || size->height > kMaxTextureSide)) {
    throw InputError(source + ": the image is " + std::to_string(size->width) + " x " + std::to_string(size->height) +
                     " px, more than " + std::to_string(kMaxTextureSide) + " px a side");
  }
  cv::Mat image;
  try {
    const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
    image = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
  }
  if (image.empty()) throw InputError(source + ": the image cannot be decoded");
  if (image.depth() == CV_16U) image.convertTo(image, CV_8U, 1.0 / 257);
  return image;
}

}  // namespace

bool is_png_or_jpeg(std::string_view bytes) {
  return bytes.starts_with("\x89PNG\r\n\x1a\n") || bytes.starts_with("\xFF\xD8\xFF");
}

Texture decode_texture(std::string_view bytes, const std::string& source) {
  const cv::Mat image = decode(bytes, source);
  static constexpr int kToRgba[5] = {-1, cv::COLOR_GRAY2RGBA, -1, cv::COLOR_BGR2RGBA, cv::COLOR_BGRA2RGBA};
  if (image.channels() != 1 && image.channels() != 3 && image.channels() != 4) {
    throw InputError(source + ": an image of " + std::to_string(image.channels()) + " channels");
  }
  cv::Mat rgba;
  cv::cvtColor(image, rgba, kToRgba[image.channels()]);
  Texture texture;
  texture.width = rgba.cols;
  texture.height = rgba.rows;
  texture.source = source;
  texture.rgba.assign(rgba.datastart, rgba.dataend);  // continuous: cvtColor's output
  for (std::size_t k = 3; k < texture.rgba.size() && !texture.has_transparency; k += 4) {
    texture.has_transparency = texture.rgba[k] < 255;
  }
  return texture;
}

Texture with_alpha_from(Texture texture, std::string_view mask, const std::string& mask_source) {
  const cv::Mat image = decode(mask, mask_source);
  cv::Mat alpha;
  if (image.channels() == 4 || image.channels() == 2) {
    cv::extractChannel(image, alpha, image.channels() - 1);
  } else if (image.channels() == 3) {
    cv::cvtColor(image, alpha, cv::COLOR_BGR2GRAY);
  } else {
    alpha = image;
  }
  if (alpha.cols != texture.width || alpha.rows != texture.height) {
    cv::resize(alpha, alpha, cv::Size(texture.width, texture.height), 0, 0, cv::INTER_LINEAR);
  }
  texture.has_transparency = false;
  for (int y = 0; y < alpha.rows; ++y) {
    for (int x = 0; x < alpha.cols; ++x) {
      const std::uint8_t a = alpha.at<std::uint8_t>(y, x);
      texture.rgba[(static_cast<std::size_t>(y) * texture.width + x) * 4 + 3] = a;
      texture.has_transparency |= a < 255;
    }
  }
  texture.source += " (alpha: " + mask_source + ")";
  return texture;
}

}  // namespace lavender::mesh
