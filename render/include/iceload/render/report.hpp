// The HTML report of a run: RUN/report/index.html with its images beside it (plots/, scene/,
// frames/), written into RUN/report.tmp/ and renamed into place, so bad input leaves no
// half-written report.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace iceload::render {

struct ReportOptions {
  bool animate = false;    // also render every recorded scene frame (and a video with ffmpeg)
  int scene_width = 1280;  // px, key-moment scene images
  int scene_height = 720;
  int frame_width = 960;  // px, animation frames
  int frame_height = 540;
  int plot_width = 1400;                        // px
  std::function<void(const std::string&)> log;  // progress lines; may be empty
};

struct ReportSummary {
  std::filesystem::path index;  // RUN/report/index.html
  int plots = 0, scenes = 0, frames = 0;
  bool video = false;
  long degraded_rows = 0;  // estimate rows with quality ≠ 0, shaded in the plots
};

ReportSummary write_report(const std::filesystem::path& run_dir, const ReportOptions& options = {});

}  // namespace iceload::render
