// loadObj(): the fixtures under tests/scene/data, files written at test time for every error
// case and text encoding, the awkward real-world files of assimp-testmodels, and a mutation
// fuzz that must only ever produce scenes or gt::Error.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "scene/obj_loader.h"
#include "scene/text_file.h"
#include "util/error.h"

namespace fs = std::filesystem;

namespace gt {
namespace {

const std::string kDataDir = std::string(GT_SOURCE_DIR) + "/tests/scene/data";
const std::string kAssimpObjDir = "/usr/share/assimp/models/OBJ";

// A fresh directory per test, removed afterwards.
class ObjLoaderTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ =
            fs::temp_directory_path() / ("gt-scene-" + std::to_string(::getpid()) + "-" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    std::string write(const std::string& name, const std::string& bytes) {
        const std::string path = (dir_ / name).string();
        std::ofstream(path, std::ios::binary) << bytes;
        return path;
    }
    fs::path dir_;
};

// The message of the gt::Error that loading `path` throws ("" and a failure if none).
std::string loadError(const std::string& path) {
    try {
        loadObj(path);
    } catch (const Error& e) {
        return e.what();
    }
    ADD_FAILURE() << path << " loaded, but an error was expected";
    return "";
}

#define EXPECT_CONTAINS(haystack, needle) \
    EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "in: " << (haystack)

// Structural invariants every loaded scene must satisfy.
void expectValidScene(const Scene& s) {
    ASSERT_FALSE(s.materials.empty());
    ASSERT_EQ(s.materialIds.size(), s.triangles.size());
    for (size_t i = 0; i < s.triangles.size(); ++i) {
        for (int k = 0; k < 3; ++k) ASSERT_LT(s.triangles[i][k], s.vertices.size()) << "triangle " << i;
        ASSERT_LT(s.materialIds[i], s.materials.size()) << "triangle " << i;
    }
    for (const glm::vec3& v : s.vertices)
        ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z));
}

bool sameGeometry(const Scene& a, const Scene& b) {
    return a.vertices == b.vertices && a.triangles == b.triangles && a.materialIds == b.materialIds;
}

// UTF-8 (ASCII) text to UTF-16 with a byte-order mark.
std::string toUtf16(const std::string& ascii, bool bigEndian) {
    std::string out = bigEndian ? "\xFE\xFF" : "\xFF\xFE";
    for (char c : ascii) {
        if (bigEndian) out += '\0', out += c;
        else out += c, out += '\0';
    }
    return out;
}

const char* kQuad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";

// ---------------------------------------------------------------------------------------------
// Fixtures in the repository.

TEST(ObjLoader, LoadsFixtureInFileOrderWithMaterials) {
    const Scene s = loadObj(kDataDir + "/shapes.obj");
    expectValidScene(s);
    EXPECT_EQ(s.vertices.size(), 9u);
    // triangle, quad (2), pentagon (3, fan), relative-index triangle; point and line ignored.
    const std::vector<glm::uvec3> expected = {{0, 1, 2}, {0, 1, 2}, {0, 2, 3}, {4, 5, 6},
                                              {4, 6, 7}, {4, 7, 8}, {5, 6, 7}};
    EXPECT_EQ(s.triangles, expected);
    // Materials in MTL order: blue = 0, red = 1.
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[0].name, "blue");
    EXPECT_EQ(s.materials[1].name, "red");
    EXPECT_FLOAT_EQ(s.materials[0].albedo.b, 0.9f);
    EXPECT_FLOAT_EQ(s.materials[1].albedo.r, 0.9f);
    EXPECT_EQ(s.materialIds, (std::vector<uint32_t>{1, 0, 0, 0, 0, 0, 1}));
    EXPECT_EQ(s.name, kDataDir + "/shapes.obj");
    EXPECT_FLOAT_EQ(s.vertices[7].x, 2.5f);
}

TEST(ObjLoader, MissingMaterialLibraryFallsBackToDefault) {
    const Scene s = loadObj(kDataDir + "/missing_mtl.obj");
    expectValidScene(s);
    ASSERT_EQ(s.triangles.size(), 1u);
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].name, "default");
    EXPECT_EQ(s.materialIds[0], 0u);
}

