#pragma once
// Scene: triangles (indexed, in file order), per-triangle material, one point light.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "util/bounds.h"

namespace gt {

struct Material {
    std::string name = "default";
    glm::vec3 albedo{0.8f};
    // Beyond Lambert (all off by default, so a diffuse material costs nothing more). From MTL:
    // Ks, Ns, illum 3 (mirror = Ks), illum 4/6/7 or d < 1 (transmission), Ni, Tf, Ke; from scene
    // files the keys of the same names (engine/scene/scene_file.h).
    glm::vec3 specular{0.0f};     // Blinn-Phong highlight colour (Ks)
    float shininess = 0.0f;       // Blinn-Phong exponent (Ns); the highlight is on when > 0 and specular > 0
    glm::vec3 mirror{0.0f};       // mirror reflectance per channel (0: none)
    float transmission = 0.0f;    // fraction refracted (glass: 1), reflected part from Fresnel (Schlick)
    float ior = 1.5f;             // index of refraction (Ni), used where transmission > 0
    glm::vec3 filter{1.0f};       // Tf: transmittance per unit distance inside (Beer), 1 = clear
    glm::vec3 emission{0.0f};     // Ke: emitted radiance, added where a ray hits the surface
    bool reflects() const { return mirror.x > 0.0f || mirror.y > 0.0f || mirror.z > 0.0f || transmission > 0.0f; }
    bool refracts() const { return transmission > 0.0f; }
    bool highlights() const { return shininess > 0.0f && (specular.x > 0.0f || specular.y > 0.0f || specular.z > 0.0f); }
    bool emits() const { return emission.x > 0.0f || emission.y > 0.0f || emission.z > 0.0f; }
};

struct Scene {
    std::string name;                    // scene name or file path
    std::vector<glm::vec3> vertices;
    std::vector<glm::uvec3> triangles;   // indices into vertices; triangle i = i-th in file order
    std::vector<uint32_t> materialIds;   // per triangle, index into materials (same size as triangles)
    std::vector<Material> materials;     // at least one
    bool hasLight = false;               // false: use defaultLight()
    glm::vec3 light{0.0f};               // point light position

    size_t triangleCount() const { return triangles.size(); }
    Bounds bounds() const;               // over the vertices that triangles use
    glm::vec3 lightPosition() const;     // light if hasLight, else defaultLight()
    // Above and in front of the box: centre + (0, ext.y/2 + s/2, ext.z/2 + s/2), s = largest
    // extent, so that what the default camera (+Z) sees is lit.
    glm::vec3 defaultLight() const;
    // Optional shading normals, three per triangle (the corners in triangle order), from an OBJ's
    // vn or computed for smooth meshes; empty: the geometric normal shades. The geometric normal
    // always decides ray offsets and sidedness.
    std::vector<glm::vec3> cornerNormals;
    void addTriangle(glm::vec3 a, glm::vec3 b, glm::vec3 c, uint32_t material);
};

}  // namespace gt
