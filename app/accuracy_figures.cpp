#include "accuracy_figures.h"

#include <cmath>
#include <cstdio>

#include "accuracy_reports.h"  // kEmbeddedReports (generated from docs/accuracy/*/accuracy.json)
#include "scene/text_file.h"
#include "util/error.h"

namespace gt::app {

namespace {

using nlohmann::json;

// 11397 -> "11,397".
std::string grouped(double v) {
    if (v != std::floor(v) || std::fabs(v) >= 1e15) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.3g", v);
        return buf;
    }
    const std::string digits = std::to_string(static_cast<long long>(std::fabs(v)));
    std::string out = v < 0 ? "-" : "";
    for (size_t i = 0; i < digits.size(); ++i) {
        if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
        out += digits[i];
    }
    return out;
}

// What the error was counted over: the pixels the metric looked at (shadow cases count only
// pixels away from boundaries), the image of each GPU case, the rays of each CPU-walk case.
std::string errorDenominator(const json& point, double& total) {
    double pixels = 0, rays = 0;
    for (const json& c : point.value("cases", json::array())) {
        if (c.contains("pixels_counted")) pixels += c["pixels_counted"].get<double>();
        else if (c.value("cpu_walk", false)) rays += c.value("rays", 0.0);
        else pixels += c.value("width", 0.0) * c.value("height", 0.0);
    }
    total = pixels + rays;
    if (pixels > 0 && rays > 0) return grouped(pixels) + " pixels and " + grouped(rays) + " rays";
    return pixels > 0 ? grouped(pixels) + " pixels" : grouped(rays) + " rays";
}

}  // namespace

std::string fixedOffsetKey(double eps) {
    const int exponent = int(std::lround(std::log10(eps)));
    char buf[32];
    // A power of ten as the sweep writes it; eps may come from a float (1e-2f), hence the tolerance.
    if (std::fabs(eps - std::pow(10.0, exponent)) <= 1e-6 * eps) std::snprintf(buf, sizeof buf, "fixed:1e%d", exponent);
    else std::snprintf(buf, sizeof buf, "fixed:%g", eps);
    return buf;
}

std::string enlargementKey(double fraction, double ulps) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g+%gulps", fraction, ulps);
    return buf;
}

AccuracyFigures AccuracyFigures::fromJson(const json& doc, const std::string& source) {
    const std::string notReport = source + ": not a gridtrace accuracy report (accuracy.json written by `gridtrace accuracy`)";
    if (!doc.is_object() || !doc.contains("format") || doc["format"] != "gridtrace-accuracy/1" || !doc.contains("knobs") ||
        !doc["knobs"].is_object())
        throw Error(notReport);
    AccuracyFigures f;
    f.doc_ = doc;
    f.source_ = source;
    // Every line the panel could ask for is made once here, so that a damaged document fails
    // now with its name rather than later in the window.
    try {
        f.device_ = doc.value("device", "");
        (void)f.origin();
        for (const auto& [name, knob] : doc["knobs"].items())
            for (const auto& [key, index] : knob.at("point_index").items()) {
                (void)index.get<size_t>();
                (void)f.line(name, key);
            }
    } catch (const json::exception& e) {
        throw Error(notReport + ": " + e.what());
    }
    return f;
}

AccuracyFigures AccuracyFigures::load(const std::string& path) {
    json doc;
    try {
        doc = json::parse(readTextFile(path, size_t(64) << 20));
    } catch (const json::parse_error& e) {
        throw Error(path + ": " + e.what());
    }
    return fromJson(doc, path);
}

AccuracyFigures AccuracyFigures::embedded(const std::string& deviceName, bool cpuDriver) {
    AccuracyFigures best;
    int bestScore = -1;
    for (const char* const* r = kEmbeddedReports; *r; ++r) {
        const json doc = json::parse(*r);
        const int score = (doc.value("cpu_driver", false) == cpuDriver ? 2 : 0) + (doc.value("device", "") == deviceName ? 1 : 0);
        // Among equals, the full suite (more points) wins over the quick one.
        if (score > bestScore || (score == bestScore && doc.value("suite", "") == "full")) {
            best = fromJson(doc, "the built-in accuracy report");
            bestScore = score;
        }
    }
    return best;
}

std::string AccuracyFigures::origin() const {
    if (empty()) return "";
    return device_ + ", " + doc_.value("suite", "?") + " suite, " + doc_.value("date", "?");
}

const json* AccuracyFigures::point(const std::string& knob, const std::string& key) const {
    if (empty()) return nullptr;
    const json& knobs = doc_["knobs"];
    const auto k = knobs.find(knob);
    if (k == knobs.end() || !k->contains("point_index") || !(*k)["point_index"].contains(key)) return nullptr;
    const size_t i = (*k)["point_index"][key].get<size_t>();
    const json& points = (*k)["points"];
    return i < points.size() ? &points[i] : nullptr;
}

bool AccuracyFigures::has(const std::string& knob, const std::string& key) const { return point(knob, key) != nullptr; }

std::optional<std::string> AccuracyFigures::line(const std::string& knob, const std::string& key,
                                                 const std::string& against) const {
    const json* p = point(knob, key);
    if (!p) return std::nullopt;
    const json& k = doc_["knobs"][knob];
    std::string text = p->value("value", key) + ":";
    if (p->contains("error")) {
        const std::string metric = (*p)["error"].value("metric", "error");
        const double value = (*p)["error"].value("value", 0.0);
        const std::string unit = k.contains("metric") ? k["metric"].value("unit", "") : "";
        text.append(" ").append(grouped(value)).append(" ").append(metric);
        double of = 0;
        const std::string counted = errorDenominator(*p, of);
        if (unit == "pixels" && of > 0) {
            char pct[32];
            std::snprintf(pct, sizeof pct, " (%.2g %%)", 100.0 * value / of);
            text += " of " + counted + (value > 0 ? pct : "");
        } else if (!unit.empty() && unit != "pixels") {
            text += " (" + unit + ")";
        }
        text += ";";
    }
    // Time against the other point (the knob's default unless named).
    const json* base = nullptr;
    if (!against.empty()) base = point(knob, against);
    else if (k.contains("points"))
        for (const json& q : k["points"])  // a reference into doc_: `base` outlives the loop
            if (q.value("default", false)) base = &q;
    const double t = p->value("time_ms_median", 0.0);
    if (base && base != p && t > 0 && base->value("time_ms_median", 0.0) > 0) {
        char buf[64];
        std::snprintf(buf, sizeof buf, " time %+.0f %% against ", 100.0 * (t / (*base)["time_ms_median"].get<double>() - 1.0));
        text += buf + base->value("value", "");
    } else if (p->value("default", false)) {
        text += " the default";
    } else if (t > 0) {
        char buf[48];
        std::snprintf(buf, sizeof buf, " %.3g ms", t);
        text += buf;
    }
    return text;
}

}  // namespace gt::app
