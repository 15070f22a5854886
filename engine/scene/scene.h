#pragma once
// Scene: triangles (indexed, in file order), per-triangle material, one point light.
//
// Frames. A scene has two: world (the coordinates of OBJ files, scene-file transforms, cameras
// and lights) and local = world − origin. The vertices are stored local, in float: every
// vertex is world − origin computed in double and rounded to float once. Everything that works
// on the vertices works in the local frame: both grid builds, their CPU walks, the oracle
// (traceBruteForce) and the GPU. The origin is a float-representable point near the centre of
// the scene's box (chooseLocalOrigin), so local coordinates stay of the order of the scene's
// extent even when the scene lies far from the world's origin (georeferenced CAD, GIS and scan
// data at 10^5..10^6, where a float's spacing is 0.008..0.06), and cells and sub-voxels of the
// grids can be as fine as the geometry needs.
//
// What is in which frame:
//   local: vertices, localBounds(), every ray handed to traceBruteForce, the CPU walks and the
//          grids (their boxes are local), addTriangle's arguments;
//   world: origin, light, lightPosition(), defaultLight(), worldBounds(), bounds(), and every
//          Camera (Camera::defaultFor(worldBounds()) frames the scene; bounds() is the same box
//          rounded outward to float, a few float steps off far from the origin). A camera or light goes
//          into the local frame by subtracting origin in double, where it is used: the
//          renderer (eye and light of each frame) and renderBruteForce.
// t along a ray is the same in both frames, so hit distances (--dump-hits) mean the same.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "util/bounds.h"

namespace gt {

struct Material {
    std::string name = "default";
    glm::vec3 albedo{0.8f};
};

// The origin of the local frame for a scene whose box (in world coordinates) is `worldBox`:
// per axis 0 where the box already lies near the world's origin (|centre| at most the box's
// largest extent: moving it would gain less than two bits and would change the vertices of
// every scene built near the origin), else the box centre rounded to float. 0 for an empty box.
glm::dvec3 chooseLocalOrigin(const Boundsd& worldBox);

struct Scene {
    std::string name;                    // scene name or file path
    glm::dvec3 origin{0.0};              // world position of local 0
    std::vector<glm::vec3> vertices;     // local: world − origin, rounded to float once
    std::vector<glm::uvec3> triangles;   // indices into vertices; triangle i = i-th in file order
    std::vector<uint32_t> materialIds;   // per triangle, index into materials (same size as triangles)
    std::vector<Material> materials;     // at least one
    bool hasLight = false;               // false: use defaultLight()
    glm::dvec3 light{0.0};               // point light position, world

    size_t triangleCount() const { return triangles.size(); }
    Bounds localBounds() const;          // over the vertices that triangles use, local
    Boundsd worldBounds() const;         // localBounds() + origin, in double
    Bounds bounds() const;               // worldBounds() rounded outward to float (for cameras)
    glm::dvec3 lightPosition() const;    // light if hasLight, else defaultLight(); world
    // Above and in front of the box: centre + (0, ext.y/2 + s/2, ext.z/2 + s/2), s = largest
    // extent, so that what the default camera (+Z) sees is lit. World (computed in the local
    // frame in float, then moved by origin).
    glm::dvec3 defaultLight() const;
    glm::dvec3 toWorld(const glm::vec3& local) const { return origin + glm::dvec3(local); }
    glm::dvec3 toLocal(const glm::dvec3& world) const { return world - origin; }
    void addTriangle(glm::vec3 a, glm::vec3 b, glm::vec3 c, uint32_t material);  // local coordinates

    // Sets the vertices from world positions: origin = chooseLocalOrigin of the box of those
    // the triangles use (of all of them if there are no triangles yet), each vertex world −
    // origin in double rounded to float. Set the triangles first.
    void setWorldVertices(const std::vector<glm::dvec3>& world);
    // Moves the local frame to origin o: each vertex becomes float((origin − o) + vertex),
    // computed in double; exact when the vertices' world positions and o are floats of about the
    // same magnitude (their difference then fits a float).
    void setOrigin(const glm::dvec3& o);
    // setOrigin(chooseLocalOrigin(worldBounds())), for scenes built from world coordinates with
    // addTriangle. Returns whether the origin moved.
    bool recentre();
};

}  // namespace gt
