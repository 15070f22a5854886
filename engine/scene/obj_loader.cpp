#include "scene/obj_loader.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string_view>

#include "scene/normals.h"
#include "scene/text_file.h"
#include "scene/texture.h"
#include "util/error.h"

// How an OBJ file becomes a Scene:
//   1. readTextFile(): the bytes, checked to be text, UTF-16 transcoded to UTF-8.
//   2. ObjValidator: our own pass over every line, so that malformed input is reported as
//      "FILE:LINE: problem" instead of being read silently (tinyobjloader reads "nan" or "1.5e"
//      as 0 and accepts out-of-range face indices with a warning). It also blanks lines we do
//      not use and that tinyobjloader would spend unbounded memory on (points, lines, tags).
//   3. tinyobjloader parses the checked text and the MTL libraries.
//   4. buildScene(): faces are fan-triangulated here, in file order, and given the material
//      their `usemtl` names. The names are read by the validator: tinyobjloader keeps only the
//      first word of a `usemtl` name but the whole line of a `newmtl` name, so "usemtl Material
//      name with spaces" would not find its own material. Per corner they get the file's vn and
//      vt where every face has them; map_Kd textures are read (attachTextures); a file without
//      vn gets computed normals (scene/normals.h).
// tinyobjloader runs with triangulate = false: its own triangulation splits quads along the
// shorter diagonal and ear-clips larger polygons (dropping triangles it cannot clip), which
// would break "triangle i is the i-th fan triangle in file order". Without triangulation it
// stores each face's vertex count in an unsigned char, so the counts come from ObjValidator.

namespace gt {

namespace {

std::string at(const std::string& path, size_t line) { return path + ":" + std::to_string(line); }

std::string shown(std::string_view s) {
    constexpr size_t kMax = 40;  // keep messages short for absurd tokens
    if (s.size() > kMax) return "'" + std::string(s.substr(0, kMax)) + "...'";
    return "'" + std::string(s) + "'";
}

// ---------------------------------------------------------------------------------------------
// Tokens. Like tinyobjloader, only space and tab separate tokens.

bool isBlank(char c) { return c == ' ' || c == '\t'; }

std::string_view nextToken(std::string_view& rest) {
    size_t b = 0;
    while (b < rest.size() && isBlank(rest[b])) ++b;
    size_t e = b;
    while (e < rest.size() && !isBlank(rest[e])) ++e;
    const std::string_view tok = rest.substr(b, e - b);
    rest.remove_prefix(e);
    return tok;
}

bool isDigit(char c) { return c >= '0' && c <= '9'; }

// The number grammar that this pass and tinyobjloader's parser read identically:
//   [+-]? ( digits ['.' digits*] | '.' digits ) ( [eE] [+-]? digits )?
// Anything else ("3.1+e2", "1e", "0x10", "1,5") is rejected rather than half-parsed.
bool isPlainNumber(std::string_view s) {
    size_t i = 0;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    size_t intDigits = 0, fracDigits = 0;
    while (i < s.size() && isDigit(s[i])) ++i, ++intDigits;
    if (i < s.size() && s[i] == '.') {
        ++i;
        while (i < s.size() && isDigit(s[i])) ++i, ++fracDigits;
    }
    if (intDigits == 0 && fracDigits == 0) return false;
    if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
        ++i;
        if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
        size_t expDigits = 0;
        while (i < s.size() && isDigit(s[i])) ++i, ++expDigits;
        if (expDigits == 0) return false;
    }
    return i == s.size();
}

// "nan", "-inf", "Infinity", "nan(0x1)": spelled-out non-finite values.
bool isNonFiniteWord(std::string_view s) {
    if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.remove_prefix(1);
    std::string w(s);
    std::transform(w.begin(), w.end(), w.begin(), [](char c) { return char(std::tolower(uint8_t(c))); });
    return w == "nan" || w == "inf" || w == "infinity" || w.rfind("nan(", 0) == 0;
}

// An OBJ index ("17", "-2", "+5"). Magnitudes saturate at 10^18, far beyond any valid index.
bool parseIndex(std::string_view s, int64_t& out) {
    bool negative = false;
    if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
        negative = s[0] == '-';
        s.remove_prefix(1);
    }
    if (s.empty()) return false;
    constexpr int64_t kCap = 1000000000000000000;
    int64_t v = 0;
    for (char c : s) {
        if (!isDigit(c)) return false;
        v = v >= kCap / 10 ? kCap : v * 10 + (c - '0');
    }
    out = negative ? -v : v;
    return true;
}

