#pragma once
// Scene files: a small JSON format that places OBJ meshes (and optionally a procedural scene)
// in one scene, with a light and a camera.
//
//   {
//     "procedural": "cornell",                       optional; merged first
//     "meshes": [                                    optional; merged in order
//       { "file": "bunny.obj",                       relative to the JSON file's folder
//         "material": { "name": "clay", "albedo": [0.8, 0.7, 0.6] },   optional: replaces
//                                                    the mesh's own (MTL) materials; more keys:
//                                                    "specular" and "shininess" (Blinn-Phong),
//                                                    "mirror", "transmission", "ior", "filter"
//                                                    (glass, Beer), "emission" and
//                                                    "emission_front_only", "texture" (an
//                                                    image relative to the JSON file; the mesh
//                                                    needs vt) and "uv_scale" (docs/cli.md)
//         "transform": { "scale": 2.0 or [sx, sy, sz], "translate": [x, y, z] } }  optional;
//                                                    p' = p * scale + translate
//     ],
//     "light": [x, y, z],                            optional point light, or instead
//     "lights": [                                    optional; 1 to kMaxSceneLights of
//       { "type": "point", "position": [x, y, z] },
//       { "type": "directional", "direction": [x, y, z] },   where its rays travel
//       { "type": "sphere", "center": [x, y, z], "radius": r },        area light (soft shadows)
//       { "type": "rect", "corner": [x, y, z], "edge1": [..], "edge2": [..] },  area light: the
//                                                    parallelogram corner + a·edge1 + b·edge2,
//                                                    a, b in [0, 1], shining to the side of
//                                                    edge1 x edge2
//       ... each with an optional "intensity" (default 1) ],
//     "camera": { "eye": [..], "target": [..], "up": [0, 1, 0], "fov": 45 }  optional;
//                                                    up and fov (degrees) may be left out
//   }
//
// Every problem is a gt::Error naming the file and where in it: "FILE:LINE:COLUMN: ..." for
// JSON syntax, "FILE: meshes[1].transform.scale: ..." for a value (wrong type, missing or
// unknown key, duplicate key, a number out of its range), and the OBJ loader's own
// "FILE: meshes[0].file: MESH.obj:LINE: ..." for a mesh that does not load.
#include <optional>
#include <string>

#include "scene/camera.h"
#include "scene/scene.h"
#include "shared/layout.h"

namespace gt {

// Limits of the format (each one named in the error that enforces it).
inline constexpr size_t kMaxSceneFileBytes = size_t(16) << 20;  // the JSON text itself
inline constexpr size_t kMaxSceneFileDepth = 32;                // JSON nesting
inline constexpr size_t kMaxSceneMeshes = 4096;                 // entries of "meshes"
inline constexpr size_t kMaxSceneTriangles = size_t(1) << 27;   // all meshes together
inline constexpr double kMaxSceneCoordinate = 1e9;              // |translate|, light, eye, target
inline constexpr size_t kMaxSceneLights = gpu::kMaxLights;     // entries of "lights": all fit a frame
inline constexpr double kMinSceneScale = 1e-6, kMaxSceneScale = 1e6;

struct SceneFile {
    Scene scene;                   // name = the JSON path; hasLight if "light" (or the procedural scene's), lights from "lights"
    std::optional<Camera> camera;  // from "camera", validated (eye != target, up not parallel)
};

// Reads the scene file at `path`. Throws gt::Error as described above.
SceneFile loadSceneFile(const std::string& path);

// The same for JSON text already in memory; `path` names it in messages and relative mesh
// paths are resolved against its folder.
SceneFile parseSceneFile(const std::string& text, const std::string& path);

}  // namespace gt
