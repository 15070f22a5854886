// The UI panel (F1 toggles it): grid choice and build parameters, how frames are traced, the
// resolution, debug views, and what each costs (GPU time from timestamp queries, grid numbers).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <imgui.h>

#include "shared/layout.h"
#include "view/viewer.h"

namespace gt::app {

namespace {

std::string bytesText(uint64_t b) {
    char buf[32];
    if (b >= (1ull << 20)) std::snprintf(buf, sizeof buf, "%.1f MiB", double(b) / double(1ull << 20));
    else std::snprintf(buf, sizeof buf, "%.1f KiB", double(b) / 1024.0);
    return buf;
}

// The heat maps' ramp (gpu::heatRamp, as the shader colours them) with its scale.
void heatLegend(float scale, const char* what) {
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 p = ImGui::GetCursorScreenPos();
    const float w = ImGui::GetContentRegionAvail().x, h = 14.0f;
    constexpr int kSegments = 32;
    for (int i = 0; i < kSegments; ++i) {
        const glm::vec4 a = gpu::heatRamp(float(i) / kSegments), b = gpu::heatRamp(float(i + 1) / kSegments);
        const ImU32 ca = ImGui::GetColorU32(ImVec4(a.r, a.g, a.b, 1.0f)), cb = ImGui::GetColorU32(ImVec4(b.r, b.g, b.b, 1.0f));
        dl->AddRectFilledMultiColor(ImVec2(p.x + w * i / kSegments, p.y), ImVec2(p.x + w * (i + 1) / kSegments, p.y + h), ca,
                                    cb, cb, ca);
    }
    ImGui::Dummy(ImVec2(w, h));
    ImGui::Text("0");
    char top[48];
    std::snprintf(top, sizeof top, "%.0f+ %s", scale, what);
    ImGui::SameLine(w - ImGui::CalcTextSize(top).x);
    ImGui::Text("%s", top);
}

}  // namespace

void Viewer::drawPanel() {
    if (!uiVisible_) return;
    constexpr float kWidth = 380.0f;
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSizeConstraints(ImVec2(kWidth, 0), ImVec2(kWidth, 1e9f));
    ImGui::SetNextWindowBgAlpha(0.75f);
    ImGui::Begin("gridtrace", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    ImGui::PushTextWrapPos(0.0f);  // long lines wrap at the panel's width
    ImGui::PushItemWidth(150.0f);  // sliders and fields leave room for their labels
    ImGui::Text("%s", ctx_.deviceName().c_str());
    if (!ctx_.driver().empty()) ImGui::TextDisabled("%s", ctx_.driver().c_str());
    ImGui::TextDisabled("%s: %zu triangles", std::filesystem::path(scene_.name).filename().c_str(), scene_.triangles.size());
    panelTiming();
    panelGrids();
    panelTracing();
    panelAccuracy();
    panelResolution();
    panelViews();
    // Camera.
    if (ImGui::CollapsingHeader("camera")) {
        const Camera c = currentCamera();
        ImGui::Text("eye %.4g, %.4g, %.4g", c.eye.x, c.eye.y, c.eye.z);
        ImGui::Text("speed %.4g units/s (wheel; Shift x4)", fly_.speed());
        ImGui::TextDisabled("%s", recording_ ? "recording a path (P stops)" : "P records a path, C prints the camera");
    }
    if (!message_.empty()) ImGui::TextWrapped("%s", message_.c_str());
    ImGui::PopItemWidth();
    ImGui::PopTextWrapPos();
    ImGui::End();
}

// Timing: the trace dispatch's GPU time, read a few frames late from timestamp queries.
void Viewer::panelTiming() {
    constexpr float kWidth = 380.0f;
    const Percentiles recent = stats_.recent();
    ImGui::Separator();
    ImGui::Text("GPU %.2f ms  (median %.2f, p95 %.2f of %zu)", stats_.last(), recent.median, recent.p95, stats_.plot().size());
    ImGui::Text("%.1f Mrays/s  at %ux%u", stats_.lastMrays(), lastExtent_.width, lastExtent_.height);
    float top = 1.0f;
    for (float v : stats_.plot()) top = std::max(top, v);
    ImGui::PlotLines("##gpu", stats_.plot().data(), int(stats_.plot().size()), 0, "GPU ms, last 120 frames", 0.0f, top * 1.1f,
                     ImVec2(kWidth - 2 * ImGui::GetStyle().WindowPadding.x, 60));
    if (loopLimited_) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%u pixels past llvmpipe's loop limit", loopLimited_);
    // Next to the time, what the settings in force trade away, as the accuracy report measured
    // it (the accuracy section below has every setting): the shadow-ray origin where it is not
    // the robust offset, and the sampling where the frame draws samples.
    if (figures_.empty()) return;
    auto traded = [&](const char* what, const char* knob, const std::string& key) {
        if (const std::optional<std::string> l = figures_.line(knob, key))
            ImGui::TextColored(ImVec4(1.0f, 0.85f, 0.45f, 1.0f), "%s%s%s", what, *what ? ", " : "", l->c_str());
    };
    bool any = false;
    if (options_.shadows && options_.shadowOffset != TraceOptions::ShadowOffset::Robust) {
        traded("shadow-ray origin", "shadow-offset",
               options_.shadowOffset == TraceOptions::ShadowOffset::None ? "none" : fixedOffsetKey(options_.offsetEpsilon));
        any = true;
    }
    const EffectSet fx = renderer_->effects();
    if (fx.softShadows) {
        traded("", "light-samples", std::to_string(renderer_->lightSamples()));  // the line names the knob
        any = true;
    }
    if (fx.multiSample) {
        traded("", "spp", std::to_string(std::max(1u, options_.spp)));
        any = true;
    }
    if (!any) ImGui::TextDisabled("exact settings: the watertight test, the robust shadow-ray offset (accuracy below)");
}

// Grids: which one, their numbers, their parameters and rebuilds.
void Viewer::panelGrids() {
    ImGui::Separator();
    int grid = int(shown_);
    ImGui::Text("grid (G)");
    ImGui::SameLine();
    bool switched = ImGui::RadioButton("uniform", &grid, int(GridKind::Uniform));
    ImGui::SameLine();
    switched |= ImGui::RadioButton("adaptive", &grid, int(GridKind::Adaptive));
    if (switched) switchGrid(GridKind(grid));
    for (GridKind k : {GridKind::Uniform, GridKind::Adaptive}) {
        const GridSet::Entry& e = grids_.entry(k);
        if (!e.gpu) {
            ImGui::TextDisabled("  %s: not built yet", gridKindName(k));
            continue;
        }
        ImGui::Text("%s %s: %llu %s, %llu references", k == shown_ ? ">" : " ", gridKindName(k),
                    (unsigned long long)e.cells, k == GridKind::Uniform ? "cells" : "voxels", (unsigned long long)e.refs);
        ImGui::TextDisabled("    %s on the GPU, built in %.0f ms", bytesText(e.bytes).c_str(), e.buildMs);
    }
    if (ImGui::CollapsingHeader("grid parameters")) {
        GridBuildParams& p = grids_.params();
        float lambda = float(p.uniform.lambda);
        if (ImGui::SliderFloat("lambda (cells per triangle)", &lambda, 0.25f, 64.0f, "%.2f", ImGuiSliderFlags_Logarithmic))
            p.uniform.lambda = lambda;
        bool bbox = !p.uniform.exactInsertion;
        if (ImGui::Checkbox("bounding-box insertion", &bbox)) p.uniform.exactInsertion = !bbox;
        int k = int(p.adaptive.maxPerVoxel), expand = int(p.adaptive.expandLayers);
        if (ImGui::SliderInt("K (triangles per voxel)", &k, 1, 64)) p.adaptive.maxPerVoxel = uint32_t(k);
        if (ImGui::SliderInt("voxel expansion", &expand, 0, 64)) p.adaptive.expandLayers = uint32_t(expand);
        float refine = float(p.adaptive.refineStepCost);
        if (ImGui::SliderFloat("refinement cost", &refine, 0.0f, 4.0f, "%.2f")) p.adaptive.refineStepCost = refine;
        float merge = float(p.adaptive.mergeStepCost);
        if (ImGui::SliderFloat("merge cost (0 = off)", &merge, 0.0f, 4.0f, "%.2f")) p.adaptive.mergeStepCost = merge;
        float fineness = float(p.adaptive.subVoxelsPerTriangle);
        if (ImGui::SliderFloat("lattice fineness", &fineness, 0.125f, 2.0f, "%.3f", ImGuiSliderFlags_Logarithmic))
            p.adaptive.subVoxelsPerTriangle = fineness;
        for (GridKind kind : {GridKind::Uniform, GridKind::Adaptive}) {
            ImGui::PushID(int(kind));
            if (grids_.building(kind)) {
                const double s = grids_.buildSeconds(kind);
                char label[64];
                std::snprintf(label, sizeof label, "building %s grid %.1f s", gridKindName(kind), s);
                ImGui::ProgressBar(float(s - std::floor(s)), ImVec2(-1, 0), label);
            } else {
                char label[64];
                std::snprintf(label, sizeof label, "rebuild %s grid", gridKindName(kind));
                if (ImGui::Button(label)) grids_.startBuild(kind);
            }
            if (!grids_.error(kind).empty())
                ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "build failed: %s", grids_.error(kind).c_str());
            ImGui::PopID();
        }
        ImGui::TextDisabled("the old grid renders until the new one is uploaded");
    }
}

// How frames are traced (each combination is a pipeline variant, compiled on first use).
void Viewer::panelTracing() {
    if (ImGui::CollapsingHeader("tracing", ImGuiTreeNodeFlags_DefaultOpen)) {
        int schedule = options_.persistent ? 1 : 0;
        ImGui::Text("schedule");
        ImGui::SameLine();
        if (ImGui::RadioButton("one workgroup per tile", &schedule, 0)) options_.persistent = false;
        ImGui::SameLine();
        if (ImGui::RadioButton("persistent", &schedule, 1)) options_.persistent = true;
        if (options_.persistent) {
            int groups[2] = {int(options_.groupsX), int(options_.groupsY)};
            if (ImGui::InputInt2("workgroups (0 = auto)", groups)) {
                options_.groupsX = uint32_t(std::max(0, groups[0]));
                options_.groupsY = uint32_t(std::max(0, groups[1]));
            }
        }
        ImGui::TextDisabled("in force: %s", renderer_->describe().c_str());
        ImGui::Checkbox("shared-memory cache", &options_.sharedCache);
        ImGui::Checkbox("empty radii (uniform grid)", &options_.emptyRadii);
        ImGui::Checkbox("shadows", &options_.shadows);
        ImGui::Checkbox("accumulate while the view rests", &accumulate_);
        if (options_.accumulate)
            ImGui::TextDisabled("showing the mean of %u frames%s", accumulation_.frames(),
                                accumulation_.frames() >= gpu::kAccumulateFrames ? " (now a moving average)" : "");
        else if (accumulate_)
            ImGui::TextDisabled("nothing sampled to refine (no soft shadows or anti-aliasing in force)");
        ImGui::TextDisabled("%zu pipeline variants compiled", renderer_->pipelineVariants());
    }
}

// Resolution: the scale of the traced image, and the governor's target while moving.
void Viewer::panelResolution() {
    if (ImGui::CollapsingHeader("resolution", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::SliderFloat("scale", &uiScale_, 0.25f, 2.0f, "%.2f");
        if (ImGui::IsItemDeactivatedAfterEdit()) scale_ = uiScale_;
        float target = float(governor_.target());
        if (ImGui::SliderFloat("target ms while moving", &target, 0.0f, 200.0f, "%.0f")) governor_.setTarget(target);
        ImGui::Text("traced %ux%u of %ux%u (step 1/%.3g per axis)", tracedExtent(governor_.step()).width,
                    tracedExtent(governor_.step()).height, capacity().width, capacity().height, 1.0 / governor_.scale());
        ImGui::TextDisabled("present: %s, %u images, %u frames in flight", presenter_.presentModeName(),
                            presenter_.imageCount(), Presenter::kFramesInFlight);
    }
}

// Debug views.
void Viewer::panelViews() {
    if (ImGui::CollapsingHeader("view", ImGuiTreeNodeFlags_DefaultOpen)) {
        int view = int(options_.debugView);
        if (ImGui::Combo("show", &view, "shaded\0normals\0depth\0cells/voxels visited\0triangles tested\0"))
            options_.debugView = uint32_t(view);
        if (view == int(gpu::kViewCells) || view == int(gpu::kViewTris)) {
            ImGui::SliderFloat("heat scale", &options_.heatScale, 1.0f, 1024.0f, "%.0f", ImGuiSliderFlags_Logarithmic);
            heatLegend(options_.heatScale, view == int(gpu::kViewCells) ? "steps per pixel" : "tests per pixel");
        }
    }
}

// What accuracy costs: for the settings in force, the error and time the accuracy report measured
// (gridtrace accuracy; the built-in report of this kind of device unless --accuracy-report
// names one), and the shadow-ray origin to try the others live.
void Viewer::panelAccuracy() {
    if (!ImGui::CollapsingHeader("accuracy", ImGuiTreeNodeFlags_DefaultOpen)) return;
    if (figures_.empty()) {
        ImGui::TextDisabled("no accuracy report for this device (gridtrace accuracy --out DIR, then --accuracy-report)");
        return;
    }
    ImGui::TextDisabled("measured: %s%s", figures_.origin().c_str(),
                        figures_.device() == ctx_.deviceName() ? "" : " (another device)");
    auto show = [&](const char* what, const char* knob, const std::string& key, const std::string& against = "") {
        const std::optional<std::string> l = figures_.line(knob, key, against);
        ImGui::TextWrapped("- %s%s%s", what, *what ? ", " : "", l ? l->c_str() : (key + ": not in the report").c_str());
    };
    // Shadow-ray origin: a pipeline variant each, switched live.
    static const char* const kOffsets[] = {"robust", "fixed:1e-2", "fixed:1e-3", "fixed:1e-4", "fixed:1e-5", "fixed:1e-6", "none"};
    using Offset = TraceOptions::ShadowOffset;
    std::string key = options_.shadowOffset == Offset::Robust ? "robust"
                      : options_.shadowOffset == Offset::None ? "none"
                                                              : fixedOffsetKey(options_.offsetEpsilon);
    if (options_.shadows && ImGui::BeginCombo("shadow-ray origin", key.c_str())) {
        for (const char* o : kOffsets) {
            if (ImGui::Selectable(o, key == o)) {
                key = o;
                const std::string s = o;
                options_.shadowOffset = s == "robust" ? Offset::Robust : s == "none" ? Offset::None : Offset::Fixed;
                if (options_.shadowOffset == Offset::Fixed) options_.offsetEpsilon = std::stof(s.substr(6));
            }
        }
        ImGui::EndCombo();
    }
    if (options_.shadows) show("shadow-ray origin", "shadow-offset", key);
    // The triangle test: the walk always runs the watertight test; the report prices the
    // textbook one in the baseline kernel.
    show("triangle test", "triangle-test", "watertight");
    show("triangle test", "triangle-test", "baseline-mt", "baseline-watertight");
    // Sampling and bounces, where the scene calls for them: sliders, and the measured error of
    // the value in force (the report's figures are for its own scenes: the Cornell box lit by
    // its lamp, and with a mirror and a glass sphere).
    const EffectSet fx = renderer_->effects();
    if (fx.softShadows) {
        int ls = int(renderer_->lightSamples());
        if (ImGui::SliderInt("light samples", &ls, 1, 256, "%d", ImGuiSliderFlags_Logarithmic)) options_.lightSamples = uint32_t(ls);
        show("", "light-samples", std::to_string(renderer_->lightSamples()));  // the line names the knob
    }
    int spp = int(std::max(1u, options_.spp));
    if (ImGui::SliderInt("samples per pixel", &spp, 1, 64, "%d", ImGuiSliderFlags_Logarithmic)) options_.spp = uint32_t(spp);
    show("", "spp", std::to_string(std::max(1u, options_.spp)));
    if (fx.reflection || fx.refraction) {
        int depth = int(fx.maxDepth);
        if (ImGui::SliderInt("bounces", &depth, 0, 16)) options_.maxDepth = depth;
        show("", "max-depth", std::to_string(fx.maxDepth));  // "depth N: ..."
    }
    // The enlargement at insertion of the grid shown, as built.
    if (shown_ == GridKind::Uniform) {
        const GridBuildOptions& u = grids_.params().uniform;
        show("insertion enlargement", "enlargement-uniform", enlargementKey(u.cellEnlargement, u.enlargementUlps));
    } else {
        const AdaptiveBuildOptions& a = grids_.params().adaptive;
        show("insertion enlargement", "enlargement-adaptive", enlargementKey(a.cellEnlargement, a.enlargementUlps));
    }
}
}  // namespace gt::app
