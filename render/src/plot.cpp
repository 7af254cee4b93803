// Cairo drawing of Figure: layout first (pure arithmetic), then axes, data, legend.
#include "iceload/render/plot.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "iceload/estimator/error.hpp"
#include "iceload/estimator/geometry.hpp"

namespace iceload::render {

namespace {

constexpr double kTitleHeight = 34.0;  // figure title band, px
constexpr double kMarginLeft = 78.0, kMarginRight = 18.0, kMarginTop = 26.0, kMarginBottom = 44.0;

Range data_range_x(const Panel& p) {
  Range r{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const Series& s : p.series) {
    if (s.style == SeriesStyle::hline || s.style == SeriesStyle::spans) continue;
    for (double v : s.x) {
      if (std::isfinite(v)) r.lo = std::min(r.lo, v), r.hi = std::max(r.hi, v);
    }
  }
  return r;
}

Range data_range_y(const Panel& p, const Range& xr) {
  Range r{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const Series& s : p.series) {
    if (s.style == SeriesStyle::spans) continue;
    if (s.style == SeriesStyle::bars) r.lo = std::min(r.lo, 0.0);
    const bool in_x = s.style == SeriesStyle::line || s.style == SeriesStyle::band;
    for (const std::vector<double>* ys : {&s.y, &s.y2}) {
      for (size_t i = 0; i < ys->size(); ++i) {
        const double v = (*ys)[i];
        if (!std::isfinite(v)) continue;
        if (in_x && i < s.x.size() && (s.x[i] < xr.lo || s.x[i] > xr.hi)) continue;
        r.lo = std::min(r.lo, v), r.hi = std::max(r.hi, v);
      }
    }
  }
  return r;
}

// Widen an empty or degenerate range so that the axes are drawable.
Range usable(Range r) {
  if (!std::isfinite(r.lo) || !std::isfinite(r.hi)) return {0.0, 1.0};
  if (r.hi - r.lo <= 1e-12 * std::max(1.0, std::abs(r.lo))) {
    const double d = std::max(1e-9, 0.5 * std::abs(r.lo));
    return {r.lo - d, r.hi + d};
  }
  return r;
}

std::string tick_label(double v, double step) {
  if (std::abs(v) < 1e-12 * step) v = 0.0;
  const double a = std::max(std::abs(v), step);
  if (a >= 1e6 || a < 1e-3) return fmt::format("{:.3g}", v);
  const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  return fmt::format("{:.{}f}", v, decimals);
}

void set_dash(cairo_t* cr, bool dashed) {
  if (dashed) {
    const double d[2] = {6.0, 4.0};
    cairo_set_dash(cr, d, 2, 0.0);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
}

// Polyline with at most two points per pixel column (the column's min and max, in order),
// so a 280 000-sample series costs what the panel's width costs and keeps its envelope.
void draw_line(cairo_t* cr, const PanelLayout& L, const Series& s) {
  const size_t n = std::min(s.x.size(), s.y.size());
  bool pen = false;
  double col = std::numeric_limits<double>::quiet_NaN(), ymin = 0, ymax = 0, first = 0;
  auto flush = [&]() {
    if (!std::isfinite(col)) return;
    if (!pen) {
      cairo_move_to(cr, col, first);
      pen = true;
    }
    cairo_line_to(cr, col, ymin);
    if (ymax != ymin) cairo_line_to(cr, col, ymax);
  };
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
      flush();
      col = std::numeric_limits<double>::quiet_NaN();
      pen = false;
      continue;
    }
    const Eigen::Vector2d p = L.to_pixel(s.x[i], s.y[i]);
    const double c = std::floor(p.x());
    if (c != col || !std::isfinite(col)) {
      flush();
      col = c;
      ymin = ymax = first = p.y();
      if (pen) cairo_line_to(cr, c, p.y());
      continue;
    }
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  flush();
  cairo_stroke(cr);
}

void draw_bars(cairo_t* cr, const PanelLayout& L, const Series& s) {
  for (size_t i = 0; i + 1 < s.x.size() && i < s.y.size(); ++i) {
    const Eigen::Vector2d a = L.to_pixel(s.x[i], 0.0), b = L.to_pixel(s.x[i + 1], s.y[i]);
    cairo_rectangle(cr, a.x(), b.y(), b.x() - a.x(), a.y() - b.y());
  }
  cairo_set_source_rgba(cr, s.color.r, s.color.g, s.color.b, 0.45);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, s.color.r, s.color.g, s.color.b);
  cairo_stroke(cr);
}

// Shaded x intervals over the full plot height; each at least one pixel wide so that a single
// degraded row stays visible.
void draw_spans(cairo_t* cr, const PanelLayout& L, const Series& s) {
  cairo_set_source_rgba(cr, s.color.r, s.color.g, s.color.b, 0.30);
  for (size_t i = 0; i + 1 < s.x.size(); i += 2) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.x[i + 1])) continue;
    const double x0 = std::max(L.left, L.to_pixel(s.x[i], 0).x());
    const double x1 = std::min(L.right, L.to_pixel(s.x[i + 1], 0).x());
    if (x1 < L.left || x0 > L.right) continue;
    cairo_rectangle(cr, std::floor(x0), L.top, std::max(1.0, x1 - std::floor(x0)),
                    L.bottom - L.top);
  }
  cairo_fill(cr);
}

