// embree_peer: Embree 3's single-ray tracer on the same scenes, cameras and cores as gridtrace's
// lavapipe benchmark, so that the ratio of the two is measured in one sitting on one machine
// state (the two cores' speed drifts by a third between hours as other work shares the host).
// What it measures follows ../shared/PEERS.md: the BVH built at high quality, one
// rtcIntersect1 per pixel centre (the camera model of `render`, gt::Camera), the rows split
// over the threads, Mrays/s = pixels / frame time, the median of the timed frames after one
// warm-up. Built only where libembree-dev is installed (app/CMakeLists.txt); the project does not
// depend on it.
//
//   embree_peer [--threads N] [--frames N] [--res WxH] [--fov DEG] --eye x,y,z --target x,y,z SCENE.obj
#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "scene/camera.h"
#include "scene/obj_loader.h"
#include "scene/procedural.h"
#include "util/error.h"

namespace {

glm::dvec3 parseVec3(const std::string& s) {
    glm::dvec3 v;
    if (std::sscanf(s.c_str(), "%lf,%lf,%lf", &v.x, &v.y, &v.z) != 3) throw gt::Error("expected x,y,z, got '" + s + "'");
    return v;
}

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
    try {
        unsigned threads = 2, frames = 5, w = 512, h = 512;
        gt::Camera cam;
        bool eyeGiven = false, targetGiven = false;
        std::string path;
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            auto next = [&]() -> std::string {
                if (i + 1 >= argc) throw gt::Error(a + " needs a value");
                return argv[++i];
            };
            if (a == "--threads") threads = unsigned(std::stoul(next()));
            else if (a == "--frames") frames = unsigned(std::stoul(next()));
            else if (a == "--res") {
                if (std::sscanf(next().c_str(), "%ux%u", &w, &h) != 2 || !w || !h) throw gt::Error("--res: expected WxH");
            } else if (a == "--fov") cam.fovDeg = std::stod(next());
            else if (a == "--eye") cam.eye = parseVec3(next()), eyeGiven = true;
            else if (a == "--target") cam.target = parseVec3(next()), targetGiven = true;
            else if (!a.empty() && a[0] == '-') throw gt::Error("unknown option " + a);
            else path = a;
        }
        if (path.empty()) throw gt::Error("usage: embree_peer [--threads N] [--frames N] [--res WxH] [--fov DEG] [--eye x,y,z --target x,y,z] SCENE.obj|PROCEDURAL");
        const gt::Scene scene = gt::isProceduralScene(path) ? gt::makeProceduralScene(path) : gt::loadObj(path);
        if (!eyeGiven || !targetGiven) {
            const double fov = cam.fovDeg;
            cam = gt::Camera::defaultFor(scene.worldBounds(), w, h, fov);
        }
        // The camera in the scene's local frame (the vertices are local).
        cam.eye -= scene.origin;
        cam.target -= scene.origin;

        RTCDevice device = rtcNewDevice(("threads=" + std::to_string(threads)).c_str());
        if (!device) throw gt::Error("rtcNewDevice failed");
        const auto tb = std::chrono::steady_clock::now();
        RTCScene rs = rtcNewScene(device);
        rtcSetSceneBuildQuality(rs, RTC_BUILD_QUALITY_HIGH);
        RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                3 * sizeof(float), scene.vertices.size()));
        for (size_t i = 0; i < scene.vertices.size(); ++i)
            for (int k = 0; k < 3; ++k) vb[3 * i + k] = scene.vertices[i][k];
        auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(unsigned), scene.triangles.size()));
        for (size_t i = 0; i < scene.triangles.size(); ++i)
            for (int k = 0; k < 3; ++k) ib[3 * i + k] = scene.triangles[i][k];
        rtcCommitGeometry(geom);
        rtcAttachGeometry(rs, geom);
        rtcReleaseGeometry(geom);
        rtcCommitScene(rs);
        const double buildMs = msSince(tb);

        // Directions in float, as the shader makes them (the camera model of gt::Camera).
        const gt::Camera::Basis basis = cam.basis(w, h);
        const glm::vec3 bf(basis.f), br(basis.r), bu(basis.u);
        std::vector<uint32_t> prim(size_t(w) * h);
        auto trace = [&](unsigned part) {
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            for (uint32_t y = part; y < h; y += threads)
                for (uint32_t x = 0; x < w; ++x) {
                    const float sx = 2.0f * (float(x) + 0.5f) / float(w) - 1.0f;
                    const float sy = 1.0f - 2.0f * (float(y) + 0.5f) / float(h);
                    const glm::vec3 d = glm::normalize(bf + sx * br + sy * bu);
                    RTCRayHit rh{};
                    rh.ray.org_x = float(cam.eye.x), rh.ray.org_y = float(cam.eye.y), rh.ray.org_z = float(cam.eye.z);
                    rh.ray.dir_x = float(d.x), rh.ray.dir_y = float(d.y), rh.ray.dir_z = float(d.z);
                    rh.ray.tnear = 0.0f;
                    rh.ray.tfar = std::numeric_limits<float>::infinity();
                    rh.ray.mask = ~0u;
                    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                    rtcIntersect1(rs, &ctx, &rh);
                    prim[size_t(y) * w + x] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? ~0u : rh.hit.primID;
                }
        };
        auto frame = [&] {
            const auto t0 = std::chrono::steady_clock::now();
            std::vector<std::thread> pool;
            for (unsigned p = 0; p < threads; ++p) pool.emplace_back(trace, p);
            for (std::thread& t : pool) t.join();
            return msSince(t0);
        };
        frame();  // warm-up
        std::vector<double> ms;
        for (unsigned f = 0; f < frames; ++f) ms.push_back(frame());
        std::sort(ms.begin(), ms.end());
        const double median = ms[ms.size() / 2];
        size_t hits = 0;
        for (uint32_t p : prim) hits += p != ~0u;
        std::printf("embree=%d.%d.%d scene=%s tris=%zu res=%ux%u threads=%u build_ms=%.2f frame_ms=%.3f mrays=%.2f hits=%.3f\n",
                    RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH, path.c_str(), scene.triangles.size(), w, h,
                    threads, buildMs, median, double(w) * h / (median * 1000.0), double(hits) / double(prim.size()));
        rtcReleaseScene(rs);
        rtcReleaseDevice(device);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "embree_peer: error: %s\n", e.what());
        return 1;
    }
}
