#include "lavender/field/top_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgproc.hpp>

#include "lavender/field/summary.h"

namespace lavender::field {
namespace {

// Colours in OpenCV's BGR order.
const cv::Scalar kFlower(200, 110, 150);
const cv::Scalar kCore(30, 55, 95);
const cv::Scalar kWeed(40, 150, 60);
const cv::Scalar kBlocking(0, 0, 230);
const cv::Scalar kRowLine(60, 60, 60);
const cv::Scalar kCenterline(0, 220, 255);
const cv::Scalar kText(20, 20, 20);
const cv::Scalar kPanel(245, 245, 245);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr int kTitle = 56, kLegend = 130, kMargin = 16, kLabels = 190;  // label room right of the field

std::string fmt(const char* format, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

class Canvas {
 public:
  Canvas(const Field& f, const TopViewOptions& o) {
    const Terrain& t = f.terrain;
    x0_ = t.origin_x_m;
    y1_ = t.origin_y_m + (t.ny - 1) * t.cell_m;
    const double w = (t.nx - 1) * t.cell_m, h = (t.ny - 1) * t.cell_m;
    ppm_ = std::min(o.px_per_m, (o.max_side_px - 2 * kMargin) / std::max(w, h));
    width_ = static_cast<int>(std::ceil(w * ppm_)) + 2 * kMargin;
    field_h_ = static_cast<int>(std::ceil(h * ppm_));
    image = cv::Mat(kTitle + field_h_ + kLegend, std::max(width_ + kLabels, 960), CV_8UC3, kPanel);
  }
  cv::Point px(double x, double y) const {
    return {kMargin + static_cast<int>(std::lround((x - x0_) * ppm_)),
            kTitle + static_cast<int>(std::lround((y1_ - y) * ppm_))};
  }
  cv::Point px(const Eigen::Vector2d& p) const { return px(p.x(), p.y()); }
  int radius(double r) const { return std::max(1, static_cast<int>(std::lround(r * ppm_))); }
  double ppm() const { return ppm_; }
  int field_bottom() const { return kTitle + field_h_; }
  // World position of a pixel's centre.
  Eigen::Vector2d world(int col, int row) const {
    return {x0_ + (col - kMargin + 0.5) / ppm_, y1_ - (row - kTitle + 0.5) / ppm_};
  }
  int field_width() const { return width_ - 2 * kMargin; }
  int field_height() const { return field_h_; }

  cv::Mat image;

 private:
  double x0_ = 0, y1_ = 0, ppm_ = 1;
  int width_ = 0, field_h_ = 0;
};

void draw_soil(const Field& f, Canvas& c) {
  // Height shading: beds come out lighter than furrows.
  for (int row = kTitle; row < c.field_bottom(); ++row) {
    auto* line = c.image.ptr<cv::Vec3b>(row);
    for (int col = kMargin; col < kMargin + c.field_width(); ++col) {
      const Eigen::Vector2d p = c.world(col, row);
      const double shade = std::clamp(1 + 2.5 * f.terrain.height_at(p.x(), p.y()), 0.6, 1.4);
      const Eigen::Vector3f rgb = f.terrain.colour_at(p.x(), p.y()) * static_cast<float>(shade * 255);
      line[col] = cv::Vec3b(cv::saturate_cast<uchar>(rgb.z()), cv::saturate_cast<uchar>(rgb.y()),
                            cv::saturate_cast<uchar>(rgb.x()));
    }
  }
}

// A dashed polyline: dashes of `dash_px` cover the even intervals
// [2k d, (2k + 1) d] of the arc length, continued across vertices.
void dashed(cv::Mat& img, const std::vector<cv::Point>& points, const cv::Scalar& colour, int thickness, double dash_px) {
  double s0 = 0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const cv::Point2d a = points[i - 1], b = points[i];
    const double len = cv::norm(b - a);
    if (len <= 0) continue;
    const double s1 = s0 + len;
    for (auto k = static_cast<long>(std::floor(s0 / (2 * dash_px))); 2 * k * dash_px < s1; ++k) {
      const double from = std::max(s0, 2 * k * dash_px), to = std::min(s1, (2 * k + 1) * dash_px);
      if (to > from) cv::line(img, a + (b - a) * ((from - s0) / len), a + (b - a) * ((to - s0) / len), colour, thickness, cv::LINE_AA);
    }
    s0 = s1;
  }
}

std::vector<cv::Point> pixels(const Canvas& c, const geometry::Polyline2& line) {
  std::vector<cv::Point> out;
  for (const auto& p : line.points()) out.push_back(c.px(p));
  return out;
}

cv::Scalar tinted(const cv::Scalar& base, const Eigen::Vector3f& tint_rgb) {
  return {base[0] * tint_rgb.z(), base[1] * tint_rgb.y(), base[2] * tint_rgb.x()};
}

void draw_legend(const Field& f, Canvas& c) {
  cv::Mat& img = c.image;
  int y = c.field_bottom() + 30;
  int x = kMargin;
  const auto item = [&](const std::string& label, auto&& swatch) {
    int base = 0;
    const int width = 50 + cv::getTextSize(label, kFont, 0.5, 1, &base).width;
    if (x + width > img.cols) x = kMargin, y += 30;  // wrap
    swatch(cv::Point(x + 12, y));
    cv::putText(img, label, {x + 30, y + 6}, kFont, 0.5, kText, 1, cv::LINE_AA);
    x += width;
  };
  item("lavender canopy", [&](cv::Point p) { cv::circle(img, p, 10, kFlower, cv::FILLED, cv::LINE_AA); });
  item("woody core", [&](cv::Point p) { cv::circle(img, p, 5, kCore, cv::FILLED, cv::LINE_AA); });
  item("weed", [&](cv::Point p) { cv::circle(img, p, 8, kWeed, cv::FILLED, cv::LINE_AA); });
  item("blocking weed", [&](cv::Point p) {
    cv::circle(img, p, 8, kWeed, cv::FILLED, cv::LINE_AA);
    cv::circle(img, p, 8, kBlocking, 2, cv::LINE_AA);
  });
  item("row line", [&](cv::Point p) { cv::line(img, p - cv::Point(12, 0), p + cv::Point(12, 0), kRowLine, 1, cv::LINE_AA); });
  item("corridor centerline: free width (narrowest)", [&](cv::Point p) {
    dashed(img, {p - cv::Point(12, 0), p + cv::Point(12, 0)}, kCenterline, 2, 5);
  });
  // Scale bar of a round length near 120 px, and the axes.
  const double bar_m = c.ppm() * 5 <= 200 ? 5 : 1;
  const int bar_px = static_cast<int>(std::lround(bar_m * c.ppm()));
  const int by = y + 34;
  cv::line(img, {kMargin, by}, {kMargin + bar_px, by}, kText, 3);
  for (int e : {kMargin, kMargin + bar_px}) cv::line(img, {e, by - 6}, {e, by + 6}, kText, 2);
  cv::putText(img, fmt("%.0f m", bar_m), {kMargin + bar_px + 10, by + 6}, kFont, 0.5, kText, 1, cv::LINE_AA);
  const int ax = kMargin + bar_px + 90;
  cv::arrowedLine(img, {ax, by}, {ax + 40, by}, kText, 2, cv::LINE_AA, 0, 0.3);
  cv::putText(img, "+x (rows)", {ax + 46, by + 6}, kFont, 0.5, kText, 1, cv::LINE_AA);
  cv::arrowedLine(img, {ax + 150, by + 8}, {ax + 150, by - 22}, kText, 2, cv::LINE_AA, 0, 0.3);
  cv::putText(img, "+y", {ax + 158, by - 8}, kFont, 0.5, kText, 1, cv::LINE_AA);
  (void)f;
}

}  // namespace

cv::Mat draw_top_view(const Field& f, const TopViewOptions& options) {
  Canvas c(f, options);
  cv::Mat& img = c.image;
  draw_soil(f, c);

  for (const auto& row : f.rows) cv::polylines(img, pixels(c, row.line), false, kRowLine, 1, cv::LINE_AA);

  // Canopies half transparent over the soil, so the row line shows through.
  cv::Mat overlay = img.clone();
  for (const auto& p : f.plants) {
    cv::circle(overlay, c.px(p.position.head<2>()), c.radius(p.canopy_radius_m), tinted(kFlower, p.tint), cv::FILLED, cv::LINE_AA);
  }
  for (const auto& w : f.weeds) {
    cv::circle(overlay, c.px(w.position.head<2>()), c.radius(w.canopy_radius_m), tinted(kWeed, w.tint), cv::FILLED, cv::LINE_AA);
  }
  cv::addWeighted(overlay, 0.7, img, 0.3, 0, img);
  for (const auto& p : f.plants) cv::circle(img, c.px(p.position.head<2>()), c.radius(p.core_radius_m), kCore, cv::FILLED, cv::LINE_AA);
  for (const auto& w : f.weeds) {
    const cv::Point at = c.px(w.position.head<2>());
    cv::circle(img, at, c.radius(w.core_radius_m), cv::Scalar(20, 90, 30), cv::FILLED, cv::LINE_AA);
    if (w.blocking) cv::circle(img, at, c.radius(w.canopy_radius_m), kBlocking, 2, cv::LINE_AA);
  }

  // Centerlines, their ends, and each corridor's widths beside its end.
  const double font = std::clamp(f.row_pitch_m * c.ppm() / 80, 0.35, 0.6);
  for (const auto& cor : f.corridors) {
    const auto pts = pixels(c, cor.centerline);
    dashed(img, pts, kCenterline, 2, std::max(4.0, 0.25 * c.ppm()));
    for (const auto& end : {pts.front(), pts.back()}) cv::circle(img, end, 4, kCenterline, cv::FILLED, cv::LINE_AA);
    char label[64];
    std::snprintf(label, sizeof label, "c%d %.2f (%.2f) m", cor.index, cor.free_width_m, cor.narrowest_free_width_m);
    const Eigen::Vector2d tip = cor.centerline.points().back() + 0.3 * cor.centerline.tangent_at(cor.centerline.length());
    cv::Point at = c.px(tip) + cv::Point(0, static_cast<int>(4 * font * 2));
    at.x = std::min(at.x, img.cols - 150);
    cv::putText(img, label, at, kFont, font, cv::Scalar(255, 255, 255), 3, cv::LINE_AA);
    cv::putText(img, label, at, kFont, font, kText, 1, cv::LINE_AA);
  }
  for (const auto& row : f.rows) {
    for (const auto& end : {row.line.points().front(), row.line.points().back()}) {
      cv::drawMarker(img, c.px(end), kRowLine, cv::MARKER_TILTED_CROSS, 8, 2, cv::LINE_AA);
    }
  }

  const FieldSummary s = summarize(f);
  const std::string title = f.name + "   seed " + std::to_string(f.seed) + "   " + std::to_string(s.rows) + " rows x " +
                            fmt("%.1f", s.row_length_m) + " m, pitch " + fmt("%.2f", f.row_pitch_m) + " m";
  const std::string counts = std::to_string(s.plants) + " plants (canopy " + fmt("%.2f", s.mean_canopy_diameter_m) +
                             " m, height " + fmt("%.2f", s.mean_plant_height_m) + " m), " + std::to_string(s.weeds) +
                             " weeds;  free corridor " + fmt("%.2f", s.mean_free_width_m) + " m mean, " +
                             fmt("%.2f", s.narrowest_free_width_m) + " m narrowest";
  cv::putText(img, title, {kMargin, 22}, kFont, 0.6, kText, 1, cv::LINE_AA);
  cv::putText(img, counts, {kMargin, 46}, kFont, 0.5, kText, 1, cv::LINE_AA);
  draw_legend(f, c);
  return img;
}

}  // namespace lavender::field
