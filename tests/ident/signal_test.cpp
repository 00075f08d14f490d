#include "iad/ident/signal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

namespace iad::ident {
namespace {

// columns of a reference CSV written by scripts/gen_ident_reference.py
std::vector<std::vector<double>> read_reference(const std::string& name) {
  std::ifstream in(std::string(IAD_SOURCE_DIR) + "/tests/ident/data/" + name);
  EXPECT_TRUE(in.good()) << name << ": run scripts/gen_ident_reference.py";
  std::string line;
  std::getline(in, line);
  const auto cols = static_cast<std::size_t>(std::count(line.begin(), line.end(), ',') + 1);
  std::vector<std::vector<double>> out(cols);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    for (std::size_t c = 0; c < cols && std::getline(ss, cell, ','); ++c) {
      out[c].push_back(std::stod(cell));
    }
  }
  return out;
}

TEST(FirLowpass, HandComputedThreeTaps) {
  // N = 3, f_c T = 0.1: w = [0.08, 1, 0.08], sinc(0.2 * [-1, 0, 1]) = [s, 1, s]
  const double s = std::sin(0.2 * std::numbers::pi) / (0.2 * std::numbers::pi);
  const double side = 0.08 * s;
  const auto h = *fir_lowpass(3, 50.0, 0.002);
  ASSERT_EQ(h.size(), 3u);
  EXPECT_NEAR(h[0], side / (1.0 + 2 * side), 1e-15);
  EXPECT_NEAR(h[1], 1.0 / (1.0 + 2 * side), 1e-15);
  EXPECT_NEAR(h[2], h[0], 1e-15);
}

TEST(FirLowpass, UnitDcGainAndSymmetric) {
  const auto h = *fir_lowpass(251, 10.0, 0.002);
  double sum = 0.0;
  for (double c : h)
    sum += c;
  EXPECT_NEAR(sum, 1.0, 1e-14);
  for (std::size_t i = 0; i < h.size(); ++i)
    EXPECT_NEAR(h[i], h[h.size() - 1 - i], 1e-17);
}

TEST(FirLowpass, RejectsBadDesign) {
  EXPECT_FALSE(fir_lowpass(250, 10.0, 0.002));
  EXPECT_FALSE(fir_lowpass(1, 10.0, 0.002));
  EXPECT_FALSE(fir_lowpass(251, 0.0, 0.002));
  EXPECT_FALSE(fir_lowpass(251, 250.0, 0.002));  // at Nyquist
  EXPECT_FALSE(fir_lowpass(251, 10.0, 0.0));
}

TEST(FirLowpass, MatchesScipyFirwin) {
  for (const auto& [taps, cutoff] : {std::pair{251, 10.0}, std::pair{31, 40.0}}) {
    const auto ref = read_reference("fir_" + std::to_string(taps) + ".csv");
    ASSERT_EQ(ref.size(), 1u);
    const auto h = *fir_lowpass(taps, cutoff, 0.002);
    ASSERT_EQ(h.size(), ref[0].size());
    for (std::size_t i = 0; i < h.size(); ++i)
      EXPECT_NEAR(h[i], ref[0][i], 1e-9) << i;
  }
}

TEST(ZeroPhase, MatchesScipyCentredAndFiltfilt) {
  for (int taps : {251, 31}) {
    const auto h = read_reference("fir_" + std::to_string(taps) + ".csv")[0];
    const auto ref = read_reference("zero_phase_" + std::to_string(taps) + ".csv");
    ASSERT_EQ(ref.size(), 4u);
    const auto centred = *filter_centred(h, ref[0]);
    const auto ff = *filtfilt(h, ref[0]);
    const auto ff10 = *filtfilt(h, ref[0], 10);
    ASSERT_EQ(ff10.size(), ref[3].size());
    ASSERT_EQ(centred.size(), ref[1].size());
    ASSERT_EQ(ff.size(), ref[2].size());
    double worst_c = 0.0, worst_f = 0.0, worst_10 = 0.0;
    for (std::size_t k = 0; k < centred.size(); ++k) {
      worst_c = std::max(worst_c, std::abs(centred[k] - ref[1][k]));
      worst_f = std::max(worst_f, std::abs(ff[k] - ref[2][k]));
      worst_10 = std::max(worst_10, std::abs(ff10[k] - ref[3][k]));
    }
    EXPECT_LT(worst_c, 1e-9) << taps;
    EXPECT_LT(worst_f, 1e-9) << taps;
    EXPECT_LT(worst_10, 1e-9) << taps;
  }
}

TEST(ZeroPhase, HandComputedCentredAndOddEdges) {
  const std::vector<double> h{0.25, 0.5, 0.25};
  const std::vector<double> x{1.0, 2.0, 4.0, 8.0};
  const auto y = *filter_centred(h, x);
  // odd extension: x[-1] = 2*1 - 2 = 0, x[4] = 2*8 - 4 = 12
  EXPECT_DOUBLE_EQ(y[0], 0.25 * 0.0 + 0.5 * 1.0 + 0.25 * 2.0);
  EXPECT_DOUBLE_EQ(y[1], 0.25 * 1.0 + 0.5 * 2.0 + 0.25 * 4.0);
  EXPECT_DOUBLE_EQ(y[2], 0.25 * 2.0 + 0.5 * 4.0 + 0.25 * 8.0);
  EXPECT_DOUBLE_EQ(y[3], 0.25 * 4.0 + 0.5 * 8.0 + 0.25 * 12.0);
  // a line passes both zero-phase filters unchanged (odd extension keeps it a line)
  const auto h251 = *fir_lowpass(251, 10.0, 0.002);
  std::vector<double> line(1000);
  for (std::size_t k = 0; k < line.size(); ++k)
    line[k] = 0.5 + 0.01 * static_cast<double>(k);
  const auto c = *filter_centred(h251, line);
  const auto f = *filtfilt(h251, line);
  for (std::size_t k = 0; k < line.size(); ++k) {
    EXPECT_NEAR(c[k], line[k], 1e-11);
    EXPECT_NEAR(f[k], line[k], 1e-11);
  }
}

TEST(ZeroPhase, RejectsTooShortRecords) {
  const auto h = *fir_lowpass(251, 10.0, 0.002);
  const std::vector<double> x(125, 1.0);
  EXPECT_FALSE(filter_centred(h, x));
  const std::vector<double> y(753, 1.0);  // filtfilt needs more than 3 * 251
  EXPECT_FALSE(filtfilt(h, y));
  EXPECT_TRUE(filtfilt(h, y, 100));
  EXPECT_FALSE(filter_centred(std::vector<double>{0.5, 0.5}, y));  // even kernel
}

TEST(Derivative, HandComputedTwice) {
  // x = t^2 at T = 0.5: centred differences are exact for a parabola in the interior
  const std::vector<double> x{0.0, 0.25, 1.0, 2.25, 4.0};
  const auto d = derivative(x, 0.5);
  EXPECT_DOUBLE_EQ(d[1], (1.0 - 0.0) / 1.0);
  EXPECT_DOUBLE_EQ(d[2], (2.25 - 0.25) / 1.0);
  EXPECT_DOUBLE_EQ(d[3], (4.0 - 1.0) / 1.0);
  EXPECT_DOUBLE_EQ(d[0], 0.25 / 0.5);  // one-sided edge
  EXPECT_DOUBLE_EQ(d[4], 1.75 / 0.5);
  const auto dd = derivative(d, 0.5);
  EXPECT_DOUBLE_EQ(dd[2], 2.0);  // (d[3] - d[1]) / 1
}

TEST(AlignCommand, AveragesTheTwoCommandsOverTheStencil) {
  const std::vector<double> u{1.0, 2.0, 4.0, 8.0, 16.0};
  const auto a1 = align_command(u, 1);
  EXPECT_DOUBLE_EQ(a1[2], 0.5 * (u[0] + u[1]));
  EXPECT_DOUBLE_EQ(a1[4], 0.5 * (u[2] + u[3]));
  EXPECT_DOUBLE_EQ(a1[0], a1[2]);  // edge repeats the first aligned value
  const auto a0 = align_command(u, 0);
  EXPECT_DOUBLE_EQ(a0[1], 1.5);
  EXPECT_DOUBLE_EQ(a0[4], 12.0);
}

}  // namespace
}  // namespace iad::ident
