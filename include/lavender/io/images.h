// Image files in the project's on-disk conventions (docs/conventions.md#images):
// RGB as 8-bit PNG, depth as 16-bit PNG in millimetres with 0 = no reading,
// masks and labels as 8-bit PNG (nonzero = crop for masks).
// In memory: RGB is CV_8UC3 in RGB order (not OpenCV's BGR), depth CV_32F in
// metres, masks CV_8U.
#pragma once

#include <filesystem>

#include <opencv2/core.hpp>

namespace lavender::io {

// Depth in memory (CV_32F metres) and as the files and bags hold it
// (CV_16U millimetres, 0 = no reading): rounded to the mm, clamped to 65.535 m.
cv::Mat depth_mm_from_m(const cv::Mat& depth_m);
cv::Mat depth_m_from_mm(const cv::Mat& mm16);

// Readers throw InputError naming the file and what is wrong with it.
cv::Mat read_rgb(const std::filesystem::path& file);
cv::Mat read_depth_mm_png(const std::filesystem::path& file);  // -> CV_32F metres
cv::Mat read_mask(const std::filesystem::path& file);          // -> CV_8U, 0/1

// Writers are atomic (see files.h).
void write_rgb(const std::filesystem::path& file, const cv::Mat& rgb);
void write_depth_mm_png(const std::filesystem::path& file, const cv::Mat& depth_m);  // rounds to mm, clamps to 65.535 m
void write_gray(const std::filesystem::path& file, const cv::Mat& gray8);  // masks, labels
// Writes a CV_8UC3 picture in OpenCV's BGR order (drawings made with cv:: calls).
void write_bgr(const std::filesystem::path& file, const cv::Mat& bgr);

// A depth image coloured for people (near = warm, no reading = black).
cv::Mat colourise_depth(const cv::Mat& depth_m, double max_m);

}  // namespace lavender::io