// A translucent band between y and y2, one polygon per finite stretch, at most one upper and one
// lower point per pixel column (the column's extremes), as draw_line.
void draw_band(cairo_t* cr, const PanelLayout& L, const Series& s) {
  const size_t n = std::min({s.x.size(), s.y.size(), s.y2.size()});
  std::vector<Eigen::Vector3d> cols;  // pixel x, top y, bottom y
  auto fill = [&]() {
    if (cols.size() >= 2) {
      cairo_move_to(cr, cols.front().x(), cols.front().y());
      for (const Eigen::Vector3d& c : cols)
        cairo_line_to(cr, c.x(), c.y());
      for (auto it = cols.rbegin(); it != cols.rend(); ++it)
        cairo_line_to(cr, it->x(), it->z());
      cairo_close_path(cr);
    }
    cols.clear();
  };
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || !std::isfinite(s.y2[i])) {
      fill();
      continue;
    }
    const Eigen::Vector2d lo = L.to_pixel(s.x[i], s.y[i]), hi = L.to_pixel(s.x[i], s.y2[i]);
    const double c = std::floor(lo.x());
    const double top = std::min(lo.y(), hi.y()), bottom = std::max(lo.y(), hi.y());
    if (cols.empty() || cols.back().x() != c) {
      cols.emplace_back(c, top, bottom);
    } else {
      cols.back().y() = std::min(cols.back().y(), top);
      cols.back().z() = std::max(cols.back().z(), bottom);
    }
  }
  fill();
  cairo_set_source_rgba(cr, s.color.r, s.color.g, s.color.b, 0.22);
  cairo_fill(cr);
}

