#pragma once
// Camera paths: a recorded fly-through, replayed one frame per line so that a replay traces
// the same views on any machine and can be timed (docs/view.md).
//
// The file is text, one frame per line, '#' starts a comment, blank lines are skipped:
//
//   # gridtrace camera path: t eye.xyz target.xyz up.xyz fov
//   0.000000 0 1 3.5 0 1 0 0 1 0 45
//
// t is the time in seconds since the recording started (kept for information; a replay draws
// one frame per line), then the camera as `render` takes it: eye, target, up, vertical fov in
// degrees. Every number must be finite, fov in (0, 180), eye and target distinct, up not along
// the view. Errors name the file and line.
#include <string>
#include <vector>

#include "scene/camera.h"

namespace gt::app {

struct PathFrame {
    double t = 0;
    Camera camera;
};

// Parses a path file; gt::Error "FILE:LINE: problem" (or "FILE: problem").
std::vector<PathFrame> loadCameraPath(const std::string& path);
std::vector<PathFrame> parseCameraPath(const std::string& text, const std::string& name);
// The file's text for these frames (full precision), and writing it (atomically).
std::string formatCameraPath(const std::vector<PathFrame>& frames);
void saveCameraPath(const std::string& path, const std::vector<PathFrame>& frames);

}  // namespace gt::app
