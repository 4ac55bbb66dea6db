#include "lavender/io/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace lavender::io {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickScale = 0.42, kLabelScale = 0.5, kTitleScale = 0.56;
constexpr int kLeft = 80, kRight = 24, kTopTitle = 40, kTopBare = 16, kBottom = 54;
constexpr int kYTitleWidth = 26;  // the y axis's title, turned a quarter, at the picture's left edge
constexpr int kLegendRow = 20, kLegendGlyph = 26;
constexpr int kShift = 4;  // sub-pixel bits for cv drawing calls
constexpr double kSub = 1 << kShift;

int text_width(const std::string& s, double scale) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, 1, &baseline).width;
}

void put_text(cv::Mat& img, const std::string& s, cv::Point at, double scale, cv::Scalar c = colour::kBlack) {
  cv::putText(img, s, at, kFont, scale, c, 1, cv::LINE_AA);
}

cv::Point sub(double px, double py) {
  return {static_cast<int>(std::lround(px * kSub)), static_cast<int>(std::lround(py * kSub))};
}

// Draws the polyline with an 8 px on / 5 px off pattern whose phase carries
// over the vertices, so short segments of a dense trajectory still look dashed.
void dashed_polyline(cv::Mat& img, const std::vector<cv::Point2d>& pts, const LineStyle& st) {
  constexpr double kOn = 8, kOff = 5;
  double phase = 0;  // distance into the current on+off period
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const cv::Point2d a = pts[i - 1], d = pts[i] - pts[i - 1];
    const double len = std::hypot(d.x, d.y);
    double t = 0;
    while (t < len) {
      const bool on = phase < kOn;
      const double step = std::min(len - t, on ? kOn - phase : kOn + kOff - phase);
      if (on) {
        const cv::Point2d p0 = a + d * (t / len), p1 = a + d * ((t + step) / len);
        cv::line(img, sub(p0.x, p0.y), sub(p1.x, p1.y), st.colour, st.thickness, cv::LINE_AA, kShift);
      }
      t += step;
      phase = std::fmod(phase + step, kOn + kOff);
    }
  }
}

void check_sizes(std::size_t a, std::size_t b, const char* what) {
  if (a != b) throw std::invalid_argument(std::string("Plot::") + what + ": series of different lengths");
}

// The distance between ticks (the whole range for a single tick).
double tick_step(const std::vector<double>& ticks, double lo, double hi) {
  return ticks.size() > 1 ? ticks[1] - ticks[0] : hi - lo;
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || hi <= lo || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const int e = static_cast<int>(std::floor(std::log10(raw)));
  const double f = raw / std::pow(10.0, e);
  const int n = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;  // step = n * 10^e
  // Each tick as an integer times 10^e, divided (not multiplied) by 10^-e
  // for small steps: 3 * 5 / 100 is the double nearest 0.15, 3 * 0.05 is not.
  const double scale = std::pow(10.0, std::abs(e));
  auto tick = [&](long long k) { return e < 0 ? (k * n) / scale : (k * n) * scale; };
  const double step = tick(1);
  const auto first = static_cast<long long>(std::ceil(lo / step - 1e-9));
  const auto last = static_cast<long long>(std::floor(hi / step + 1e-9));
  for (long long k = first; k <= last; ++k) ticks.push_back(tick(k));
  return ticks;
}

std::string tick_label(double value, double step) {
  const int decimals = step > 0 ? std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9))) : 0;
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  std::string s = text;
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

