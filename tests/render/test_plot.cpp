// Plots of known data draw their lines where the layout says, read back from the PNG.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "iceload/render/plot.hpp"

namespace iceload::render {
namespace {

namespace fs = std::filesystem;

bool is_red(const uint8_t* p) {
  return p[0] > 200 && p[1] < 80 && p[2] < 80;
}
bool is_blue(const uint8_t* p) {
  return p[2] > 200 && p[0] < 80 && p[1] < 80;
}

TEST(Plot, KnownDataIsDrawnWhereTheAxesSay) {
  Figure fig;
  fig.title = "known data";
  fig.width = 800;
  fig.height = 500;
  Panel p;
  p.title = "lines";
  p.xlabel = "t (s)";
  p.ylabel = "y (m)";
  p.x_range = Range{0.0, 10.0};
  p.y_range = Range{0.0, 1.0};
  Series flat{"", {0.0, 10.0}, {0.5, 0.5}, {1.0, 0.0, 0.0}, 2.0, false, SeriesStyle::line, {}};
  Series ramp;
  ramp.color = {0.0, 0.0, 1.0};
  ramp.width = 2.0;
  for (int i = 0; i <= 100000; ++i) {  // many samples: the per-column decimation must keep it
    ramp.x.push_back(i * 1e-4);
    ramp.y.push_back(i * 1e-5);
  }
  p.series = {flat, ramp};
  fig.panels = {p};
  const fs::path file = fs::path(ICELOAD_BINARY_DIR) / "test_render_plot.png";
  write_png(fig, file);
  const Image img = read_png(file);
  ASSERT_EQ(img.width, 800);
  ASSERT_EQ(img.height, 500);
  const PanelLayout L = layout(fig).at(0);

  // The flat line: its row is red at every tenth of the axis (away from the ramp's crossing at
  // x = 5), and 5 px above or below is not (line width 2 px, antialiasing spreads it one pixel).
  for (double x : {0.5, 1.5, 2.5, 3.5, 6.5, 7.5, 8.5, 9.5}) {
    const Eigen::Vector2d q = L.to_pixel(x, 0.5);
    bool hit = false;
    for (int dy = -1; dy <= 1; ++dy)
      hit = hit || is_red(img.pixel(int(q.x()), int(q.y()) + dy));
    EXPECT_TRUE(hit) << "x = " << x << " at pixel " << q.transpose();
    EXPECT_FALSE(is_red(img.pixel(int(q.x()), int(q.y()) - 5)));
    EXPECT_FALSE(is_red(img.pixel(int(q.x()), int(q.y()) + 5)));
  }
  // The ramp y = x / 10: blue within a pixel of the mapped point.
  for (double x : {1.0, 3.0, 7.0, 9.0}) {
    const Eigen::Vector2d q = L.to_pixel(x, x / 10.0);
    bool hit = false;
    for (int dy = -1; dy <= 1; ++dy)
      hit = hit || is_blue(img.pixel(int(q.x()), int(q.y()) + dy));
    EXPECT_TRUE(hit) << "x = " << x << " at pixel " << q.transpose();
  }
  // The layout maps the range onto the plot area.
  EXPECT_DOUBLE_EQ(L.to_pixel(0.0, 0.0).x(), L.left);
  EXPECT_DOUBLE_EQ(L.to_pixel(10.0, 1.0).y(), L.top);
}

// Spans shade their x intervals over the full height behind the data, at least one pixel wide
// for a zero-length interval, and do not widen the axes.
TEST(Plot, SpansShadeTheirIntervalsAndLeaveTheAxes) {
  Figure fig;
  fig.width = 800;
  fig.height = 500;
  Panel p;
  p.xlabel = "t (s)";
  Series data{"", {0.0, 10.0}, {0.0, 1.0}, {0.0, 0.0, 1.0}, 1.0, false, SeriesStyle::line, {}};
  Series spans;
  spans.x = {2.0, 4.0, 7.0, 7.0};
  spans.color = {1.0, 0.5, 0.0};
  spans.style = SeriesStyle::spans;
  p.series = {spans, data};
  fig.panels = {p};
  const PanelLayout L = layout(fig).at(0);
  EXPECT_DOUBLE_EQ(L.x.lo, 0.0);  // the data's range: the spans do not count
  EXPECT_DOUBLE_EQ(L.x.hi, 10.0);
  const fs::path file = fs::path(ICELOAD_BINARY_DIR) / "test_render_plot_spans.png";
  write_png(fig, file);
  const Image img = read_png(file);
  // Orange at 30 % over white: (255, 217, 178); white outside.
  auto tinted = [&](double x, double y_frac) {
    const Eigen::Vector2d q = L.to_pixel(x, 0.0);
    const uint8_t* px = img.pixel(int(q.x()), int(L.top + y_frac * (L.bottom - L.top)));
    return px[0] > 240 && px[1] > 200 && px[1] < 235 && px[2] > 160 && px[2] < 195;
  };
  for (double yf : {0.1, 0.5, 0.9}) {
    EXPECT_TRUE(tinted(3.0, yf)) << yf;
    EXPECT_TRUE(tinted(7.0, yf)) << yf;  // zero length: one pixel
    EXPECT_FALSE(tinted(1.5, yf)) << yf;
    EXPECT_FALSE(tinted(5.0, yf)) << yf;
    EXPECT_FALSE(tinted(8.0, yf)) << yf;
  }
}

TEST(Plot, NiceTicksAndHistogram) {
  const std::vector<double> t = nice_ticks(0.0, 2800.0);
  ASSERT_FALSE(t.empty());
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 500.0);
  const std::vector<double> v{0.0, 0.1, 0.2, 0.9, 1.0, std::nan("")};
  const Series h = histogram(v, 2, "h", {0, 0, 0});
  ASSERT_EQ(h.y.size(), 2u);
  EXPECT_DOUBLE_EQ(h.y[0], 3.0);
  EXPECT_DOUBLE_EQ(h.y[1], 2.0);
}

}  // namespace
}  // namespace iceload::render
