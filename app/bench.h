#pragma once
#include <string>

#include "common.h"

namespace gt::app {

struct BenchArgs {
    std::string suite = "lavapipe";  // lavapipe (512² cases) | gpu (adds 1920x1080 / 4K cases)
    std::string assets = "../shared/assets";
    std::string json;                // results file ('' = none)
    std::string device;
    std::string only;                // run only cases whose scene contains this
    std::string view;                // ... and whose view label is this ('' = any)
    std::string res;                 // ... and whose image size is this, WxH ('' = any)
    int frames = 7;
    double lambda = 0;               // 0 = device default
    bool variants = true;            // also the one-mechanism-off variants
    std::string grid = "both";       // uniform | adaptive | both
    std::string variantList;         // comma-separated variant names to run ('' = all)
    // The base configuration the variants change one mechanism of (default: the device's).
    int mailbox = -1;                // -1 = device default, else 0, 4, 8
    std::string eagerCells = "auto", emptyRadii = "auto", loop = "auto";
    bool fusedShear = false;
    double refineCost = -1;          // -1 = device default
    uint32_t maxPerVoxel = 6;        // adaptive grid K
    int expand = -1;                 // adaptive voxel expansion rounds; -1 = the device's default
    WalkShapeFlags shape;
};

int runBench(const BenchArgs& args);

}  // namespace gt::app
