#pragma once
// The scene on the GPU: its triangles (three vec4 each, v0.w carrying the material id bits) and
// materials, uploaded once. Grids are separate objects (render/gpu_grid.h) built over it, so
// several can stay resident over one uploaded scene.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "scene/effects.h"
#include "scene/scene.h"
#include "util/bounds.h"
#include "vk/buffer.h"
#include "vk/context.h"

namespace gt {

class GpuScene {
public:
    GpuScene(const vk::Context& ctx, const Scene& scene);
    GpuScene(const GpuScene&) = delete;
    GpuScene& operator=(const GpuScene&) = delete;

    uint32_t triangleCount() const { return numTriangles_; }
    // The scene's point light and the origin of its local frame, in world coordinates (double):
    // the renderer moves the camera and the light into the local frame, where the vertices are.
    glm::dvec3 light() const { return light_; }
    // Every light of the scene (Scene::effectiveLights), world.
    const std::vector<Light>& lights() const { return lights_; }
    // Scene::lightFollowsCamera: each frame is lit from cameraLight(camera) with the sky term.
    bool lightFollowsCamera() const { return followsCamera_; }
    glm::dvec3 origin() const { return origin_; }
    const Bounds& bounds() const { return bounds_; }  // world
    const vk::Buffer& triangles() const { return triangles_; }
    // vec4s per chunk of the triangles = 2^triChunkShift() (kSpecTriChunkShift; 0 = bound whole).
    uint32_t triChunkShift() const { return triChunkShift_; }
    const vk::Buffer& materials() const { return materials_; }
    const vk::Buffer& cornerNormals() const { return normals_; }  // kBindingNormals (one dummy vec4 without)
    const vk::Buffer& texCoords() const { return texCoords_; }     // kBindingTexCoords (one dummy vec2 without)
    const vk::Buffer& texels() const { return texels_; }           // kBindingTexels (one dummy word without)
    // kBindingLightTris: the emissive triangles sampled as lights (scene/emissive.h; one dummy
    // entry without), and how many there are.
    const vk::Buffer& lightTriangles() const { return lightTris_; }
    uint32_t lightTriangleCount() const { return numLightTris_; }
    // What the scene's materials and light call for (scene/effects.h).
    const EffectSet& effects() const { return effects_; }
    // The uploaded triangle array, kept on the host: each grid makes its references' inline
    // copies from it.
    const std::vector<glm::vec4>& packedTriangles() const { return packed_; }
    uint64_t bytes() const {
        return triangles_.size + materials_.size + normals_.size + texCoords_.size + texels_.size + lightTris_.size;
    }

private:
    // The constructor's steps, one buffer (or a pair) each.
    void uploadTriangles(const vk::Context& ctx, const Scene& scene);
    std::vector<uint32_t> uploadTextures(const vk::Context& ctx, const Scene& scene);  // first texel per texture
    void uploadMaterials(const vk::Context& ctx, const Scene& scene, const std::vector<uint32_t>& texelStart);
    void uploadCornerData(const vk::Context& ctx, const Scene& scene);

    uint32_t numTriangles_ = 0, numLightTris_ = 0, triChunkShift_ = 0;
    glm::dvec3 light_{0}, origin_{0};
    std::vector<Light> lights_;
    bool followsCamera_ = false;
    Bounds bounds_;
    EffectSet effects_;
    std::vector<glm::vec4> packed_;
    vk::Buffer triangles_, materials_, normals_, texCoords_, texels_, lightTris_;
};

}  // namespace gt
