// A colour-separable toy dataset for the network's tests: purple blobs
// (crop) on brown noise (soil), written in the dataset layout of dataset.h.
#pragma once

#include <filesystem>
#include <string>

#include <opencv2/imgproc.hpp>

#include "lavender/common/rng.h"
#include "lavender/io/images.h"
#include "lavender/nn/dataset.h"

namespace lavender::nn::testing {

struct ToyFrame {
  cv::Mat rgb, mask;
};

inline ToyFrame toy_frame(int size, Rng& rng) {
  ToyFrame f{cv::Mat(size, size, CV_8UC3), cv::Mat::zeros(size, size, CV_8U)};
  const int blobs = rng.uniform_int(2, 5);
  for (int b = 0; b < blobs; ++b) {
    const cv::Point centre(rng.uniform_int(0, size - 1), rng.uniform_int(0, size - 1));
    const cv::Size axes(rng.uniform_int(size / 12, size / 5), rng.uniform_int(size / 12, size / 5));
    cv::ellipse(f.mask, centre, axes, rng.uniform(0, 180), 0, 360, cv::Scalar(1), cv::FILLED);
  }
  for (int r = 0; r < size; ++r) {
    for (int c = 0; c < size; ++c) {
      const bool crop = f.mask.at<std::uint8_t>(r, c) != 0;
      const double n = rng.uniform(-25, 25);
      const cv::Vec3d base = crop ? cv::Vec3d(150, 95, 200) : cv::Vec3d(115, 82, 55);
      cv::Vec3b& px = f.rgb.at<cv::Vec3b>(r, c);
      for (int k = 0; k < 3; ++k) px[k] = cv::saturate_cast<std::uint8_t>(base[k] + n);
    }
  }
  return f;
}

// Writes `frames` toy frames of `size` x `size` to `dir` (masks as 0/255).
inline void write_toy_dataset(const std::filesystem::path& dir, int frames, int size, std::uint64_t seed) {
  std::filesystem::create_directories(dir);
  Rng rng(seed);
  for (int i = 0; i < frames; ++i) {
    const ToyFrame f = toy_frame(size, rng);
    io::write_rgb(rgb_path(dir, frame_id(i)), f.rgb);
    io::write_gray(mask_path(dir, frame_id(i)), f.mask * 255);
  }
}

// A fresh, empty folder for one test under the system's temporary folder.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("lavender_nn_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace lavender::nn::testing
