// The scene recording of a run directory (RUN/scene/, docs/render.md): the hull mesh, the floe
// shapes and, at a rate the recorder's owner chooses, the poses of the hull and of every floe in
// the window, so that a report can draw what the simulator had at time t without simulating again.
//
// Plain CSV through CsvWriter/CsvReader (rundir/csv.hpp): no GL, no cairo, no Bullet. The
// simulator writes it, render reads it; the format is part of the run directory (docs/render.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <memory>
#include <span>
#include <vector>

#include "iceload/rundir/atomic.hpp"

namespace iceload::rundir {

// A closed triangle mesh in body axes (x forward, y starboard, z down, origin CO), m.
struct Mesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

// A floe: a convex polygon in the floe frame's x-y plane (vertices relative to the centre of
// mass, m, either winding) extruded ±thickness/2 along the floe frame's z.
struct FloeShape {
  int id = 0;
  double thickness = 0.0;
  std::vector<Eigen::Vector2d> polygon_f;
};

struct FloePose {
  int id = 0;
  Eigen::Vector3d c_n = Eigen::Vector3d::Zero();             // centre of mass, NED m
  Eigen::Quaterniond q_nf = Eigen::Quaterniond::Identity();  // floe frame to NED
  bool contact = false;                                      // touching the hull at this instant
};

// A contact point on the hull with the force the ice puts on the hull there (NED).
struct ContactForce {
  Eigen::Vector3d point_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();
};

// The water surface around the ship at one instant (runs with waves only): the elevation η (m,
// up; the surface is at NED z = −η) on a grid aligned north/east, `rows` points northwards by
// `cols` points eastwards, `spacing` apart, from the south-west point `origin_ne` (north, east).
// Empty in calm water.
struct WaterGrid {
  Eigen::Vector2d origin_ne = Eigen::Vector2d::Zero();  // NED m, point (0, 0)
  double spacing = 0.0;                                 // m, both directions
  int rows = 0, cols = 0;
  std::vector<double> eta;  // rows · cols, row by row from the south: eta[i · cols + j]

  bool empty() const { return eta.empty(); }
  // Point i northwards, j eastwards: (north, east), m.
  Eigen::Vector2d point(int i, int j) const {
    return origin_ne + spacing * Eigen::Vector2d(double(i), double(j));
  }
  double at(int i, int j) const { return eta[size_t(i) * size_t(cols) + size_t(j)]; }
};

struct SceneFrame {
  double t = 0.0;
  Eigen::Vector3d p_n = Eigen::Vector3d::Zero();    // CO, NED m
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();  // roll, pitch, yaw (rad)
  std::vector<FloePose> floes;
  std::vector<ContactForce> contacts;
  WaterGrid water;  // empty unless the recording has water.csv
};

struct SceneRecording {
  Mesh hull;
  std::vector<FloeShape> floes;  // sorted by id
  std::vector<SceneFrame> frames;
  const FloeShape* floe(int id) const;  // nullptr when unknown
};

// Writes RUN/scene/ (built as RUN/scene.tmp/, an AtomicDir, renamed into place by commit()); a
// recorder destroyed without commit() leaves no scene files.
//
//   SceneRecorder rec(run_dir, 1.0);          // a frame every 1 s of simulated time
//   rec.set_hull(mesh.vertices, mesh.triangles);
//   each step: for a newly spawned floe, rec.add_floe(id, polygon, h);
//              if (rec.frame_due(t)) { rec.begin_frame(t, p_n, euler);
//                                      rec.floe(id, c_n, q_nf, contact) for each live floe;
//                                      rec.contact(point_n, force_n) for each contact (optional);
//                                      rec.water(grid) in waves (optional) }
//   at the end: rec.commit();
class SceneRecorder {
 public:
  // period: seconds of simulated time between frames (> 0); frame_due() uses it.
  SceneRecorder(const std::filesystem::path& run_dir, double period);
  ~SceneRecorder();
  SceneRecorder(const SceneRecorder&) = delete;
  SceneRecorder& operator=(const SceneRecorder&) = delete;

  void set_hull(std::span<const Eigen::Vector3d> vertices_b,
                std::span<const std::array<int, 3>> triangles);
  // Declares a floe shape; ids are the caller's (unique, ≥ 0), declared before first use.
  void add_floe(int id, std::span<const Eigen::Vector2d> polygon_f, double thickness);
  // True when a frame is due at t (the first call is always due), then not again for `period`.
  bool frame_due(double t);
  void begin_frame(double t, const Eigen::Vector3d& p_n, const Eigen::Vector3d& euler);
  void floe(int id, const Eigen::Vector3d& c_n, const Eigen::Quaterniond& q_nf, bool contact);
  void contact(const Eigen::Vector3d& point_n, const Eigen::Vector3d& force_n);
  // The frame's water surface (at most once per frame; runs with waves only): water.csv is
  // created by the first call, so a recording without waves has none. η is written to the
  // millimetre. std::invalid_argument for fewer than 2 rows or columns, a spacing ≤ 0, eta of
  // another size than rows · cols, or other columns than the first grid's.
  void water(const WaterGrid& grid);
  void commit();

 private:
  struct Files;
  AtomicDir dir_;                 // RUN/scene.tmp until commit()
  std::unique_ptr<Files> files_;  // destroyed (temporaries closed) before dir_
  double period_;
  double next_due_ = -1e300;
  double frame_t_ = -1e300;
  double water_t_ = -1e300;  // the frame time of the last water() call
  bool in_frame_ = false;
  bool committed_ = false;
};

// Reads RUN/scene/ (the directory itself is `scene_dir`). With `wanted` times, keeps only the
// frame nearest to each (duplicates merged); empty keeps every frame. water.csv, when present,
// fills the frames' `water`. InputError names the file, line and column at fault.
SceneRecording read_scene(const std::filesystem::path& scene_dir,
                          std::span<const double> wanted = {});

// The times of the recorded frames (reads only hull_poses.csv).
std::vector<double> scene_frame_times(const std::filesystem::path& scene_dir);

}  // namespace iceload::rundir
