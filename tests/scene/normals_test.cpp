// Packed shading normals (shared/layout.h unpackOctNormal, scene/normals.h packOctNormal): what
// the GPU holds of a normal is within 1e-4 rad of it, in every octant and on the axes, and a
// corner without a normal stays without one.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "scene/normals.h"
#include "shared/layout.h"

namespace gt::test {
namespace {

double angleBetween(glm::dvec3 a, glm::dvec3 b) {
    return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0));
}

TEST(PackedNormals, WithinATenThousandthOfARadian) {
    std::mt19937 rng(5);
    std::normal_distribution<float> g;
    double worst = 0.0;
    for (int i = 0; i < 200000; ++i) {
        const glm::vec3 n(g(rng), g(rng), g(rng));
        if (glm::length(n) < 1e-3f) continue;
        worst = std::max(worst, angleBetween(glm::dvec3(n), glm::dvec3(shadingNormalAsStored(n))));
    }
    EXPECT_LT(worst, 1e-4);
    for (int axis = 0; axis < 3; ++axis)
        for (float sign : {1.0f, -1.0f}) {
            glm::vec3 n(0.0f);
            n[axis] = sign * 3.0f;  // any length: the code is of the direction
            EXPECT_LT(angleBetween(glm::dvec3(n), glm::dvec3(shadingNormalAsStored(n))), 1e-4) << axis << " " << sign;
        }
    // The seams of the folded half: z = 0 and the diagonals below it.
    for (const glm::vec3 n : {glm::vec3(1, 1, 0), glm::vec3(-1, 1, 0), glm::vec3(1, -1, -1e-7f), glm::vec3(-1, -1, -1)})
        EXPECT_LT(angleBetween(glm::dvec3(n), glm::dvec3(shadingNormalAsStored(n))), 1e-4);
}

TEST(PackedNormals, NoNormalStaysNone) {
    EXPECT_EQ(packOctNormal(glm::vec3(0.0f)), gpu::kZeroNormal);
    EXPECT_EQ(packOctNormal(glm::vec3(NAN, 0.0f, 1.0f)), gpu::kZeroNormal);
    EXPECT_EQ(packOctNormal(glm::vec3(INFINITY, 0.0f, 0.0f)), gpu::kZeroNormal);
    EXPECT_EQ(gpu::unpackOctNormal(gpu::kZeroNormal), glm::vec3(0.0f));
    EXPECT_NE(packOctNormal(glm::vec3(0.0f, 0.0f, 1e-30f)), gpu::kZeroNormal);
}

}  // namespace
}  // namespace gt::test