// ---------------------------------------------------------------------------------------------
// Validation pass.

struct ObjSummary {
    size_t vertexCount = 0;
    std::vector<uint32_t> vertexLines;       // line of each `v`, for errors found after parsing
    std::vector<uint32_t> faceSizes;         // vertices of each face, in file order
    std::vector<int32_t> faceMaterials;      // per face: index into usedMaterials, -1 before any usemtl
    std::vector<std::string> usedMaterials;  // distinct `usemtl` names, in order of first use
    size_t triangleCount = 0;
};

class ObjValidator {
public:
    ObjValidator(std::string& text, const std::string& path) : text_(text), path_(path) {}

    ObjSummary run() {
        // Pass 1 counts the vertices, so that positive face indices (which may refer forward,
        // as tinyobjloader allows) are checked where they occur and errors come in file order.
        forEachLine([&](size_t, size_t, std::string_view kw, std::string_view) {
            if (kw == "v") ++totalVertices_;
        });
        if (totalVertices_ > size_t(std::numeric_limits<int32_t>::max()))
            throw Error(path_ + ": too many vertices (" + std::to_string(totalVertices_) + ")");

        // Pass 2 checks each line and blanks the ones tinyobjloader should not see.
        forEachLine([&](size_t line, size_t begin, std::string_view kw, std::string_view args) {
            line_ = line;
            if (kw == "v") checkVertex(args);
            else if (kw == "f") checkFace(args);
            else if (kw == "usemtl") useMaterial(args);
            else if (kw == "p" || kw == "l" || kw == "t") blank(begin, begin + lineLength_);
        });
        return std::move(summary_);
    }

private:
    // Calls fn(line, lineBegin, keyword, arguments) for every non-empty, non-comment line.
    // Lines end at "\n", "\r\n" or a lone "\r", as in tinyobjloader. On `v` and `f` lines a '#'
    // starts a trailing comment; it is blanked, since tinyobjloader would read it as an index.
    template <typename Fn>
    void forEachLine(Fn&& fn) {
        size_t pos = 0, line = 0;
        while (pos < text_.size()) {
            size_t end = text_.find_first_of("\r\n", pos);
            if (end == std::string::npos) end = text_.size();
            ++line;
            lineLength_ = end - pos;
            std::string_view rest(text_.data() + pos, end - pos);
            const std::string_view kw = nextToken(rest);
            if (!kw.empty() && kw[0] != '#') {
                if (kw == "v" || kw == "f") {
                    const size_t hash = rest.find('#');
                    if (hash != std::string_view::npos) {
                        const size_t from = size_t(rest.data() - text_.data()) + hash;
                        blank(from, end);
                        rest = rest.substr(0, hash);
                    }
                }
                fn(line, pos, kw, rest);
            }
            pos = end;
            if (pos < text_.size())
                pos += (text_[pos] == '\r' && pos + 1 < text_.size() && text_[pos + 1] == '\n') ? 2 : 1;
        }
    }

    void blank(size_t from, size_t to) { std::fill(text_.begin() + from, text_.begin() + to, ' '); }

    [[noreturn]] void fail(const std::string& what) const {
        throw Error(at(path_, line_) + ": " + what);
    }

    // v x y z [w | r g b]: at least three numbers, all of them finite in single precision.
    void checkVertex(std::string_view args) {
        size_t count = 0;
        for (std::string_view tok = nextToken(args); !tok.empty(); tok = nextToken(args)) {
            ++count;
            if (isNonFiniteWord(tok))
                fail("vertex coordinate " + shown(tok) + " is not a finite number");
            if (!isPlainNumber(tok)) fail("bad number " + shown(tok) + " in vertex");
            std::string_view digits = tok[0] == '+' ? tok.substr(1) : tok;
            double value = 0.0;
            const auto res = std::from_chars(digits.data(), digits.data() + digits.size(), value);
            if (res.ec != std::errc() || res.ptr != digits.data() + digits.size() ||
                !(std::fabs(value) <= double(std::numeric_limits<float>::max())))
                fail("vertex coordinate " + shown(tok) + " is out of single-precision range");
        }
        if (count < 3) fail("vertex needs 3 coordinates, found " + std::to_string(count));
        ++summary_.vertexCount;
        summary_.vertexLines.push_back(uint32_t(std::min<size_t>(line_, UINT32_MAX)));
    }