cv::Scalar colour::series(int index) {
  static const cv::Scalar kPalette[] = {
      {180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214},  {189, 103, 148},
      {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};
  constexpr int n = sizeof kPalette / sizeof kPalette[0];
  return kPalette[((index % n) + n) % n];
}

Plot::Plot(int width_px, int height_px) : width_(width_px), height_(height_px) {
  if (width_px < kLeft + kRight + 20 || height_px < kTopTitle + kBottom + 20) {
    throw std::invalid_argument("Plot: picture too small for its margins");
  }
}

Plot& Plot::title(std::string text) { title_ = std::move(text); return *this; }
Plot& Plot::xlabel(std::string text) { xlabel_ = std::move(text); return *this; }
Plot& Plot::ylabel(std::string text) { ylabel_ = std::move(text); return *this; }
Plot& Plot::x_range(double lo, double hi) { x_range_.emplace(lo, hi); return *this; }
Plot& Plot::y_range(double lo, double hi) { y_range_.emplace(lo, hi); return *this; }
Plot& Plot::legend(LegendPlace place) { legend_ = place; return *this; }
Plot& Plot::area_height(int px) { area_height_ = std::max(px, 20); return *this; }
Plot& Plot::add(Series s) { series_.push_back(std::move(s)); return *this; }

Plot& Plot::line(std::vector<double> x, std::vector<double> y, LineStyle style, std::string label) {
  check_sizes(x.size(), y.size(), "line");
  return add({Kind::kLine, std::move(x), std::move(y), {}, style, 0, 1, std::move(label)});
}

Plot& Plot::scatter(std::vector<double> x, std::vector<double> y, cv::Scalar c, int radius_px, std::string label) {
  check_sizes(x.size(), y.size(), "scatter");
  return add({Kind::kScatter, std::move(x), std::move(y), {}, {c, 1, false}, radius_px, 1, std::move(label)});
}

Plot& Plot::circles(std::vector<double> x, std::vector<double> y, std::vector<double> radius, cv::Scalar c,
                    double opacity, std::string label) {
  check_sizes(x.size(), y.size(), "circles");
  check_sizes(x.size(), radius.size(), "circles");
  return add({Kind::kCircles, std::move(x), std::move(y), std::move(radius), {c, 1, false}, 0,
              std::clamp(opacity, 0.0, 1.0), std::move(label)});
}

Plot& Plot::error_bars(std::vector<double> x, std::vector<double> y, std::vector<double> err, cv::Scalar c,
                       std::string label) {
  check_sizes(x.size(), y.size(), "error_bars");
  check_sizes(x.size(), err.size(), "error_bars");
  return add({Kind::kErrorBars, std::move(x), std::move(y), std::move(err), {c, 1, false}, 4, 1, std::move(label)});
}

Plot& Plot::hline(double y, LineStyle style, std::string label) {
  return add({Kind::kHLine, {}, {y}, {}, style, 0, 1, std::move(label)});
}

Plot::Ranges Plot::ranges() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  double xl = inf, xh = -inf, yl = inf, yh = -inf;
  auto take = [](double v, double& lo, double& hi) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  };
  for (const auto& s : series_) {
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      const double e = s.extra.empty() ? 0 : std::abs(s.extra[i]);
      const double ex = s.kind == Kind::kCircles ? e : 0;  // error bars are vertical only
      if (s.kind != Kind::kHLine) {
        take(s.x[i] - ex, xl, xh);
        take(s.x[i] + ex, xl, xh);
      }
      take(s.y[i] - e, yl, yh);
      take(s.y[i] + e, yl, yh);
    }
  }
  // Data ranges get 4 % padding; a flat range opens around its value.
  auto finish = [](double lo, double hi, const std::optional<std::pair<double, double>>& fixed,
                   double& out_lo, double& out_hi) {
    if (fixed && fixed->second > fixed->first) {
      out_lo = fixed->first, out_hi = fixed->second;
      return;
    }
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (hi - lo < 1e-12) {
      const double half = lo == 0 ? 1 : 0.1 * std::abs(lo);
      lo -= half, hi += half;
    }
    const double pad = 0.04 * (hi - lo);
    out_lo = lo - pad, out_hi = hi + pad;
  };
  Ranges r{};
  finish(xl, xh, x_range_, r.x_lo, r.x_hi);
  finish(yl, yh, y_range_, r.y_lo, r.y_hi);
  return r;
}

int Plot::legend_rows() const { return legend_rows_at(left_margin()); }

int Plot::legend_rows_at(int left) const {
  if (legend_ != LegendPlace::kBelow) return 0;
  int rows = 0, x = 0;
  const int avail = width_ - left - kRight;
  for (const auto& s : series_) {
    if (s.label.empty()) continue;
    const int w = kLegendGlyph + 6 + text_width(s.label, kTickScale) + 18;
    if (rows == 0 || x + w > avail) ++rows, x = 0;
    x += w;
  }
  return rows;
}

int Plot::height() const { return height_at(left_margin()); }

int Plot::height_at(int left) const {
  if (!area_height_) return height_;
  const int rows = legend_rows_at(left);
  return *area_height_ + (title_.empty() ? kTopBare : kTopTitle) + kBottom + (rows > 0 ? rows * kLegendRow + 6 : 0);
}

cv::Rect Plot::area_at(int left) const {
  const int top = title_.empty() ? kTopBare : kTopTitle;
  const int rows = legend_rows_at(left);
  const int below = rows > 0 ? rows * kLegendRow + 6 : 0;
  return {left, top, width_ - left - kRight, std::max(20, height_at(left) - top - kBottom - below)};
}

cv::Rect Plot::area() const { return area_at(left_margin()); }

std::vector<double> Plot::y_ticks(int area_height) const {
  const Ranges rg = ranges();
  return nice_ticks(rg.y_lo, rg.y_hi, std::max(2, area_height / 55));
}

