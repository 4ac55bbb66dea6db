#include "texture.h"

#include <algorithm>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lavender/common/error.h"

namespace lavender::mesh {
namespace {

// The image as OpenCV decodes it (any channels, 8 bits); only PNG and JPEG
// reach OpenCV, so no other decoder sees the bytes.
cv::Mat decode(std::string_view bytes, const std::string& source) {
  if (!is_png_or_jpeg(bytes)) throw InputError(source + ": the image is not PNG or JPEG");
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