    // f v1 v2 v3 ...: each vertex is v, v/vt, v//vn or v/vt/vn with non-zero indices; vertex
    // indices must exist (negative ones count back from the vertices read so far).
    void checkFace(std::string_view args) {
        size_t count = 0;
        for (std::string_view tok = nextToken(args); !tok.empty(); tok = nextToken(args)) {
            ++count;
            std::string_view parts[3];
            size_t nParts = 0;
            for (std::string_view r = tok;;) {
                if (nParts == 3) fail(badRef(tok));
                const size_t slash = r.find('/');
                parts[nParts++] = r.substr(0, slash);
                if (slash == std::string_view::npos) break;
                r.remove_prefix(slash + 1);
            }
            checkVertexIndex(tok, parts[0]);
            if (nParts >= 2 && !(nParts == 3 && parts[1].empty()))
                checkOtherIndex(tok, parts[1], "texture coordinate");
            if (nParts == 3) checkOtherIndex(tok, parts[2], "normal");
        }
        if (count < 3) fail("face has " + std::to_string(count) + " vertices (needs at least 3)");
        if (count > UINT32_MAX) fail("face has too many vertices");
        summary_.faceSizes.push_back(uint32_t(count));
        summary_.faceMaterials.push_back(currentMaterial_);
        summary_.triangleCount += count - 2;
        if (summary_.triangleCount > size_t(std::numeric_limits<int32_t>::max()))
            fail("too many triangles");
    }

    // usemtl NAME: the rest of the line, outer blanks trimmed (names may contain spaces).
    void useMaterial(std::string_view args) {
        while (!args.empty() && isBlank(args.front())) args.remove_prefix(1);
        while (!args.empty() && isBlank(args.back())) args.remove_suffix(1);
        const auto [it, inserted] =
            materialIndex_.emplace(std::string(args), int32_t(summary_.usedMaterials.size()));
        if (inserted) summary_.usedMaterials.push_back(it->first);
        currentMaterial_ = it->second;
    }

    std::string badRef(std::string_view tok) const {
        return "bad face vertex " + shown(tok) + " (expected v, v/vt, v//vn or v/vt/vn)";
    }

    void checkVertexIndex(std::string_view tok, std::string_view s) {
        int64_t idx = 0;
        if (!parseIndex(s, idx)) fail(badRef(tok));
        if (idx == 0) fail("face index 0 is invalid (OBJ indices start at 1)");
        if (idx > 0 && size_t(idx) > totalVertices_)
            fail("face index " + std::string(s) + " out of range (file has " +
                 std::to_string(totalVertices_) + " vertices)");
        if (idx < 0 && size_t(-idx) > summary_.vertexCount)
            fail("face index " + std::string(s) + " out of range (" +
                 std::to_string(summary_.vertexCount) + " vertices before this line)");
    }

    // Texture and normal indices only have to be well-formed and non-zero here (tinyobjloader
    // rejects the whole file on a zero); buildScene ignores those that refer to nothing.
    void checkOtherIndex(std::string_view tok, std::string_view s, const char* what) {
        int64_t idx = 0;
        if (!parseIndex(s, idx)) fail(badRef(tok));
        if (idx == 0) fail(std::string(what) + " index 0 is invalid (OBJ indices start at 1)");
        if (idx > std::numeric_limits<int32_t>::max() ||
            idx < -int64_t(std::numeric_limits<int32_t>::max()))
            fail(std::string(what) + " index " + std::string(s) + " out of range");
    }

    std::string& text_;
    const std::string& path_;
    size_t totalVertices_ = 0;
    size_t line_ = 0;
    size_t lineLength_ = 0;
    int32_t currentMaterial_ = -1;
    std::map<std::string, int32_t> materialIndex_;
    ObjSummary summary_;
};