void draw_panel(cairo_t* cr, const Panel& p, const PanelLayout& L) {
  // frame, grid, ticks
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_rectangle(cr, L.left, L.top, L.right - L.left, L.bottom - L.top);
  cairo_fill(cr);
  cairo_set_font_size(cr, 11.0);
  cairo_set_line_width(cr, 1.0);
  cairo_text_extents_t ext;
  const std::vector<double> xt = nice_ticks(L.x.lo, L.x.hi), yt = nice_ticks(L.y.lo, L.y.hi);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0,
               ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double v : xt) {
    const double x = std::round(L.to_pixel(v, 0).x()) + 0.5;
    cairo_set_source_rgb(cr, 0.90, 0.90, 0.90);
    cairo_move_to(cr, x, L.top);
    cairo_line_to(cr, x, L.bottom);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_move_to(cr, x, L.bottom);
    cairo_line_to(cr, x, L.bottom + 4);
    cairo_stroke(cr);
    const std::string s = tick_label(v, xstep);
    cairo_text_extents(cr, s.c_str(), &ext);
    cairo_move_to(cr, x - ext.x_advance / 2, L.bottom + 16);
    cairo_show_text(cr, s.c_str());
  }
  for (double v : yt) {
    const double y = std::round(L.to_pixel(0, v).y()) + 0.5;
    cairo_set_source_rgb(cr, 0.90, 0.90, 0.90);
    cairo_move_to(cr, L.left, y);
    cairo_line_to(cr, L.right, y);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_move_to(cr, L.left - 4, y);
    cairo_line_to(cr, L.left, y);
    cairo_stroke(cr);
    const std::string s = tick_label(v, ystep);
    cairo_text_extents(cr, s.c_str(), &ext);
    cairo_move_to(cr, L.left - 7 - ext.x_advance, y + 4);
    cairo_show_text(cr, s.c_str());
  }

  // data, clipped to the plot area
  cairo_save(cr);
  cairo_rectangle(cr, L.left, L.top, L.right - L.left, L.bottom - L.top);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const Series& s : p.series) {
    if (s.style == SeriesStyle::spans) draw_spans(cr, L, s);
  }
  for (const Series& s : p.series) {
    if (s.style == SeriesStyle::spans) continue;
    cairo_set_line_width(cr, s.width);
    set_dash(cr, s.dashed);
    cairo_set_source_rgb(cr, s.color.r, s.color.g, s.color.b);
    switch (s.style) {
      case SeriesStyle::line:
        draw_line(cr, L, s);
        break;
      case SeriesStyle::bars:
        draw_bars(cr, L, s);
        break;
      case SeriesStyle::band:
        draw_band(cr, L, s);
        break;
      case SeriesStyle::spans:
        break;  // drawn first, behind everything
      case SeriesStyle::hline:
        if (!s.y.empty() && std::isfinite(s.y[0])) {
          const double y = L.to_pixel(0, s.y[0]).y();
          cairo_move_to(cr, L.left, y);
          cairo_line_to(cr, L.right, y);
          cairo_stroke(cr);
        }
        break;
    }
  }
  set_dash(cr, false);
  cairo_restore(cr);

  // frame on top
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, std::round(L.left) + 0.5, std::round(L.top) + 0.5,
                  std::round(L.right - L.left), std::round(L.bottom - L.top));
  cairo_stroke(cr);

  // labels
  cairo_set_font_size(cr, 12.5);
  cairo_text_extents(cr, p.xlabel.c_str(), &ext);
  cairo_move_to(cr, 0.5 * (L.left + L.right) - ext.x_advance / 2, L.bottom + 33);
  cairo_show_text(cr, p.xlabel.c_str());
  cairo_text_extents(cr, p.ylabel.c_str(), &ext);
  cairo_save(cr);
  cairo_move_to(cr, L.left - 60, 0.5 * (L.top + L.bottom) + ext.x_advance / 2);
  cairo_rotate(cr, -(0.5 * kPi));
  cairo_show_text(cr, p.ylabel.c_str());
  cairo_restore(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_move_to(cr, L.left, L.top - 8);
  cairo_show_text(cr, p.title.c_str());
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  // legend, top right inside the plot area
  std::vector<const Series*> items;
  for (const Series& s : p.series) {
    if (!s.label.empty()) items.push_back(&s);
  }
  if (items.empty()) return;
  cairo_set_font_size(cr, 11.0);
  double wmax = 0;
  for (const Series* s : items) {
    cairo_text_extents(cr, s->label.c_str(), &ext);
    wmax = std::max(wmax, ext.x_advance);
  }
  const double row = 15.0, bw = wmax + 40.0, bh = row * double(items.size()) + 8.0;
  const double bx = L.right - bw - 6.0, by = L.top + 6.0;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_rectangle(cr, bx, by, bw, bh);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 0.8);
  cairo_stroke(cr);
  for (size_t i = 0; i < items.size(); ++i) {
    const Series& s = *items[i];
    const double y = by + 4.0 + row * (double(i) + 0.5);
    cairo_set_source_rgb(cr, s.color.r, s.color.g, s.color.b);
    if (s.style == SeriesStyle::bars || s.style == SeriesStyle::band ||
        s.style == SeriesStyle::spans) {
      if (s.style != SeriesStyle::bars)
        cairo_set_source_rgba(cr, s.color.r, s.color.g, s.color.b, 0.35);
      cairo_rectangle(cr, bx + 6, y - 5, 22, 10);
      cairo_fill(cr);
    } else {
      cairo_set_line_width(cr, std::max(1.5, s.width));
      set_dash(cr, s.dashed);
      cairo_move_to(cr, bx + 6, y);
      cairo_line_to(cr, bx + 28, y);
      cairo_stroke(cr);
      set_dash(cr, false);
    }
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_move_to(cr, bx + 34, y + 4);
    cairo_show_text(cr, s.label.c_str());
  }
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double step = (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * mag;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step) {
    ticks.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
  }
  return ticks;
}

