#include "cli_util.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "util/error.h"

namespace gt::app {

glm::dvec3 parseVec3(const std::string& flag, const std::string& s) {
    glm::dvec3 v;
    char c1 = 0, c2 = 0, extra = 0;
    std::istringstream in(s);
    if (!(in >> v.x >> c1 >> v.y >> c2 >> v.z) || c1 != ',' || c2 != ',' || (in >> extra))
        throw Error(flag + " " + s + ": expected three comma-separated numbers, e.g. 0,1,2.5");
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
        throw Error(flag + " " + s + ": coordinates must be finite");
    return v;
}

void parseSize(const std::string& flag, const std::string& s, uint32_t& w, uint32_t& h) {
    long long a = 0, b = 0;
    char x = 0, extra = 0;
    std::istringstream in(s);
    if (!(in >> a >> x >> b) || (x != 'x' && x != 'X') || (in >> extra))
        throw Error(flag + " " + s + ": expected WIDTHxHEIGHT, e.g. 512x512");
    if (a < 1 || b < 1 || a > 16384 || b > 16384)
        throw Error(flag + " " + s + ": width and height must be in [1, 16384]");
    w = uint32_t(a);
    h = uint32_t(b);
}

std::string noSpaces(std::string s) {
    std::replace(s.begin(), s.end(), ' ', '_');
    return s;
}

CLI::Validator numberIn(double lo, double hi, bool loOpen, bool hiOpen) {
    auto fmt = [](double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", v);
        return std::string(buf);
    };
    const std::string range = std::string(loOpen ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + (hiOpen ? ")" : "]");
    auto check = [=](const std::string& s) -> std::string {
        // The whole string must be one number, as CLI11's own conversion reads it.
        const char* begin = s.c_str();
        char* end = nullptr;
        const double v = std::strtod(begin, &end);
        if (s.empty() || end != begin + s.size()) return "must be a number in " + range + ", got '" + s + "'";
        const bool inside = std::isfinite(v) && (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi);
        if (!inside) return "must be in " + range + ", got " + s;
        return "";
    };
    return CLI::Validator(check, "in " + range);
}

void checkOutputPath(const std::string& flag, const std::string& path) {
    namespace fs = std::filesystem;
    if (path.empty()) return;
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw Error(flag + " " + path + ": is a directory, not a file");
    const fs::path parent = fs::path(path).parent_path();
    const std::string folder = parent.empty() ? "." : parent.string();
    if (!fs::is_directory(folder, ec)) throw Error(flag + " " + path + ": folder " + folder + " does not exist");
    if (::access(folder.c_str(), W_OK) != 0) throw Error(flag + " " + path + ": folder " + folder + " is not writable");
}

}  // namespace gt::app
