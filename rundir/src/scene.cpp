// RUN/scene/ writer and reader (format: docs/render.md).
#include "iceload/rundir/scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include "iceload/rundir/atomic.hpp"
#include "iceload/rundir/csv.hpp"
#include "iceload/rundir/error.hpp"
#include "iceload/rundir/layout.hpp"

namespace iceload::rundir {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kVertexColumns{"x", "y", "z"};
const std::vector<std::string> kTriangleColumns{"a", "b", "c"};
const std::vector<std::string> kFloeColumns{"id", "thickness", "x", "y"};
const std::vector<std::string> kHullPoseColumns{"t", "n", "e", "d", "roll", "pitch", "yaw"};
const std::vector<std::string> kFloePoseColumns{"t",  "id", "n",  "e",  "d",
                                                "qw", "qx", "qy", "qz", "contact"};
const std::vector<std::string> kContactColumns{"t", "n", "e", "d", "fn", "fe", "fd"};
// water.csv: a row per grid row (from the south): its west end (n, e), the spacing, then η at
// each of its points from the west (eta_0 … eta_{cols−1}).
const std::vector<std::string> kWaterLeadColumns{"t", "n", "e", "spacing"};
constexpr const char* kWaterFile = "water.csv";

std::string eta_column(int j) {
  return fmt::format("eta_{}", j);
}

std::vector<std::string> water_columns(int cols) {
  std::vector<std::string> c = kWaterLeadColumns;
  for (int j = 0; j < cols; ++j)
    c.push_back(eta_column(j));
  return c;
}

constexpr CsvOptions kUntimed{.check_time = false, .allow_nan = false};

int as_index(const CsvReader& r, size_t column, double v) {
  if (v != std::floor(v) || v < 0.0 || v > 2e9) {
    throw InputError(fmt::format("{}:{}: column '{}': {} is not an index", r.path().string(),
                                 r.line(), r.columns()[column], v));
  }
  return static_cast<int>(v);
}

// Checks that t does not decrease within a long-format file (several rows per instant).
void check_order(const CsvReader& r, double& last_t) {
  const double t = r.value(0);
  if (t < last_t) {
    throw InputError(fmt::format("{}:{}: column 't': time {} decreases (previous {})",
                                 r.path().string(), r.line(), t, last_t));
  }
  last_t = t;
}

// RUN/scene, once the period is known to be valid (before anything is created).
fs::path scene_dir(const fs::path& run_dir, double period) {
  if (!(period > 0.0)) throw InputError(fmt::format("scene recording: period {} s", period));
  return run_dir / kSceneDir;
}

}  // namespace

const FloeShape* SceneRecording::floe(int id) const {
  auto it = std::lower_bound(floes.begin(), floes.end(), id,
                             [](const FloeShape& f, int i) { return f.id < i; });
  return it != floes.end() && it->id == id ? &*it : nullptr;
}

// ---------------------------------------------------------------------------------------------
// Writer

struct SceneRecorder::Files {
  Files(const fs::path& d)
      : floes(d / "floes.csv", kFloeColumns, "iceload scene: floe polygons (floe frame, m)"),
        hull_poses(d / "hull_poses.csv", kHullPoseColumns, "iceload scene: CO in NED, rad"),
        floe_poses(d / "floe_poses.csv", kFloePoseColumns,
                   "iceload scene: floe centre of mass in NED, q_nf"),
        contacts(d / "contacts.csv", kContactColumns, "iceload scene: ice force on hull, NED") {}
  CsvWriter floes, hull_poses, floe_poses, contacts;
  std::optional<CsvWriter> vertices, triangles;
  std::optional<CsvWriter> water;  // created by the first water(): none in calm water
  int water_cols = 0;
  std::vector<double> water_row;
  std::vector<int> declared;  // sorted floe ids
};

SceneRecorder::SceneRecorder(const fs::path& run_dir, double period)
    : dir_(scene_dir(run_dir, period)), period_(period) {
  files_ = std::make_unique<Files>(dir_.tmp_path());
}

SceneRecorder::~SceneRecorder() = default;

