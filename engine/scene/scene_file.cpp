#include "scene/scene_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <map>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/obj_loader.h"
#include "scene/procedural.h"
#include "scene/text_file.h"
#include "scene/texture.h"
#include "util/error.h"

// How a scene file becomes a Scene:
//   1. readTextFile(): the bytes, checked to be text (UTF-16 transcoded, BOM dropped).
//   2. nlohmann::json's SAX parser drives our own DOM builder (JsonBuilder), which is what
//      gives every syntax error a line and column (nlohmann reports some, e.g. a number too
//      large for a double, without one), refuses duplicate keys (nlohmann keeps the last one
//      silently) and bounds the nesting depth.
//   3. The schema walk (SceneFileReader) visits each key it knows, checks its type and range,
//      and names the key path ("meshes[1].transform.scale") in every error; any key it does not
//      know is an error too, so that a typo cannot be ignored silently.
//   4. Procedural scene first, then each mesh (loadObj, transformed), are merged in order.

namespace gt {

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

// 1-based line and column of the byte at 0-based `offset` (offset == text.size(): just past
// the end). Columns count bytes; lines end at '\n' (so "\r\n" counts once).
struct LineColumn {
    size_t line = 1, column = 1;
};
LineColumn lineColumnAt(const std::string& text, size_t offset) {
    offset = std::min(offset, text.size());
    LineColumn lc;
    size_t lineStart = 0;
    for (size_t i = 0; i < offset; ++i) {
        if (text[i] == '\n') {
            ++lc.line;
            lineStart = i + 1;
        }
    }
    lc.column = offset - lineStart + 1;
    return lc;
}

// A key as it appears in a key path: bare when it looks like an identifier, else quoted (and
// shortened: keys come from the file and may be anything).
std::string pathKey(const std::string& key) {
    const bool bare = !key.empty() && key.size() <= 40 &&
                      (std::isalpha(uint8_t(key[0])) || key[0] == '_') &&
                      std::all_of(key.begin(), key.end(), [](char c) {
                          return std::isalnum(uint8_t(c)) || c == '_' || c == '-';
                      });
    if (bare) return key;
    std::string shown = key.size() > 40 ? key.substr(0, 40) + "..." : key;
    // dump() escapes quotes and control characters; 'replace' keeps invalid UTF-8 printable.
    return "[" + json(shown).dump(-1, ' ', false, json::error_handler_t::replace) + "]";
}

std::string joinPath(const std::string& parent, const std::string& key) {
    const std::string k = pathKey(key);
    if (parent.empty()) return k;
    return k[0] == '[' ? parent + k : parent + "." + k;
}

// ---------------------------------------------------------------------------------------------
// JSON text -> nlohmann::json, through the SAX interface.

class JsonBuilder {
public:
    explicit JsonBuilder(const std::string& text) : text_(text) {}

    // Parses the whole text (one value, nothing but white space after it); throws gt::Error
    // "PATH:LINE:COLUMN: problem" or "PATH: KEY.PATH: problem".
    json parse(const std::string& path) {
        const bool ok = json::sax_parse(text_, this, json::input_format_t::json, /*strict=*/true,
                                        /*ignore_comments=*/false);
        if (!ok) throw Error(path + (error_.empty() ? std::string(": invalid JSON") : error_));
        return std::move(root_);
    }

    // --- nlohmann SAX interface (returning false stops the parse) ---
    bool null() { return put(nullptr); }
    bool boolean(bool v) { return put(v); }
    bool number_integer(json::number_integer_t v) { return put(v); }
    bool number_unsigned(json::number_unsigned_t v) { return put(v); }
    bool number_float(json::number_float_t v, const json::string_t&) { return put(v); }
    bool string(json::string_t& v) { return put(std::move(v)); }
    bool binary(json::binary_t&) { return fail(": unexpected binary value"); }
    bool start_object(size_t) { return open(json::object()); }
    bool start_array(size_t) { return open(json::array()); }
    bool end_object() { return close(); }
    bool end_array() { return close(); }

