// The segmenters whose mask is given: a recorded mask (nonzero = crop) and
// the renderer's labels (crop = Label::kLavender only), on hand-made images.
#include "lavender/perception/label_segmenters.h"

#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "lavender/common/error.h"
#include "lavender/perception/labels.h"

namespace lavender::perception {
namespace {

using perception::Label;

cv::Mat bytes(int rows, int cols, std::initializer_list<int> values) {
  cv::Mat m(rows, cols, CV_8UC1);
  auto it = values.begin();
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) m.at<std::uint8_t>(i, j) = static_cast<std::uint8_t>(*it++);
  }
  return m;
}

void expect_mask(const cv::Mat& got, const cv::Mat& want) {
  ASSERT_EQ(got.type(), CV_8UC1);
  ASSERT_EQ(got.size(), want.size());
  EXPECT_EQ(cv::countNonZero(got != want), 0) << "got\n" << got << "\nwant\n" << want;
}

TEST(MaskSegmenter, AnyNonzeroIsCropAndComesOutAsOne) {
  MaskSegmenter seg;
  Frame f;
  f.mask = bytes(2, 3, {0, 1, 255, 7, 0, 128});
  expect_mask(seg.segment(f), bytes(2, 3, {0, 1, 1, 1, 0, 1}));
}

TEST(MaskSegmenter, NeedsAnEightBitMask) {
  MaskSegmenter seg;
  EXPECT_THROW(seg.segment(Frame{}), std::invalid_argument);
  Frame f;
  f.mask = cv::Mat::zeros(2, 2, CV_16UC1);
  EXPECT_THROW(seg.segment(f), std::invalid_argument);
}

TEST(OracleSegmenter, OnlyLavenderLabelsAreCrop) {
  constexpr int sky = int(Label::kSky), soil = int(Label::kSoil), lav = int(Label::kLavender),
                weed = int(Label::kWeed), other = int(Label::kOther);
  // Row 0 at the top: sky, then a lavender plant with a weed beside it, then soil.
  Frame f;
  f.label = bytes(3, 4, {sky, sky, sky, sky,        //
                         lav, lav, weed, other,     //
                         soil, lav, soil, soil});
  expect_mask(OracleSegmenter().segment(f), bytes(3, 4, {0, 0, 0, 0, 1, 1, 0, 0, 0, 1, 0, 0}));
}

TEST(OracleSegmenter, NeedsTheLabelImage) {
  OracleSegmenter seg;
  Frame f;
  f.mask = cv::Mat::ones(2, 2, CV_8UC1);  // a mask is not labels
  EXPECT_THROW(seg.segment(f), std::invalid_argument);
  f.label = cv::Mat::zeros(2, 2, CV_32FC1);
  EXPECT_THROW(seg.segment(f), std::invalid_argument);
}

TEST(MakeBasicSegmenter, BuildsTheOnesThisModuleOwns) {
  PerceptionParams p;
  for (const char* name : {"mask", "oracle", "colour"}) {
    p.segmenter = name;
    EXPECT_EQ(make_basic_segmenter(p)->name(), name);
  }
}

TEST(MakeBasicSegmenter, TheNetworkIsNotHere) {
  PerceptionParams p;  // the default is nn, which lives in its own library
  try {
    make_basic_segmenter(p);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("perception.segmenter: nn"));
  }
}

}  // namespace
}  // namespace lavender::perception
