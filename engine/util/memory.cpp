#include "util/memory.h"

#include <fstream>
#include <sstream>

namespace gt {

uint64_t parseMemAvailable(const std::string& meminfo) {
    std::istringstream in(meminfo);
    std::string key, unit;
    for (std::string line; std::getline(in, line);) {
        std::istringstream fields(line);
        uint64_t value = 0;
        if (!(fields >> key >> value) || key != "MemAvailable:") continue;
        fields >> unit;
        return unit == "kB" ? value * 1024 : value;
    }
    return 0;
}

uint64_t availableMemoryBytes() {
    std::ifstream f("/proc/meminfo");
    if (!f) return 0;
    std::ostringstream text;
    text << f.rdbuf();
    return parseMemAvailable(text.str());
}

uint64_t defaultBuildByteLimit() { return availableMemoryBytes() / 2; }

}  // namespace gt
