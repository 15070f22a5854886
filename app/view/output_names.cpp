#include "view/output_names.h"

#include <ctime>
#include <filesystem>

namespace gt::app {

std::string timestampedPath(const std::string& dir, const std::string& prefix, const std::string& ext) {
    namespace fs = std::filesystem;
    const std::time_t now = std::time(nullptr);
    std::tm local{};
    localtime_r(&now, &local);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &local);
    const fs::path folder = dir.empty() ? fs::path(".") : fs::path(dir);
    const std::string base = prefix + "-" + stamp;
    fs::path p = folder / (base + ext);
    for (int n = 2; fs::exists(p); ++n) p = folder / (base + "-" + std::to_string(n) + ext);
    return dir.empty() ? p.filename().string() : p.string();
}

}  // namespace gt::app