    bool key(json::string_t& k) {
        Frame& top = stack_.back();
        if (top.value->contains(k))
            return fail(": " + joinPath(pathThrough(stack_.size() - 1), k) + ": duplicate key");
        top.key = std::move(k);
        return true;
    }

    bool parse_error(size_t position, const std::string& lastToken, const nlohmann::detail::exception& ex) {
        // nlohmann's position is the count of bytes read, the offending one included: syntax
        // errors point at that byte. A number out of double range (out_of_range.406) is only
        // found once it has been read whole; that error points at its first character.
        size_t offset = position > 0 ? position - 1 : 0;
        if (dynamic_cast<const json::out_of_range*>(&ex) && lastToken.size() <= position)
            offset = position - lastToken.size();
        const LineColumn lc = lineColumnAt(text_, offset);
        // (Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "literal" + string&&.)
        error_ = ":";
        error_ += std::to_string(lc.line);
        error_ += ":";
        error_ += std::to_string(lc.column);
        error_ += ": ";
        error_ += describe(ex.what());
        return false;
    }

private:
    struct Frame {
        json* value;      // the object or array being filled
        std::string key;  // objects: the key whose value comes next
    };

    // Stores a finished value where it belongs: the root, the next array element, or the
    // value of the pending key.
    json* place(json&& v) {
        if (stack_.empty()) {
            root_ = std::move(v);
            return &root_;
        }
        Frame& top = stack_.back();
        if (top.value->is_array()) {
            top.value->push_back(std::move(v));
            return &top.value->back();
        }
        json& slot = (*top.value)[top.key];
        slot = std::move(v);
        return &slot;
    }
    bool put(json&& v) {
        place(std::move(v));
        return true;
    }
    bool open(json&& container) {
        if (stack_.size() >= kMaxSceneFileDepth)
            return fail(": " + pathThrough(stack_.size()) +
                        ": nested deeper than " + std::to_string(kMaxSceneFileDepth) + " levels");
        json* v = place(std::move(container));
        stack_.push_back({v, {}});
        return true;
    }
    bool close() {
        stack_.pop_back();
        return true;
    }
    bool fail(const std::string& what) {
        error_ = what;
        return false;
    }

    // Key path through the first `frames` open containers, each contributing the child it is
    // filling: below the top, the open container above it (an array's last element); at the
    // top, the value that comes next (an object's pending key, an array's next index).
    std::string pathThrough(size_t frames) const {
        std::string p;
        for (size_t i = 0; i < frames; ++i) {
            const Frame& f = stack_[i];
            if (f.value->is_array()) {
                const size_t n = f.value->size();
                p += '[';
                p += std::to_string(i + 1 < stack_.size() ? n - 1 : n);
                p += ']';
            } else {
                p = joinPath(p, f.key);
            }
        }
        return p;
    }

    // "[json.exception.parse_error.101] parse error at line 1, column 2: syntax error ..." ->
    // "syntax error ..." (the position is ours).
    static std::string describe(std::string what) {
        if (what.rfind("[json.exception.", 0) == 0) {
            const size_t close = what.find("] ");
            if (close != std::string::npos) what.erase(0, close + 2);
        }
        if (what.rfind("parse error", 0) == 0) {
            const size_t colon = what.find(": ");
            if (colon != std::string::npos) what.erase(0, colon + 2);
        }
        return what;
    }

    const std::string& text_;
    json root_;
    std::vector<Frame> stack_;
    std::string error_;
};

// ---------------------------------------------------------------------------------------------
// Schema walk.

// A closed or open interval, printed as "[0, 1]" or "(0, 180)".
struct Range {
    double lo, hi;
    bool loOpen = false, hiOpen = false;

