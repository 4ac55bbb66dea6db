// Reading images: PNG only, recognised by its signature before any decoder
// sees the bytes (OpenCV's DICOM decoder aborts on damaged input, found by
// tests/fuzz/ replay_fuzz).
#include "lavender/io/images.h"

#include <fstream>
#include <string>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "lavender/common/error.h"

namespace lavender::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class Images : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lavender_images_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return dir_ / name;
  }
  static std::string error_of(const fs::path& file) {
    try {
      read_rgb(file);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(Images, APngReadsBack) {
  const cv::Mat img(4, 6, CV_8UC3, cv::Scalar(10, 20, 30));
  cv::imwrite((dir_ / "a.png").string(), img);
  const cv::Mat rgb = read_rgb(dir_ / "a.png");
  ASSERT_EQ(rgb.size(), img.size());
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 0), cv::Vec3b(30, 20, 10));  // BGR on disk, RGB in memory
}

TEST_F(Images, OtherFormatsAreRefusedBeforeAnyDecoderSeesThem) {
  // A DICOM preamble: 128 bytes, then "DICM", then a damaged header.
  const auto dicom = write("scan.png", std::string(128, '\0') + "DICM" + std::string(40, '\x7f'));
  EXPECT_THAT(error_of(dicom), HasSubstr("scan.png: not a PNG image (no PNG signature)"));
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", cv::Mat(4, 4, CV_8UC3, cv::Scalar(1, 2, 3)), jpeg);
  EXPECT_THAT(error_of(write("photo.png", std::string(jpeg.begin(), jpeg.end()))), HasSubstr("not a PNG image"));
  EXPECT_THAT(error_of(write("short.png", "\x89PN")), HasSubstr("not a PNG image"));
}

TEST_F(Images, ADamagedPngIsNotReadable) {
  EXPECT_THAT(error_of(write("bad.png", std::string("\x89PNG\r\n\x1a\n", 8) + "garbage")),
              HasSubstr("bad.png: not a readable image"));
}

}  // namespace
}  // namespace lavender::io
