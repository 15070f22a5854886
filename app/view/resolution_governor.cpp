#include "view/resolution_governor.h"

namespace gt::app {

int ResolutionGovernor::update(bool moving, double now) {
    if (moving) lastMotion_ = now;
    const bool resting = now - lastMotion_ > kRestSeconds;
    if (targetMs_ <= 0.0 || resting) {
        if (step_ != 0) haveMeasure_ = false;
        step_ = 0;
        return step_;
    }
    if (!haveMeasure_) return step_;
    // Predict each step's time from the one measured (time ~ pixels ~ scale^2): step down to
    // the first that fits the target, or up one step when that still fits with room to spare
    // (the margin keeps it from oscillating).
    const double s = kScale[step_];
    int next = step_;
    if (measuredMs_ > targetMs_) {
        while (next + 1 < kSteps) {
            ++next;
            const double r = kScale[next] / s;
            if (measuredMs_ * r * r <= 0.9 * targetMs_) break;
        }
    } else if (step_ > 0) {
        const double r = kScale[step_ - 1] / s;
        if (measuredMs_ * r * r <= 0.7 * targetMs_) next = step_ - 1;
    }
    if (next != step_) {
        step_ = next;
        haveMeasure_ = false;
    }
    return step_;
}

void ResolutionGovernor::measured(int step, double ms) {
    if (step != step_ || !(ms >= 0.0)) return;
    haveMeasure_ = true;
    measuredMs_ = ms;
}

}  // namespace gt::app
