#include "view/grid_set.h"

#include <cstdio>

#include "util/error.h"
#include "vk/check.h"

namespace gt::app {

GridSet::GridSet(const vk::Context& ctx, const Scene& scene, const GpuScene& gpuScene, const GridBuildParams& params)
    : ctx_(ctx), scene_(scene), gpuScene_(gpuScene), params_(params) {}

GridSet::~GridSet() {
    for (Job& j : jobs_)
        if (j.running.valid()) j.running.wait();
}

std::string GridSet::describe(GridKind kind, const GridBuildParams& p) const {
    char buf[256];
    if (kind == GridKind::Uniform)
        std::snprintf(buf, sizeof buf, "lambda %.3g, %s insertion", p.uniform.lambda,
                      p.uniform.exactInsertion ? "exact" : "bounding-box");
    else
        std::snprintf(buf, sizeof buf,
                      "K %u, expansion %u, refinement cost %.3g, merge cost %.3g, lattice lambda %.3g, fineness %.3g",
                      p.adaptive.maxPerVoxel, p.adaptive.expandLayers, p.adaptive.refineStepCost, p.adaptive.mergeStepCost,
                      p.adaptive.latticeLambda, p.adaptive.subVoxelsPerTriangle);
    return buf;
}

// The CPU build (any thread: it reads only the scene and its parameters).
GridSet::Built GridSet::build(GridKind kind, const GridBuildParams& p) const {
    Built b;
    b.params = describe(kind, p);
    if (kind == GridKind::Uniform) b.uniform = std::make_unique<UniformGrid>(buildUniformGrid(scene_, p.uniform));
    else b.adaptive = std::make_unique<AdaptiveGrid>(buildAdaptiveGrid(scene_, p.adaptive));
    return b;
}

// Main thread: upload, then swap it in (after the device is idle if it replaces a grid in use).
void GridSet::upload(GridKind kind, Built b) {
    Entry e;
    e.params = std::move(b.params);
    if (b.uniform) {
        e.uniform = std::move(b.uniform);
        e.gpu = std::make_unique<GpuGrid>(ctx_, gpuScene_, *e.uniform);
        e.buildMs = e.uniform->stats.buildMs;
        e.cells = e.uniform->cellCount();
        e.refs = e.uniform->refs.size();
        e.summary = e.uniform->stats.summary();
    } else {
        e.adaptive = std::move(b.adaptive);
        e.gpu = std::make_unique<GpuGrid>(ctx_, gpuScene_, *e.adaptive);
        e.buildMs = e.adaptive->stats.buildMs;
        e.cells = e.adaptive->voxels.size();
        e.refs = e.adaptive->refs.size();
        e.summary = e.adaptive->stats.summary();
    }
    e.bytes = e.gpu->bytes();
    if (slot(kind).gpu) VK_CHECK(vkDeviceWaitIdle(ctx_.device()));
    slot(kind) = std::move(e);
    errors_[int(kind)].clear();
    std::printf("grid ready: %s (%s), %llu %s, %llu references, %.1f ms build\n", gridKindName(kind),
                entry(kind).params.c_str(), (unsigned long long)entry(kind).cells,
                kind == GridKind::Uniform ? "cells" : "voxels", (unsigned long long)entry(kind).refs, entry(kind).buildMs);
    std::fflush(stdout);
}

void GridSet::buildNow(GridKind kind) { upload(kind, build(kind, params_)); }

void GridSet::startBuild(GridKind kind) {
    Job& j = jobs_[int(kind)];
    if (j.running.valid()) {
        j.again = true;
        return;
    }
    const GridBuildParams p = params_;
    j.start = std::chrono::steady_clock::now();
    j.again = false;
    j.running = std::async(std::launch::async, [this, kind, p] { return build(kind, p); });
}

unsigned GridSet::poll() {
    unsigned changed = 0;
    for (int k = 0; k < 2; ++k) {
        Job& j = jobs_[k];
        if (!j.running.valid() || j.running.wait_for(std::chrono::seconds(0)) != std::future_status::ready) continue;
        const GridKind kind = GridKind(k);
        try {
            Built b = j.running.get();
            if (!j.again) {
                upload(kind, std::move(b));
                changed |= 1u << k;
            }
        } catch (const std::exception& e) {
            errors_[k] = e.what();
            std::fprintf(stderr, "gridtrace: %s grid build failed: %s\n", gridKindName(kind), e.what());
        }
        if (j.again) startBuild(kind);
    }
    return changed;
}

double GridSet::buildSeconds(GridKind k) const {
    const Job& j = jobs_[int(k)];
    if (!j.running.valid()) return 0.0;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - j.start).count();
}

}  // namespace gt::app