    bool contains(double v) const {
        return std::isfinite(v) && (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi);
    }
    std::string str() const {
        return std::string(loOpen ? "(" : "[") + number(lo) + ", " + number(hi) + (hiOpen ? ")" : "]");
    }
    static std::string number(double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.9g", v);
        return buf;
    }
};

const Range kCoordinateRange{-kMaxSceneCoordinate, kMaxSceneCoordinate};
const Range kScaleRange{kMinSceneScale, kMaxSceneScale};
const Range kAlbedoRange{0.0, 1.0};
const Range kFovRange{0.0, 180.0, true, true};

std::string typeName(const json& j) {
    switch (j.type()) {
        case json::value_t::object: return "an object";
        case json::value_t::array: return "an array";
        case json::value_t::string: return "a string";
        case json::value_t::boolean: return "a boolean";
        case json::value_t::null: return "null";
        default: return "a number";
    }
}

// One JSON value and where it is; errors name the file and the key path.
class Node {
public:
    Node(const json& j, std::string path, const std::string& file)
        : j_(j), path_(std::move(path)), file_(file) {}

    const json& value() const { return j_; }
    const std::string& path() const { return path_; }

    [[noreturn]] void fail(const std::string& what) const {
        throw Error(file_ + ": " + (path_.empty() ? std::string("top level") : path_) + ": " + what);
    }

    // An object whose keys are all among `known`.
    void expectObject(std::initializer_list<const char*> known) const {
        if (!j_.is_object()) fail("expected an object, got " + typeName(j_));
        for (auto it = j_.begin(); it != j_.end(); ++it) {
            const std::string& k = it.key();
            const bool ok = std::any_of(known.begin(), known.end(), [&](const char* n) { return k == n; });
            if (!ok) {
                std::string list;
                for (const char* n : known) list += std::string(list.empty() ? "" : ", ") + n;
                child(k).fail("unknown key (known here: " + list + ")");
            }
        }
    }
    std::optional<Node> optional(const char* key) const {
        const auto it = j_.find(key);
        if (it == j_.end()) return std::nullopt;
        return child(key);
    }
    Node required(const char* key) const {
        if (!j_.contains(key)) fail(std::string("missing required key '") + key + "'");
        return child(key);
    }
    Node child(const std::string& key) const { return Node(j_.at(key), joinPath(path_, key), file_); }
    Node element(size_t i) const { return Node(j_.at(i), path_ + "[" + std::to_string(i) + "]", file_); }

