// `gridtrace accuracy`: its error metrics on inputs with known differences, and the sweep itself
// on the tiny suite (two knobs, two values each, 64x64 on lavapipe with validation on), whose
// JSON must parse and whose defaults must meet their bounds: the watertight test no slips and no
// wrong pixels on the closed-mesh cameras, the robust shadow-ray offset no acne and no leaks.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "accuracy.h"
#include "accuracy_cases.h"
#include "accuracy_metrics.h"
#include "render/gpu_fixture.h"
#include "util/error.h"

namespace gt {
namespace {

uint32_t rgba(int r, int g, int b, int a = 255) { return uint32_t(r) | uint32_t(g) << 8 | uint32_t(b) << 16 | uint32_t(a) << 24; }

TEST(AccuracyMetrics, ImageRmseAndPsnr) {
    const std::vector<uint32_t> a = {rgba(10, 20, 30), rgba(0, 0, 0), rgba(255, 255, 255), rgba(7, 7, 7)};
    acc::ImageError same = acc::compareImages(a, a);
    EXPECT_EQ(same.rmse, 0.0);
    EXPECT_EQ(same.differing, 0u);
    EXPECT_TRUE(std::isinf(same.psnr));
    // One channel of one pixel off by 30, and an alpha difference (ignored).
    std::vector<uint32_t> b = a;
    b[1] = rgba(30, 0, 0);
    b[3] = rgba(7, 7, 7, 0);
    const acc::ImageError e = acc::compareImages(a, b);
    EXPECT_EQ(e.pixels, 4u);
    EXPECT_EQ(e.differing, 1u);
    EXPECT_NEAR(e.rmse, std::sqrt(900.0 / 12.0), 1e-12);
    EXPECT_NEAR(e.psnr, 20.0 * std::log10(255.0 / std::sqrt(75.0)), 1e-9);
    // Every channel of every pixel off by 255: RMSE 255, PSNR 0 dB.
    const std::vector<uint32_t> black(4, rgba(0, 0, 0)), white(4, rgba(255, 255, 255));
    EXPECT_NEAR(acc::compareImages(black, white).rmse, 255.0, 1e-12);
    EXPECT_NEAR(acc::compareImages(black, white).psnr, 0.0, 1e-12);
    EXPECT_THROW(acc::compareImages(a, std::vector<uint32_t>(3)), Error);
}

TEST(AccuracyMetrics, Slips) {
    EXPECT_EQ(acc::countSlips({0, 1, 2}), 0u);
    EXPECT_EQ(acc::countSlips({acc::kMissPrim, 4, acc::kMissPrim, 0}), 2u);
}

TEST(AccuracyMetrics, AcneAndLeaks) {
    // Pixels: 0 lit & lit (ok), 1 lit but shaded dark (acne), 2 shadowed & dark (ok), 3 shadowed
    // but lit (leak), 4 invalid (not counted), 5 another primary hit (not counted), 6 lit with a
    // difference within the tolerance (ok).
    std::vector<acc::RefShade> ref(7);
    for (int i = 0; i < 7; ++i) ref[i] = {uint32_t(i), true, false};
    ref[2].shadowed = ref[3].shadowed = true;
    ref[4].valid = false;
    const std::vector<uint32_t> flat(7, rgba(200, 180, 160));
    std::vector<uint32_t> lit = flat;
    lit[1] = rgba(40, 36, 32);
    lit[2] = rgba(40, 36, 32);
    lit[4] = rgba(0, 0, 0);
    lit[6] = rgba(202, 178, 160);
    std::vector<uint32_t> prim = {0, 1, 2, 3, 4, 99, 6};
    const acc::ShadowErrors e = acc::countShadowErrors(ref, lit, flat, prim);
    EXPECT_EQ(e.counted, 5u);
    EXPECT_EQ(e.referenceShadowed, 2u);
    EXPECT_EQ(e.acne, 1u);
    EXPECT_EQ(e.leaks, 1u);
    EXPECT_EQ(acc::countShadowErrors(ref, lit, flat, prim, 1).acne, 2u);  // pixel 6 counts at tolerance 1
}

TEST(AccuracyMetrics, HitsAgainstTheBruteForce) {
    // A quad of two triangles filling the middle of the view.
    Scene s = acc::emptyScene("quad");
    acc::addQuad(s, {-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0});
    Camera cam;
    cam.eye = {0.1, 0.05, 3.0};
    cam.target = {0.1, 0.05, 0};
    cam.fovDeg = 60;
    const uint32_t w = 16, h = 16;
    const std::vector<RefHit> ref = renderBruteForce(s, cam, w, h);
    std::vector<uint32_t> prim(ref.size());
    std::vector<float> t(ref.size());
    size_t hits = 0, firstHit = 0, firstMiss = 0;
    for (size_t i = 0; i < ref.size(); ++i) {
        prim[i] = ref[i].prim;
        t[i] = ref[i].hit() ? float(ref[i].t) : std::numeric_limits<float>::infinity();
        if (ref[i].hit() && hits++ == 0) firstHit = i;
        if (!ref[i].hit()) firstMiss = i;
    }
    ASSERT_GT(hits, 50u);
    ASSERT_LT(hits, ref.size());
    acc::HitAgreement a = acc::compareHits(s, cam, w, h, ref, prim, t);
    EXPECT_EQ(a.pixels, size_t(w * h));
    EXPECT_EQ(a.referenceHits, hits);
    EXPECT_EQ(a.same, a.pixels);
    EXPECT_EQ(a.wrong, 0u);
    // A slip (miss where the reference hits), a phantom hit where it misses, and a t far off.
    std::vector<uint32_t> p2 = prim;
    std::vector<float> t2 = t;
    p2[firstHit] = acc::kMissPrim;
    t2[firstHit] = std::numeric_limits<float>::infinity();
    p2[firstMiss] = 0;
    t2[firstMiss] = 2.0f;
    const size_t third = ref.size() / 2 + w / 2;  // a hit in the middle of the quad
    ASSERT_TRUE(ref[third].hit());
    t2[third] = float(ref[third].t * 1.5);
    a = acc::compareHits(s, cam, w, h, ref, p2, t2);
    EXPECT_EQ(a.wrong, 3u);
    EXPECT_EQ(a.missed, 1u);
    EXPECT_EQ(a.same, a.pixels - 3);
    // The other triangle of the quad at the same depth is a tie, not an error.
    std::vector<uint32_t> p3 = prim;
    p3[third] = prim[third] ^ 1u;
    a = acc::compareHits(s, cam, w, h, ref, p3, t);
    EXPECT_EQ(a.wrong, 0u);
    EXPECT_EQ(a.ties, 1u);
}

TEST(AccuracyMetrics, RaysAgainstTheBruteForce) {
    Scene s = acc::emptyScene("quad");
    acc::addQuad(s, {-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0});
    const glm::vec3 o(0.2f, 0.3f, 2.0f), d(0, 0, -1);
    bool refHit = false;
    // Triangle 0 is (a, b, c): the lower right half, which (0.2, 0.3) is not in; the hit is triangle 1 at t = 2.
    EXPECT_EQ(acc::classifyRay(s, o, d, 1, 2.0f, refHit), acc::RayVerdict::Same);
    EXPECT_TRUE(refHit);
    EXPECT_EQ(acc::classifyRay(s, o, d, acc::kMissPrim, std::numeric_limits<float>::infinity(), refHit), acc::RayVerdict::Wrong);
    EXPECT_EQ(acc::classifyRay(s, o, d, 1, 2.5f, refHit), acc::RayVerdict::Wrong);
    // On the shared diagonal both triangles are at the same depth: a tie.
    EXPECT_EQ(acc::classifyRay(s, {0.25f, 0.25f, 2.0f}, d, 0, 2.0f, refHit), acc::RayVerdict::Same);
    EXPECT_NE(acc::classifyRay(s, {0.25f, 0.25f, 2.0f}, d, 1, 2.0f, refHit), acc::RayVerdict::Wrong);
    // A ray that misses everything, traced as a miss.
    EXPECT_EQ(acc::classifyRay(s, {3, 3, 2}, d, acc::kMissPrim, std::numeric_limits<float>::infinity(), refHit),
              acc::RayVerdict::Same);
    EXPECT_FALSE(refHit);
    acc::RayCounts c;
    acc::countRay(c, acc::RayVerdict::Same, true, true);
    acc::countRay(c, acc::RayVerdict::Wrong, true, false);
    acc::countRay(c, acc::RayVerdict::Wrong, false, true);
    acc::countRay(c, acc::RayVerdict::Graze, true, true);
    EXPECT_EQ(c.rays, 4u);
    EXPECT_EQ(c.referenceHits, 3u);
    EXPECT_EQ(c.wrong, 2u);
    EXPECT_EQ(c.missed, 1u);
    EXPECT_EQ(c.grazes, 1u);
}

TEST(Accuracy, TinySweepMeetsItsBounds) {
    std::vector<std::string> lines;
    const nlohmann::json doc =
        app::runAccuracySweep(test::gpu(), "tiny", "", [&](const std::string& l) { lines.push_back(l); });
    test::expectNoNewValidationErrors();
    // The document survives a round trip through its text form.
    const nlohmann::json j = nlohmann::json::parse(doc.dump(1));
    EXPECT_EQ(j["format"], "gridtrace-accuracy/1");
    EXPECT_EQ(j["knob_order"], nlohmann::json({"triangle-test", "shadow-offset"}));
    EXPECT_GE(lines.size(), 2u * 2u * 2u);  // a line per point and case at least
    for (const std::string knob : {"triangle-test", "shadow-offset"}) {
        SCOPED_TRACE(knob);
        const nlohmann::json& k = j["knobs"][knob];
        ASSERT_EQ(k["points"].size(), 2u);
        int defaults = 0;
        for (const nlohmann::json& p : k["points"]) {
            defaults += p["default"].get<bool>();
            EXPECT_GT(p["time_ms_median"].get<double>(), 0.0);
            EXPECT_GE(p["time_ms_p95"].get<double>(), p["time_ms_median"].get<double>() * 0.999);
            EXPECT_EQ(p["error"]["metric"], k["metric"]["name"]);
            EXPECT_EQ(p["cases"].size(), 2u);
            for (const nlohmann::json& c : p["cases"]) {
                EXPECT_EQ(c["width"], 64);
                EXPECT_EQ(c["height"], 64);
            }
            // Looked up by value key, as the window will.
            EXPECT_EQ(k["points"][k["point_index"][p["key"].get<std::string>()].get<size_t>()]["key"], p["key"]);
        }
        EXPECT_EQ(defaults, 1);
    }
    const nlohmann::json& wt = j["knobs"]["triangle-test"]["points"][j["knobs"]["triangle-test"]["point_index"]["watertight"].get<size_t>()];
    EXPECT_TRUE(wt["default"].get<bool>());
    EXPECT_EQ(wt["errors"]["slips"], 0.0) << "the watertight test must not slip on the closed-mesh cameras";
    EXPECT_EQ(wt["errors"]["wrong pixels"], 0.0);
    for (const nlohmann::json& c : wt["cases"]) EXPECT_TRUE(c["closed_mesh"].get<bool>());
    const nlohmann::json& robust = j["knobs"]["shadow-offset"]["points"][j["knobs"]["shadow-offset"]["point_index"]["robust"].get<size_t>()];
    EXPECT_TRUE(robust["default"].get<bool>());
    EXPECT_EQ(robust["errors"]["acne"], 0.0);
    EXPECT_EQ(robust["errors"]["leaks"], 0.0);
    for (const nlohmann::json& c : robust["cases"]) {
        EXPECT_GT(c["pixels_counted"].get<int>(), 64 * 64 / 5);
        EXPECT_GT(c["reference_shadowed"].get<int>(), 20);
    }
    const std::string md = app::accuracyMarkdown(j);
    EXPECT_NE(md.find("## Triangle test (`triangle-test`)"), std::string::npos) << md;
    EXPECT_NE(md.find("**robust"), std::string::npos) << md;
}

TEST(Accuracy, UnknownKnobIsRefused) {
    try {
        app::runAccuracySweep(test::gpu(), "tiny", "triangle-test,nope", [](const std::string&) {});
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("'nope'"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace gt
