// The live window as a person uses it: the built gridtrace binary under a private Xvfb server
// on lavapipe with validation layers on, driven by real key events from xdotool
// (`xdotool windowfocus W; xdotool key F12`). Skipped, with the reason, where Xvfb or xdotool
// is missing. Each test checks that the run exits 0 and that the validation layers said nothing.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "util/io.h"

extern char** environ;

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace gt {
namespace {

std::string findInPath(const std::string& name) {
    const char* path = std::getenv("PATH");
    std::istringstream dirs(path ? path : "/usr/bin:/bin");
    std::string dir;
    while (std::getline(dirs, dir, ':'))
        if (!dir.empty() && ::access((dir + "/" + name).c_str(), X_OK) == 0) return dir + "/" + name;
    return "";
}

std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A child process with stdout and stderr in one file.
struct Child {
    pid_t pid = -1;
    fs::path log;
    int status = 0;
    bool exited = false;

    void start(const std::vector<std::string>& args, const std::vector<std::string>& env, const fs::path& logFile) {
        log = logFile;
        exited = false;  // a Child may run one process after another
        status = 0;
        std::vector<std::string> a = args;
        std::vector<char*> argv;
        for (std::string& s : a) argv.push_back(s.data());
        argv.push_back(nullptr);
        std::vector<std::string> e = env;
        for (char** p = environ; *p; ++p) {
            const std::string kv = *p;
            const std::string key = kv.substr(0, kv.find('='));
            if (key == "DISPLAY" || key == "WAYLAND_DISPLAY") continue;
            e.push_back(kv);
        }
        std::vector<char*> envp;
        for (std::string& s : e) envp.push_back(s.data());
        envp.push_back(nullptr);
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_adddup2(&actions, 1, 2);
        posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
        const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
        posix_spawn_file_actions_destroy(&actions);
        if (rc != 0) {
            pid = -1;
            ADD_FAILURE() << "cannot start " << args[0] << ": " << std::strerror(rc);
        }
    }
    bool running() {
        if (pid < 0 || exited) return false;
        if (waitpid(pid, &status, WNOHANG) == pid) exited = true;
        return !exited;
    }
    // Waits for the exit; SIGKILL after the timeout (a failure).
    int wait(std::chrono::seconds timeout) {
        const auto deadline = std::chrono::steady_clock::now() + timeout;
        while (running()) {
            if (std::chrono::steady_clock::now() > deadline) {
                ADD_FAILURE() << "timed out; output:\n" << output();
                kill(pid, SIGKILL);
                waitpid(pid, &status, 0);
                exited = true;
                return -1;
            }
            std::this_thread::sleep_for(20ms);
        }
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    void stop() {
        if (running()) {
            kill(pid, SIGTERM);
            for (int i = 0; i < 100 && running(); ++i) std::this_thread::sleep_for(20ms);
            if (running()) {
                kill(pid, SIGKILL);
                waitpid(pid, &status, 0);
                exited = true;
            }
        }
    }
    std::string output() const { return readFile(log); }
};

class ViewWindow : public ::testing::Test {
protected:
    void SetUp() override {
        xvfb_ = findInPath("Xvfb");
        xdotool_ = findInPath("xdotool");
        if (xvfb_.empty()) GTEST_SKIP() << "Xvfb is not installed (./setup.sh installs xvfb): the window tests need an X server";
        if (xdotool_.empty()) GTEST_SKIP() << "xdotool is not installed (./setup.sh installs it): the window tests send keys with it";
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / ("gt-view-" + std::to_string(::getpid()) + "-" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        // A display number nobody uses (no lock file, no socket).
        for (int n = 90 + ::getpid() % 50; n < 400; ++n) {
            if (fs::exists("/tmp/.X" + std::to_string(n) + "-lock") || fs::exists("/tmp/.X11-unix/X" + std::to_string(n)))
                continue;
            display_ = ":";
            display_ += std::to_string(n);  // (not ":" + ...: GCC 12 warns falsely of an overlap)
            server_.start({xvfb_, display_, "-screen", "0", "1280x800x24", "-nolisten", "tcp"}, {}, dir_ / "xvfb.log");
            // Ours once its socket is there and the lock file holds its pid (another test's server
            // may have taken the number meanwhile).
            const fs::path socket = "/tmp/.X11-unix/X" + std::to_string(n);
            const fs::path lock = "/tmp/.X" + std::to_string(n) + "-lock";
            auto ours = [&] { return std::atoi(readFile(lock).c_str()) == server_.pid; };
            for (int i = 0; i < 250 && server_.running() && !(fs::exists(socket) && ours()); ++i)
                std::this_thread::sleep_for(20ms);
            if (server_.running() && fs::exists(socket) && ours()) break;
            server_.stop();
            display_.clear();
        }
        ASSERT_FALSE(display_.empty()) << "could not start Xvfb:\n" << server_.output();
    }
    void TearDown() override {
        app_.stop();
        server_.stop();
        if (!HasFailure()) {
            std::error_code ec;
            fs::remove_all(dir_, ec);
        } else {
            std::printf("kept %s for inspection\n", dir_.c_str());
        }
    }

    // gridtrace with these arguments on our display, validation layers on.
    void launch(std::vector<std::string> args) {
        args.insert(args.begin(), GT_GRIDTRACE);
        args.push_back("--validation");
        app_.start(args, {"DISPLAY=" + display_}, dir_ / "gridtrace.log");
    }
    // xdotool on our display; its stdout.
    std::string xdo(const std::string& args) {
        const std::string cmd = "DISPLAY=" + display_ + " " + xdotool_ + " " + args + " 2>&1";
        std::string out;
        if (FILE* p = ::popen(cmd.c_str(), "r")) {
            char buf[256];
            while (std::fgets(buf, sizeof buf, p)) out += buf;
            ::pclose(p);
        }
        return out;
    }
    // Waits until the output has `count` matches of the pattern; returns the last match's first group (or match).
    std::string waitFor(const std::string& pattern, size_t count = 1, std::chrono::seconds timeout = 120s) {
        const std::regex re(pattern);
        const auto deadline = std::chrono::steady_clock::now() + timeout;
        for (;;) {
            const std::string out = app_.output();
            std::vector<std::string> found;
            for (std::sregex_iterator it(out.begin(), out.end(), re), end; it != end; ++it)
                found.push_back(it->size() > 1 ? (*it)[1].str() : it->str());
            if (found.size() >= count) return found[count - 1];
            if (!app_.running() || std::chrono::steady_clock::now() > deadline) {
                ADD_FAILURE() << "never saw '" << pattern << "' x" << count << "; output:\n" << out;
                return "";
            }
            std::this_thread::sleep_for(50ms);
        }
    }
    std::string windowId() {
        const std::string out = xdo("search --sync --onlyvisible --name '^gridtrace'");
        std::istringstream in(out);
        std::string id;
        in >> id;
        EXPECT_FALSE(id.empty()) << out;
        return id;
    }
    // Real key events into the window: focus it, then press.
    void key(const std::string& window, const std::string& keys) { xdo("windowfocus --sync " + window + " key " + keys); }
    // F12 and the screenshot it wrote (the n-th of the run).
    std::vector<uint32_t> screenshot(const std::string& window, size_t n, uint32_t& w, uint32_t& h) {
        key(window, "F12");
        const std::string path = waitFor("screenshot: ([^\\n]+)\\n", n);
        if (path.empty()) return {};
        return readPng(path, w, h);
    }
    void expectCleanExit(int code) {
        const std::string out = app_.output();
        EXPECT_EQ(code, 0) << out;
        EXPECT_EQ(out.find("[validation"), std::string::npos) << "validation messages:\n" << out;
        EXPECT_EQ(out.find("Vulkan validation"), std::string::npos) << out;
    }

    std::string xvfb_, xdotool_, display_;
    fs::path dir_;
    Child server_, app_;
};

bool oneColour(const std::vector<uint32_t>& px) {
    return std::set<uint32_t>(px.begin(), px.end()).size() <= 1;
}

TEST_F(ViewWindow, OpensMovesSwitchesGridsAndQuits) {
    // The point-lit Cornell box (no sampled effect, so nothing accumulates and screenshots compare
    // exactly). Starts on the adaptive grid (the box's own default is the uniform grid), so G
    // switches to the uniform one.
    launch({"view", "--scene", "cornell:point", "--grid", "adaptive", "--res", "320x240", "--vsync", "off",
            "--screenshot-dir", dir_.string()});
    const std::string w = windowId();
    // Both grids built (the second on a worker thread while the first is on screen).
    waitFor("grid ready: uniform");
    waitFor("grid ready: adaptive");

    // The window renders the scene: F12 writes a screenshot that is not one colour.
    uint32_t w1, h1, w2, h2, w3, h3, w4, h4;
    const std::vector<uint32_t> first = screenshot(w, 1, w1, h1);
    ASSERT_FALSE(first.empty());
    EXPECT_EQ(w1, 320u);
    EXPECT_EQ(h1, 240u);
    EXPECT_FALSE(oneColour(first));

    // Held W moves the camera: the next screenshot differs.
    xdo("windowfocus --sync " + w + " keydown w");
    std::this_thread::sleep_for(700ms);
    xdo("keyup w");
    const std::vector<uint32_t> moved = screenshot(w, 2, w2, h2);
    EXPECT_NE(moved, first) << "holding W did not move the camera";
    // C prints the camera as render flags.
    key(w, "c");
    const std::string flags = waitFor("camera: (--eye [^\\n]+)\\n");

    // G switches the grid: the same hits, so the same image; the summary names the other grid.
    const std::vector<uint32_t> before = screenshot(w, 3, w3, h3);
    key(w, "g");
    waitFor("grid: uniform");
    const std::vector<uint32_t> after = screenshot(w, 4, w4, h4);
    EXPECT_EQ(before, after) << "the uniform and the adaptive grid gave different images";

    key(w, "Escape");
    expectCleanExit(app_.wait(120s));
    EXPECT_NE(app_.output().find("grid=uniform"), std::string::npos) << app_.output();

    // The printed flags reproduce the view: render with them gives the screenshot taken there.
    std::vector<std::string> args = {GT_GRIDTRACE, "render", "--scene", "cornell:point", "--res", "320x240",
                                     "--frames", "1", "--out", (dir_ / "moved.png").string()};
    std::istringstream words(flags);
    for (std::string word; words >> word;) args.push_back(word);
    Child render;
    render.start(args, {}, dir_ / "render.log");
    ASSERT_EQ(render.wait(300s), 0) << render.output();
    uint32_t rw, rh;
    EXPECT_TRUE(readPng((dir_ / "moved.png").string(), rw, rh) == moved) << "render " << flags << " differs from the view";
}

TEST_F(ViewWindow, ResizeMinimiseRestoreKeepRendering) {
    launch({"view", "--scene", "cornell:point", "--res", "320x240", "--screenshot-dir", dir_.string()});
    const std::string w = windowId();
    uint32_t sw, sh;
    ASSERT_FALSE(screenshot(w, 1, sw, sh).empty());
    EXPECT_EQ(sw, 320u);

    // Resized: the traced image follows the framebuffer.
    xdo("windowsize --sync " + w + " 400 300");
    std::this_thread::sleep_for(500ms);
    std::vector<uint32_t> px = screenshot(w, 2, sw, sh);
    EXPECT_EQ(sw, 400u);
    EXPECT_EQ(sh, 300u);
    EXPECT_FALSE(oneColour(px));

    // Minimised and restored. Without a window manager nobody iconifies, so the window is
    // unmapped and mapped again, which is what a window manager does to minimise it.
    xdo("windowminimize " + w);
    xdo("windowunmap --sync " + w);
    std::this_thread::sleep_for(1000ms);
    EXPECT_TRUE(app_.running());
    xdo("windowmap --sync " + w);
    std::this_thread::sleep_for(500ms);
    px = screenshot(w, 3, sw, sh);
    EXPECT_EQ(sw, 400u);
    EXPECT_FALSE(oneColour(px));

    key(w, "Escape");
    expectCleanExit(app_.wait(120s));
}

TEST_F(ViewWindow, ScriptedFramesMatchRender) {
    const fs::path shot = dir_ / "view.png", ref = dir_ / "render.png";
    launch({"view", "--scene", "cornell:point", "--res", "320x240", "--frames", "30", "--screenshot", shot.string()});
    expectCleanExit(app_.wait(300s));
    const std::string out = app_.output();
    EXPECT_TRUE(std::regex_search(out, std::regex("frames=30 grid=(uniform|adaptive) res=320x240 median_ms=[0-9.]+ "
                                                  "p95_ms=[0-9.]+ mrays=[0-9.]+ accumulated=0 device=\\S+")))
        << out;

    Child render;
    render.start({GT_GRIDTRACE, "render", "--scene", "cornell:point", "--res", "320x240", "--frames", "1", "--out",
                  ref.string()},
                 {}, dir_ / "render.log");
    ASSERT_EQ(render.wait(300s), 0) << render.output();
    uint32_t vw, vh, rw, rh;
    const std::vector<uint32_t> a = readPng(shot.string(), vw, vh), b = readPng(ref.string(), rw, rh);
    EXPECT_EQ(vw, rw);
    EXPECT_EQ(vh, rh);
    EXPECT_TRUE(a == b) << "view --screenshot differs from render's PNG";
}

// Noise: the mean absolute difference between horizontally neighbouring pixels' channels.
double neighbourNoise(const std::vector<uint32_t>& px, uint32_t w) {
    double sum = 0.0;
    size_t n = 0;
    for (size_t i = 0; i + 1 < px.size(); ++i) {
        if ((i + 1) % w == 0) continue;
        for (int c = 0; c < 3; ++c) sum += std::abs(int((px[i] >> (8 * c)) & 255u) - int((px[i + 1] >> (8 * c)) & 255u));
        ++n;
    }
    return sum / double(3 * n);
}

// The default scene (the Cornell box under its area lamp: soft shadows) at rest: the frames
// accumulate, and the screenshot, the mean of 30 frames, is much less noisy than one frame.
TEST_F(ViewWindow, RestingViewAccumulatesSoftShadows) {
    const fs::path shot = dir_ / "view.png", ref = dir_ / "render.png";
    launch({"view", "--res", "160x120", "--light-samples", "2", "--frames", "30", "--screenshot", shot.string()});
    expectCleanExit(app_.wait(300s));
    EXPECT_NE(app_.output().find("frames=30 "), std::string::npos) << app_.output();
    EXPECT_NE(app_.output().find(" accumulated=30 "), std::string::npos) << app_.output();
    Child render;
    render.start({GT_GRIDTRACE, "render", "--res", "160x120", "--light-samples", "2", "--frames", "1", "--out", ref.string()},
                 {}, dir_ / "render.log");
    ASSERT_EQ(render.wait(300s), 0) << render.output();
    uint32_t vw, vh, rw, rh;
    const std::vector<uint32_t> a = readPng(shot.string(), vw, vh), b = readPng(ref.string(), rw, rh);
    ASSERT_EQ(vw, rw);
    ASSERT_EQ(vh, rh);
    const double accumulated = neighbourNoise(a, vw), single = neighbourNoise(b, rw);
    EXPECT_LT(accumulated, 0.8 * single) << "accumulated " << accumulated << " vs one frame " << single;

    // --accumulate off: every frame stands alone.
    launch({"view", "--res", "160x120", "--light-samples", "2", "--frames", "5", "--accumulate", "off"});
    expectCleanExit(app_.wait(300s));
    EXPECT_NE(app_.output().find(" accumulated=0 "), std::string::npos) << app_.output();
}

TEST_F(ViewWindow, CameraPathReplaysAndExits) {
    const fs::path path = dir_ / "path.txt";
    std::ofstream(path) << "# a short path\n0 0.2 0 3.5 0 0 0 0 1 0 45\n0.1 0.1 0 3.4 0 0 0 0 1 0 45\n"
                           "0.2 0 0 3.3 0 0 0 0 1 0 45\n";
    launch({"view", "--res", "160x120", "--camera-path", path.string()});
    expectCleanExit(app_.wait(300s));
    EXPECT_NE(app_.output().find("frames=3 "), std::string::npos) << app_.output();
}

// Without a display the window says so in one line and names the headless way.
TEST(ViewHeadless, NoDisplayExitsOneWithTheHeadlessWay) {
    const fs::path log = fs::temp_directory_path() / ("gt-view-nodisplay-" + std::to_string(::getpid()) + ".log");
    Child c;
    c.start({GT_GRIDTRACE}, {}, log);
    const int code = c.wait(60s);
    const std::string out = c.output();
    fs::remove(log);
    EXPECT_EQ(code, 1) << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
    EXPECT_NE(out.find("no display"), std::string::npos) << out;
    EXPECT_NE(out.find("gridtrace render"), std::string::npos) << out;
}

}  // namespace
}  // namespace gt
