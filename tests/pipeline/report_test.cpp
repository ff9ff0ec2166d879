// The report's figures read on their own: metric axes at one scale, ticks where their values are,
// a legend naming each drawn method in its colour, and error curves at the height of the error.
#include "pipeline/chart.hpp"
#include "support/test_data.hpp"

#include <fednav/io/image_png.hpp>
#include <fednav/pipeline/report.hpp>

#include <gtest/gtest.h>

#include <filesystem>

namespace fednav::pipeline {
namespace {

// A ground truth through `corners` at 1 m/s, sampled at 10 Hz.
std::vector<NavState> walk(const std::vector<Eigen::Vector2d>& corners) {
  std::vector<NavState> states;
  Time t = 0.0;
  for (std::size_t i = 1; i < corners.size(); ++i) {
    const double length = (corners[i] - corners[i - 1]).norm();
    for (double s = 0.0; s < length - 1e-9; s += 0.1, t += 0.1) {
      NavState state;
      state.time = t;
      state.T_world_body.translation().head<2>() = corners[i - 1] + (corners[i] - corners[i - 1]) * (s / length);
      states.push_back(state);
    }
  }
  NavState last;
  last.time = t;
  last.T_world_body.translation().head<2>() = corners.back();
  states.push_back(last);
  return states;
}

// `method`'s run: the ground truth shifted by `offset`, with its metrics.
MethodRun shifted_run(Method method, const std::vector<NavState>& truth, const Eigen::Vector2d& offset) {
  MethodRun run;
  run.method = method;
  run.ran = true;
  for (NavState s : truth) {
    s.T_world_body.translation().head<2>() += offset;
    run.trajectory.push_back(s.time, s.T_world_body);
  }
  run.metrics = compute_metrics(truth, run.trajectory, false);
  return run;
}

Rgb rgb_at(const io::Image8& image, int column, int row) {
  const auto* px = &image.pixels[3 * (static_cast<std::size_t>(row) * image.width + column)];
  return {px[0], px[1], px[2]};
}
bool is_dark(const Rgb& c) { return c[0] < 110 && c[1] < 110 && c[2] < 110; }

// Pixels in columns [c0, c1) and rows [r0, r1) for which `test` holds.
template <typename Test>
int count_pixels(const io::Image8& image, int c0, int c1, int r0, int r1, Test test) {
  int n = 0;
  for (int r = std::max(r0, 0); r < std::min(r1, image.height); ++r)
    for (int c = std::max(c0, 0); c < std::min(c1, image.width); ++c) n += test(rgb_at(image, c, r)) ? 1 : 0;
  return n;
}

// The middle of the run of `colour` pixels along row `row` (or column `column`): where a line of
// that colour crosses it; -1 when it does not.
double crossing_column(const io::Image8& image, int row, const Rgb& colour) {
  std::vector<int> hits;
  for (int c = 0; c < image.width; ++c)
    if (rgb_at(image, c, row) == colour) hits.push_back(c);
  return hits.empty() ? -1.0 : (hits.front() + hits.back()) / 2.0;
}
double crossing_row(const io::Image8& image, int column, const Rgb& colour) {
  std::vector<int> hits;
  for (int r = 0; r < image.height; ++r)
    if (rgb_at(image, column, r) == colour) hits.push_back(r);
  return hits.empty() ? -1.0 : (hits.front() + hits.back()) / 2.0;
}

const Tick& tick_at(const std::vector<Tick>& ticks, double value) {
  for (const Tick& t : ticks)
    if (std::abs(t.value - value) < 1e-9) return t;
  throw std::runtime_error("no tick at " + std::to_string(value));
}

// An L: 4 m along x, then 3 m along y.
const std::vector<NavState>& l_walk() {
  static const std::vector<NavState> truth = walk({{0, 0}, {4, 0}, {4, 3}});
  return truth;
}

TEST(Chart, TickStepIsOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(nice_step(7.3, 10), 1.0);
  EXPECT_DOUBLE_EQ(nice_step(10.0, 10), 1.0);
  EXPECT_DOUBLE_EQ(nice_step(0.37, 10), 0.05);
  EXPECT_DOUBLE_EQ(nice_step(180.0, 10), 20.0);
  EXPECT_DOUBLE_EQ(nice_step(31.0, 6), 10.0);
}

TEST(TrajectoryFigure, OneMetreTakesAsManyPixelsAlongXAsAlongY) {
  RunResult result;
  result.methods.push_back(shifted_run(Method::kLidar, l_walk(), {1, 1}));  // (1, 1) → (5, 1) → (5, 4)
  const Chart chart = trajectory_chart(io::SampleSeries(l_walk()), result, {Method::kLidar}, 900);
  const io::Image8& image = chart.image();
  const Rgb blue = method_colour(Method::kLidar);
  // The 4 m leg along row y = 1 m and the 3 m leg along column x = 5 m, measured in the image.
  int x0 = image.width, x1 = -1, y0 = image.height, y1 = -1;
  const int row = chart.pixel(3, 1).y(), column = chart.pixel(5, 2.5).x();
  for (int c = 0; c < image.width; ++c)
    if (rgb_at(image, c, row) == blue) x0 = std::min(x0, c), x1 = std::max(x1, c);
  for (int r = 0; r < image.height; ++r)
    if (rgb_at(image, column, r) == blue) y0 = std::min(y0, r), y1 = std::max(y1, r);
  ASSERT_GT(x1, x0);
  ASSERT_GT(y1, y0);
  const double along_x = (x1 - x0) / 4.0, along_y = (y1 - y0) / 3.0;  // px per m, with the line's width
  EXPECT_NEAR(along_x, along_y, 1.0);
  EXPECT_NEAR(along_x, chart.x_scale(), 1.0);
  EXPECT_NEAR(along_y, chart.y_scale(), 1.0);
  EXPECT_GT(along_x, 50.0);  // the figure is filled, not a corner of it
}

TEST(TrajectoryFigure, TicksSayWherePointsAre) {
  RunResult result;
  result.methods.push_back(shifted_run(Method::kLidar, l_walk(), {1, 1}));
  const Chart chart = trajectory_chart(io::SampleSeries(l_walk()), result, {Method::kLidar}, 900);
  const io::Image8& image = chart.image();
  const auto [left, right, top, bottom] = chart.frame();
  ASSERT_GE(chart.x_ticks().size(), 4u);
  ASSERT_GE(chart.y_ticks().size(), 4u);
  EXPECT_DOUBLE_EQ(chart.x_ticks()[1].value - chart.x_ticks()[0].value, 1.0);  // a 6.4 m wide view: 1 m ticks
  // Tick marks below the frame and left of it, each with its label's ink beside it, and no other mark.
  for (const Tick& t : chart.x_ticks()) {
    EXPECT_TRUE(is_dark(rgb_at(image, t.pixel, bottom + 3))) << t.value;
    EXPECT_GT(count_pixels(image, t.pixel - 15, t.pixel + 16, bottom + 8, bottom + 26, is_dark), 5) << t.value;
  }
  EXPECT_EQ(count_pixels(image, left, right + 1, bottom + 3, bottom + 4, is_dark),
            static_cast<int>(chart.x_ticks().size()));
  for (const Tick& t : chart.y_ticks()) {
    EXPECT_TRUE(is_dark(rgb_at(image, left - 3, t.pixel))) << t.value;
    EXPECT_GT(count_pixels(image, left - 50, left - 8, t.pixel - 8, t.pixel + 9, is_dark), 5) << t.value;
  }
  EXPECT_EQ(count_pixels(image, left - 3, left - 2, top, bottom + 1, is_dark),
            static_cast<int>(chart.y_ticks().size()));
  // The estimate's leg x = 5 m crosses a row at the column of the 5 m tick, its leg y = 1 m a column
  // at the row of the 1 m tick.
  const Rgb blue = method_colour(Method::kLidar);
  EXPECT_NEAR(crossing_column(image, (top + bottom) / 2, blue), tick_at(chart.x_ticks(), 5.0).pixel, 1.0);
  EXPECT_NEAR(crossing_row(image, tick_at(chart.x_ticks(), 3.0).pixel, blue), tick_at(chart.y_ticks(), 1.0).pixel, 1.0);
  // The axis names: "x [m]" centred under the tick labels, "y [m]" turned, left of them.
  EXPECT_GT(
      count_pixels(image, (left + right) / 2 - 30, (left + right) / 2 + 30, image.height - 26, image.height, is_dark),
      20);
  EXPECT_GT(count_pixels(image, 0, 26, (top + bottom) / 2 - 30, (top + bottom) / 2 + 30, is_dark), 20);
}

TEST(TrajectoryFigure, LegendShowsEachDrawnMethodInItsColourBesideItsName) {
  RunResult result;
  result.methods.push_back(shifted_run(Method::kLidar, l_walk(), {0, 1}));
  result.methods.push_back(shifted_run(Method::kFederated, l_walk(), {0, -1}));
  MethodRun skipped;
  skipped.method = Method::kVisual;
  skipped.note = "no camera";
  result.methods.push_back(skipped);
  const std::vector<Method> methods = {Method::kVisual, Method::kLidar, Method::kFederated};
  const Chart chart = trajectory_chart(io::SampleSeries(l_walk()), result, methods, 900);
  const io::Image8& image = chart.image();
  const int band = chart.legend_bottom();
  for (Method m : {Method::kLidar, Method::kFederated}) {
    const Rgb colour = method_colour(m);
    int c1 = -1, r0 = band, r1 = -1;
    for (int r = 0; r < band; ++r)
      for (int c = 0; c < image.width; ++c)
        if (rgb_at(image, c, r) == colour) c1 = std::max(c1, c), r0 = std::min(r0, r), r1 = std::max(r1, r);
    ASSERT_GE(c1, 0) << to_string(m) << " has no legend sample";
    EXPECT_GE(count_pixels(image, 0, image.width, 0, band, [&](const Rgb& p) { return p == colour; }), 40)
        << to_string(m);
    EXPECT_GT(count_pixels(image, c1 + 3, c1 + 60, r0 - 8, r1 + 9, is_dark), 10) << to_string(m) << " has no name";
  }
  EXPECT_EQ(count_pixels(image, 0, image.width, 0, image.height,
                         [&](const Rgb& p) { return p == method_colour(Method::kVisual); }),
            0);  // skipped: neither drawn nor in the legend
  // Ground truth (black line, 56 px), start (black ring, ~75 px) and end (black square, 121 px) are
  // in the legend too; the text is anti-aliased, never pure black.
  EXPECT_GT(count_pixels(image, 0, image.width, 0, band, [](const Rgb& p) { return p == Rgb{0, 0, 0}; }), 200);
  // The plot itself starts below the legend.
  EXPECT_GT(chart.frame()[2], band);
}

TEST(ErrorFigure, CurveHeightIsTheError) {
  const std::vector<NavState> truth = walk({{0, 0}, {10, 0}});  // 10 s
  RunResult result;
  result.methods.push_back(shifted_run(Method::kLidar, truth, {0, 0.5}));      // 0.5 m off throughout
  result.methods.push_back(shifted_run(Method::kFederated, truth, {1.5, 0}));  // 1.5 m
  const Chart chart = error_chart(io::SampleSeries(truth), result, {Method::kLidar, Method::kFederated}, 900, 450);
  const io::Image8& image = chart.image();
  EXPECT_DOUBLE_EQ(chart.y_ticks().front().value, 0.0);
  EXPECT_DOUBLE_EQ(chart.y_ticks()[1].value, 0.5);
  const int middle = tick_at(chart.x_ticks(), 5.0).pixel;  // t = 5 s
  EXPECT_NEAR(crossing_row(image, middle, method_colour(Method::kLidar)), tick_at(chart.y_ticks(), 0.5).pixel, 1.0);
  EXPECT_NEAR(crossing_row(image, middle, method_colour(Method::kFederated)), tick_at(chart.y_ticks(), 1.5).pixel, 1.0);
  // The curve spans the recording: from the 0 s tick to the 10 s tick.
  const int row = tick_at(chart.y_ticks(), 0.5).pixel;
  int first = image.width, last = -1;
  for (int c = 0; c < image.width; ++c)
    if (rgb_at(image, c, row) == method_colour(Method::kLidar)) first = std::min(first, c), last = std::max(last, c);
  EXPECT_NEAR(first, tick_at(chart.x_ticks(), 0.0).pixel, 2.0);
  EXPECT_NEAR(last, tick_at(chart.x_ticks(), 10.0).pixel, 2.0);
  // Both methods are named in the legend above the plot.
  for (Method m : {Method::kLidar, Method::kFederated})
    EXPECT_GE(count_pixels(image, 0, image.width, 0, chart.legend_bottom(),
                           [&](const Rgb& p) { return p == method_colour(m); }),
              40)
        << to_string(m);
}

TEST(WriteFigures, ErrorFigureOnlyWithGroundTruth) {
  RunResult result;
  result.methods.push_back(shifted_run(Method::kLidar, l_walk(), {0, 0.5}));
  const std::string dir = test::scratch_dir("report_figures");
  const std::vector<std::string> both = write_figures(io::SampleSeries(l_walk()), result, dir);
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[0], dir + "/trajectories.png");
  EXPECT_EQ(both[1], dir + "/errors.png");
  const io::Image8 errors = io::read_png_grey(both[1]);
  EXPECT_EQ(errors.width, 900);
  EXPECT_EQ(errors.height, 450);