// ---------------------------------------------------------------------------------------------
// MTL libraries: read through readTextFile() (so they get the same decoding and checks), parsed
// by tinyobjloader. A library that cannot be read is a warning; its materials fall back to the
// default material.

class MtlLibraryReader : public tinyobj::MaterialReader {
public:
    explicit MtlLibraryReader(const std::string& objPath)
        : dir_(std::filesystem::path(objPath).parent_path()) {}

    bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* matMap, std::string* warn, std::string* err) override {
        // tinyobjloader does not ask again for a library that loaded; one that failed is only
        // tried (and reported) once.
        if (!tried_.insert(name).second) return false;
        const std::filesystem::path p(name);
        const std::string file = (p.is_absolute() ? p : dir_ / p).string();
        std::string text;
        try {
            text = readTextFile(file);
        } catch (const Error& e) {
            if (warn)
                *warn += std::string("material library ") + e.what() + "; using the default material\n";
            return false;
        }
        recordTextureLines(text, file);
        std::istringstream in(std::move(text));
        tinyobj::LoadMtl(matMap, materials, &in, warn, err);
        return true;
    }

    // Where a material's map_Kd is (the last one, which tinyobjloader keeps): the MTL file and line.
    struct Place {
        std::string file;
        size_t line = 0;
    };
    const Place* textureLine(const std::string& material) const {
        const auto it = mapKd_.find(material);
        return it == mapKd_.end() ? nullptr : &it->second;
    }

private:
    // The map_Kd lines of an MTL text, by the material they follow; names are read as
    // tinyobjloader reads them (the rest of the newmtl line, trailing blanks trimmed).
    void recordTextureLines(const std::string& text, const std::string& file) {
        std::istringstream in(text);
        std::string name;
        size_t line = 0;
        for (std::string l; std::getline(in, l);) {
            ++line;
            while (!l.empty() && (isBlank(l.back()) || l.back() == '\r')) l.pop_back();
            std::string_view rest(l);
            while (!rest.empty() && isBlank(rest.front())) rest.remove_prefix(1);
            auto keyword = [&](std::string_view kw) {
                return rest.size() > kw.size() && rest.substr(0, kw.size()) == kw && isBlank(rest[kw.size()]);
            };
            if (keyword("newmtl")) name = std::string(rest.substr(7));
            else if (keyword("map_Kd")) mapKd_[name] = {file, line};
        }
    }

    std::filesystem::path dir_;
    std::set<std::string> tried_;
    std::map<std::string, Place> mapKd_;
};

// A value of an MTL colour, clamped to [lo, hi]; non-finite values give `fallback`.
glm::vec3 mtlColor(const tinyobj::real_t c[3], float lo, float hi, float fallback) {
    glm::vec3 v;
    for (int k = 0; k < 3; ++k) v[k] = std::isfinite(c[k]) ? std::clamp(float(c[k]), lo, hi) : fallback;
    return v;
}

// What a material does beyond Lambert: Ks and Ns (Blinn-Phong), illum 3 (a mirror of colour
// Ks, white where Ks is black), illum 4, 6 or 7 or a dissolve d < 1 (glass: transmission 1,
// resp. 1 - d, of index Ni, absorbing by Tf per unit distance), Ke (emission).
void convertMaterialEffects(const tinyobj::material_t& m, Material& out) {
    out.specular = mtlColor(m.specular, 0.0f, 1.0f, 0.0f);
    out.shininess = std::isfinite(m.shininess) ? std::clamp(float(m.shininess), 0.0f, 10000.0f) : 0.0f;
    out.emission = mtlColor(m.emission, 0.0f, 1e6f, 0.0f);
    out.ior = std::isfinite(m.ior) && m.ior >= 1.0f ? std::min(float(m.ior), 4.0f) : 1.5f;
    if (m.ior == 1.0f) out.ior = 1.5f;  // tinyobjloader's value where Ni is absent
    out.filter = mtlColor(m.transmittance, 0.0f, 1.0f, 1.0f);
    if (out.filter == glm::vec3(0.0f)) out.filter = glm::vec3(1.0f);  // Tf absent: clear
    const bool shiny = out.specular != glm::vec3(0.0f);
    if (m.illum == 3) out.mirror = shiny ? out.specular : glm::vec3(1.0f);
    if (m.illum == 4 || m.illum == 6 || m.illum == 7) {
        out.transmission = 1.0f;
    } else if (std::isfinite(m.dissolve) && m.dissolve < 1.0f) {
        out.transmission = std::clamp(1.0f - float(m.dissolve), 0.0f, 1.0f);
    }
    if (out.mirror != glm::vec3(0.0f) || out.transmission > 0.0f) out.specular = glm::vec3(0.0f);
}