// ---------------------------------------------------------------------------------------------
// Errors: each names the file, and the line where there is one.

TEST_F(ObjLoaderTest, MissingFile) {
    const std::string path = (dir_ / "nope.obj").string();
    EXPECT_EQ(loadError(path), path + ": no such file");
    EXPECT_CONTAINS(loadError(path + "/inside.obj"), "no such file");
    EXPECT_CONTAINS(loadError(""), "empty file path");
}

TEST_F(ObjLoaderTest, DirectoryIsNotAFile) {
    fs::create_directory(dir_ / "dir.obj");
    const std::string path = (dir_ / "dir.obj").string();
    EXPECT_EQ(loadError(path), path + ": is a directory, not a file");
}

TEST_F(ObjLoaderTest, NonRegularFile) {
    EXPECT_EQ(loadError("/dev/null"), "/dev/null: not a regular file");
    const std::string fifo = (dir_ / "pipe.obj").string();
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_EQ(loadError(fifo), fifo + ": not a regular file");  // and does not block
}

// A file that opens but cannot be read (Linux: page 0 of our own address space).
TEST(ObjLoader, ReadError) {
    if (!fs::exists("/proc/self/mem")) GTEST_SKIP() << "no /proc/self/mem";
    EXPECT_EQ(loadError("/proc/self/mem"), "/proc/self/mem: read error: Input/output error");
}

TEST_F(ObjLoaderTest, UnreadableFile) {
    const std::string path = write("locked.obj", kQuad);
    ::chmod(path.c_str(), 0);
    if (::geteuid() != 0) {
        EXPECT_CONTAINS(loadError(path), path + ": cannot open");
        return;
    }
    // Root reads mode-000 files, so the load runs in a child that has dropped to an
    // unprivileged user (nobody); the folder is made traversable for it.
    ::chmod(dir_.c_str(), 0755);
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        ::close(fds[0]);
        if (::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(2);
        const std::string msg = loadError(path);
        const ssize_t n = ::write(fds[1], msg.data(), msg.size());
        ::_exit(n == ssize_t(msg.size()) ? 0 : 3);
    }
    ::close(fds[1]);
    std::string msg;
    char buf[512];
    for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) msg.append(buf, size_t(n));
    ::close(fds[0]);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "child could not drop to user nobody";
    // "cannot open" for the file itself; "cannot access" where a folder above it is closed to
    // that user too (a root made with mktemp is mode 700): either way the file and the reason.
    EXPECT_CONTAINS(msg, path + ": cannot ");
    EXPECT_CONTAINS(msg, "Permission denied");
}

TEST_F(ObjLoaderTest, BinaryGarbage) {
    const std::string nul = write("nul.obj", std::string("v 0 0 0\nv 1\0 0 0\n", 17));
    EXPECT_CONTAINS(loadError(nul), nul + ":2: binary data (byte 0x00");

    const std::string ctrl = write("ctrl.obj", "v 0 0 0\n\nv 1 \x01 0\n");
    EXPECT_CONTAINS(loadError(ctrl), ctrl + ":3: binary data (byte 0x01");

    // Pseudo-random bytes (a fixed LCG), like a mis-named image or archive.
    std::string noise(4096, '\0');
    uint32_t x = 12345;
    for (char& c : noise) c = char((x = x * 1664525u + 1013904223u) >> 24);
    const std::string bin = write("noise.obj", noise);
    EXPECT_CONTAINS(loadError(bin), bin + ":");
    EXPECT_CONTAINS(loadError(bin), "binary data");
}

TEST_F(ObjLoaderTest, MalformedVertices) {
    const std::string few = write("few.obj", "# header\nv 0 0 0\nv 1 2\nf 1 2 3\n");
    EXPECT_EQ(loadError(few), few + ":3: vertex needs 3 coordinates, found 2");

    const std::string none = write("none.obj", "v\n");
    EXPECT_EQ(loadError(none), none + ":1: vertex needs 3 coordinates, found 0");

    const std::string word = write("word.obj", "v 1 abc 2\n");
    EXPECT_EQ(loadError(word), word + ":1: bad number 'abc' in vertex");

    for (const char* bad : {"3.1+e2", "1e", "1.5.2", "0x10", "1,5", "--1", ".", "+", "1e+"}) {
        const std::string path = write("num.obj", std::string("v 0 0 0\nv 0 ") + bad + " 0\n");
        EXPECT_EQ(loadError(path), path + ":2: bad number '" + bad + "' in vertex") << bad;
    }
}

