#pragma once
// The accuracy report's figures for one setting, in words: what `gridtrace accuracy` measured
// for a knob's value (its error against the reference, and its time against the default), so
// the window can show, next to the frame time, what the setting in force costs and buys.
// Reads the accuracy.json document the sweep writes (app/accuracy.h); the binary carries the
// committed reports (docs/accuracy/*/accuracy.json) and `view --accuracy-report` reads another.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace gt::app {

class AccuracyFigures {
public:
    AccuracyFigures() = default;
    // `source` names the document in error messages. Throws gt::Error naming it when the
    // document is not a gridtrace accuracy report.
    static AccuracyFigures fromJson(const nlohmann::json& doc, const std::string& source);
    static AccuracyFigures load(const std::string& path);
    // The committed report of the device kind closest to this one: measured on a CPU driver
    // (llvmpipe) or on a GPU, the same device name preferred.
    static AccuracyFigures embedded(const std::string& deviceName, bool cpuDriver);

    bool empty() const { return doc_.is_null(); }
    // "llvmpipe (LLVM 15.0.6, 256 bits), quick suite, 2026-12-17 00:33 UTC".
    std::string origin() const;
    const std::string& device() const { return device_; }
    bool has(const std::string& knob, const std::string& key) const;
    // One line for the point `key` of `knob`: "fixed 0.0001 of the diagonal: 0 acne + leaks of
    // 11,397 pixels; time +2 % against robust (Wachter-Binder, 4 ulps)". The time is compared
    // with the point `against` (the knob's default when empty); speed knobs give time only.
    // Empty when the report lacks the knob or the point.
    std::optional<std::string> line(const std::string& knob, const std::string& key, const std::string& against = "") const;

private:
    const nlohmann::json* point(const std::string& knob, const std::string& key) const;
    nlohmann::json doc_;
    std::string source_, device_;
};

// The report's key for a fixed shadow-ray offset of `eps` times the scene diagonal
// ("fixed:1e-4"), as the sweep names its points.
std::string fixedOffsetKey(double eps);
// The report's key for an insertion enlargement of `fraction` of a cell (sub-voxel) and `ulps`
// float ulps of the largest coordinate ("0.0001+4ulps"): the sweep and the window both name the
// points through it.
std::string enlargementKey(double fraction, double ulps);

}  // namespace gt::app