void SceneRecorder::set_hull(std::span<const Eigen::Vector3d> vertices_b,
                             std::span<const std::array<int, 3>> triangles) {
  const fs::path& tmp = dir_.tmp_path();
  files_->vertices.emplace(tmp / "hull_vertices.csv", kVertexColumns,
                           "iceload scene: hull vertices, body axes m");
  files_->triangles.emplace(tmp / "hull_triangles.csv", kTriangleColumns,
                            "iceload scene: hull triangles, vertex indices from 0");
  for (const Eigen::Vector3d& v : vertices_b)
    files_->vertices->row(std::array{v.x(), v.y(), v.z()});
  for (const auto& tri : triangles) {
    files_->triangles->row(std::array<double, 3>{double(tri[0]), double(tri[1]), double(tri[2])});
  }
}

void SceneRecorder::add_floe(int id, std::span<const Eigen::Vector2d> polygon_f, double thickness) {
  auto& d = files_->declared;
  auto it = std::lower_bound(d.begin(), d.end(), id);
  if (id < 0 || (it != d.end() && *it == id)) {
    throw std::invalid_argument(fmt::format("scene recording: floe id {} reused or negative", id));
  }
  d.insert(it, id);
  for (const Eigen::Vector2d& p : polygon_f) {
    files_->floes.row(std::array{double(id), thickness, p.x(), p.y()});
  }
}

bool SceneRecorder::frame_due(double t) {
  if (t + 1e-9 < next_due_) return false;
  next_due_ = (next_due_ < -1e299 ? t : next_due_) + period_;
  if (next_due_ <= t) next_due_ = t + period_;
  return true;
}

void SceneRecorder::begin_frame(double t, const Eigen::Vector3d& p_n,
                                const Eigen::Vector3d& euler) {
  if (!(t > frame_t_)) {
    throw std::invalid_argument(
        fmt::format("scene recording: frame time {} after {}", t, frame_t_));
  }
  frame_t_ = t;
  in_frame_ = true;
  files_->hull_poses.row(std::array{t, p_n.x(), p_n.y(), p_n.z(), euler.x(), euler.y(), euler.z()});
}

void SceneRecorder::floe(int id, const Eigen::Vector3d& c_n, const Eigen::Quaterniond& q_nf,
                         bool contact) {
  if (!in_frame_) throw std::logic_error("scene recording: floe() before begin_frame()");
  if (!std::binary_search(files_->declared.begin(), files_->declared.end(), id)) {
    throw std::invalid_argument(fmt::format("scene recording: floe {} not declared", id));
  }
  files_->floe_poses.row(std::array{frame_t_, double(id), c_n.x(), c_n.y(), c_n.z(), q_nf.w(),
                                    q_nf.x(), q_nf.y(), q_nf.z(), contact ? 1.0 : 0.0});
}

void SceneRecorder::contact(const Eigen::Vector3d& point_n, const Eigen::Vector3d& force_n) {
  if (!in_frame_) throw std::logic_error("scene recording: contact() before begin_frame()");
  files_->contacts.row(std::array{frame_t_, point_n.x(), point_n.y(), point_n.z(), force_n.x(),
                                  force_n.y(), force_n.z()});
}

void SceneRecorder::water(const WaterGrid& g) {
  if (!in_frame_) throw std::logic_error("scene recording: water() before begin_frame()");
  if (water_t_ == frame_t_) {
    throw std::logic_error(
        fmt::format("scene recording: water() twice in the frame at t = {}", frame_t_));
  }
  if (g.rows < 2 || g.cols < 2 || !(g.spacing > 0.0) || !std::isfinite(g.spacing) ||
      g.eta.size() != size_t(g.rows) * size_t(g.cols)) {
    throw std::invalid_argument(
        fmt::format("scene recording: water grid of {} × {} points, spacing {} m, {} values",
                    g.rows, g.cols, g.spacing, g.eta.size()));
  }
  Files& f = *files_;
  if (!f.water) {
    f.water.emplace(dir_.tmp_path() / kWaterFile, water_columns(g.cols),
                    "iceload scene: water surface elevation eta (m, up; NED z = -eta) on a\n"
                    "north/east grid: a row per grid row from the south, (n, e) its west end");
    f.water_cols = g.cols;
  } else if (g.cols != f.water_cols) {
    throw std::invalid_argument(
        fmt::format("scene recording: water grid of {} columns after {} (water.csv has one header)",
                    g.cols, f.water_cols));
  }
  f.water_row.resize(kWaterLeadColumns.size() + size_t(g.cols));
  for (int i = 0; i < g.rows; ++i) {
    const Eigen::Vector2d p = g.point(i, 0);
    f.water_row[0] = frame_t_;
    f.water_row[1] = p.x();
    f.water_row[2] = p.y();
    f.water_row[3] = g.spacing;
    for (int j = 0; j < g.cols; ++j) {
      // to the millimetre (+ 0.0: no "-0")
      f.water_row[4 + size_t(j)] = std::round(1000.0 * g.at(i, j)) / 1000.0 + 0.0;
    }
    f.water->row(f.water_row);
  }
  water_t_ = frame_t_;
}