Series histogram(std::span<const double> values, int bins, std::string label, Rgb color) {
  Series s;
  s.label = std::move(label);
  s.color = color;
  s.style = SeriesStyle::bars;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if (!std::isfinite(lo) || bins < 1) return s;
  if (hi <= lo) hi = lo + 1.0;
  s.x.resize(size_t(bins) + 1);
  for (int i = 0; i <= bins; ++i)
    s.x[size_t(i)] = lo + (hi - lo) * i / bins;
  s.y.assign(size_t(bins), 0.0);
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    const int k = std::min(bins - 1, static_cast<int>((v - lo) / (hi - lo) * bins));
    s.y[size_t(k)] += 1.0;
  }
  return s;
}

std::vector<PanelLayout> layout(const Figure& figure) {
  std::vector<PanelLayout> out;
  const int cols = std::max(1, figure.columns);
  const int n = static_cast<int>(figure.panels.size());
  const int rows = std::max(1, (n + cols - 1) / cols);
  const double top0 = figure.title.empty() ? 0.0 : kTitleHeight;
  const double cw = double(figure.width) / cols, ch = (figure.height - top0) / rows;
  for (int k = 0; k < n; ++k) {
    const Panel& p = figure.panels[size_t(k)];
    const int r = k / cols, c = k % cols;
    PanelLayout L;
    L.left = c * cw + kMarginLeft;
    L.right = (c + 1) * cw - kMarginRight;
    L.top = top0 + r * ch + kMarginTop;
    L.bottom = top0 + (r + 1) * ch - kMarginBottom;
    L.x = p.x_range ? *p.x_range : usable(data_range_x(p));
    if (p.y_range) {
      L.y = *p.y_range;
    } else {
      Range y = usable(data_range_y(p, L.x));
      const double pad = 0.05 * (y.hi - y.lo);
      L.y = {y.lo - pad, y.hi + pad};
    }
    L.x = usable(L.x);
    out.push_back(L);
  }
  return out;
}

void write_png(const Figure& figure, const std::filesystem::path& file) {
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, figure.width, figure.height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 0.97, 0.97, 0.97);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  if (!figure.title.empty()) {
    cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
    cairo_set_font_size(cr, 16.0);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, figure.title.c_str(), &ext);
    cairo_move_to(cr, 0.5 * (figure.width - ext.x_advance), 23.0);
    cairo_show_text(cr, figure.title.c_str());
  }
  const std::vector<PanelLayout> L = layout(figure);
  for (size_t k = 0; k < L.size(); ++k)
    draw_panel(cr, figure.panels[k], L[k]);
  cairo_destroy(cr);
  const cairo_status_t st = cairo_surface_write_to_png(surface, file.c_str());
  cairo_surface_destroy(surface);
  if (st != CAIRO_STATUS_SUCCESS) {
    throw InputError(
        fmt::format("{}: cannot write PNG ({})", file.string(), cairo_status_to_string(st)));
  }
}

}  // namespace iceload::render
