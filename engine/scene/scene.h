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

#include "scene/camera.h"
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
    // Emission to both sides of a triangle (MTL has no sidedness; Ke lamps are modelled either
    // way round), or only to its front, the side cross(b - a, c - a) points to (a ceiling lamp
    // just under the ceiling: no light, and no noise, above it).
    bool emitsFrontOnly = false;
    // Diffuse texture (MTL map_Kd, scene-file "texture"): index into Scene::textures, -1 for none.
    // Where set (and the scene has texture coordinates) its bilinear sample replaces albedo.
    int32_t texture = -1;
    bool reflects() const { return mirror.x > 0.0f || mirror.y > 0.0f || mirror.z > 0.0f || transmission > 0.0f; }
    bool refracts() const { return transmission > 0.0f; }
    bool highlights() const { return shininess > 0.0f && (specular.x > 0.0f || specular.y > 0.0f || specular.z > 0.0f); }
    bool emits() const { return emission.x > 0.0f || emission.y > 0.0f || emission.z > 0.0f; }
    bool textured() const { return texture >= 0; }
};

// A decoded image (scene/texture.h loadTexture): RGBA8 texels, R in the low byte, row 0 = the
// image's top, as the GPU reads them (shared/layout.h kBindingTexels).
struct Texture {
    std::string path;  // the file it was read from
    uint32_t width = 0, height = 0;
    std::vector<uint32_t> texels;  // width * height
};

// The origin of the local frame for a scene whose box (in world coordinates) is `worldBox`:
// per axis 0 where the box already lies near the world's origin (|centre| at most the box's
// largest extent: moving it would gain less than two bits and would change the vertices of
// every scene built near the origin), else the box centre rounded to float. 0 for an empty box.
glm::dvec3 chooseLocalOrigin(const Boundsd& worldBox);

// A light, in world coordinates: a point light at `position`, or a directional light whose
// parallel rays travel along `direction` (unit; the sun), both of radiance `intensity`; or an
// area light (soft shadows): a sphere of `radius` about `position`, or a rectangle with corner
// `position` and edges `edgeU`, `edgeV`, shining to the side of cross(edgeU, edgeV). An area light
// is the point light spread evenly over its surface: each of its samples is a point light of
// intensity / samples at a uniformly drawn point (no fall-off with distance, as for the point
// light), so a sphere of radius 0 is the point light.
enum class AreaShape { None, Sphere, Rect };
struct Light {
    bool directional = false;
    glm::dvec3 position{0.0};
    glm::dvec3 direction{0.0, -1.0, 0.0};
    double intensity = 1.0;
    AreaShape area = AreaShape::None;
    double radius = 0.0;
    glm::dvec3 edgeU{0.0}, edgeV{0.0};
    bool isArea() const { return area != AreaShape::None; }
    // Where the light shines from when soft shadows are off (an area light's centre).
    glm::dvec3 centre() const { return area == AreaShape::Rect ? position + 0.5 * (edgeU + edgeV) : position; }
    bool operator==(const Light&) const = default;
};

// The light of a view whose scene has none: above, behind and to the right of the eye,
// eye + 0.6·dist·up + 0.3·dist·right − 0.25·dist·forward (dist = |target − eye|, up
// orthogonalised), so that what the camera sees is lit and shadows fall visibly to one side
// (a light at the eye would hide each shadow behind its caster). World.
glm::dvec3 cameraLight(const Camera& cam);

// Of a room open on one side whose walls face inward (the Cornell box's published data: open
// toward -Z), the default camera sees the back of a wall. The triangles' area vector (the sum
// of area x winding normal: zero for a closed mesh, pointing out of the opening for an open
// box seen from inside) tells that side: where its component across y is more than
// kOpenSideFraction of the triangles' total area, the side among +Z, -Z, +X, -X it points to
// most. Else +Z, the default camera's side.
inline constexpr double kOpenSideFraction = 0.1;
// With it, a hemispheric sky term: albedo · kDefaultSky · (1 + n_y)/2 added to the ambient term
// (unshadowed), so that faces turned from the light still show their shape.
inline constexpr double kDefaultSky = 0.15;

struct Scene {
    std::string name;                    // scene name or file path
    glm::dvec3 origin{0.0};              // world position of local 0
    std::vector<glm::vec3> vertices;     // local: world − origin, rounded to float once
    std::vector<glm::uvec3> triangles;   // indices into vertices; triangle i = i-th in file order
    std::vector<uint32_t> materialIds;   // per triangle, index into materials (same size as triangles)
    std::vector<Material> materials;     // at least one
    bool hasLight = false;               // false: use defaultLight()
    glm::dvec3 light{0.0};               // point light position, world
    // The lights of a scene file's "lights" (world, at most gpu::kMaxLights); when given they
    // replace hasLight/light.
    std::vector<Light> lights;
    // What lights the scene: `lights` if any; none where it has no point light of its own but
    // emissive triangles (it is lit by them alone: an OBJ's lamp, a scene file's emissive
    // mesh); else one point light at lightPosition().
    std::vector<Light> effectiveLights() const;
    // Triangle i's area where its material emits (Ke, "emission"), else 0: what makes it one of
    // the emissive triangles sampled as lights (scene/emissive.h).
    double emissiveArea(size_t i) const;
    // Some triangle has positive emissiveArea: the scene brings its own light.
    bool emitsLight() const;
    // Set by the OBJ loader and by scene files that give no light (of their own or of their
    // procedural scene) and have no emissive triangles: the renderer and the oracle then light
    // the view from cameraLight() with the sky term kDefaultSky instead of defaultLight().
    // --light clears it.
    bool lightFollowsCamera = false;
    // The lights of a frame seen by `cam`: one point at cameraLight(cam) where the light follows
    // the camera, else effectiveLights(). World.
    std::vector<Light> frameLights(const Camera& cam) const;
    double frameSky() const { return lightFollowsCamera ? kDefaultSky : 0.0; }

    size_t triangleCount() const { return triangles.size(); }
    Bounds localBounds() const;          // over the vertices that triangles use, local
    Boundsd worldBounds() const;         // localBounds() + origin, in double
    // The side the default camera looks from (kOpenSideFraction above), and that camera: the
    // world one `render` and `view` use without a camera of their own (Camera::defaultFrom).
    glm::dvec3 openSide() const;
    Camera defaultCamera(uint32_t width, uint32_t height, double fovDeg = 45.0) const;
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
    // Optional shading normals, three per triangle (the corners in triangle order), from an OBJ's
    // vn or computed for smooth meshes; empty: the geometric normal shades. The geometric normal
    // always decides ray offsets and sidedness. Directions: the same in both frames.
    std::vector<glm::vec3> cornerNormals;
    // Optional texture coordinates, three per triangle (corners in triangle order; u right, v up,
    // as OBJ's vt), and the textures materials refer to. Empty: no material is textured.
    std::vector<glm::vec2> cornerUVs;
    std::vector<Texture> textures;
};

}  // namespace gt
