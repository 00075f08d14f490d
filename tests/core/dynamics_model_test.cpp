#include "iad/core/dynamics_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace iad {
namespace {

DecoupledAxesParams<4> iad_model() {
  DecoupledAxesParams<4> p;
  p.mass << 507.0, 356.0, 150.0, 30.0;
  p.viscous << 369.0, 32.0, 50.0, 5.0;
  p.coulomb << 92.0, 71.0, 40.0, 3.0;
  p.gravity << 0.0, 0.0, 9.81, 0.0;
  p.payload_inertia << 1.0, 1.0, 1.0, 0.25;
  p.payload = 100.0;
  p.payload_max = 113.0;
  return p;
}

TEST(DecoupledAxesModel, MassMatrixIsDiagonalWithPayload) {
  const auto m = *DecoupledAxesModel<4>::create(iad_model());
  const Mat<4> mm = m.mass_matrix(Vec<4>::Zero());
  EXPECT_EQ(mm(0, 0), 607.0);
  EXPECT_EQ(mm(1, 1), 456.0);
  EXPECT_EQ(mm(2, 2), 250.0);
  EXPECT_EQ(mm(3, 3), 55.0);  // 30 kg·m² + 100 kg · 0.25 m²
  EXPECT_EQ(mm(0, 1), 0.0);
  EXPECT_TRUE(mm.isApprox(mm.transpose()));
  const Vec<4> a(1.0, 2.0, 3.0, 4.0);
  EXPECT_TRUE(m.inertia_force(Vec<4>::Zero(), a).isApprox(mm * a, 1e-15));
}

TEST(DecoupledAxesModel, GravityOnZCarriesMovingMassAndPayload) {
  const auto m = *DecoupledAxesModel<4>::create(iad_model());
  const Vec<4> g = m.gravity(Vec<4>::Zero());
  EXPECT_NEAR(g[2], 250.0 * 9.81, 1e-12);
  EXPECT_EQ(g[0], 0.0);
  EXPECT_EQ(g[3], 0.0);
  EXPECT_EQ(m.coriolis(Vec<4>::Ones(), Vec<4>::Ones(), Vec<4>::Ones()), Vec<4>::Zero());
}

TEST(DecoupledAxesModel, FrictionMatchesAlgorithmsVectors) {
  // docs/control_law.md#friction-compensation: f̂_c = 1.84 A, α = 100: τ_c(0.005) = 0.723984,
  // τ_c(0.01) = 1.163102, τ_c(-0.02) = -1.590983
  DecoupledAxesParams<1> p;
  p.coulomb << 1.84;
  const auto m = *DecoupledAxesModel<1>::create(p);
  EXPECT_NEAR(m.friction(Vec<1>::Constant(0.005))[0], 0.723984, 1e-6);
  EXPECT_NEAR(m.friction(Vec<1>::Constant(0.01))[0], 1.163102, 1e-6);
  EXPECT_NEAR(m.friction(Vec<1>::Constant(-0.02))[0], -1.590983, 1e-6);
  EXPECT_EQ(m.friction(Vec<1>::Zero())[0], 0.0);
  // C¹ at zero with slope f_c α
  const double h = 1e-9;
  EXPECT_NEAR(m.friction(Vec<1>::Constant(h))[0] / h, 184.0, 1e-4);
}

TEST(DecoupledAxesModel, ViscousTermAddsLinearly) {
  DecoupledAxesParams<1> p;
  p.viscous << 369.0;
  p.coulomb << 92.0;
  const auto m = *DecoupledAxesModel<1>::create(p);
  EXPECT_NEAR(m.friction(Vec<1>::Constant(0.5))[0], 369.0 * 0.5 + 92.0 * (1 - std::exp(-50.0)),
              1e-9);
}

TEST(DecoupledAxesModel, RejectsBadParams) {
  auto p = iad_model();
  p.mass[1] = -1.0;
  p.payload = -5.0;
  const auto m = DecoupledAxesModel<4>::create(p);
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("mass[1]"), std::string::npos);
  EXPECT_NE(m.error().message.find("payload"), std::string::npos);
}

}  // namespace
}  // namespace iad
