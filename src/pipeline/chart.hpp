#pragma once
// A figure with metric axes for the report (report.hpp): a title, a legend, a framed plot area with
// tick marks, numeric tick labels, a grid and axis labels, and curves clipped to the plot area.
// OpenCV draws the lines and the text inside chart.cpp only.

#include <fednav/io/image_png.hpp>
#include <fednav/pipeline/run.hpp>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fednav::pipeline {

using Rgb = std::array<std::uint8_t, 3>;

/// How a legend entry shows its colour: a line sample, a ring or a filled square.
enum class Marker { kLine, kRing, kSquare };

struct LegendEntry {
  std::string name;
  Rgb colour;
  Marker marker = Marker::kLine;
};

/// What a chart shows: its ranges in data units (widened to whole ticks, or with `equal_scale` to
/// fill the plot area at one scale on both axes).
struct ChartSpec {
  int width = 900, height = 900;
  std::string title, x_label, y_label;
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  bool equal_scale = false;
};

/// A tick: its value and the pixel column (x axis) or row (y axis) it is drawn at.
struct Tick {
  double value;
  int pixel;
};

/// The smallest of 1, 2 or 5 × 10^k that divides `span` into at most `ticks` intervals.
[[nodiscard]] double nice_step(double span, int ticks);

/// A figure being drawn: construction lays it out and draws the title and legend (top rows, entries
/// wrapped to the width), the grid, the framed axes with ticks and tick labels, and the axis labels
/// (the y label turned); curves and markers go on top.
class Chart {
 public:
  Chart(const ChartSpec& spec, const std::vector<LegendEntry>& legend);

  /// The image pixel (column, row) of a data point.
  [[nodiscard]] Eigen::Vector2i pixel(double x, double y) const;
  /// Pixels per data unit along x and along y (equal with `equal_scale`).
  [[nodiscard]] double x_scale() const { return x_scale_; }
  [[nodiscard]] double y_scale() const { return y_scale_; }
  [[nodiscard]] const std::vector<Tick>& x_ticks() const { return x_ticks_; }
  [[nodiscard]] const std::vector<Tick>& y_ticks() const { return y_ticks_; }
  /// The frame of the plot area: left and right columns, top and bottom rows.
  [[nodiscard]] std::array<int, 4> frame() const { return {left_, right_, top_, bottom_}; }
  /// The title and the legend take the rows above `legend_bottom()`.
  [[nodiscard]] int legend_bottom() const { return legend_bottom_; }

  /// A polyline through data points, clipped to the plot area, drawn without anti-aliasing so that
  /// its pixels have exactly `colour`.
  void polyline(const std::vector<Eigen::Vector2d>& points, const Rgb& colour, int thickness);
  void marker(const Eigen::Vector2d& at, Marker marker, const Rgb& colour);

  [[nodiscard]] const io::Image8& image() const { return image_; }

 private:
  void draw_legend(const std::string& title, const std::vector<LegendEntry>& legend);
  void place_axes(const ChartSpec& spec);
  void draw_axes(const ChartSpec& spec);

  io::Image8 image_;
  int left_ = 0, right_ = 0, top_ = 0, bottom_ = 0, legend_bottom_ = 0;
  double x_lo_ = 0, y_lo_ = 0, x_scale_ = 1, y_scale_ = 1, x_step_ = 1, y_step_ = 1;
  std::vector<Tick> x_ticks_, y_ticks_;
};

/// The report's figures with their axes (report.hpp's plot_trajectories and plot_errors return
/// their images).
[[nodiscard]] Chart trajectory_chart(const io::SampleSeries<NavState>& groundtruth, const RunResult& result,
                                     const std::vector<Method>& methods, int size);
[[nodiscard]] Chart error_chart(const io::SampleSeries<NavState>& groundtruth, const RunResult& result,
                                const std::vector<Method>& methods, int width, int height);

}  // namespace fednav::pipeline