Material convertMaterial(const tinyobj::material_t& m, size_t index) {
    Material out;
    out.name = m.name.empty() ? "material" + std::to_string(index) : m.name;
    for (int k = 0; k < 3; ++k) {
        const float kd = m.diffuse[k];
        out.albedo[k] = std::isfinite(kd) ? std::clamp(kd, 0.0f, 1.0f) : 0.8f;
    }
    convertMaterialEffects(m, out);
    return out;
}

// Prints tinyobjloader's and our warnings once each, and at most a handful of them.
void printWarnings(const std::string& warn, const std::string& path) {
    constexpr size_t kMaxShown = 8;
    std::set<std::string> seen;
    std::istringstream in(warn);
    size_t skipped = 0;
    for (std::string line; std::getline(in, line);) {
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        // Skip tinyobjloader's material look-up warnings (buildScene() does its own look-up) and
        // the stray "." it prints after some messages.
        if (line.empty() || line == "." || line.rfind("material [ '", 0) == 0 ||
            !seen.insert(line).second)
            continue;
        if (seen.size() > kMaxShown) {
            ++skipped;
            continue;
        }
        std::cerr << "warning: " << path << ": " << line << "\n";
    }
    if (skipped) std::cerr << "warning: " << path << ": (" << skipped << " more warnings)\n";
}

// ---------------------------------------------------------------------------------------------
// tinyobjloader output -> Scene. The faces come out of tinyobjloader's shapes in file order;
// their vertex counts are taken from the validator and cross-checked.

// The vn normals of fan triangle (0, k, k + 1) of the face starting at index `first`, appended to
// scene.cornerNormals while every corner so far had a finite, non-zero one (else it stops growing
// and buildScene drops them).
void addCornerNormals(Scene& scene, const tinyobj::attrib_t& attrib, const tinyobj::mesh_t& mesh, size_t first,
                      size_t k) {
    if (scene.cornerNormals.size() != 3 * (scene.triangles.size() - 1)) return;
    glm::vec3 ns[3];
    const size_t corner[3] = {first, first + k, first + k + 1};
    for (int c = 0; c < 3; ++c) {
        const int ni = mesh.indices[corner[c]].normal_index;
        if (ni < 0 || 3 * size_t(ni) + 2 >= attrib.normals.size()) return;
        const glm::vec3 n(attrib.normals[3 * ni], attrib.normals[3 * ni + 1], attrib.normals[3 * ni + 2]);
        const float len = glm::length(n);
        if (!std::isfinite(len) || !(len > 0.0f)) return;
        ns[c] = n / len;
    }
    for (const glm::vec3& n : ns) scene.cornerNormals.push_back(n);
}

// The vt coordinates of fan triangle (0, k, k + 1), appended to scene.cornerUVs while every corner
// so far had finite ones (as addCornerNormals).
void addCornerUVs(Scene& scene, const tinyobj::attrib_t& attrib, const tinyobj::mesh_t& mesh, size_t first, size_t k) {
    if (scene.cornerUVs.size() != 3 * (scene.triangles.size() - 1)) return;
    glm::vec2 uv[3];
    const size_t corner[3] = {first, first + k, first + k + 1};
    for (int c = 0; c < 3; ++c) {
        const int ti = mesh.indices[corner[c]].texcoord_index;
        if (ti < 0 || 2 * size_t(ti) + 1 >= attrib.texcoords.size()) return;
        uv[c] = glm::vec2(float(attrib.texcoords[2 * ti]), float(attrib.texcoords[2 * ti + 1]));
        if (!std::isfinite(uv[c].x) || !std::isfinite(uv[c].y)) return;
    }
    for (const glm::vec2& t : uv) scene.cornerUVs.push_back(t);
}

