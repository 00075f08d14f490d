#include "iad/experiments/reproduce.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace {

double metric(const iad::io::JsonTree& t, const std::string& key) {
  const auto* v = t.find(key);
  if (v == nullptr) ADD_FAILURE() << "missing metric " << key;
  return v ? std::get<double>(*v) : std::nan("");
}

struct Reproduced {
  iad::experiments::ReproduceSummary summary;
  std::filesystem::path out;
};

/// One quick run shared by the tests of this file.
const Reproduced& quick_run() {
  static const Reproduced r = [] {
    const auto config = iad::io::load_config(std::string(IAD_SOURCE_DIR) + "/configs/iad4.yaml");
    EXPECT_TRUE(config);
    iad::experiments::ReproduceOptions o;
    o.out = std::filesystem::path(IAD_BINARY_DIR) / "reproduce_test_out";
    std::filesystem::remove_all(o.out);
    o.quick = true;
    auto s = iad::experiments::reproduce(*config, o);
    EXPECT_TRUE(s) << (s ? "" : s.error().message);
    return Reproduced{s ? *s : iad::experiments::ReproduceSummary{}, o.out};
  }();
  return r;
}

}  // namespace

TEST(Reproduce, MetricsHaveTheDocumentedKeys) {
  const auto& m = quick_run().summary.metrics;
  for (const char* k : {"fig4.cubic.max_output", "fig4.quintic.max_output", "fig5.jerk_basic",
                        "fig5.jerk_cubic", "fig6.jerk_basic", "fig6.jerk_smooth"}) {
    EXPECT_TRUE(std::isfinite(metric(m, k))) << k;
  }
}

TEST(Reproduce, SmoothSaturationAndTransitionLowerTheJerk) {
  const auto& m = quick_run().summary.metrics;
  EXPECT_LT(metric(m, "fig5.jerk_cubic"), 0.2 * metric(m, "fig5.jerk_basic"));
  EXPECT_LT(metric(m, "fig5.jerk_quintic"), 0.2 * metric(m, "fig5.jerk_basic"));
  EXPECT_LT(metric(m, "fig6.jerk_smooth"), 0.2 * metric(m, "fig6.jerk_basic"));
  EXPECT_LE(metric(m, "fig4.cubic.max_output"), 0.7 + 1e-12);
  EXPECT_LT(metric(m, "fig4.cubic.slope_jump"), 1e-4);        // C¹
  EXPECT_LT(metric(m, "fig4.quintic.curvature_jump"), 1e-2);  // C²
}

TEST(Reproduce, WritesMetricsReportCsvsAndNonEmptyFigures) {
  const auto& out = quick_run().out;
  for (const char* f : {"metrics.json", "report.md", "fig4.csv", "fig5.csv", "fig6.csv", "fig4.png",
                        "fig5.png", "fig6.png"}) {
    ASSERT_TRUE(std::filesystem::exists(out / f)) << f;
    EXPECT_GT(std::filesystem::file_size(out / f), 100u) << f;
  }
  EXPECT_NE(quick_run().summary.report.find("| fig5 | jerk, basic saturation"), std::string::npos);
}

TEST(Reproduce, UnknownExperimentIsAnError) {
  const auto config = iad::io::load_config(std::string(IAD_SOURCE_DIR) + "/configs/iad4.yaml");
  iad::experiments::ReproduceOptions o;
  o.out = std::filesystem::path(IAD_BINARY_DIR) / "reproduce_unknown";
  o.only = {"fig99"};
  const auto s = iad::experiments::reproduce(*config, o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("fig99"), std::string::npos);
}
