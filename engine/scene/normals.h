#pragma once
// Shading normals computed for meshes that bring none (an OBJ without vn, the procedural
// scenes): per corner, the angle-weighted average of the normals of the triangles around its
// vertex whose normal lies within the crease angle of the corner's own triangle. A tessellated
// sphere then shades smooth while a cube's edges (90 degrees) stay sharp. Triangles count as
// neighbours where they share a vertex index (the OBJ's, the generator's), not merely a position.
// The normals are computed once on the host, in double from the local float vertices; the GPU
// holds them packed in a word each (packOctNormal) and the oracle shades with the same packed
// values (shadingNormalAsStored).
#include "scene/scene.h"

namespace gt {

// Neighbouring faces further apart than this keep a crease between them (degrees).
inline constexpr double kCreaseAngleDeg = 60.0;
// Smoothing that moves no corner's normal further than this from its own triangle's normal is
// not kept (degrees): a mesh of nearly flat faces (quads split into two triangles slightly out of
// plane, a room of measured walls) then shades flat at no cost. Within 0.1 degrees the cosine
// term changes by at most sin(0.1°) = 0.0017, under half a level of 8-bit colour.
inline constexpr double kFlatWithinDeg = 0.1;
// A vertex shared by more triangles than this (a fan's apex) gives its corners their own
// triangle's normal: the crease test is quadratic in the count.
inline constexpr uint32_t kMaxSmoothValence = 256;

// Sets scene.cornerNormals (three per triangle) where the scene has none and smoothing turns
// some corner's normal by more than kFlatWithinDeg; a mesh of flat or nearly flat faces keeps
// none (and costs no smooth-normal pass).
// Degenerate triangles get a zero normal, which the shading replaces by the geometric one.
// Returns whether it set them.
bool computeCornerNormals(Scene& scene, double creaseDeg = kCreaseAngleDeg);

// A shading normal packed for the GPU (shared/layout.h unpackOctNormal): the nearest of the
// octahedral fixed-point codes; gpu::kZeroNormal for a zero or non-finite vector.
uint32_t packOctNormal(const glm::vec3& n);
// n as the shader decodes it (shading.glsl cornerNormal): unpackOctNormal(packOctNormal(n)),
// normalized; 0 for kZeroNormal.
glm::vec3 shadingNormalAsStored(const glm::vec3& n);

}  // namespace gt
