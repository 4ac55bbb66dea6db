// A small 2-D plotting helper for result pictures, drawn with OpenCV: one
// panel with axes, "nice" ticks, labels, a title, line series (solid or
// dashed), scatter markers, filled circles sized in data units, error bars
// and a legend. Series are recorded first and drawn by render(), so ranges
// can follow the data. The result is a CV_8UC3 BGR picture for write_bgr().
//
// Text is drawn with OpenCV's Hershey font, which has ASCII only: write
// "+/-", not "±".
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace lavender::io {

// Tick positions at 1, 2 or 5 times a power of ten, about `target` of them,
// covering [lo, hi] (all ticks lie inside it). Empty if the range is empty
// or not finite.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

// A tick value printed with as many decimals as the tick step needs
// (step 0.05 -> "0.15", step 2 -> "14"); never "-0".
std::string tick_label(double value, double step);

// BGR colours used across the project's pictures.
namespace colour {
inline const cv::Scalar kBlack{0, 0, 0};
inline const cv::Scalar kGrey{150, 150, 150};
inline const cv::Scalar kLightGrey{225, 225, 225};
inline const cv::Scalar kBlue{200, 90, 20};
inline const cv::Scalar kGreen{60, 150, 40};
inline const cv::Scalar kGold{20, 165, 218};
inline const cv::Scalar kRed{30, 30, 220};
inline const cv::Scalar kOrange{0, 130, 250};
inline const cv::Scalar kPurple{150, 40, 130};
// Distinct colours for many series, cycled by index.
cv::Scalar series(int index);
}  // namespace colour

struct LineStyle {
  cv::Scalar colour = colour::kBlack;
  int thickness = 1;   // px
  bool dashed = false; // 8 px on, 5 px off
};

enum class LegendPlace { kNone, kTopRight, kTopLeft, kBelow };

class Plot {
 public:
  Plot(int width_px, int height_px);

  Plot& title(std::string text);
  Plot& xlabel(std::string text);
  Plot& ylabel(std::string text);
  // Fixed data ranges; by default each follows the data with 4 % padding.
  Plot& x_range(double lo, double hi);
  Plot& y_range(double lo, double hi);
  Plot& legend(LegendPlace place);
  // Makes the data area exactly this tall, whatever the margins need
  // (the picture's height then follows). For plots with a fixed scale.
  Plot& area_height(int px);

  // A series with an empty label stays out of the legend. x and y have the
  // same length (std::invalid_argument otherwise); non-finite points break a
  // line and are skipped by the markers.
  Plot& line(std::vector<double> x, std::vector<double> y, LineStyle style, std::string label = "");
  Plot& scatter(std::vector<double> x, std::vector<double> y, cv::Scalar colour, int radius_px,
                std::string label = "");
  // Filled circles with radii in data units (ellipses where the two axes'
  // scales differ), blended over what is below with `opacity` in [0, 1].
  Plot& circles(std::vector<double> x, std::vector<double> y, std::vector<double> radius,
                cv::Scalar colour, double opacity, std::string label = "");
  // Markers with vertical bars of +/- err.
  Plot& error_bars(std::vector<double> x, std::vector<double> y, std::vector<double> err,
                   cv::Scalar colour, std::string label = "");
  // A horizontal line across the whole data area (a reference level).
  Plot& hline(double y, LineStyle style, std::string label = "");

  // The data area in picture pixels, as render() will lay it out now.
  cv::Rect area() const;
  cv::Mat render() const;

 private:
  enum class Kind { kLine, kScatter, kCircles, kErrorBars, kHLine };
  struct Series {
    Kind kind;
    std::vector<double> x, y, extra;  // extra: radius or error
    LineStyle style;
    int radius_px = 3;
    double opacity = 1;
    std::string label;
  };
  struct Ranges {
    double x_lo, x_hi, y_lo, y_hi;
  };
  Plot& add(Series s);
  Ranges ranges() const;
  int legend_rows() const;
  // Layout with a given left margin, and the margin the y tick labels need.
  int legend_rows_at(int left) const;
  int height_at(int left) const;
  cv::Rect area_at(int left) const;
  int left_margin() const;
  std::vector<double> y_ticks(int area_height) const;
  int height() const;

  int width_, height_;
  std::optional<int> area_height_;
  std::string title_, xlabel_, ylabel_;
  std::optional<std::pair<double, double>> x_range_, y_range_;
  LegendPlace legend_ = LegendPlace::kTopRight;
  std::vector<Series> series_;
};

// Panels of the same width, one below the other (std::invalid_argument if
// the widths differ).
cv::Mat stack_vertical(const std::vector<cv::Mat>& panels);

}  // namespace lavender::io