TEST_F(ObjLoaderTest, NonFiniteCoordinates) {
    for (const char* bad : {"nan", "NaN", "-nan", "inf", "-Infinity", "+INF"}) {
        const std::string path = write("nf.obj", std::string("v 0 0 0\nv 1 1 0\nv 0 ") + bad + " 0\n");
        EXPECT_EQ(loadError(path), path + ":3: vertex coordinate '" + bad + "' is not a finite number")
            << bad;
    }
    // Finite in text, but not as a float.
    for (const char* big : {"1e39", "-3.5e38", "1e400", "1e-400"}) {
        const std::string path = write("big.obj", std::string("v ") + big + " 0 0\n");
        EXPECT_EQ(loadError(path),
                  path + ":1: vertex coordinate '" + big + "' is out of single-precision range")
            << big;
    }
}

TEST_F(ObjLoaderTest, FaceIndexErrors) {
    // The canonical message: a face at line 12 refers past the 5 vertices of the file.
    const std::string bad = write("bad.obj",
                                  "# 1\n# 2\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 2 0\n# 8\n# 9\n"
                                  "f 1 2 3\n\nf 1 2 7\n");
    EXPECT_EQ(loadError(bad), bad + ":12: face index 7 out of range (file has 5 vertices)");

    const std::string zero = write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
    EXPECT_EQ(loadError(zero), zero + ":4: face index 0 is invalid (OBJ indices start at 1)");

    // Relative indices count back from the vertices read so far (3 here, 5 in the file).
    const std::string rel =
        write("rel.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\nv 5 5 5\nv 6 6 6\n");
    EXPECT_EQ(loadError(rel), rel + ":4: face index -4 out of range (3 vertices before this line)");

    const std::string huge =
        write("huge.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999999\n");
    EXPECT_EQ(loadError(huge),
              huge + ":4: face index 99999999999999999999999 out of range (file has 3 vertices)");

    const std::string hugeNeg = write("hugeneg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4294967296\n");
    EXPECT_CONTAINS(loadError(hugeNeg), hugeNeg + ":4: face index -4294967296 out of range");

    const std::string vt0 = write("vt0.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/0 2/1 3/1\n");
    EXPECT_EQ(loadError(vt0),
              vt0 + ":5: texture coordinate index 0 is invalid (OBJ indices start at 1)");

    const std::string vn0 = write("vn0.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//0 2 3\n");
    EXPECT_EQ(loadError(vn0), vn0 + ":4: normal index 0 is invalid (OBJ indices start at 1)");

    for (const char* ref : {"1/2/3/4", "1//", "1/", "a", "1.5", "/1", "1/x/2", "--1"}) {
        const std::string path =
            write("ref.obj", std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf ") + ref + " 2 3\n");
        EXPECT_EQ(loadError(path),
                  path + ":5: bad face vertex '" + ref + "' (expected v, v/vt, v//vn or v/vt/vn)")
            << ref;
    }

    const std::string two = write("two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n");
    EXPECT_EQ(loadError(two), two + ":3: face has 2 vertices (needs at least 3)");
}

TEST_F(ObjLoaderTest, NoTriangles) {
    for (const auto& [name, text] :
         std::map<std::string, std::string>{{"empty.obj", ""},
                                            {"comments.obj", "# nothing here\n\n   \n"},
                                            {"verts.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"},
                                            {"points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2 3\n"},
                                            {"lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3 1\n"},
                                            {"bom.obj", "\xEF\xBB\xBF"}}) {
        const std::string path = write(name, text);
        EXPECT_CONTAINS(loadError(path), path + ": no triangles");
    }
}

TEST_F(ObjLoaderTest, BadUtf16) {
    std::string odd = toUtf16(kQuad, false);
    odd.pop_back();
    const std::string path = write("odd.obj", odd);
    EXPECT_EQ(loadError(path), path + ": truncated UTF-16 text (odd number of bytes)");

    std::string lone = toUtf16("v 0 0 0\nv ", false);
    lone.append("\x00\xD8", 2);  // a high surrogate with nothing after it
    const std::string path2 = write("lone.obj", lone);
    EXPECT_EQ(loadError(path2), path2 + ":2: invalid UTF-16 (unpaired surrogate)");
}

// ---------------------------------------------------------------------------------------------
// Text variations that must load, and load identically.

TEST_F(ObjLoaderTest, LineEndingsEncodingsAndFinalNewline) {
    const Scene ref = loadObj(write("lf.obj", kQuad));
    ASSERT_EQ(ref.triangles.size(), 2u);

    auto replaceAll = [](std::string s, const std::string& from, const std::string& to) {
        for (size_t p = 0; (p = s.find(from, p)) != std::string::npos; p += to.size())
            s.replace(p, from.size(), to);
        return s;
    };
    const std::map<std::string, std::string> variants = {
        {"crlf.obj", replaceAll(kQuad, "\n", "\r\n")},
        {"cr.obj", replaceAll(kQuad, "\n", "\r")},
        {"nofinal.obj", std::string(kQuad, std::strlen(kQuad) - 1)},
        {"utf8bom.obj", std::string("\xEF\xBB\xBF") + kQuad},
        {"utf16le.obj", toUtf16(kQuad, false)},
        {"utf16be.obj", toUtf16(replaceAll(kQuad, "\n", "\r\n"), true)},
        {"spaces.obj", replaceAll(replaceAll(kQuad, " ", " \t  "), "\n", "  \t\n")},
        {"comments.obj", replaceAll(kQuad, "\n", "  # trailing comment\n")},
    };
    for (const auto& [name, text] : variants) {
        SCOPED_TRACE(name);
        const Scene s = loadObj(write(name, text));
        expectValidScene(s);
        EXPECT_TRUE(sameGeometry(s, ref));
    }
    // Line numbers count CR, LF and CRLF line ends alike.
    const std::string cr = write("crerr.obj", "v 0 0 0\rv 1 0 0\r\nv 0 1\nf 1 2 3\r");
    EXPECT_EQ(loadError(cr), cr + ":3: vertex needs 3 coordinates, found 2");
    const std::string be = write("beerr.obj", toUtf16("v 0 0 0\r\nv 1 0 0\r\nf 1 2 5\r\n", true));
    EXPECT_EQ(loadError(be), be + ":3: face index 5 out of range (file has 2 vertices)");
}

TEST_F(ObjLoaderTest, NumberFormats) {
    const Scene s =
        loadObj(write("nums.obj", "v +1 2. -.5\nv 1e2 2.E1 +3.1e-2\nv 0.000001 -0 1E+2\nf 1 2 3\n"));
    ASSERT_EQ(s.vertices.size(), 3u);
    EXPECT_FLOAT_EQ(s.vertices[0].x, 1.0f);
    EXPECT_FLOAT_EQ(s.vertices[0].y, 2.0f);
    EXPECT_FLOAT_EQ(s.vertices[0].z, -0.5f);
    EXPECT_FLOAT_EQ(s.vertices[1].x, 100.0f);
    EXPECT_FLOAT_EQ(s.vertices[1].y, 20.0f);
    EXPECT_FLOAT_EQ(s.vertices[1].z, 0.031f);
    EXPECT_FLOAT_EQ(s.vertices[2].z, 100.0f);
}

TEST_F(ObjLoaderTest, VertexColorsAndW) {
    const Scene s = loadObj(write("cols.obj", "v 0 0 0 1 0 0\nv 1 0 0 1.0\nv 0 1 0 0 0 1\nf 1 2 3\n"));
    ASSERT_EQ(s.vertices.size(), 3u);
    EXPECT_EQ(s.vertices[1], glm::vec3(1, 0, 0));
}

TEST_F(ObjLoaderTest, ForwardAndRelativeReferences) {
    const Scene s =
        loadObj(write("fwd.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf -1 -3 -2\n"));
    const std::vector<glm::uvec3> expected = {{0, 1, 2}, {3, 1, 2}};
    EXPECT_EQ(s.triangles, expected);
}

// Large polygons: more than 255 vertices (tinyobjloader keeps face sizes in an unsigned char)
// on one very long line, fan-triangulated in order.
TEST_F(ObjLoaderTest, LongLinesAndLargePolygons) {
    const int n = 1000;
    std::string text = "# " + std::string(3 << 20, 'x') + "\n";  // a 3 MiB comment line
    for (int i = 0; i < n; ++i) {
        const double a = 2.0 * M_PI * i / n;
        text += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
    }
    text += "f";
    for (int i = 1; i <= n; ++i) text += " " + std::to_string(i) + "//1";
    text += "\nvn 0 0 1\nf 1 2 3";
    const Scene s = loadObj(write("long.obj", text));
    expectValidScene(s);
    ASSERT_EQ(s.triangles.size(), size_t(n - 2 + 1));
    for (int k = 0; k < n - 2; ++k) ASSERT_EQ(s.triangles[k], glm::uvec3(0, k + 1, k + 2));
    EXPECT_EQ(s.triangles.back(), glm::uvec3(0, 1, 2));
}

// Lines tinyobjloader would allocate for in proportion to numbers they contain (tags ask for up
// to 3 x 8192 values each) are skipped, so a small file stays cheap.
TEST_F(ObjLoaderTest, AbsurdCountsStayCheap) {
    std::string text = "# Vertices: 99999999999999\n";
    for (int i = 0; i < 20000; ++i) text += "t crease 8192/8192/8192\n";
    for (int i = 0; i < 2000; ++i) text += "p 1 2 3\nl 1 2 3\n";
    text += std::string(kQuad);
    const Scene s = loadObj(write("tags.obj", text));
    EXPECT_EQ(s.triangles.size(), 2u);
}

TEST_F(ObjLoaderTest, UnreadableMaterialLibraryIsAWarning) {
    fs::create_directory(dir_ / "lib.mtl");
    write("bin.mtl", std::string("newmtl x\0\0\0", 11));
    write("utf16.mtl", toUtf16("newmtl wide\nKd 0.25 0.5 0.75\n", false));
    const Scene s =
        loadObj(write("m.obj", std::string("mtllib lib.mtl\nmtllib bin.mtl\nmtllib utf16.mtl\n") +
                                   "usemtl wide\n" + kQuad + "usemtl missing\nf 1 3 4\n"));
    expectValidScene(s);
    ASSERT_EQ(s.triangles.size(), 3u);
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[0].name, "wide");
    EXPECT_FLOAT_EQ(s.materials[0].albedo.g, 0.5f);
    EXPECT_EQ(s.materials[1].name, "default");
    EXPECT_EQ(s.materialIds, (std::vector<uint32_t>{0, 0, 1}));
}

