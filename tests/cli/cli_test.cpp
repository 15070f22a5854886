// The gridtrace binary on bad input: every case must end in a non-zero exit (not a signal, not
// a hang, no sanitizer report) with a message naming the file (and line or key) or the flag and
// its valid range, and must leave an existing output file untouched.
//
// Cli.* cases fail before Vulkan is initialised and need no GPU. CliGpu.* (kept few: CI has two
// cores) render for real on whatever device there is (lavapipe in CI); the sanitizer job skips
// them, since Mesa is not built with the sanitizers.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "util/io.h"

extern char** environ;

namespace fs = std::filesystem;

namespace gt {
namespace {

#define EXPECT_CONTAINS(haystack, needle) \
    EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "in: " << (haystack)

struct RunResult {
    int exitCode = -1;    // when the process exited
    int signal = 0;       // when a signal ended it
    bool timedOut = false;
    std::string output;   // stdout and stderr together
};

// Runs gridtrace with `args`, output captured, killed (SIGKILL) after `timeout` or, when
// killAfter is set, after that long (to simulate an interrupted run).
RunResult runGridtrace(const std::vector<std::string>& args, const fs::path& dir,
                       std::chrono::milliseconds timeout = std::chrono::seconds(120),
                       bool killOnTimeoutIsExpected = false) {
    const std::string outFile = (dir / "output.txt").string();
    std::vector<std::string> argv = {GT_GRIDTRACE};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> cargv;
    for (std::string& a : argv) cargv.push_back(a.data());
    cargv.push_back(nullptr);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, outFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, cargv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    RunResult r;
    if (rc != 0) {
        ADD_FAILURE() << "cannot start " << argv[0] << ": " << std::strerror(rc);
        return r;
    }

    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    for (;;) {
        const pid_t w = waitpid(pid, &status, WNOHANG);
        if (w == pid) break;
        if (std::chrono::steady_clock::now() > deadline) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            r.timedOut = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (WIFEXITED(status)) r.exitCode = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    std::ifstream in(outFile, std::ios::binary);
    r.output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (r.timedOut && !killOnTimeoutIsExpected) ADD_FAILURE() << "gridtrace hung:\n" << r.output;
    return r;
}

std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Files in `dir` whose name contains ".tmp." (what writeFileAtomic leaves behind if it fails).
std::vector<std::string> tempLeftovers(const fs::path& dir) {
    std::vector<std::string> found;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().find(".tmp.") != std::string::npos) found.push_back(e.path().string());
    return found;
}

class Cli : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / ("gt-cli-" + std::to_string(::getpid()) + "-" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        // An existing output that no failing run may touch.
        precious_ = write("precious.png", "not really a PNG, but it must survive\n");
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    std::string write(const std::string& name, const std::string& bytes) {
        const fs::path p = dir_ / name;
        std::ofstream(p, std::ios::binary) << bytes;
        return p.string();
    }

    // Runs `render ARGS --out precious.png` and checks everything a rejected run must do;
    // returns the output for the caller's checks of the message.
    std::string expectRejected(std::vector<std::string> args) {
        const std::string before = readFile(precious_);
        args.insert(args.begin(), "render");
        if (std::find(args.begin(), args.end(), "--out") == args.end()) {
            args.push_back("--out");
            args.push_back(precious_);
        }
        std::string cmd;
        for (const std::string& a : args) cmd += " " + a;
        const RunResult r = runGridtrace(args, dir_);
        EXPECT_FALSE(r.timedOut) << cmd;
        EXPECT_EQ(r.signal, 0) << cmd << ": killed by signal " << r.signal << "\n" << r.output;
        EXPECT_NE(r.exitCode, 0) << cmd << ": accepted\n" << r.output;
        EXPECT_NE(r.exitCode, 2) << cmd << ": internal error instead of a clear message\n" << r.output;
        for (const char* marker : {"Sanitizer", "runtime error:", "terminate called", "Assertion"})
            EXPECT_EQ(r.output.find(marker), std::string::npos) << cmd << ":\n" << r.output;
        // Rejected before any rendering: no device was opened.
        EXPECT_EQ(r.output.find("device:"), std::string::npos) << cmd << ": got as far as the GPU\n" << r.output;
        EXPECT_EQ(readFile(precious_), before) << cmd << ": the existing output was modified";
        EXPECT_TRUE(tempLeftovers(dir_).empty()) << cmd << ": temporary files left behind";
        return r.output;
    }

    fs::path dir_;
    std::string precious_;
};

// Scene inputs: missing, empty, garbage, broken OBJ content, directories. Each message names
// the file and, where there is one, the line.
TEST_F(Cli, BadSceneFilesAreRejectedWithFileAndLine) {
    const std::string dir = dir_.string() + "/";
    write("empty.obj", "");
    write("garbage.obj", std::string("\x7f" "ELF\x02\x01\x01\0\0\0\0", 12));
    write("badindex.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
    write("zeroindex.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
    write("nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
    write("inf.obj", "v 0 0 0\nv 1 0 1e39\nv 0 1 0\nf 1 2 3\n");
    write("truncated.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2");
    write("points.obj", "v 0 0 0\nv 1 0 0\np 1 2\n");
    fs::create_directory(dir_ / "folder.obj");
    struct Case {
        std::string scene, message;
    };
    const std::vector<Case> cases = {
        {dir + "missing.obj", dir + "missing.obj: no such file"},
        {dir + "empty.obj", dir + "empty.obj: no triangles"},
        {dir + "garbage.obj", dir + "garbage.obj:1: binary data"},
        {dir + "badindex.obj", dir + "badindex.obj:4: face index 7 out of range"},
        {dir + "zeroindex.obj", dir + "zeroindex.obj:4: face index 0 is invalid"},
        {dir + "nan.obj", dir + "nan.obj:2: vertex coordinate 'nan' is not a finite number"},
        {dir + "inf.obj", dir + "inf.obj:2: vertex coordinate '1e39' is out of single-precision range"},
        {dir + "truncated.obj", dir + "truncated.obj:4: face has 2 vertices"},
        {dir + "points.obj", dir + "points.obj: no triangles"},
        {dir + "folder.obj", dir + "folder.obj: is a directory"},
        {"/dev/null", "/dev/null: not a regular file"},
        {"nonsense", "--scene nonsense: not a file and not a procedural scene"},
        {"random:0", "procedural scene 'random:0': count must be a whole number from 1 to"},
    };
    for (const Case& c : cases) {
        const std::string out = expectRejected({"--scene", c.scene});
        EXPECT_CONTAINS(out, "gridtrace: error: " + c.message);
    }
}

TEST_F(Cli, BadSceneJsonIsRejectedWithKeyOrLine) {
    const std::string dir = dir_.string() + "/";
    write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    write("badindex.obj", "v 0 0 0\nf 1 2 3\n");
    struct Case {
        std::string json, message;
    };
    const std::vector<Case> cases = {
        {"{\n  \"meshes\": [\n    {\"file\": \"tri.obj\"},\n  ]\n}", "scene.json:4:3: syntax error"},
        {"{\"meshes\": [{\"file\": \"tri.obj\"}], \"light\": [0, 0, 1e999]}", "scene.json:1:51: number overflow"},
        {R"({"meshes": [{"file": "tri.obj"}, {"file": "tri.obj", "transform": {"scale": 0}}]})",
         "scene.json: meshes[1].transform.scale: expected a finite number in [1e-06, 1000000], got 0"},
        {R"({"meshes": [{"file": "tri.obj", "trasnform": {}}]})", "scene.json: meshes[0].trasnform: unknown key"},
        {R"({"meshes": [{"file": "gone.obj"}]})", "scene.json: meshes[0].file: " + dir + "gone.obj: no such file"},
        {R"({"meshes": [{"file": "badindex.obj"}]})",
         "scene.json: meshes[0].file: " + dir + "badindex.obj:2: face index 2 out of range"},
        {R"({"meshes": [{"file": "tri.obj"}], "camera": {"eye": [0, 0, 1], "target": [0, 0, 1]}})",
         "scene.json: camera: eye and target must differ"},
        {R"({"procedural": "cornell", "camera": {"eye": [0, 0, 1], "target": [0, 0, 0], "fov": 200}})",
         "scene.json: camera.fov: expected a finite number in (0, 180), got 200"},
    };
    for (const Case& c : cases) {
        const std::string json = write("scene.json", c.json);
        const std::string out = expectRejected({"--scene", json});
        EXPECT_CONTAINS(out, "gridtrace: error: " + dir + c.message);
    }
    fs::create_directory(dir_ / "folder.json");
    EXPECT_CONTAINS(expectRejected({"--scene", dir + "folder.json"}), dir + "folder.json: is a directory");
    EXPECT_CONTAINS(expectRejected({"--scene", dir + "none.json"}), dir + "none.json: no such file");
}

// Flags: unknown ones, values out of range (the message gives the range), malformed vectors
// and sizes, NaN.
TEST_F(Cli, BadFlagsAreRejectedWithTheValidRange) {
    struct Case {
        std::vector<std::string> args;
        std::string message;
    };
    const std::vector<Case> cases = {
        {{"--bogus"}, "--bogus"},
        {{"--out", precious_, "--scene"}, "--scene"},
        {{"--fov", "200"}, "--fov: must be in (0, 180), got 200"},
        {{"--fov", "0"}, "--fov: must be in (0, 180), got 0"},
        {{"--fov", "-5"}, "--fov: must be in (0, 180), got -5"},
        {{"--fov", "nan"}, "--fov: must be in (0, 180), got nan"},
        {{"--fov", "inf"}, "--fov: must be in (0, 180), got inf"},
        {{"--fov", "45deg"}, "--fov: must be a number in (0, 180), got '45deg'"},
        {{"--lambda", "nan"}, "--lambda: must be in (0, 1000], got nan"},
        {{"--lambda", "0"}, "--lambda: must be in (0, 1000], got 0"},
        {{"--frames", "0"}, "--frames: Value 0 not in range 1 to 100000"},
        {{"--frames", "-3"}, "--frames: Value -3 not in range 1 to 100000"},
        {{"--frames", "two"}, "--frames"},
        {{"--max-per-voxel", "-1"}, "--max-per-voxel: Value -1 not in range 0 to 100000"},
        {{"--lattice-fineness", "0"}, "--lattice-fineness: must be in (0, 64], got 0"},
        {{"--lattice-fineness", "65"}, "--lattice-fineness: must be in (0, 64], got 65"},
        {{"--light", "1,2"}, "--light 1,2: expected three comma-separated numbers"},
        {{"--triangle-test", "exact"}, "--triangle-test"},
        {{"--schedule", "random"}, "--schedule"},
        {{"--res", "0x512"}, "--res 0x512: width and height must be in [1, 16384]"},
        {{"--res", "-512x512"}, "--res -512x512: width and height must be in [1, 16384]"},
        {{"--res", "20000x10"}, "--res 20000x10: width and height must be in [1, 16384]"},
        {{"--res", "512"}, "--res 512: expected WIDTHxHEIGHT"},
        {{"--groups", "0x4"}, "--groups 0x4: width and height must be in [1, 16384]"},
        {{"--eye", "1,2"}, "--eye 1,2: expected three comma-separated numbers"},
        {{"--eye", "nan,0,0"}, "--eye nan,0,0: expected three comma-separated numbers"},
        {{"--target", "0,0,1e999"}, "--target 0,0,1e999"},
        {{"--up", "0,0,0"}, "--up 0,0,0: must not be the zero vector"},
        {{"--grid", "kd"}, "--grid"},
        {{"--voxel-map", "sparse"}, "--voxel-map"},
        {{"--baseline", "--trace-only"}, "--trace-only runs the real kernel: drop --baseline"},
        {{"--out", (dir_ / "no/such/dir/x.png").string()}, "folder " + (dir_ / "no/such/dir").string() + " does not exist"},
        {{"--out", dir_.string()}, "--out " + dir_.string() + ": is a directory"},
        {{"--dump-hits", (dir_ / "nodir/hits").string()}, "--dump-hits " + (dir_ / "nodir/hits_t.bin").string()},
    };
    for (const Case& c : cases) {
        const std::string out = expectRejected(c.args);
        EXPECT_CONTAINS(out, c.message);
    }
}

TEST_F(Cli, OtherCommands) {
    RunResult r = runGridtrace({"rendr"}, dir_);
    EXPECT_NE(r.exitCode, 0);
    EXPECT_EQ(r.signal, 0);
    EXPECT_CONTAINS(r.output, "rendr");
    r = runGridtrace({"bench", "--json", (dir_ / "missing/bench.json").string()}, dir_);
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_CONTAINS(r.output, "--json " + (dir_ / "missing/bench.json").string() + ": folder");
    r = runGridtrace({"bench", "--lambda", "nan"}, dir_);
    EXPECT_NE(r.exitCode, 0);
    EXPECT_CONTAINS(r.output, "--lambda: must be in (0, 1000], got nan");
    r = runGridtrace({"render", "--help"}, dir_);
    EXPECT_EQ(r.exitCode, 0);
    EXPECT_CONTAINS(r.output, "(0, 180)");
    r = runGridtrace({"accuracy"}, dir_);
    EXPECT_NE(r.exitCode, 0);
    EXPECT_EQ(r.signal, 0);
    EXPECT_CONTAINS(r.output, "--out");
    r = runGridtrace({"accuracy", "--suite", "everything", "--out", dir_.string()}, dir_);
    EXPECT_NE(r.exitCode, 0);
    EXPECT_CONTAINS(r.output, "everything");
}

// ---------------------------------------------------------------------------------------------
// Cases that render (on lavapipe in CI).

class CliGpu : public Cli {};

// A scene file's camera is used; the new image replaces the old file in one rename; a run
// killed part-way leaves the existing file as it was.
TEST_F(CliGpu, SceneFileCameraAndAtomicOutput) {
    write("tri.obj", "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n");
    const std::string json =
        write("scene.json", R"({"meshes": [{"file": "tri.obj", "material": {"albedo": [1, 0, 0]}}],
            "light": [0, 0, 5], "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "fov": 50}})");
    RunResult r = runGridtrace({"render", "--scene", json, "--res", "16x16", "--frames", "1", "--out", precious_}, dir_);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_CONTAINS(r.output, "camera: eye 0,0,3 target 0,0,0 fov 50");
    uint32_t w = 0, h = 0;
    const std::vector<uint32_t> px = readPng(precious_, w, h);
    EXPECT_EQ(w, 16u);
    EXPECT_EQ(h, 16u);
    EXPECT_EQ(px[8 * 16 + 8] & 0xFFu, 0xFFu) << "the centre pixel should be lit red";
    EXPECT_TRUE(tempLeftovers(dir_).empty());

    // --fov overrides the file's; --eye replaces its camera.
    r = runGridtrace({"render", "--scene", json, "--res", "8x8", "--frames", "1", "--out", "", "--fov", "30"}, dir_);
    EXPECT_CONTAINS(r.output, "camera: eye 0,0,3 target 0,0,0 fov 30");
    r = runGridtrace({"render", "--scene", json, "--res", "8x8", "--frames", "1", "--out", "", "--eye", "0,0,4"}, dir_);
    EXPECT_CONTAINS(r.output, "camera: eye 0,0,4 target 0,0,0 fov 45");

    // Interrupted: a long run killed after a second.
    const std::string before = readFile(precious_);
    r = runGridtrace({"render", "--scene", "sphereflake", "--res", "2048x2048", "--frames", "100000", "--out",
                      precious_},
                     dir_, std::chrono::milliseconds(1500), /*killOnTimeoutIsExpected=*/true);
    EXPECT_TRUE(r.timedOut) << r.output;
    EXPECT_EQ(readFile(precious_), before);
}

// Runs gridtrace with one environment variable set (the device-limit and allocation-failure
// hooks of the engine), then unsets it.
RunResult runWithEnv(const char* name, const std::string& value, const std::vector<std::string>& args,
                     const fs::path& dir) {
    setenv(name, value.c_str(), 1);
    RunResult r = runGridtrace(args, dir);
    unsetenv(name);
    return r;
}

// A scene whose references pass what the device can bind (here 8 chunks of a 64 KiB range) is
// refused before its grid is built: the message names the scene, the buffer, its estimated
// size, the limit and a lambda that fits; exit 1; the existing output is untouched.
TEST_F(CliGpu, SceneTooLargeForTheDeviceIsRefusedBeforeTheBuild) {
    // 1000 triangles in 500 stacked unit squares: each crosses a whole layer of cells.
    std::string obj;
    for (int i = 0; i < 500; ++i) {
        const std::string z = std::to_string(i / 500.0);
        obj += "v 0 0 " + z + "\nv 1 0 " + z + "\nv 1 1 " + z + "\nv 0 1 " + z + "\n";
        const int b = 4 * i + 1;
        obj += "f " + std::to_string(b) + " " + std::to_string(b + 1) + " " + std::to_string(b + 2) + "\n";
        obj += "f " + std::to_string(b) + " " + std::to_string(b + 2) + " " + std::to_string(b + 3) + "\n";
    }
    const std::string file = write("layers.obj", obj);
    const std::string before = readFile(precious_);
    const std::vector<std::string> args = {"render", "--scene", file, "--grid", "uniform", "--lambda", "16",
                                           "--res", "16x16", "--frames", "1", "--out", precious_};
    RunResult r = runWithEnv("GT_DEVICE_LIMITS", "storage_range=65536", args, dir_);
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_CONTAINS(r.output, "layers.obj' does not fit");
    EXPECT_CONTAINS(r.output, "(checked before the build)");
    EXPECT_CONTAINS(r.output, "the grid references buffer needs");
    EXPECT_CONTAINS(r.output, "(estimated), more than 8 chunks of maxStorageBufferRange (0.5 MiB in all)");
    EXPECT_CONTAINS(r.output, "--grid uniform --lambda");
    EXPECT_EQ(r.output.find("grid: uniform"), std::string::npos) << "the grid was built:\n" << r.output;
    EXPECT_EQ(readFile(precious_), before);
    EXPECT_TRUE(tempLeftovers(dir_).empty());

    // The same scene on the device as it is renders, its references in one descriptor.
    r = runGridtrace({"render", "--scene", file, "--grid", "uniform", "--lambda", "16", "--res", "16x16", "--frames",
                      "1", "--out", ""}, dir_);
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_CONTAINS(r.output, " ref_chunks=1 ");
    EXPECT_CONTAINS(r.output, " texel_loads=on ");  // llvmpipe's default, where the arrays fit the views
    // Texel views of at most 4096 texels: the references' view would not hold them, so the walk
    // reads storage buffers and says so.
    r = runWithEnv("GT_DEVICE_LIMITS", "texel_elements=4096",
                   {"render", "--scene", file, "--grid", "uniform", "--lambda", "16", "--res", "16x16", "--frames", "1",
                    "--out", ""}, dir_);
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_CONTAINS(r.output, " texel_loads=off(fallback) ");
    // With a 256 KiB range its references are bound in chunks and the frame renders.
    r = runWithEnv("GT_DEVICE_LIMITS", "storage_range=262144",
                   {"render", "--scene", file, "--grid", "uniform", "--lambda", "16", "--res", "16x16", "--frames", "1",
                    "--out", ""}, dir_);
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(r.output.find(" ref_chunks=1 "), std::string::npos) << r.output;
    EXPECT_CONTAINS(r.output, " inline_tris=off(fallback) ");
    EXPECT_CONTAINS(r.output, " texel_loads=off(fallback) ");  // chunked arrays read storage buffers
    EXPECT_CONTAINS(r.output, " tri_chunks=1 ");
    // 3000 triangles (144,000 bytes) in descriptors of 64 KiB: the triangles take three chunks.
    r = runWithEnv("GT_DEVICE_LIMITS", "storage_range=65536",
                   {"render", "--scene", "random:3000", "--grid", "uniform", "--res", "16x16", "--frames", "1", "--out", ""},
                   dir_);
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_CONTAINS(r.output, " tri_chunks=3 ");
}

// An allocation that fails (out of device memory, injected) ends the run with a message naming
// the buffer and its size, exit 1, and the existing output untouched.
TEST_F(CliGpu, OutOfDeviceMemoryIsReportedWithTheBuffer) {
    const std::string before = readFile(precious_);
    RunResult r = runWithEnv("GT_FAIL_ALLOCATION", "grid references",
                             {"render", "--scene", "random:2000", "--grid", "uniform", "--res", "16x16", "--frames", "1",
                              "--out", precious_}, dir_);
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_CONTAINS(r.output, "out of memory (VK_ERROR_OUT_OF_DEVICE_MEMORY from vkAllocateMemory) allocating the grid "
                              "references buffer (");
    EXPECT_CONTAINS(r.output, "largest device-local heap");
    EXPECT_EQ(readFile(precious_), before);
    // A malformed limit is refused, not ignored.
    r = runWithEnv("GT_DEVICE_LIMITS", "storage_range=lots", {"render", "--scene", "random:10", "--out", ""}, dir_);
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_CONTAINS(r.output, "GT_DEVICE_LIMITS: bad entry 'storage_range=lots'");
}

// A frame that does not finish within the wait (GT_GPU_TIMEOUT_S, here 1 s for a frame that
// takes several on llvmpipe on two cores: 64 M pixels) ends the run with a "likely hang" message
// naming the dispatch and its sizes, exit 1, the output untouched, and no hang of the program
// itself.
TEST_F(CliGpu, GpuWaitTimeoutReportsALikelyHang) {
    const std::string before = readFile(precious_);
    RunResult r = runWithEnv("GT_GPU_TIMEOUT_S", "1",
                             {"render", "--scene", "sphereflake", "--res", "8192x8192", "--frames", "1", "--out",
                              precious_}, dir_);
    if (r.exitCode == 0) GTEST_SKIP() << "this device renders the frame within 1 s";
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_CONTAINS(r.output, "trace dispatch (8192x8192 pixels, grid ");
    EXPECT_CONTAINS(r.output, "the GPU did not finish within 1 s");
    EXPECT_CONTAINS(r.output, "a likely hang");
    EXPECT_EQ(readFile(precious_), before);
}

// `accuracy` writes its JSON and Markdown (the sweep itself is tested in tests/accuracy); an
// unknown knob is refused with the suite's knobs named.
TEST_F(CliGpu, AccuracyWritesJsonAndMarkdown) {
    const fs::path out = dir_ / "acc";
    RunResult r = runGridtrace({"accuracy", "--suite", "tiny", "--knobs", "shadow-offset", "--no-plots", "--out", out.string()}, dir_);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_CONTAINS(r.output, "[shadow-offset] case 2/2");
    EXPECT_CONTAINS(r.output, "plots skipped (--no-plots)");
    EXPECT_CONTAINS(readFile(out / "accuracy.json"), "\"format\": \"gridtrace-accuracy/1\"");
    EXPECT_CONTAINS(readFile(out / "accuracy.md"), "## Shadow-ray origin (`shadow-offset`)");
    EXPECT_TRUE(tempLeftovers(out).empty());
    r = runGridtrace({"accuracy", "--suite", "tiny", "--knobs", "lambda", "--out", out.string()}, dir_);
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_CONTAINS(r.output, "--knobs: unknown knob 'lambda' (the tiny suite has: triangle-test, shadow-offset)");
}

}  // namespace
}  // namespace gt
