#include "pipeline/chart.hpp"

#include <fmt/format.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace fednav::pipeline {
namespace {

// OpenCV's built-in Hershey font (imgproc, already a dependency of the vision module) draws the
// text, so the report needs no font of its own.
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTextScale = 0.45, kTitleScale = 0.6;
const cv::Scalar kInk(30, 30, 30), kGrid(225, 225, 225);
// Margins, px: the left one holds the rotated y label and the tick labels, the bottom one the tick
// labels and the x label.
constexpr int kLeft = 84, kRight = 20, kBottom = 50, kTick = 6, kLegendRow = 20, kSample = 28;

cv::Mat view(io::Image8& image) { return {image.height, image.width, CV_8UC3, image.pixels.data()}; }
cv::Scalar scalar(const Rgb& c) { return {double(c[0]), double(c[1]), double(c[2])}; }

cv::Size text_size(const std::string& text, double scale) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, 1, &baseline);
}

void text(cv::Mat& mat, const std::string& s, cv::Point baseline_left, double scale = kTextScale) {
  cv::putText(mat, s, baseline_left, kFont, scale, kInk, 1, cv::LINE_AA);
}

// Text read bottom to top, centred on `centre`: drawn level in a scratch image, then turned.
void vertical_text(cv::Mat& mat, const std::string& s, cv::Point centre) {
  const cv::Size size = text_size(s, kTextScale);
  cv::Mat level(size.height + 6, size.width + 2, CV_8UC3, cv::Scalar(255, 255, 255)), turned;
  text(level, s, {1, size.height + 1});
  cv::rotate(level, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect at(centre.x - turned.cols / 2, centre.y - turned.rows / 2, turned.cols, turned.rows);
  if ((at & cv::Rect(0, 0, mat.cols, mat.rows)) == at) turned.copyTo(mat(at));
}

// The marks of the legend and of the plot: a line sample, a ring, a square, centred on `c`.
void draw_marker(cv::Mat& mat, cv::Point c, Marker marker, const Rgb& colour) {
  const cv::Point half(kSample / 2, 0), corner(5, 5);
  if (marker == Marker::kLine) cv::line(mat, c - half, c + half, scalar(colour), 2, cv::LINE_8);
  if (marker == Marker::kRing) cv::circle(mat, c, 6, scalar(colour), 2, cv::LINE_8);
  if (marker == Marker::kSquare) cv::rectangle(mat, c - corner, c + corner, scalar(colour), cv::FILLED, cv::LINE_8);
}

// The inside of the frame {left, right, top, bottom}, where curves are drawn (OpenCV clips to it),
// and an image pixel's position in it.
cv::Mat plot_area(io::Image8& image, const std::array<int, 4>& f) {
  return view(image)(cv::Rect(f[0] + 1, f[2] + 1, f[1] - f[0] - 1, f[3] - f[2] - 1));
}
cv::Point in_area(const Eigen::Vector2i& px, const std::array<int, 4>& f) {
  return {px.x() - f[0] - 1, px.y() - f[2] - 1};
}

// Tick labels with as many decimals as the step needs ("0.5", "2", "0.05"), never "-0".
std::string tick_label(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  if (std::abs(value) < step * 1e-6) value = 0.0;
  return fmt::format("{:.{}f}", value, decimals);
}

// The multiples of `step` inside [lo, hi].
std::vector<double> tick_values(double lo, double hi, double step) {
  std::vector<double> values;
  for (double k = std::ceil(lo / step - 1e-9); k <= std::floor(hi / step + 1e-9); k += 1.0) values.push_back(k * step);
  return values;
}

}  // namespace

double nice_step(double span, int ticks) {
  const double raw = span / std::max(ticks, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * magnitude >= raw * (1 - 1e-9)) return m * magnitude;
  return 10.0 * magnitude;
}

Chart::Chart(const ChartSpec& spec, const std::vector<LegendEntry>& legend) {
  image_.width = spec.width;
  image_.height = spec.height;
  image_.channels = 3;
  image_.pixels.assign(static_cast<std::size_t>(spec.width) * spec.height * 3, 255);
  draw_legend(spec.title, legend);
  place_axes(spec);
  draw_axes(spec);
}

void Chart::draw_legend(const std::string& title, const std::vector<LegendEntry>& legend) {
  cv::Mat mat = view(image_);
  int y = 8;
  if (!title.empty()) {
    y += text_size(title, kTitleScale).height;
    text(mat, title, {kLeft, y}, kTitleScale);
    y += 6;
  }
  int x = kLeft;
  y += kLegendRow / 2;
  for (const LegendEntry& e : legend) {
    const int width = kSample + 6 + text_size(e.name, kTextScale).width;
    if (x > kLeft && x + width > image_.width - kRight) x = kLeft, y += kLegendRow;
    draw_marker(mat, {x + kSample / 2, y}, e.marker, e.colour);
    text(mat, e.name, {x + kSample + 6, y + text_size(e.name, kTextScale).height / 2});
    x += width + 18;
  }
  legend_bottom_ = y + kLegendRow / 2;
}

