#include "view/camera_path.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "util/error.h"
#include "util/io.h"

namespace gt::app {

std::vector<PathFrame> loadCameraPath(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot be read");
    std::ostringstream text;
    text << in.rdbuf();
    return parseCameraPath(text.str(), path);
}

std::vector<PathFrame> parseCameraPath(const std::string& text, const std::string& name) {
    std::vector<PathFrame> frames;
    std::istringstream lines(text);
    std::string line;
    for (int lineNo = 1; std::getline(lines, line); ++lineNo) {
        const std::string where = name + ":" + std::to_string(lineNo) + ": ";
        if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        // Eleven numbers, read as strtod does (so "nan" and "inf" are seen and refused below).
        std::istringstream words(line);
        std::vector<double> v;
        std::string word;
        while (words >> word) {
            char* end = nullptr;
            const double x = std::strtod(word.c_str(), &end);
            if (end != word.c_str() + word.size()) throw Error(where + "'" + word + "' is not a number");
            if (!std::isfinite(x)) throw Error(where + "'" + word + "' is not a finite number");
            v.push_back(x);
        }
        if (v.size() != 11)
            throw Error(where + "expected 11 numbers (t eye.xyz target.xyz up.xyz fov), got " + std::to_string(v.size()));
        PathFrame f;
        f.t = v[0];
        f.camera.eye = {v[1], v[2], v[3]};
        f.camera.target = {v[4], v[5], v[6]};
        f.camera.up = {v[7], v[8], v[9]};
        f.camera.fovDeg = v[10];
        if (!(f.camera.fovDeg > 0.0 && f.camera.fovDeg < 180.0))
            throw Error(where + "fov must be in (0, 180), got " + word);
        const glm::dvec3 dir = f.camera.target - f.camera.eye;
        if (glm::length(dir) == 0.0) throw Error(where + "eye and target must differ");
        if (glm::length(f.camera.up) == 0.0 || glm::length(glm::cross(glm::normalize(dir), glm::normalize(f.camera.up))) < 1e-9)
            throw Error(where + "up must not be zero or along the view direction");
        frames.push_back(f);
    }
    if (frames.empty()) throw Error(name + ": no frames (one line per frame: t eye.xyz target.xyz up.xyz fov)");
    return frames;
}

std::string formatCameraPath(const std::vector<PathFrame>& frames) {
    std::string out = "# gridtrace camera path: t eye.xyz target.xyz up.xyz fov (one frame per line)\n";
    char buf[512];
    for (const PathFrame& f : frames) {
        const Camera& c = f.camera;
        std::snprintf(buf, sizeof buf, "%.6f %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", f.t, c.eye.x,
                      c.eye.y, c.eye.z, c.target.x, c.target.y, c.target.z, c.up.x, c.up.y, c.up.z, c.fovDeg);
        out += buf;
    }
    return out;
}

void saveCameraPath(const std::string& path, const std::vector<PathFrame>& frames) {
    const std::string text = formatCameraPath(frames);
    writeFileAtomic(path, text.data(), text.size());
}

}  // namespace gt::app