// usemtl names are whole lines (spaces included), matched exactly first, then by first word.
TEST_F(ObjLoaderTest, MaterialNamesWithSpaces) {
    write("spaces.mtl", "newmtl two words  \nKd 0.5 0.5 0.5\nnewmtl Hard\nKd 1 0 0\n");
    const Scene s =
        loadObj(write("spaces.obj", std::string("mtllib spaces.mtl\nusemtl\ttwo words \n") + kQuad +
                                        "usemtl Hard wood\nf 1 3 4\nusemtl two\nf 2 3 4\n"));
    ASSERT_EQ(s.materials.size(), 3u);
    EXPECT_EQ(s.materials[0].name, "two words");
    EXPECT_EQ(s.materials[1].name, "Hard");
    EXPECT_EQ(s.materials[2].name, "default");
    EXPECT_EQ(s.materialIds, (std::vector<uint32_t>{0, 0, 1, 2}));
}

TEST_F(ObjLoaderTest, MaterialColoursAreSanitised) {
    write("odd.mtl", "newmtl hot\nKd 2 -1 1e999\n");
    const Scene s = loadObj(write("odd.obj", std::string("mtllib odd.mtl\nusemtl hot\n") + kQuad));
    ASSERT_EQ(s.materials.size(), 1u);
    const glm::vec3 a = s.materials[0].albedo;
    EXPECT_FLOAT_EQ(a.r, 1.0f);
    EXPECT_FLOAT_EQ(a.g, 0.0f);
    EXPECT_TRUE(std::isfinite(a.b) && a.b >= 0.0f && a.b <= 1.0f);
}