void Chart::place_axes(const ChartSpec& spec) {
  left_ = kLeft, right_ = spec.width - kRight, top_ = legend_bottom_ + 12, bottom_ = spec.height - kBottom;
  const double w = right_ - left_, h = bottom_ - top_;
  double x_lo = spec.x_lo, x_hi = std::max(spec.x_hi, spec.x_lo + 1e-9), y_lo = spec.y_lo,
         y_hi = std::max(spec.y_hi, spec.y_lo + 1e-9);
  if (spec.equal_scale) {
    // One scale: the tighter of the two, the other range widened about its centre.
    x_scale_ = y_scale_ = std::min(w / (x_hi - x_lo), h / (y_hi - y_lo));
    const double cx = (x_lo + x_hi) / 2, cy = (y_lo + y_hi) / 2;
    x_lo = cx - w / x_scale_ / 2, x_hi = cx + w / x_scale_ / 2;
    y_lo = cy - h / y_scale_ / 2, y_hi = cy + h / y_scale_ / 2;
    x_step_ = y_step_ = nice_step(std::max(x_hi - x_lo, y_hi - y_lo), 10);
  } else {
    // Each range widened to whole ticks, so that the frame starts and ends on a labelled value.
    x_step_ = nice_step(x_hi - x_lo, 10), y_step_ = nice_step(y_hi - y_lo, 6);
    x_lo = std::floor(x_lo / x_step_ + 1e-9) * x_step_, x_hi = std::ceil(x_hi / x_step_ - 1e-9) * x_step_;
    y_lo = std::floor(y_lo / y_step_ + 1e-9) * y_step_, y_hi = std::ceil(y_hi / y_step_ - 1e-9) * y_step_;
    x_scale_ = w / (x_hi - x_lo), y_scale_ = h / (y_hi - y_lo);
  }
  x_lo_ = x_lo, y_lo_ = y_lo;
  for (double v : tick_values(x_lo, x_hi, x_step_)) x_ticks_.push_back({v, pixel(v, y_lo).x()});
  for (double v : tick_values(y_lo, y_hi, y_step_)) y_ticks_.push_back({v, pixel(x_lo, v).y()});
}

void Chart::draw_axes(const ChartSpec& spec) {
  cv::Mat mat = view(image_);
  const int text_h = text_size("0", kTextScale).height;
  for (const Tick& t : x_ticks_) {
    cv::line(mat, {t.pixel, top_}, {t.pixel, bottom_}, kGrid, 1, cv::LINE_8);
    cv::line(mat, {t.pixel, bottom_}, {t.pixel, bottom_ + kTick}, kInk, 1, cv::LINE_8);
    const std::string label = tick_label(t.value, x_step_);
    text(mat, label, {t.pixel - text_size(label, kTextScale).width / 2, bottom_ + kTick + 4 + text_h});
  }
  for (const Tick& t : y_ticks_) {
    cv::line(mat, {left_, t.pixel}, {right_, t.pixel}, kGrid, 1, cv::LINE_8);
    cv::line(mat, {left_ - kTick, t.pixel}, {left_, t.pixel}, kInk, 1, cv::LINE_8);
    const std::string label = tick_label(t.value, y_step_);
    text(mat, label, {left_ - kTick - 4 - text_size(label, kTextScale).width, t.pixel + text_h / 2});
  }
  cv::rectangle(mat, {left_, top_}, {right_, bottom_}, kInk, 1, cv::LINE_8);
  text(mat, spec.x_label, {(left_ + right_ - text_size(spec.x_label, kTextScale).width) / 2, spec.height - 10});
  vertical_text(mat, spec.y_label, {14, (top_ + bottom_) / 2});
}

Eigen::Vector2i Chart::pixel(double x, double y) const {
  // Far-off points (a diverged estimate) stay within int; OpenCV clips them to the plot area.
  const auto clamp = [](double v) { return static_cast<int>(std::lround(std::clamp(v, -1e6, 1e6))); };
  return {left_ + clamp((x - x_lo_) * x_scale_), bottom_ - clamp((y - y_lo_) * y_scale_)};
}

void Chart::polyline(const std::vector<Eigen::Vector2d>& points, const Rgb& colour, int thickness) {
  std::vector<cv::Point> pixels;
  pixels.reserve(points.size());
  for (const Eigen::Vector2d& p : points) {
    const cv::Point px = in_area(pixel(p.x(), p.y()), frame());
    if (pixels.empty() || pixels.back() != px) pixels.push_back(px);
  }
  if (pixels.size() == 1) pixels.push_back(pixels.front());
  cv::Mat area = plot_area(image_, frame());
  if (!pixels.empty()) cv::polylines(area, pixels, false, scalar(colour), thickness, cv::LINE_8);
}

void Chart::marker(const Eigen::Vector2d& at, Marker marker, const Rgb& colour) {
  cv::Mat area = plot_area(image_, frame());
  draw_marker(area, in_area(pixel(at.x(), at.y()), frame()), marker, colour);
}

}  // namespace fednav::pipeline