    bool flag() const {
        if (!j_.is_boolean()) fail("expected true or false, got " + typeName(j_));
        return j_.get<bool>();
    }
    double number(const Range& r) const {
        if (!j_.is_number()) fail("expected a number in " + r.str() + ", got " + typeName(j_));
        const double v = j_.get<double>();
        if (!r.contains(v)) fail("expected a finite number in " + r.str() + ", got " + Range::number(v));
        return v;
    }
    glm::dvec3 vec3(const Range& r) const {
        if (!j_.is_array() || j_.size() != 3) {
            const std::string got = j_.is_array() ? "an array of " + std::to_string(j_.size()) : typeName(j_);
            fail("expected an array of 3 numbers in " + r.str() + ", got " + got);
        }
        return {element(0).number(r), element(1).number(r), element(2).number(r)};
    }
    // A non-empty string without control characters (it may name a file).
    std::string text() const {
        if (!j_.is_string()) fail("expected a string, got " + typeName(j_));
        const std::string& s = j_.get_ref<const std::string&>();
        if (s.empty()) fail("expected a non-empty string");
        if (std::any_of(s.begin(), s.end(), [](char c) { return uint8_t(c) < 0x20 || c == 0x7F; }))
            fail("string contains control characters");
        return s;
    }

private:
    const json& j_;
    std::string path_;
    const std::string& file_;
};

// Drops the vertices no triangle uses (an OBJ may hold many), keeping the others in order, so
// that what a placed mesh adds to the scene is bounded by its triangle count.
void dropUnusedVertices(Scene& s) {
    constexpr uint32_t kUnused = UINT32_MAX;
    std::vector<uint32_t> remap(s.vertices.size(), kUnused);
    for (const glm::uvec3& t : s.triangles)
        for (int k = 0; k < 3; ++k) remap[t[k]] = 0;
    uint32_t next = 0;
    for (size_t i = 0; i < remap.size(); ++i) {
        if (remap[i] == kUnused) continue;
        s.vertices[next] = s.vertices[i];
        remap[i] = next++;
    }
    s.vertices.resize(next);
    s.vertices.shrink_to_fit();
    for (glm::uvec3& t : s.triangles) t = glm::uvec3(remap[t.x], remap[t.y], remap[t.z]);
}

// The geometric normal of triangle i, as a shading normal where a part has none.
glm::vec3 faceNormal(const Scene& s, size_t i) {
    const glm::uvec3 t = s.triangles[i];
    const glm::vec3 n = glm::cross(s.vertices[t.y] - s.vertices[t.x], s.vertices[t.z] - s.vertices[t.x]);
    const float len = glm::length(n);
    return len > 0.0f ? n / len : glm::vec3(0.0f, 0.0f, 1.0f);
}

// Shading normals of `part` (scaled as normals are, by 1 / scale) after out's; where only one
// side has them the other gets its geometric normals, so the scene has them for all or none.
// Called before part's triangles are appended.
void appendCornerNormals(Scene& out, const Scene& part, glm::dvec3 scale) {
    const bool partHas = part.cornerNormals.size() == 3 * part.triangles.size() && !part.triangles.empty();
    if (!partHas && out.cornerNormals.empty()) return;
    for (size_t i = out.cornerNormals.size() / 3; i < out.triangles.size(); ++i)
        for (int c = 0; c < 3; ++c) out.cornerNormals.push_back(faceNormal(out, i));
    for (size_t i = 0; i < part.triangles.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            if (!partHas) {
                const glm::dvec3 g = glm::dvec3(faceNormal(part, i)) / scale;
                out.cornerNormals.push_back(glm::vec3(glm::normalize(g)));
                continue;
            }
            const glm::dvec3 n = glm::dvec3(part.cornerNormals[3 * i + c]) / scale;
            // (A degenerate triangle's computed normal is zero, and stays so: the shading uses the geometric one.)
            out.cornerNormals.push_back(glm::length(n) > 0.0 ? glm::vec3(glm::normalize(n)) : glm::vec3(0.0f));
        }
}

// The index of texture t in out.textures: the one read from the same file, else t appended.
int32_t addTexture(Scene& out, const Texture& t) {
    for (size_t i = 0; i < out.textures.size(); ++i)
        if (out.textures[i].path == t.path) return int32_t(i);
    out.textures.push_back(t);
    return int32_t(out.textures.size() - 1);
}

// Texture coordinates of `part` (times uvScale) after out's, all or none as the normals: where only
// one side has them the other's corners get (0, 0). Called before part's triangles are appended.
void appendCornerUVs(Scene& out, const Scene& part, glm::dvec2 uvScale) {
    const bool partHas = part.cornerUVs.size() == 3 * part.triangles.size() && !part.triangles.empty();
    if (!partHas && out.cornerUVs.empty()) return;
    out.cornerUVs.resize(3 * out.triangles.size(), glm::vec2(0.0f));
    for (size_t i = 0; i < 3 * part.triangles.size(); ++i)
        out.cornerUVs.push_back(partHas ? glm::vec2(glm::dvec2(part.cornerUVs[i]) * uvScale) : glm::vec2(0.0f));
}

// A mesh placed by the scene file: world position p' = p * scale + translate (scale > 0).
struct Placement {
    const Scene* part;
    glm::dvec3 scale, translate;
    std::optional<Material> material;  // replaces the mesh's own materials (its texture: out's)
    glm::dvec2 uvScale;                // the material's "uv_scale"
    Node where;                        // for errors
};

// Appends a placed mesh to `out`, whose local frame has origin out.origin: each vertex's world
// position (part.origin + p) * scale + translate in double, then minus out.origin, rounded to
// float once; triangles re-indexed; materials either the part's own or the single override.
void appendMesh(Scene& out, const Placement& pl) {
    const Scene& part = *pl.part;
    // (No exact reserve() here: placing many meshes would then copy the arrays each time.)
    const size_t vBase = out.vertices.size();
    const size_t mBase = out.materials.size();
    if (vBase + part.vertices.size() > size_t(std::numeric_limits<uint32_t>::max()))
        pl.where.fail("too many vertices in the scene");
    for (const glm::vec3& p : part.vertices) {
        const glm::dvec3 q = part.toWorld(p) * pl.scale + pl.translate;
        const double lim = double(std::numeric_limits<float>::max());
        if (!(std::fabs(q.x) <= lim && std::fabs(q.y) <= lim && std::fabs(q.z) <= lim))
            pl.where.fail("transform moves vertex coordinates out of single-precision range");
        out.vertices.emplace_back(out.toLocal(q));
    }
    appendCornerNormals(out, part, pl.scale);
    appendCornerUVs(out, part, pl.uvScale);
    if (pl.material) {
        out.materials.push_back(*pl.material);
    } else {
        // The mesh's own materials, their textures (MTL map_Kd) appended after out's.
        for (Material m : part.materials) {
            if (m.textured()) m.texture = addTexture(out, part.textures[size_t(m.texture)]);
            out.materials.push_back(std::move(m));
        }
    }
    for (size_t i = 0; i < part.triangles.size(); ++i) {
        out.triangles.push_back(part.triangles[i] + glm::uvec3(uint32_t(vBase)));
        out.materialIds.push_back(uint32_t(mBase + (pl.material ? 0 : part.materialIds[i])));
    }
}

const Range kShininessRange{0.0, 10000.0};
const Range kIorRange{1.0, 4.0};
const Range kEmissionRange{0.0, 1e6};
const Range kIntensityRange{0.0, 1e6};
const Range kUvScaleRange{-1e6, 1e6};
const Range kRadiusRange{0.0, kMaxSceneCoordinate};

// A number or an array of 3 numbers in r, as a colour.
glm::vec3 colorOrNumber(const Node& n, const Range& r) {
    if (n.value().is_number()) return glm::vec3(float(n.number(r)));
    if (n.value().is_array()) return glm::vec3(n.vec3(r));
    n.fail("expected a number or an array of 3 numbers in " + r.str() + ", got " + typeName(n.value()));
}

// The material keys beyond "albedo" (scene_file.h lists them).
void readMaterialEffects(const Node& m, Material& mat) {
    if (auto v = m.optional("specular")) mat.specular = colorOrNumber(*v, kAlbedoRange);
    if (auto v = m.optional("shininess")) mat.shininess = float(v->number(kShininessRange));
    if (auto v = m.optional("mirror")) mat.mirror = colorOrNumber(*v, kAlbedoRange);
    if (auto v = m.optional("transmission")) mat.transmission = float(v->number(kAlbedoRange));
    if (auto v = m.optional("ior")) mat.ior = float(v->number(kIorRange));
    if (auto v = m.optional("filter")) mat.filter = colorOrNumber(*v, kAlbedoRange);
    if (auto v = m.optional("emission")) mat.emission = colorOrNumber(*v, kEmissionRange);
    if (auto v = m.optional("emission_front_only")) mat.emitsFrontOnly = v->flag();
}

class SceneFileReader {
public:
    SceneFileReader(const json& root, const std::string& path) : path_(path), root_(root, "", path_) {}