// The diffuse textures (map_Kd) of the scene's MTL materials, resolved against the MTL file's
// folder and each read once. One that cannot be read, or a file without texture coordinates on
// every face, is a warning naming the texture, the MTL file and line; the material keeps Kd.
void attachTextures(Scene& scene, const std::vector<tinyobj::material_t>& mtls, const MtlLibraryReader& reader,
                    std::string& warn) {
    std::map<std::string, int32_t> loaded;
    for (size_t i = 0; i < mtls.size(); ++i) {
        const std::string& name = mtls[i].diffuse_texname;
        if (name.empty()) continue;
        const MtlLibraryReader::Place* place = reader.textureLine(mtls[i].name);
        const std::string where = place ? at(place->file, place->line) + ": map_Kd " + shown(name) : "map_Kd " + shown(name);
        if (scene.cornerUVs.size() != 3 * scene.triangles.size()) {
            warn += where + ": not every face has texture coordinates (vt); using Kd\n";
            continue;
        }
        // MTL files written on Windows name textures with backslashes (".\wood.jpg"): where
        // the name as written is not a file, the same name with forward slashes is tried.
        auto resolve = [&](const std::string& n) {
            std::filesystem::path p(n);
            if (p.is_relative() && place) p = std::filesystem::path(place->file).parent_path() / p;
            return p.lexically_normal().string();
        };
        std::string file = resolve(name);
        if (std::error_code ec; name.find('\\') != std::string::npos && !std::filesystem::exists(file, ec)) {
            std::string slashed = name;
            std::replace(slashed.begin(), slashed.end(), '\\', '/');
            if (std::filesystem::exists(resolve(slashed), ec)) file = resolve(slashed);
        }
        auto it = loaded.find(file);
        if (it == loaded.end()) {
            int32_t index = -1;
            try {
                scene.textures.push_back(loadTexture(file));
                index = int32_t(scene.textures.size() - 1);
            } catch (const Error& e) {
                warn += where + ": " + e.what() + "; using Kd\n";
            }
            it = loaded.emplace(file, index).first;
        }
        scene.materials[i].texture = it->second;
    }
}

// Materials, in MTL order, into the scene; the default material is appended only if some face
// needs it. A usemtl name finds the first MTL material of that name (as tinyobjloader does), else
// the one named by its first word (tinyobjloader's reading), else the default. Returns each
// face's material.
std::vector<uint32_t> faceMaterials(Scene& scene, const ObjSummary& summary, const std::vector<tinyobj::material_t>& mtls,
                                    std::string& warn) {
    std::map<std::string, uint32_t> byName;
    for (size_t i = 0; i < mtls.size(); ++i) {
        scene.materials.push_back(convertMaterial(mtls[i], i));
        byName.emplace(mtls[i].name, uint32_t(i));
    }
    uint32_t defaultId = UINT32_MAX;
    std::vector<uint32_t> used(summary.usedMaterials.size());
    auto defaultMaterial = [&]() {
        if (defaultId == UINT32_MAX) {
            defaultId = uint32_t(scene.materials.size());
            scene.materials.push_back(Material{});
        }
        return defaultId;
    };
    for (size_t i = 0; i < used.size(); ++i) {
        const std::string& name = summary.usedMaterials[i];
        auto it = byName.find(name);
        if (it == byName.end()) it = byName.find(name.substr(0, name.find_first_of(" \t")));
        if (it != byName.end()) {
            used[i] = it->second;
        } else {
            warn += "material " + shown(name) + " not found; using the default material\n";
            used[i] = defaultMaterial();
        }
    }
    std::vector<uint32_t> ids(summary.faceMaterials.size());
    for (size_t face = 0; face < ids.size(); ++face) {
        const int32_t m = summary.faceMaterials[face];
        ids[face] = m < 0 ? defaultMaterial() : used[size_t(m)];
    }
    return ids;
}