// Random edits of a valid file: every outcome is a valid scene or a gt::Error.
TEST_F(ObjLoaderTest, MutationFuzzNeverCrashes) {
    std::ifstream in(kDataDir + "/shapes.obj", std::ios::binary);
    const std::string original((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_FALSE(original.empty());
    write("shapes.mtl", "newmtl red\nKd 1 0 0\n");
    const std::string alphabet = " \t\r\n/-+.0123456789eEfvnlpt#\xff\x01";
    uint64_t x = 0x9E3779B97F4A7C15ull;
    auto rnd = [&](size_t n) {
        x ^= x << 13, x ^= x >> 7, x ^= x << 17;
        return size_t(x % n);
    };
    int loaded = 0, rejected = 0;
    for (int iter = 0; iter < 600; ++iter) {
        std::string text = original;
        const int edits = 1 + int(rnd(4));
        for (int e = 0; e < edits; ++e) {
            const size_t pos = rnd(text.size());
            switch (rnd(3)) {
                case 0:
                    text[pos] = alphabet[rnd(alphabet.size())];
                    break;
                case 1:
                    text.insert(pos, 1, alphabet[rnd(alphabet.size())]);
                    break;
                default:
                    text.erase(pos, 1 + rnd(8));
                    break;
            }
        }
        const std::string path = write("shapes.obj", text);
        try {
            const Scene s = loadObj(path);
            expectValidScene(s);
            ++loaded;
        } catch (const Error& e) {
            ASSERT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
            ++rejected;
        }
    }
    EXPECT_GT(loaded, 0);
    EXPECT_GT(rejected, 0);
}

// ---------------------------------------------------------------------------------------------
// assimp-testmodels: awkward real files.

class AssimpObjTest : public ::testing::Test {
protected:
    void SetUp() override {
        if (!fs::is_directory(kAssimpObjDir))
            GTEST_SKIP() << kAssimpObjDir << " is missing (Debian package assimp-testmodels)";
    }
    static std::string file(const std::string& name) { return kAssimpObjDir + "/" + name; }
};

TEST_F(AssimpObjTest, LoadWithExpectedTriangleCounts) {
    // Triangles = sum over faces of (vertices - 2).
    const std::map<std::string, size_t> expected = {
        {"box.obj", 12},
        {"box_UTF16BE.obj", 12},             // UTF-16 BE with BOM, CRLF
        {"box_longline.obj", 944},           // a face line of ~1900 characters
        {"box_without_lineending.obj", 12},  // no final newline
        {"box_mat_with_spaces.obj", 12},
        {"concave_polygon.obj", 64},      // one 66-gon (fanned)
        {"cube_mtllib_after_g.obj", 12},  // CRLF, its library is missing
        {"cube_usemtl.obj", 12},
        {"cube_with_vertexcolors.obj", 12},
        {"cube_with_vertexcolors_uni.obj", 12},
        {"empty_mat.obj", 256},
        {"multiple_spaces.obj", 1},
        {"regr01.obj", 2710},
        {"regr_3429812.obj", 4},
        {"space_in_material_name.obj", 64},
        {"spider.obj", 1368},
        {"testmixed.obj", 12},  // points and lines mixed with six quads
        {"WusonOBJ.obj", 3732},
    };
    for (const auto& [name, triangles] : expected) {
        SCOPED_TRACE(name);
        if (!fs::exists(file(name))) continue;
        const Scene s = loadObj(file(name));
        expectValidScene(s);
        EXPECT_EQ(s.triangles.size(), triangles);
        EXPECT_FALSE(s.bounds().empty());
    }
}

TEST_F(AssimpObjTest, Utf16MatchesPlainBox) {
    if (!fs::exists(file("box_UTF16BE.obj")) || !fs::exists(file("box.obj"))) GTEST_SKIP();
    EXPECT_TRUE(sameGeometry(loadObj(file("box_UTF16BE.obj")), loadObj(file("box.obj"))));
}

TEST_F(AssimpObjTest, SpiderMaterials) {
    if (!fs::exists(file("spider.obj"))) GTEST_SKIP();
    const Scene s = loadObj(file("spider.obj"));
    bool found = false;
    for (const Material& m : s.materials)
        if (m.name == "Skin") {
            found = true;
            EXPECT_NEAR(m.albedo.r, 0.827451f, 1e-6f);
            EXPECT_NEAR(m.albedo.g, 0.792157f, 1e-6f);
            EXPECT_NEAR(m.albedo.b, 0.772549f, 1e-6f);
        }
    EXPECT_TRUE(found);
}

TEST_F(AssimpObjTest, MaterialNamesWithSpaces) {
    for (const auto& [name, material] : std::map<std::string, std::string>{
             {"box_mat_with_spaces.obj", "Material name with many, many spaces"},
             {"space_in_material_name.obj", "Hard Shiny Plastic White"}}) {
        SCOPED_TRACE(name);
        if (!fs::exists(file(name))) continue;
        const Scene s = loadObj(file(name));
        for (uint32_t m : s.materialIds) ASSERT_EQ(s.materials[m].name, material);
    }
}

TEST_F(AssimpObjTest, CleanErrorsForUnusableFiles) {
    const std::map<std::string, std::string> expected = {
        {"number_formats.obj", ":11: bad number '3.1+e2' in vertex"},
        {"point_cloud.obj", ": no triangles"},
        {"testline.obj", ": no triangles"},
        {"testpoints.obj", ": no triangles"},
    };
    for (const auto& [name, message] : expected) {
        SCOPED_TRACE(name);
        if (!fs::exists(file(name))) continue;
        EXPECT_CONTAINS(loadError(file(name)), file(name) + message);
    }
}

// Whatever else is in the directory: a valid scene or a gt::Error naming the file.
TEST_F(AssimpObjTest, EveryFileLoadsOrFailsCleanly) {
    int files = 0;
    for (const auto& entry : fs::directory_iterator(kAssimpObjDir)) {
        const std::string path = entry.path().string();
        SCOPED_TRACE(path);
        ++files;
        try {
            expectValidScene(loadObj(path));
        } catch (const Error& e) {
            EXPECT_CONTAINS(e.what(), path);
        }
    }
    EXPECT_GT(files, 0);
}

// ---------------------------------------------------------------------------------------------
// The project's shared meshes (../shared/assets), when present: counts and boxes as their
// README lists them.

TEST(SharedAssets, CountsAndBounds) {
    const std::string dir = GT_SHARED_ASSETS;
    if (!fs::is_directory(dir)) GTEST_SKIP() << dir << " is missing";
    struct Expected {
        const char* file;
        size_t triangles, vertices;
        glm::vec3 lo, hi;
    };
    const Expected expected[] = {
        {"bunny.obj", 69451, 35947, {-0.09469f, 0.032987f, -0.061874f}, {0.061009f, 0.187321f, 0.0588f}},
        {"bunny_lowres.obj",
         3674,
         1839,
         {-4.95847f, -0.003149f, -3.72983f},
         {4.94885f, 9.65475f, 3.81064f}},
        {"teapot.obj", 6320, 3644, {-3.0f, 0.0f, -2.0f}, {3.434f, 3.15f, 2.0f}},
        {"cornell_box.obj", 32, 64, {0.0f, 0.0f, 0.0f}, {556.0f, 548.8f, 559.2f}},
        {"sponza_dabrovic.obj",
         66454,
         39999,
         {-17.4028f, -0.906689f, -7.79851f},
         {17.4172f, 15.6533f, 7.80149f}},
    };
    for (const Expected& e : expected) {
        SCOPED_TRACE(e.file);
        const std::string path = dir + "/" + e.file;
        if (!fs::exists(path)) continue;
        const Scene s = loadObj(path);
        expectValidScene(s);
        EXPECT_EQ(s.triangles.size(), e.triangles);
        EXPECT_EQ(s.vertices.size(), e.vertices);
        const Bounds b = s.bounds();
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(b.lo[k], e.lo[k], 1e-5f * (1.0f + std::fabs(e.lo[k])));
            EXPECT_NEAR(b.hi[k], e.hi[k], 1e-5f * (1.0f + std::fabs(e.hi[k])));
        }
    }
}

}  // namespace
}  // namespace gt