    SceneFile read() {
        SceneFile out;
        out.scene.name = path_;
        root_.expectObject({"procedural", "meshes", "light", "lights", "camera"});

        if (auto p = root_.optional("procedural")) {
            const std::string name = p->text();
            try {
                out.scene = makeProceduralScene(name);
            } catch (const Error& e) {
                p->fail(e.what());
            }
            out.scene.name = path_;
        }
        if (auto m = root_.optional("meshes")) readMeshes(*m, out.scene);
        if (out.scene.triangles.empty())
            root_.fail("no geometry: give \"meshes\" (OBJ files) and/or \"procedural\"");
        if (out.scene.materials.empty()) out.scene.materials.push_back(Material{});

        if (auto l = root_.optional("light")) {
            out.scene.light = l->vec3(kCoordinateRange);  // world
            out.scene.hasLight = true;
            out.scene.lights.clear();  // the one point light replaces the procedural scene's lights
        }
        if (auto l = root_.optional("lights")) {
            if (root_.optional("light")) l->fail("give either \"light\" or \"lights\", not both");
            readLights(*l, out.scene);
        }
        if (auto c = root_.optional("camera")) out.camera = readCamera(*c);
        // No light of its own nor of its procedural scene, and nothing emissive: the view's light
        // (scene.h cameraLight).
        out.scene.lightFollowsCamera = !out.scene.hasLight && out.scene.lights.empty() && !out.scene.emitsLight();
        return out;
    }

private:
    // "lights": [{"type": "point", "position": [..]}, {"type": "directional", "direction": [..]},
    // {"type": "sphere", "center": [..], "radius": r} or {"type": "rect", "corner": [..], "edge1": [..],
    // "edge2": [..]}, each with an optional "intensity"].
    static void readLights(const Node& lights, Scene& scene) {
        if (!lights.value().is_array()) lights.fail("expected an array of lights, got " + typeName(lights.value()));
        if (lights.value().empty()) lights.fail("expected at least one light");
        if (lights.value().size() > kMaxSceneLights)
            lights.fail(std::to_string(lights.value().size()) + " lights; at most " + std::to_string(kMaxSceneLights) +
                        " are allowed");
        scene.lights.clear();  // the file's lights replace the procedural scene's
        for (size_t i = 0; i < lights.value().size(); ++i) scene.lights.push_back(readLight(lights.element(i)));
    }