int Plot::left_margin() const {
  // Wide enough for the widest y tick label beside the y axis's title (the
  // ticks as laid out with the default margin: more room never adds ticks).
  const Ranges rg = ranges();
  const auto yt = y_ticks(area_at(kLeft).height);
  const double step = tick_step(yt, rg.y_lo, rg.y_hi);
  int widest = 0;
  for (double v : yt) widest = std::max(widest, text_width(tick_label(v, step), kTickScale));
  return std::max(kLeft, widest + kYTitleWidth + 10);
}

cv::Mat Plot::render() const {
  cv::Mat img(height(), width_, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect a = area();
  const Ranges rg = ranges();
  auto px = [&](double x) { return (x - rg.x_lo) / (rg.x_hi - rg.x_lo) * (a.width - 1); };
  auto py = [&](double y) { return (1 - (y - rg.y_lo) / (rg.y_hi - rg.y_lo)) * (a.height - 1); };
  const double sx = (a.width - 1) / (rg.x_hi - rg.x_lo), sy = (a.height - 1) / (rg.y_hi - rg.y_lo);

  // Grid and tick labels.
  const auto xt = nice_ticks(rg.x_lo, rg.x_hi, std::max(2, a.width / 110));
  const auto yt = y_ticks(a.height);
  const double xstep = tick_step(xt, rg.x_lo, rg.x_hi);
  const double ystep = tick_step(yt, rg.y_lo, rg.y_hi);
  cv::Mat area_img = img(a);
  for (double v : xt) {
    const int x = static_cast<int>(std::lround(px(v)));
    cv::line(area_img, {x, 0}, {x, a.height - 1}, colour::kLightGrey, 1);
    const std::string s = tick_label(v, xstep);
    put_text(img, s, {a.x + x - text_width(s, kTickScale) / 2, a.y + a.height + 17}, kTickScale);
  }
  for (double v : yt) {
    const int y = static_cast<int>(std::lround(py(v)));
    cv::line(area_img, {0, y}, {a.width - 1, y}, colour::kLightGrey, 1);
    const std::string s = tick_label(v, ystep);
    put_text(img, s, {a.x - 6 - text_width(s, kTickScale), a.y + y + 5}, kTickScale);
  }

  // Series, drawn into the data area only: OpenCV clips to the sub-image.
  for (const auto& s : series_) {
    switch (s.kind) {
      case Kind::kLine: {
        std::vector<cv::Point2d> run;
        auto flush = [&] {
          if (s.style.dashed) {
            dashed_polyline(area_img, run, s.style);
          } else if (run.size() > 1) {
            std::vector<cv::Point> p;
            for (const auto& q : run) p.push_back(sub(q.x, q.y));
            cv::polylines(area_img, p, false, s.style.colour, s.style.thickness, cv::LINE_AA, kShift);
          }
          run.clear();
        };
        for (std::size_t i = 0; i < s.x.size(); ++i) {
          if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
            flush();
            continue;
          }
          run.emplace_back(px(s.x[i]), py(s.y[i]));
        }
        flush();
        break;
      }
      case Kind::kScatter:
      case Kind::kErrorBars:
        for (std::size_t i = 0; i < s.x.size(); ++i) {
          if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
          const double x = px(s.x[i]), y = py(s.y[i]);
          if (s.kind == Kind::kErrorBars && std::isfinite(s.extra[i])) {
            const double e = std::abs(s.extra[i]) * sy;
            cv::line(area_img, sub(x, y - e), sub(x, y + e), s.style.colour, 1, cv::LINE_AA, kShift);
            for (double yy : {y - e, y + e}) {
              cv::line(area_img, sub(x - 5, yy), sub(x + 5, yy), s.style.colour, 1, cv::LINE_AA, kShift);
            }
          }
          cv::circle(area_img, sub(x, y), static_cast<int>(s.radius_px * kSub), s.style.colour, cv::FILLED,
                     cv::LINE_AA, kShift);
        }
        break;
      case Kind::kCircles: {
        cv::Mat over = area_img.clone();
        for (std::size_t i = 0; i < s.x.size(); ++i) {
          if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || !(s.extra[i] > 0)) continue;
          const cv::Size axes(std::max(1, static_cast<int>(std::lround(s.extra[i] * sx * kSub))),
                              std::max(1, static_cast<int>(std::lround(s.extra[i] * sy * kSub))));
          cv::ellipse(over, sub(px(s.x[i]), py(s.y[i])), axes, 0, 0, 360, s.style.colour, cv::FILLED,
                      cv::LINE_AA, kShift);
        }
        cv::addWeighted(over, s.opacity, area_img, 1 - s.opacity, 0, area_img);
        break;
      }
      case Kind::kHLine: {
        const double y = py(s.y[0]);
        if (s.style.dashed) {
          dashed_polyline(area_img, {{0, y}, {a.width - 1.0, y}}, s.style);
        } else {
          cv::line(area_img, sub(0, y), sub(a.width - 1, y), s.style.colour, s.style.thickness, cv::LINE_AA, kShift);
        }
        break;
      }
    }
  }
  cv::rectangle(img, a, colour::kBlack, 1);

  // Labels and title.
  if (!xlabel_.empty()) {
    put_text(img, xlabel_, {a.x + (a.width - text_width(xlabel_, kLabelScale)) / 2, a.y + a.height + 42},
             kLabelScale);
  }
  if (!ylabel_.empty()) {
    // Drawn flat on a strip, then turned a quarter: Hershey text cannot be rotated.
    const int w = text_width(ylabel_, kLabelScale) + 4;
    cv::Mat strip(22, w, CV_8UC3, cv::Scalar(255, 255, 255));
    put_text(strip, ylabel_, {2, 16}, kLabelScale);
    cv::rotate(strip, strip, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y0 = std::max(0, a.y + (a.height - strip.rows) / 2);
    const cv::Rect dst(4, y0, strip.cols, std::min(strip.rows, img.rows - y0));
    strip(cv::Rect(0, 0, dst.width, dst.height)).copyTo(img(dst));
  }
  if (!title_.empty()) {
    put_text(img, title_, {std::max(4, (width_ - text_width(title_, kTitleScale)) / 2), 26}, kTitleScale);
  }

  // Legend: a glyph per labelled series.
  std::vector<const Series*> entries;
  for (const auto& s : series_) {
    if (!s.label.empty()) entries.push_back(&s);
  }
  if (legend_ == LegendPlace::kNone || entries.empty()) return img;
  auto glyph = [&](const Series& s, cv::Point at) {  // `at`: left end, vertical middle
    switch (s.kind) {
      case Kind::kLine:
      case Kind::kHLine:
        if (s.style.dashed) {
          dashed_polyline(img, {{at.x + 0.0, at.y + 0.0}, {at.x + kLegendGlyph + 0.0, at.y + 0.0}}, s.style);
        } else {
          cv::line(img, at, at + cv::Point(kLegendGlyph, 0), s.style.colour, s.style.thickness, cv::LINE_AA);
        }
        break;
      case Kind::kCircles: {
        cv::Mat over = img.clone();
        cv::circle(over, at + cv::Point(kLegendGlyph / 2, 0), 7, s.style.colour, cv::FILLED, cv::LINE_AA);
        cv::addWeighted(over, s.opacity, img, 1 - s.opacity, 0, img);
        break;
      }
      case Kind::kScatter:
      case Kind::kErrorBars:
        cv::circle(img, at + cv::Point(kLegendGlyph / 2, 0), std::max(3, s.radius_px), s.style.colour, cv::FILLED,
                   cv::LINE_AA);
        break;
    }
  };
  if (legend_ == LegendPlace::kBelow) {
    int x = a.x, y = a.y + a.height + kBottom + kLegendRow / 2 - 2;
    for (const Series* s : entries) {
      const int w = kLegendGlyph + 6 + text_width(s->label, kTickScale) + 18;
      if (x > a.x && x + w > a.x + a.width) x = a.x, y += kLegendRow;
      glyph(*s, {x, y});
      put_text(img, s->label, {x + kLegendGlyph + 6, y + 5}, kTickScale);
      x += w;
    }
    return img;
  }
  int box_w = 0;
  for (const Series* s : entries) box_w = std::max(box_w, text_width(s->label, kTickScale));
  box_w += kLegendGlyph + 22;
  const int box_h = static_cast<int>(entries.size()) * kLegendRow + 8;
  const int bx = legend_ == LegendPlace::kTopLeft ? a.x + 8 : a.x + a.width - box_w - 8;
  const cv::Rect box(bx, a.y + 8, box_w, box_h);
  cv::Mat under = img(box);
  under.convertTo(under, -1, 0.15, 255 * 0.85);  // see-through, so data under it still shows
  cv::rectangle(img, box, colour::kGrey, 1);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int y = box.y + 4 + static_cast<int>(i) * kLegendRow + kLegendRow / 2;
    glyph(*entries[i], {box.x + 6, y});
    put_text(img, entries[i]->label, {box.x + 12 + kLegendGlyph, y + 5}, kTickScale);
  }
  return img;
}

cv::Mat stack_vertical(const std::vector<cv::Mat>& panels) {
  if (panels.empty()) return {};
  for (const auto& p : panels) {
    if (p.cols != panels.front().cols || p.type() != panels.front().type()) {
      throw std::invalid_argument("stack_vertical: panels differ in width or type");
    }
  }
  cv::Mat out;
  cv::vconcat(panels, out);
  return out;
}

}  // namespace lavender::io