  const std::string bare = test::scratch_dir("report_figures_no_truth");
  result.methods.front().metrics.reset();
  const std::vector<std::string> one = write_figures(io::SampleSeries<NavState>(), result, bare);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(io::read_png_grey(one[0]).width, 900);
  EXPECT_FALSE(std::filesystem::exists(bare + "/errors.png"));
}

}  // namespace
}  // namespace fednav::pipeline

namespace fednav::pipeline {
namespace {

// The paper's rows with the paper's front ends read the lidar-paper and federated-paper runs, with
// ours the lidar and federated runs; the VO row is the same run in both.
TEST(PaperTable, EachFrontEndReadsItsOwnRuns) {
  const std::vector<NavState> truth = walk({{0, 0}, {4, 0}});
  RunResult zigzag;
  zigzag.methods = {shifted_run(Method::kVisual, truth, {0.5, 0}), shifted_run(Method::kLidar, truth, {0.01, 0}),
                    shifted_run(Method::kLidarPaper, truth, {0.3, 0}),
                    shifted_run(Method::kFederated, truth, {0.02, 0})};
  const std::vector<NamedRun> runs = {{"zigzag", &zigzag}};
  const std::string paper = paper_table(runs, FrontEnds::kPaper);
  const std::string ours = paper_table(runs, FrontEnds::kOurs);
  EXPECT_NE(paper.find("| LiDAR alone | lidar-paper | 0.300 | 0.300 | 0.43 / 0.78 |"), std::string::npos) << paper;
  EXPECT_NE(paper.find("| federated filter | federated-paper | — | — | 0.21 / 0.35 |"), std::string::npos) << paper;
  EXPECT_NE(ours.find("| LiDAR alone | lidar | 0.010 | 0.010 |"), std::string::npos) << ours;
  EXPECT_NE(ours.find("| federated filter | federated | 0.020 | 0.020 |"), std::string::npos) << ours;
  for (const std::string& table : {paper, ours})
    EXPECT_NE(table.find("| VO alone | visual | 0.500 | 0.500 | 2.15 / 4.89 |"), std::string::npos) << table;
}

}  // namespace
}  // namespace fednav::pipeline