void SceneRecorder::commit() {
  if (committed_) return;
  if (!files_->vertices) throw std::logic_error("scene recording: commit() without set_hull()");
  files_->vertices->commit();
  files_->triangles->commit();
  files_->floes.commit();
  files_->hull_poses.commit();
  files_->floe_poses.commit();
  files_->contacts.commit();
  if (files_->water) files_->water->commit();
  files_.reset();
  dir_.commit();
  committed_ = true;
}

// ---------------------------------------------------------------------------------------------
// Reader

std::vector<double> scene_frame_times(const fs::path& scene_dir) {
  CsvReader r(scene_dir / "hull_poses.csv", {"t"});
  std::vector<double> times;
  while (r.next())
    times.push_back(r.value(0));
  return times;
}

SceneRecording read_scene(const fs::path& scene_dir, std::span<const double> wanted) {
  SceneRecording rec;
  {
    CsvReader r(scene_dir / "hull_vertices.csv", kVertexColumns, kUntimed);
    while (r.next())
      rec.hull.vertices.emplace_back(r.value(0), r.value(1), r.value(2));
  }
  {
    CsvReader r(scene_dir / "hull_triangles.csv", kTriangleColumns, kUntimed);
    const int nv = static_cast<int>(rec.hull.vertices.size());
    while (r.next()) {
      std::array<int, 3> tri{};
      for (size_t k = 0; k < 3; ++k) {
        tri[k] = as_index(r, k, r.value(k));
        if (tri[k] >= nv) {
          throw InputError(fmt::format("{}:{}: column '{}': vertex {} of {}", r.path().string(),
                                       r.line(), kTriangleColumns[k], tri[k], nv));
        }
      }
      rec.hull.triangles.push_back(tri);
    }
  }
  {
    CsvReader r(scene_dir / "floes.csv", kFloeColumns, kUntimed);
    std::map<int, FloeShape> shapes;
    while (r.next()) {
      const int id = as_index(r, 0, r.value(0));
      FloeShape& s = shapes[id];
      s.id = id;
      s.thickness = r.value(1);
      s.polygon_f.emplace_back(r.value(2), r.value(3));
    }
    for (auto& [id, s] : shapes)
      rec.floes.push_back(std::move(s));
  }

  // Frames to keep: the nearest recorded frame to each wanted time.
  const std::vector<double> times = scene_frame_times(scene_dir);
  std::vector<char> keep(times.size(), wanted.empty() ? 1 : 0);
  for (double w : wanted) {
    if (times.empty()) break;
    auto it = std::lower_bound(times.begin(), times.end(), w);
    size_t k = static_cast<size_t>(it - times.begin());
    if (k == times.size() || (k > 0 && w - times[k - 1] < times[k] - w)) --k;
    keep[k] = 1;
  }
  std::vector<int> frame_of(times.size(), -1);
  {
    CsvReader r(scene_dir / "hull_poses.csv", kHullPoseColumns);
    for (size_t k = 0; r.next(); ++k) {
      if (!keep[k]) continue;
      frame_of[k] = static_cast<int>(rec.frames.size());
      SceneFrame& f = rec.frames.emplace_back();
      f.t = r.value(0);
      f.p_n = {r.value(1), r.value(2), r.value(3)};
      f.euler = {r.value(4), r.value(5), r.value(6)};
    }
  }
  // Long-format files: rows in time order; attach each to the frame with its exact time.
  auto frame_at = [&](const CsvReader& r, double t, size_t& k) -> SceneFrame* {
    while (k < times.size() && times[k] < t)
      ++k;
    if (k == times.size() || times[k] != t) {
      throw InputError(fmt::format("{}:{}: column 't': {} is not a frame time of hull_poses.csv",
                                   r.path().string(), r.line(), t));
    }
    return frame_of[k] >= 0 ? &rec.frames[static_cast<size_t>(frame_of[k])] : nullptr;
  };
  {
    CsvReader r(scene_dir / "floe_poses.csv", kFloePoseColumns, kUntimed);
    double last_t = -1e300;
    size_t k = 0;
    while (r.next()) {
      check_order(r, last_t);
      SceneFrame* f = frame_at(r, r.value(0), k);
      if (!f) continue;
      FloePose p;
      p.id = as_index(r, 1, r.value(1));
      if (!rec.floe(p.id)) {
        throw InputError(fmt::format("{}:{}: column 'id': floe {} is not in floes.csv",
                                     r.path().string(), r.line(), p.id));
      }
      p.c_n = {r.value(2), r.value(3), r.value(4)};
      p.q_nf = Eigen::Quaterniond(r.value(5), r.value(6), r.value(7), r.value(8)).normalized();
      p.contact = r.value(9) != 0.0;
      f->floes.push_back(p);
    }
  }
  if (fs::exists(scene_dir / "contacts.csv")) {
    CsvReader r(scene_dir / "contacts.csv", kContactColumns, kUntimed);
    double last_t = -1e300;
    size_t k = 0;
    while (r.next()) {
      check_order(r, last_t);
      SceneFrame* f = frame_at(r, r.value(0), k);
      if (!f) continue;
      f->contacts.push_back(
          {{r.value(1), r.value(2), r.value(3)}, {r.value(4), r.value(5), r.value(6)}});
    }
  }
  if (fs::exists(scene_dir / kWaterFile)) {
    // The grid's columns: eta_0, eta_1, … as far as they go in the header.
    const fs::path file = scene_dir / kWaterFile;
    const int header_line = CsvReader(file, kWaterLeadColumns, kUntimed).line();
    const std::vector<std::string> header = csv_header(file);
    int cols = 0;
    while (std::find(header.begin(), header.end(), eta_column(cols)) != header.end())
      ++cols;
    if (cols < 2) {
      throw InputError(fmt::format(
          "{}:{}: missing column '{}' (a water grid row has at least 2 points: eta_0, eta_1, …)",
          file.string(), header_line, eta_column(cols)));
    }
    CsvReader r(file, water_columns(cols), kUntimed);
    double last_t = -1e300;
    size_t k = 0;
    SceneFrame* f = nullptr;  // the frame of the grid being read (null: a frame not kept)
    WaterGrid g;              // the grid being read
    double grid_t = 0.0;      // its time
    int first_line = 0;       // its first row's line
    auto finish = [&] {
      if (first_line == 0) return;
      if (g.rows < 2) {
        throw InputError(fmt::format("{}:{}: the water grid at t = {} has {} row; at least 2",
                                     file.string(), first_line, grid_t, g.rows));
      }
      if (f) f->water = std::move(g);
      g = WaterGrid{};
    };
    auto fail = [&](size_t column, const std::string& what) {
      throw InputError(fmt::format("{}:{}: column '{}': {}", file.string(), r.line(),
                                   r.columns()[column], what));
    };
    while (r.next()) {
      const double t = r.value(0), n = r.value(1), e = r.value(2), spacing = r.value(3);
      if (first_line == 0 || t != grid_t) {  // a new grid
        check_order(r, last_t);
        finish();
        f = frame_at(r, t, k);
        grid_t = t;
        first_line = r.line();
        if (!(spacing > 0.0)) fail(3, fmt::format("spacing {} m is not positive", spacing));
        g.origin_ne = {n, e};
        g.spacing = spacing;
        g.cols = cols;
      } else {
        // a row of the same grid: `spacing` north of the one before, at the same east
        const double tol = 1e-9 * std::max(1.0, std::abs(n));  // written: exact; by hand: decimals
        if (spacing != g.spacing) {
          fail(3, fmt::format("spacing {} m in a grid of spacing {} m", spacing, g.spacing));
        }
        const double n_expected = g.point(g.rows, 0).x();
        if (std::abs(n - n_expected) > tol) {
          fail(1, fmt::format("{} is not the previous row's n + spacing ({})", n, n_expected));
        }
        if (std::abs(e - g.origin_ne.y()) > tol) {
          fail(2, fmt::format("{} is not the grid's west end ({})", e, g.origin_ne.y()));
        }
      }
      ++g.rows;
      if (f) {
        const std::span<const double> v = r.values();
        g.eta.insert(g.eta.end(), v.begin() + long(kWaterLeadColumns.size()), v.end());
      }
    }
    finish();
  }
  return rec;
}

}  // namespace iceload::rundir
