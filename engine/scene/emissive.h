#pragma once
// Emissive triangles as lights: the list the renderer uploads (kBindingLightTris) and the oracle
// samples, built once on the host, so both choose the same triangle for the same random number.
#include <vector>

#include "scene/scene.h"
#include "shared/layout.h"

namespace gt {

// Every triangle of positive area whose (used) material emits, in triangle order, with its
// area-weighted selection range over 2^24 (shared/layout.h LightTri; the last range ends at
// 2^24) and area / probability in float. Areas are of the local (float) vertices. Empty where
// nothing emits.
std::vector<gpu::LightTri> emissiveTriangles(const Scene& scene);

}  // namespace gt