Scene buildScene(const std::string& path, const ObjSummary& summary, const tinyobj::attrib_t& attrib,
                 const std::vector<tinyobj::shape_t>& shapes,
                 const std::vector<tinyobj::material_t>& mtls, const MtlLibraryReader& reader, std::string& warn) {
    auto internal = [&](const std::string& what) {
        return Error(path + ": internal error: tinyobjloader disagrees with the validator (" + what +
                     ")");
    };
    Scene scene;
    scene.name = path;

    // Vertices, in world coordinates and double precision (tinyobjloader's double build): they
    // become local, world − origin rounded to float once, when the triangles are known. The
    // validator bounded every coordinate; tinyobjloader's own (less exact) number parser is
    // checked once more here.
    const size_t nv = attrib.vertices.size() / 3;
    if (nv != summary.vertexCount) internal("vertex count");
    static_assert(sizeof(tinyobj::real_t) == sizeof(double), "tinyobjloader's double-precision build expected");
    std::vector<glm::dvec3> world(nv);
    constexpr double kFloatMax = double(std::numeric_limits<float>::max());
    for (size_t i = 0; i < nv; ++i) {
        const glm::dvec3 p(attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2]);
        if (!(std::abs(p.x) <= kFloatMax && std::abs(p.y) <= kFloatMax && std::abs(p.z) <= kFloatMax))
            throw Error(at(path, summary.vertexLines[i]) +
                        ": vertex coordinate is out of single-precision range");
        world[i] = p;
    }

    const std::vector<uint32_t> materialOf = faceMaterials(scene, summary, mtls, warn);

    // Faces -> fan triangles (v0, vk, vk+1).
    scene.triangles.reserve(summary.triangleCount);
    scene.materialIds.reserve(summary.triangleCount);
    size_t face = 0;
    for (const tinyobj::shape_t& shape : shapes) {
        const tinyobj::mesh_t& mesh = shape.mesh;
        size_t first = 0;
        for (size_t f = 0; f < mesh.num_face_vertices.size(); ++f, ++face) {
            if (face >= summary.faceSizes.size()) internal("face count");
            const size_t n = summary.faceSizes[face];
            if ((n & 0xFF) != mesh.num_face_vertices[f] || first + n > mesh.indices.size())
                internal("face size");
            if (face >= materialOf.size()) internal("face materials");
            const uint32_t material = materialOf[face];
            auto vertex = [&](size_t k) -> uint32_t {
                const int v = mesh.indices[first + k].vertex_index;
                if (v < 0 || size_t(v) >= nv) throw internal("vertex index");
                return uint32_t(v);
            };
            const uint32_t v0 = vertex(0);
            for (size_t k = 1; k + 1 < n; ++k) {
                scene.triangles.emplace_back(v0, vertex(k), vertex(k + 1));
                scene.materialIds.push_back(material);
                addCornerNormals(scene, attrib, mesh, first, k);
                addCornerUVs(scene, attrib, mesh, first, k);
            }
            first += n;
        }
        if (first != mesh.indices.size()) internal("index count");
    }
    if (face != summary.faceSizes.size()) internal("face count");
    // Shading normals only where every corner of the file has one.
    if (scene.cornerNormals.size() != 3 * scene.triangles.size()) scene.cornerNormals.clear();
    // Texture coordinates likewise.
    if (scene.cornerUVs.size() != 3 * scene.triangles.size()) scene.cornerUVs.clear();
    attachTextures(scene, mtls, reader, warn);
    if (scene.materials.empty()) scene.materials.push_back(Material{});
    scene.setWorldVertices(world);
    // Without vn: normals computed from the faces (scene/normals.h), smooth within the crease angle.
    computeCornerNormals(scene);
    return scene;
}

}  // namespace

Scene loadObj(const std::string& path) {
    std::string text = readTextFile(path);

    ObjSummary summary = ObjValidator(text, path).run();
    if (summary.faceSizes.empty())
        throw Error(path + ": no triangles (" + std::to_string(summary.vertexCount) +
                    " vertices, no faces; points and lines are not rendered)");

    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    MtlLibraryReader mtlReader(path);
    std::istringstream in(std::move(text));
    const bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, &mtlReader,
                                     /*triangulate=*/false, /*default_vcols_fallback=*/false);
    if (!ok) throw Error(path + ": " + (err.empty() ? std::string("tinyobjloader failed") : err));
    if (!err.empty()) warn += err;

    Scene scene = buildScene(path, summary, attrib, shapes, materials, mtlReader, warn);
    // An OBJ has no light but its emissive materials': without them, the view's own (scene.h
    // cameraLight); with them, they alone light it.
    scene.lightFollowsCamera = !scene.emitsLight();
    printWarnings(warn, path);
    return scene;
}

}  // namespace gt
