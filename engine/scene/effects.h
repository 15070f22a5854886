#pragma once
// The effects a scene calls for, derived from its materials and light: the renderer compiles in
// only these (specialization constants, shaders/shared/layout.h kFx*), so a scene without
// mirrors or glass casts no reflection or refraction ray and pays nothing for them.
#include <cstdint>
#include <string>

#include "scene/scene.h"

namespace gt {

struct EffectSet {
    bool shadows = true;        // every scene has a light (its own or the default one)
    bool reflection = false;    // a mirror or glass material
    bool refraction = false;    // a glass material (transmission > 0)
    bool specular = false;      // a Blinn-Phong highlight (specular > 0 and shininess > 0)
    bool emission = false;      // an emissive material
    bool smoothNormals = false; // the scene has shading normals
    bool textures = false;      // a textured material, and texture coordinates to sample it by
    bool softShadows = false;   // an area light, or emissive triangles (sampled as lights)
    bool multiSample = false;   // more than one camera ray per pixel (--spp; no scene calls for it)
    uint32_t maxDepth = 0;      // bounces the materials can use: 0 without mirrors and glass

    // Every effect on (the names --effects knows).
    static EffectSet everything();
    // The kFx* bits (shadows excluded: they have their own switch).
    uint32_t bits() const;
    static EffectSet fromBits(uint32_t bits, bool shadows, uint32_t maxDepth);
    // "shadows,reflection,refraction" ("none" when empty), the order of kEffectNames.
    std::string names() const;
    bool operator==(const EffectSet&) const = default;
};

// Bounces a scene with mirrors or glass gets by default (glass needs two to pass through a
// solid object and one more to see what lies behind it reflected).
inline constexpr uint32_t kDefaultMaxDepth = 5;

EffectSet sceneEffects(const Scene& scene);

// Light samples per hit on an area light by default: a 4x4 grid of strata, enough that the
// penumbra of the Cornell box's lamp shows no banding at 8 bits (each sample a step of 1/16) while
// a frame casts 16 shadow rays per hit, not hundreds. A scene without area lights casts one.
inline constexpr uint32_t kDefaultLightSamples = 16;

// The names --effects takes: shadows, reflection, refraction, specular, emission, smooth-normals,
// textures, soft-shadows, multi-sample.
// Returns the subset of `scene` left on by a comma-separated list of names to keep ("all",
// "none" and names prefixed with '-' to switch one off are accepted too); never turns on what
// the scene does not call for. Throws gt::Error naming an unknown effect.
EffectSet restrictEffects(const EffectSet& scene, const std::string& list);

}  // namespace gt
