// Line plots and histograms with cairo: a figure is a grid of panels, each with axes, ticks,
// labels (with units), a legend. Figures are plain data; layout() computes where everything goes
// (so tests can find a data point's pixel) and write_png() draws.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "iceload/render/image.hpp"

namespace iceload::render {

enum class SeriesStyle {
  line,   // polyline through (x, y); NaN breaks it
  bars,   // histogram: x are the n+1 bin edges, y the n bar heights
  hline,  // horizontal line at y[0] across the panel (x ignored)
  band,   // filled between y (lower) and y2 (upper) over x, translucent; NaN breaks it
  spans,  // x intervals [x[2i], x[2i+1]] shaded over the panel's full height, behind the data
          // (y ignored; they do not widen the axes)
};

struct Series {
  std::string label;  // empty: not in the legend
  std::vector<double> x, y;
  Rgb color{0.0, 0.0, 0.0};
  double width = 1.2;  // px
  bool dashed = false;
  SeriesStyle style = SeriesStyle::line;
  std::vector<double> y2;  // band: the upper edge (last, so aggregate initialisers keep order)
};

struct Range {
  double lo = 0.0, hi = 1.0;
};

struct Panel {
  std::string title, xlabel, ylabel;  // labels carry units: "t (s)", "roll (deg)"
  std::vector<Series> series;
  std::optional<Range> x_range, y_range;  // default: the data's, y padded by 5 %
};

struct Figure {
  std::string title;
  int width = 1400, height = 900;  // px
  int columns = 1;                 // panels fill rows left to right
  std::vector<Panel> panels;
};

// Where a panel's plot area is and what it shows.
struct PanelLayout {
  double left = 0, top = 0, right = 0, bottom = 0;  // plot area, px (y down)
  Range x, y;                                       // data range shown
  Eigen::Vector2d to_pixel(double xd, double yd) const {
    return {left + (xd - x.lo) / (x.hi - x.lo) * (right - left),
            bottom - (yd - y.lo) / (y.hi - y.lo) * (bottom - top)};
  }
};

std::vector<PanelLayout> layout(const Figure& figure);
void write_png(const Figure& figure, const std::filesystem::path& file);

// Tick positions: "nice" steps (1, 2, 5 × 10^k) giving about `target` ticks inside [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

// A histogram series of `values` (NaN skipped) over `bins` equal bins spanning their range.
Series histogram(std::span<const double> values, int bins, std::string label, Rgb color);

// The palette the report uses.
namespace colors {
inline constexpr Rgb truth{0.0, 0.0, 0.0};
inline constexpr Rgb estimate{0.12, 0.47, 0.71};
inline constexpr Rgb measured{0.60, 0.60, 0.60};
inline constexpr Rgb error{0.84, 0.15, 0.16};
inline constexpr Rgb orange{1.0, 0.50, 0.05};
inline constexpr Rgb green{0.17, 0.63, 0.17};
inline constexpr Rgb purple{0.58, 0.40, 0.74};
inline constexpr Rgb brown{0.55, 0.34, 0.29};
inline constexpr Rgb faint{0.86, 0.86, 0.86};  // the raw truth behind its low-passed curve
}  // namespace colors

}  // namespace iceload::render
