#pragma once
// Parsing and checking of command-line values, shared by the commands. Every error names the
// flag and is raised before any work is done (scene load, grid build, Vulkan).
#include <cstdint>
#include <string>

#include <glm/glm.hpp>

namespace CLI {
class Validator;
}

namespace gt::app {

// "x,y,z"; errors name the flag.
glm::dvec3 parseVec3(const std::string& flag, const std::string& s);
// "WxH" with both in [1, 16384]; errors name the flag.
void parseSize(const std::string& flag, const std::string& s, uint32_t& w, uint32_t& h);
// Spaces to underscores, for key=value summary lines.
std::string noSpaces(std::string s);

// CLI11 check for a number flag: a finite number in the interval [lo, hi], either end open
// when loOpen/hiOpen (NaN and infinities are refused: CLI::Range lets NaN through). The
// message gives the interval: "--fov: must be in (0, 180), got 200".
CLI::Validator numberIn(double lo, double hi, bool loOpen, bool hiOpen);
// An output file flag: refuses, before any work is done, a path that is a directory or whose
// folder does not exist or is not writable ("" = no output, accepted).
void checkOutputPath(const std::string& flag, const std::string& path);

}  // namespace gt::app
