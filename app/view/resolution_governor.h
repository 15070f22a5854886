#pragma once
// Staying interactive on a slow device: while the camera moves, the traced resolution drops in
// steps (down to 1/8 per axis) so the GPU frame time stays within a target; when the camera
// rests, full resolution returns. The frame times come a few frames late (deferred
// timestamps), so a decision waits for a time measured at the current step.
#include <cstdint>

namespace gt::app {

class ResolutionGovernor {
public:
    // Per-axis scale of each step (at least 1/4 per axis, as the window promises, and further).
    static constexpr int kSteps = 7;
    static constexpr float kScale[kSteps] = {1.0f, 0.75f, 0.5f, 0.375f, 0.25f, 0.1875f, 0.125f};
    static constexpr double kRestSeconds = 0.2;  // no motion for this long: full resolution

    explicit ResolutionGovernor(double targetMs = 33.0) : targetMs_(targetMs) {}
    void setTarget(double ms) { targetMs_ = ms; }  // <= 0: always full resolution
    double target() const { return targetMs_; }

    // Once per frame before recording: whether the camera (or the UI) moved, and the time now.
    // Returns the step for the frame about to be recorded.
    int update(bool moving, double nowSeconds);
    // A measured frame: the step it was traced at and its GPU time.
    void measured(int step, double ms);
    int step() const { return step_; }
    float scale() const { return kScale[step_]; }

private:
    double targetMs_;
    int step_ = 0;
    double lastMotion_ = -1e30;
    bool haveMeasure_ = false;  // a time measured at step_ since it was chosen
    double measuredMs_ = 0;
};

}  // namespace gt::app
