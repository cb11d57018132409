// The calibration search's one-dimensional step (Calibration.h) on hand-made histories with known
// answers: the first step, the elasticity of a clean pair, a pair spoilt by another parameter,
// the bracket, the bounds and a property that does not respond.
#include <gtest/gtest.h>

#include <cmath>

#include "app/Calibration.h"

using namespace dembreak;

namespace {
CalibrationEvaluation point(std::vector<double> parameters, std::vector<double> values) {
  return {std::move(parameters), std::move(values), 0.0};
}
}  // namespace

TEST(unitCalibrationStep, FirstStepIsProportional) {
  // No pair yet: e = 1, p = p1 t / y1 (400 MPa giving c = 1.92 MPa, target 4.3 MPa).
  const std::vector<CalibrationEvaluation> h{point({400e6, 1.5}, {1.92e6, 40.6})};
  const CalibrationStep s = calibration_step(h, 0, 4.3e6, 50e6, 4000e6);
  EXPECT_FALSE(s.stop);
  EXPECT_NEAR(s.value, 400e6 * 4.3 / 1.92, 1.0);
}

TEST(unitCalibrationStep, NewtonStepWithTheCleanPairsElasticity) {
  // y = A p^0.5 along parameter 0: the clean pair (0 → 1) gives e = 0.5 exactly, and one step
  // from the current point reaches the target of the same power law.
  const auto y = [](double p) { return 3.0 * std::sqrt(p); };
  const std::vector<CalibrationEvaluation> h{point({1.0, 7.0}, {y(1.0), 0.2}), point({2.0, 7.0}, {y(2.0), 0.2})};
  const CalibrationStep s = calibration_step(h, 0, y(3.5), 0.1, 10.0);
  EXPECT_FALSE(s.stop);
  EXPECT_NEAR(s.value, 3.5, 1e-12);
}

TEST(unitCalibrationStep, IgnoresPairsInWhichAnotherParameterMoved) {
  // Iterations 3 → 4 move parameter 0 (a clean pair, e = 0.5). Iteration 5 moves parameter 1,
  // which lowers property 0: the pair (4, 5) and the latest two values of parameter 0 would read
  // a negative response. The step must use the clean pair and go up.
  const std::vector<CalibrationEvaluation> h{
      point({1.0, 5.0}, {1.0, 0.25}),
      point({4.0, 5.0}, {2.0, 0.24}),
      point({4.0, 1.7}, {1.4, 0.17}),
  };
  const CalibrationStep s = calibration_step(h, 0, 2.5, 0.01, 100.0);
  EXPECT_FALSE(s.stop);
  EXPECT_NEAR(s.value, 4.0 * std::pow(2.5 / 1.4, 1.0 / 0.5), 1e-9);  // 12.8, inside the factor-4 cap
}

TEST(unitCalibrationStep, StepIsCappedAtAFactorOfFour) {
  const std::vector<CalibrationEvaluation> h{point({1.0}, {1.0}), point({1.1}, {1.01})};  // e ≈ 0.104
  const CalibrationStep s = calibration_step(h, 0, 2.0, 0.01, 100.0);
  EXPECT_FALSE(s.stop);
  EXPECT_NEAR(s.value, 1.1 * calibration_max_factor, 1e-12);
}

TEST(unitCalibrationStep, StaysInsideTheBracketAtTheCurrentOtherParameters) {
  // The evaluations nearest the target 4 from either side are p = 1 (y = 1) and p = 2 (y = 8.9).
  // The pair 2 → 3 is nearly flat (e = 0.028), so its step lands at p = 0.75, outside them: the
  // bracket's midpoint replaces it.
  const std::vector<CalibrationEvaluation> h{point({1.0}, {1.0}), point({2.0}, {8.9}), point({3.0}, {9.0})};
  const CalibrationStep s = calibration_step(h, 0, 4.0, 0.1, 10.0);
  EXPECT_FALSE(s.stop);
  EXPECT_DOUBLE_EQ(s.value, 1.5);
}

TEST(unitCalibrationStep, OutOfReachAtABoundAlreadyEvaluated) {
  const std::vector<CalibrationEvaluation> h{point({1.5}, {20e6})};
  const CalibrationStep s = calibration_step(h, 0, 60e6, 0.2, 1.5);
  ASSERT_TRUE(s.stop);
  EXPECT_DOUBLE_EQ(s.value, 1.5);
  EXPECT_NE(s.stop->find("at its bound 1.5"), std::string::npos) << *s.stop;
}

TEST(unitCalibrationStep, ClampedToTheBoundFromInside) {
  const std::vector<CalibrationEvaluation> h{point({1.0}, {20e6})};
  const CalibrationStep s = calibration_step(h, 0, 60e6, 0.2, 1.5);
  EXPECT_FALSE(s.stop);
  EXPECT_DOUBLE_EQ(s.value, 1.5);
}

TEST(unitCalibrationStep, PropertyThatDoesNotRespondStops) {
  // The bond cohesion doubled and c moved by 0.5 %: elasticity 0.007 < calibration_min_elasticity.
  const std::vector<CalibrationEvaluation> h{point({900e6}, {1.92e6}), point({2015e6}, {1.91e6})};
  const CalibrationStep s = calibration_step(h, 0, 4.3e6, 50e6, 4000e6);
  ASSERT_TRUE(s.stop);
  EXPECT_NE(s.stop->find("does not respond"), std::string::npos) << *s.stop;
}

TEST(unitCalibrationStep, NonPositiveValuesStepOnALinearScale) {
  // y = 2 p − 1 crosses zero: the clean pair's slope 2 reaches the target 0.5 from y = −0.5.
  const std::vector<CalibrationEvaluation> h{point({0.0}, {-1.0}), point({0.25}, {-0.5})};
  const CalibrationStep s = calibration_step(h, 0, 0.5, -1.0, 1.0);
  EXPECT_FALSE(s.stop);
  EXPECT_NEAR(s.value, 0.75, 1e-12);
}
