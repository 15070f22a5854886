#pragma once
#include <string>
#include <vector>

#include "scene/scene.h"

namespace gt {

// Scenes the project generates itself, selectable by name:
//   cornell        Cornell box from its published measurements (mm), opening toward +Z, lit
//                  by its ceiling lamp (the lamp quad emits, downward); cornell:point lights it with one point
//                  light under the lamp (hard shadows)
//   sphereflake    recursive spheres (tessellated), Haines' SPD style; sphereflake:depth:detail,
//                  detail = the root sphere's icosphere level (default 4)
//   teapot-stadium a dense small object in a huge, sparse room
//   random         seeded random triangles in a unit cube
// Names may carry parameters after a colon, e.g. "random:5000:7" (count, seed),
// "sphereflake:3" (depth).
std::vector<std::string> proceduralSceneNames();
bool isProceduralScene(const std::string& name);
Scene makeProceduralScene(const std::string& name);  // throws gt::Error for unknown names

}  // namespace gt
