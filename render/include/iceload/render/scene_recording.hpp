// Forwarding header: the scene recording's format (RUN/scene/) belongs to the run-directory module
// (iceload/rundir/scene.hpp); render reads it from there under its old names.
#pragma once

#include "iceload/estimator/geometry.hpp"  // Vec3, Vec2: what render code used through it
#include "iceload/rundir/scene.hpp"

namespace iceload::render {

using rundir::ContactForce;
using rundir::FloePose;
using rundir::FloeShape;
using rundir::Mesh;
using rundir::read_scene;
using rundir::scene_frame_times;
using rundir::SceneFrame;
using rundir::SceneRecorder;
using rundir::SceneRecording;
using rundir::WaterGrid;

}  // namespace iceload::render
