#include "render/gpu_scene.h"

#include <cstring>

#include "shared/layout.h"

namespace gt {

GpuScene::GpuScene(const vk::Context& ctx, const Scene& scene) {
    // Triangles as three vec4 each, v0.w carrying the material id bits.
    numTriangles_ = uint32_t(scene.triangles.size());
    light_ = scene.lightPosition();
    origin_ = scene.origin;
    bounds_ = scene.bounds();
    packed_.resize(3 * size_t(numTriangles_));
    for (uint32_t i = 0; i < numTriangles_; ++i) {
        const glm::uvec3 t = scene.triangles[i];
        uint32_t mat = i < scene.materialIds.size() ? scene.materialIds[i] : 0;
        if (mat >= scene.materials.size()) mat = 0;
        float matBits;
        std::memcpy(&matBits, &mat, 4);
        packed_[3 * i + 0] = glm::vec4(scene.vertices[t.x], matBits);
        packed_[3 * i + 1] = glm::vec4(scene.vertices[t.y], 0.0f);
        packed_[3 * i + 2] = glm::vec4(scene.vertices[t.z], 0.0f);
    }
    triangles_ = vk::createStorageBuffer(ctx, packed_.data(), packed_.size() * sizeof(glm::vec4), "triangles");

    // Materials: albedo per material (a default one when the scene has none).
    std::vector<gpu::Material> mats;
    for (const Material& m : scene.materials) mats.push_back({glm::vec4(m.albedo, 1.0f)});
    if (mats.empty()) mats.push_back({glm::vec4(0.8f)});
    materials_ = vk::createStorageBuffer(ctx, mats.data(), mats.size() * sizeof(gpu::Material), "materials");
}

}  // namespace gt