    // The keys each light type takes besides "type" and "intensity".
    struct LightType {
        const char* name;
        std::vector<const char*> keys;
    };
    static const std::vector<LightType>& lightTypes() {
        static const std::vector<LightType> types = {{"point", {"position"}},
                                                     {"directional", {"direction"}},
                                                     {"sphere", {"center", "radius"}},
                                                     {"rect", {"corner", "edge1", "edge2"}}};
        return types;
    }

    static Light readLight(const Node& e) {
        e.expectObject({"type", "intensity", "position", "direction", "center", "radius", "corner", "edge1", "edge2"});
        const Node type = e.required("type");
        const std::string kind = type.text();
        const LightType* lt = nullptr;
        std::string known;
        for (const LightType& t : lightTypes()) {
            if (kind == t.name) lt = &t;
            known += std::string(known.empty() ? "" : ", ") + t.name;
        }
        if (!lt) type.fail("unknown light type '" + kind + "' (known: " + known + ")");
        // A key of another type is a mistake worth naming (a point light with a "radius").
        for (auto it = e.value().begin(); it != e.value().end(); ++it) {
            const std::string& k = it.key();
            if (k == "type" || k == "intensity") continue;
            if (std::none_of(lt->keys.begin(), lt->keys.end(), [&](const char* n) { return k == n; })) {
                std::string keys;
                for (const char* n : lt->keys) keys += std::string(keys.empty() ? "" : ", ") + "\"" + n + "\"";
                e.child(k).fail("a " + kind + " light takes " + keys + " (and \"intensity\"), not \"" + k + "\"");
            }
        }
        Light light;
        if (kind == "point") {
            light.position = e.required("position").vec3(kCoordinateRange);
        } else if (kind == "directional") {
            const Node dn = e.required("direction");
            const glm::dvec3 d = dn.vec3(kCoordinateRange);
            if (!(glm::length(d) >= 1e-9)) dn.fail("must not be the zero vector");
            light.directional = true;
            light.direction = glm::normalize(d);
        } else if (kind == "sphere") {
            light.area = AreaShape::Sphere;
            light.position = e.required("center").vec3(kCoordinateRange);
            light.radius = e.required("radius").number(kRadiusRange);
        } else {
            light.area = AreaShape::Rect;
            light.position = e.required("corner").vec3(kCoordinateRange);
            light.edgeU = e.required("edge1").vec3(kCoordinateRange);
            const Node e2 = e.required("edge2");
            light.edgeV = e2.vec3(kCoordinateRange);
            if (!(glm::length(glm::cross(light.edgeU, light.edgeV)) > 0.0))
                e2.fail("the edges must span a rectangle (they are parallel or zero)");
        }
        if (auto v = e.optional("intensity")) light.intensity = v->number(kIntensityRange);
        return light;
    }

