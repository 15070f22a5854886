#include "scene/effects.h"

#include <sstream>
#include <vector>

#include "shared/layout.h"
#include "util/error.h"

namespace gt {

namespace {

struct EffectName {
    const char* name;
    bool EffectSet::*flag;
};
const EffectName kEffectNames[] = {
    {"shadows", &EffectSet::shadows},   {"reflection", &EffectSet::reflection},
    {"refraction", &EffectSet::refraction}, {"specular", &EffectSet::specular},
    {"emission", &EffectSet::emission}, {"smooth-normals", &EffectSet::smoothNormals},
    {"textures", &EffectSet::textures},
    {"soft-shadows", &EffectSet::softShadows}, {"multi-sample", &EffectSet::multiSample},
};

}  // namespace

uint32_t EffectSet::bits() const {
    uint32_t b = 0;
    if (reflection) b |= gpu::kFxReflection;
    if (refraction) b |= gpu::kFxRefraction;
    if (specular) b |= gpu::kFxSpecular;
    if (emission) b |= gpu::kFxEmission;
    if (smoothNormals) b |= gpu::kFxSmoothNormals;
    if (textures) b |= gpu::kFxTextures;
    if (softShadows) b |= gpu::kFxSoftShadows;
    if (multiSample) b |= gpu::kFxMultiSample;
    return b;
}

EffectSet EffectSet::fromBits(uint32_t bits, bool shadows, uint32_t maxDepth) {
    EffectSet e;
    e.shadows = shadows;
    e.reflection = (bits & gpu::kFxReflection) != 0;
    e.refraction = (bits & gpu::kFxRefraction) != 0;
    e.specular = (bits & gpu::kFxSpecular) != 0;
    e.emission = (bits & gpu::kFxEmission) != 0;
    e.smoothNormals = (bits & gpu::kFxSmoothNormals) != 0;
    e.textures = (bits & gpu::kFxTextures) != 0;
    e.softShadows = (bits & gpu::kFxSoftShadows) != 0;
    e.multiSample = (bits & gpu::kFxMultiSample) != 0;
    e.maxDepth = (e.reflection || e.refraction) ? maxDepth : 0;
    return e;
}

EffectSet EffectSet::everything() {
    EffectSet e;
    for (const EffectName& n : kEffectNames) e.*n.flag = true;
    e.maxDepth = kDefaultMaxDepth;
    return e;
}

std::string EffectSet::names() const {
    std::string s;
    for (const EffectName& n : kEffectNames) {
        if (!(this->*n.flag)) continue;
        if (!s.empty()) s += ',';
        s += n.name;
    }
    return s.empty() ? "none" : s;
}

EffectSet sceneEffects(const Scene& scene) {
    EffectSet e;
    std::vector<bool> used(scene.materials.size(), false);
    for (uint32_t m : scene.materialIds)
        if (m < used.size()) used[m] = true;
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        if (!used[i]) continue;
        const Material& m = scene.materials[i];
        e.reflection |= m.reflects();
        e.refraction |= m.refracts();
        e.specular |= m.highlights();
        e.emission |= m.emits();
        e.textures |= m.textured() && size_t(m.texture) < scene.textures.size();
    }
    e.textures &= scene.cornerUVs.size() == 3 * scene.triangles.size() && !scene.triangles.empty();
    e.smoothNormals = !scene.cornerNormals.empty() && scene.cornerNormals.size() == 3 * scene.triangles.size();
    // Soft shadows: an area light of the scene's own, or emissive triangles (lights too).
    if (!scene.lightFollowsCamera)
        for (const Light& l : scene.effectiveLights()) e.softShadows |= l.isArea();
    e.softShadows |= e.emission;
    e.maxDepth = (e.reflection || e.refraction) ? kDefaultMaxDepth : 0;
    return e;
}

EffectSet restrictEffects(const EffectSet& scene, const std::string& list) {
    EffectSet keep = scene;
    std::istringstream in(list);
    bool first = true;
    for (std::string name; std::getline(in, name, ',');) {
        if (name == "all") {
            first = false;
            continue;
        }
        const bool off = !name.empty() && name[0] == '-';
        if (off) name.erase(0, 1);
        if (name == "none") {
            for (const EffectName& n : kEffectNames) keep.*n.flag = false;
            first = false;
            continue;
        }
        const EffectName* found = nullptr;
        for (const EffectName& n : kEffectNames)
            if (name == n.name) found = &n;
        if (!found) {
            std::string known;
            for (const EffectName& n : kEffectNames) known += std::string(known.empty() ? "" : ", ") + n.name;
            throw Error("--effects: unknown effect '" + name + "' (known: " + known + ", all, none)");
        }
        if (!off && first) {
            // A plain list names what stays on: start from nothing.
            for (const EffectName& n : kEffectNames) keep.*n.flag = false;
        }
        first = false;
        keep.*found->flag = off ? false : (scene.*found->flag);
    }
    if (!keep.reflection && !keep.refraction) keep.maxDepth = 0;
    return keep;
}

}  // namespace gt
