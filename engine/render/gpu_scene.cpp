#include "render/gpu_scene.h"

#include <cstring>

#include "render/trace_layout.h"
#include "scene/texture.h"
#include "scene/emissive.h"
#include "scene/normals.h"
#include "shared/layout.h"
#include "util/error.h"

namespace gt {

GpuScene::GpuScene(const vk::Context& ctx, const Scene& scene) {
    numTriangles_ = uint32_t(scene.triangles.size());
    light_ = scene.lightPosition();
    lights_ = scene.effectiveLights();
    followsCamera_ = scene.lightFollowsCamera;
    if (lights_.size() > gpu::kMaxLights) lights_.resize(gpu::kMaxLights);
    for (const Light& l : lights_)
        if (!l.directional) {
            light_ = l.centre();  // the baseline kernel's point light
            break;
        }
    origin_ = scene.origin;
    bounds_ = scene.bounds();
    effects_ = sceneEffects(scene);
    uploadTriangles(ctx, scene);
    const std::vector<uint32_t> texelStart = uploadTextures(ctx, scene);
    uploadMaterials(ctx, scene, texelStart);
    uploadCornerData(ctx, scene);
    // Emissive triangles as lights, where the scene has them (soft shadows then sample them).
    std::vector<gpu::LightTri> lightTris = emissiveTriangles(scene);
    numLightTris_ = uint32_t(lightTris.size());
    if (lightTris.empty()) lightTris.push_back(gpu::LightTri{});
    lightTris_ = vk::createStorageBuffer(ctx, lightTris.data(), lightTris.size() * sizeof(gpu::LightTri),
                                         "emissive triangles");
}

// Triangles as three vec4 each, v0.w carrying the material id bits.
void GpuScene::uploadTriangles(const vk::Context& ctx, const Scene& scene) {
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
    // Bound whole where one descriptor holds it, else in chunks (kBindingTriChunks, layout.h).
    triChunkShift_ = chunkShift(packed_.size(), sizeof(glm::vec4), gpu::kTriChunkSlots, ctx.limits().maxStorageBufferRange,
                                ctx.limits().minStorageBufferOffsetAlignment, scene.name + ": triangles", "use a smaller scene");
    triangles_ = vk::createStorageBuffer(ctx, packed_.data(), packed_.size() * sizeof(glm::vec4), "triangles",
                                         triChunkShift_ != 0);
}

// Textures (kFxTextures only): every texture's texels one after another, each material's texture
// placed by its first texel (returned per texture) and size; one dummy word for a scene without.
std::vector<uint32_t> GpuScene::uploadTextures(const vk::Context& ctx, const Scene& scene) {
    std::vector<uint32_t> texels(1, 0u), texelStart;
    if (effects_.textures) {
        texels.clear();
        for (const Texture& t : scene.textures) {
            texelStart.push_back(uint32_t(texels.size()));
            if (texels.size() + t.texels.size() > kMaxSceneTexels)
                throw Error(scene.name + ": the textures hold more than " + std::to_string(kMaxSceneTexels) +
                            " texels together");
            texels.insert(texels.end(), t.texels.begin(), t.texels.end());
        }
        if (texels.empty()) texels.push_back(0u);
    }
    texels_ = vk::createStorageBuffer(ctx, texels.data(), texels.size() * sizeof(uint32_t), "texels");
    return texelStart;
}

// Materials: the shared/layout.h Material per material (a default one when the scene has none).
void GpuScene::uploadMaterials(const vk::Context& ctx, const Scene& scene, const std::vector<uint32_t>& texelStart) {
    std::vector<gpu::Material> mats;
    for (const Material& m : scene.materials) {
        gpu::Material g{};
        g.albedo = glm::vec4(m.albedo, 1.0f);
        g.specular = glm::vec4(m.specular, m.shininess);
        g.mirror = glm::vec4(m.mirror, m.transmission);
        g.absorb = glm::vec4(m.filter, m.ior);
        g.emission = glm::vec4(m.emission, m.emitsFrontOnly ? gpu::kEmitFrontOnly : gpu::kEmitBothSides);
        g.texInfo = glm::uvec4(gpu::kNoTexture, 0u, 0u, 0u);
        if (effects_.textures && m.textured() && size_t(m.texture) < scene.textures.size()) {
            const Texture& t = scene.textures[size_t(m.texture)];
            g.texInfo = glm::uvec4(texelStart[size_t(m.texture)], t.width, t.height, 0u);
        }
        mats.push_back(g);
    }
    if (mats.empty()) {
        gpu::Material g{};
        g.albedo = glm::vec4(0.8f);
        g.absorb = glm::vec4(1.0f, 1.0f, 1.0f, 1.5f);
        g.texInfo = glm::uvec4(gpu::kNoTexture, 0u, 0u, 0u);
        mats.push_back(g);
    }
    materials_ = vk::createStorageBuffer(ctx, mats.data(), mats.size() * sizeof(gpu::Material), "materials");
}

// Per corner: shading normals where the scene has them (its effect set then has smooth normals),
// texture coordinates where a material is textured; one dummy entry each without.
void GpuScene::uploadCornerData(const vk::Context& ctx, const Scene& scene) {
    std::vector<uint32_t> normals(1, gpu::kZeroNormal);
    if (effects_.smoothNormals) {
        normals.resize(3 * size_t(numTriangles_));
        for (size_t i = 0; i < normals.size(); ++i) normals[i] = packOctNormal(scene.cornerNormals[i]);
    }
    normals_ = vk::createStorageBuffer(ctx, normals.data(), normals.size() * sizeof(uint32_t), "corner normals");
    std::vector<glm::vec2> uvs(1, glm::vec2(0.0f));
    if (effects_.textures) uvs = scene.cornerUVs;
    texCoords_ = vk::createStorageBuffer(ctx, uvs.data(), uvs.size() * sizeof(glm::vec2), "corner texture coordinates");
}

}  // namespace gt