    void readMeshes(const Node& meshes, Scene& scene) {
        if (!meshes.value().is_array()) meshes.fail("expected an array of meshes, got " + typeName(meshes.value()));
        if (meshes.value().size() > kMaxSceneMeshes)
            meshes.fail(std::to_string(meshes.value().size()) + " meshes; at most " +
                        std::to_string(kMaxSceneMeshes) + " are allowed");
        std::vector<Placement> placed;
        size_t triangles = scene.triangles.size();
        for (size_t i = 0; i < meshes.value().size(); ++i) {
            const Node mesh = meshes.element(i);
            mesh.expectObject({"file", "material", "transform"});

            // Transform and material first, so that their errors come before a slow load.
            glm::dvec3 scale(1.0), translate(0.0);
            const std::optional<Node> t = mesh.optional("transform");
            if (t) {
                t->expectObject({"scale", "translate"});
                if (auto s = t->optional("scale")) {
                    if (s->value().is_number()) {
                        scale = glm::dvec3(s->number(kScaleRange));
                    } else if (s->value().is_array()) {
                        scale = s->vec3(kScaleRange);
                    } else {
                        s->fail("expected a number or an array of 3 numbers in " + kScaleRange.str() +
                                ", got " + typeName(s->value()));
                    }
                }
                if (auto tr = t->optional("translate")) translate = tr->vec3(kCoordinateRange);
            }
            const Node file = mesh.required("file");
            const std::string fileName = file.text();
            std::optional<Material> material;
            glm::dvec2 uvScale(1.0);
            if (auto m = mesh.optional("material")) material = readMaterial(*m, fileName, scene, uvScale);

            const Scene& part = loadMesh(file, fileName);
            if (material && material->textured() && part.cornerUVs.size() != 3 * part.triangles.size())
                mesh.child("material").child("texture").fail(fileName + " has no texture coordinates (vt) on every face");
            triangles += part.triangles.size();
            if (triangles > kMaxSceneTriangles)
                mesh.fail("the scene would have more than " + std::to_string(kMaxSceneTriangles) +
                          " triangles, the limit for a scene file");
            placed.push_back({&part, scale, translate, material, uvScale, t ? *t : mesh});
        }

        // The local frame of the whole scene: its origin from the world box of everything
        // placed (each mesh's box, transformed), then the vertices appended in that frame.
        Boundsd box = scene.worldBounds();
        for (const Placement& pl : placed) {
            const Boundsd b = pl.part->worldBounds();
            if (b.empty()) continue;
            box.extend(b.lo * pl.scale + pl.translate);
            box.extend(b.hi * pl.scale + pl.translate);
        }
        scene.setOrigin(chooseLocalOrigin(box));
        for (const Placement& pl : placed) appendMesh(scene, pl);
    }

