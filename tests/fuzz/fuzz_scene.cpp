// The scene recording RUN/scene/ (rundir/scene.hpp), read for the report: the input is its files,
// in the order hull_vertices, hull_triangles, floes, hull_poses, floe_poses and (optional)
// contacts and water, separated by lines "%%". What reads must keep the reader's promises:
// triangles of existing vertices, floe poses of known floes, water grids of rows × cols values.
#include <array>

#include "fuzz_support.hpp"
#include "iceload/rundir/scene.hpp"

namespace {

using namespace iceload;

void check(const rundir::SceneRecording& rec) {
  // the recording's promises
  for (const auto& tri : rec.hull.triangles) {
    for (int v : tri) {
      if (v < 0 || v >= static_cast<int>(rec.hull.vertices.size()))
        fuzz::finding("a triangle of a vertex not in hull_vertices.csv");
    }
  }
  for (const rundir::SceneFrame& f : rec.frames) {
    for (const rundir::FloePose& p : f.floes) {
      if (!rec.floe(p.id)) fuzz::finding("a pose of a floe not in floes.csv");
    }
    const rundir::WaterGrid& g = f.water;
    if (!g.empty() && (g.rows < 2 || g.cols < 2 || !(g.spacing > 0.0) ||
                       g.eta.size() != static_cast<size_t>(g.rows) * static_cast<size_t>(g.cols)))
      fuzz::finding("a water grid not of rows × cols values, spacing apart");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<std::string_view> parts = fuzz::split_parts(fuzz::as_text(data, size));
  const fuzz::ScratchDir dir;
  const std::array<const char*, 7> files{"hull_vertices.csv", "hull_triangles.csv", "floes.csv",
                                         "hull_poses.csv",    "floe_poses.csv",     "contacts.csv",
                                         "water.csv"};
  for (size_t i = 0; i < parts.size() && i < files.size(); ++i)
    dir.write(files[i], parts[i]);
  // every frame, then the frames nearest to a few times
  fuzz::refusal_is_fine([&] { check(rundir::read_scene(dir.path())); });
  const std::array<double, 3> wanted{0.0, 1.5, 1e9};
  fuzz::refusal_is_fine([&] { check(rundir::read_scene(dir.path(), wanted)); });
  return 0;
}
