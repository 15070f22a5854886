#pragma once
// Diffuse textures: decoding an image file into a gt::Texture, and the bilinear, wrapping
// sample of one in double precision (the oracle's; shaders/shading.glsl textureAlbedo computes
// the same in float from the same texels).
//
// Sampling, both sides alike: texture coordinates wrap (repeat), u' = u − floor(u) and
// v' = v − floor(v); the texel grid is sampled at x = u'·W − ½, y = (1 − v')·H − ½ (v up, row 0
// at the top), between the four texels around (x, y), column and row indices taken modulo W and
// H; each texel channel decoded to (c / 255)^kTexelGamma (shared/layout.h) before the weights.
#include <cstdint>
#include <string>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace gt {

// The largest texture side accepted (texels), and the most texels a scene's textures may hold
// together (the GPU's texel indices are 32-bit; this keeps the buffer under 1 GiB).
inline constexpr uint32_t kMaxTextureSide = 16384;
inline constexpr uint64_t kMaxSceneTexels = uint64_t(1) << 28;

// Reads an image that stb_image decodes (PNG, JPEG, TGA, BMP, ...) as RGBA8. Throws gt::Error
// "PATH: cannot read texture (why)".
Texture loadTexture(const std::string& path);

// Texel (x, y) of t decoded to linear reflectance, per channel (c / 255)^kTexelGamma.
glm::dvec3 texelColor(const Texture& t, uint32_t x, uint32_t y);

// The bilinear sample of t at texture coordinates uv, wrapping (see above). t must not be empty.
glm::dvec3 sampleTexture(const Texture& t, const glm::dvec2& uv);

}  // namespace gt