    // A mesh's "material": its texture, read once however often it is named, goes into `scene`
    // (Material::texture indexes scene.textures); "uv_scale" multiplies the mesh's texture coordinates.
    Material readMaterial(const Node& m, const std::string& fileName, Scene& scene, glm::dvec2& uvScale) {
        m.expectObject({"name", "albedo", "specular", "shininess", "mirror", "transmission", "ior", "filter",
                        "emission", "emission_front_only", "texture", "uv_scale"});
        Material mat;
        mat.name = fs::path(fileName).stem().string();
        if (auto n = m.optional("name")) mat.name = n->text();
        if (auto a = m.optional("albedo")) mat.albedo = glm::vec3(a->vec3(kAlbedoRange));
        readMaterialEffects(m, mat);
        if (auto t = m.optional("texture")) {
            fs::path p(t->text());
            if (p.is_relative()) p = fs::path(path_).parent_path() / p;
            const std::string file = p.lexically_normal().string();
            for (size_t i = 0; i < scene.textures.size() && !mat.textured(); ++i)
                if (scene.textures[i].path == file) mat.texture = int32_t(i);
            try {
                if (!mat.textured()) mat.texture = addTexture(scene, loadTexture(file));
            } catch (const Error& e) {
                t->fail(e.what());
            }
        }
        if (auto s = m.optional("uv_scale")) {
            if (!mat.textured()) s->fail("\"uv_scale\" needs a \"texture\" in the same material");
            if (s->value().is_number()) {
                uvScale = glm::dvec2(s->number(kUvScaleRange));
            } else if (s->value().is_array() && s->value().size() == 2) {
                uvScale = glm::dvec2(s->element(0).number(kUvScaleRange), s->element(1).number(kUvScaleRange));
            } else {
                s->fail("expected a number or an array of 2 numbers in " + kUvScaleRange.str() + ", got " +
                        typeName(s->value()));
            }
        }
        return mat;
    }

    // loadObj() of a mesh path relative to the scene file; each file is loaded once however
    // often it is placed.
    const Scene& loadMesh(const Node& where, const std::string& name) {
        fs::path p(name);
        if (p.is_relative()) p = fs::path(path_).parent_path() / p;
        std::string ext = p.extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](char c) { return char(std::tolower(uint8_t(c))); });
        if (ext == ".json") where.fail("a scene file cannot include another scene file (" + p.string() + ")");
        const std::string key = p.lexically_normal().string();
        auto it = meshCache_.find(key);
        if (it == meshCache_.end()) {
            try {
                Scene mesh = loadObj(p.string());
                dropUnusedVertices(mesh);
                it = meshCache_.emplace(key, std::move(mesh)).first;
            } catch (const Error& e) {
                where.fail(e.what());
            }
        }
        return it->second;
    }

    Camera readCamera(const Node& c) {
        c.expectObject({"eye", "target", "up", "fov"});
        Camera cam;
        cam.eye = c.required("eye").vec3(kCoordinateRange);
        cam.target = c.required("target").vec3(kCoordinateRange);
        if (auto u = c.optional("up")) cam.up = u->vec3(kCoordinateRange);
        if (auto f = c.optional("fov")) cam.fovDeg = f->number(kFovRange);
        // Lengths that underflow to 0 are caught here too, so normalize() never sees zero.
        const glm::dvec3 f = cam.target - cam.eye;
        if (!(glm::length(f) >= 1e-9)) c.fail("eye and target must differ (by at least 1e-9)");
        if (!(glm::length(cam.up) >= 1e-9)) c.child("up").fail("must not be the zero vector");
        if (glm::length(glm::cross(glm::normalize(f), glm::normalize(cam.up))) < 1e-9)
            c.child("up").fail("must not be parallel to the view direction (target - eye)");
        return cam;
    }

    std::string path_;  // before root_, which refers to it
    Node root_;
    std::map<std::string, Scene> meshCache_;
};

}  // namespace

SceneFile parseSceneFile(const std::string& text, const std::string& path) {
    const json root = JsonBuilder(text).parse(path);
    return SceneFileReader(root, path).read();
}

SceneFile loadSceneFile(const std::string& path) {
    return parseSceneFile(readTextFile(path, kMaxSceneFileBytes), path);
}

}  // namespace gt
