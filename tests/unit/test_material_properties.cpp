// The analytic comparisons' material from a triaxial run or a calibration (properties_from).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <fstream>

#include "core/Error.h"
#include "input_error.h"
#include "stage/MaterialProperties.h"

namespace dembreak {
namespace {
using testing::error_of;

class MeasuredMaterialTest : public ::testing::Test {
 protected:
  std::filesystem::path dir;
  void SetUp() override {
    dir = std::filesystem::temp_directory_path() /
          ("dembreak-material-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir / "iteration_2");
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  static void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }
  // Three tests: the unconfined one reads ν = 6 from walls that follow protruding grains.
  static constexpr const char* summary =
      R"({"triaxial": {"cohesion_Pa": 1.5e6, "friction_angle_deg": 41.0, "peaks": [
          {"sigma3_Pa": 0.0, "poisson": 6.0, "poisson_bulk": 1.9},
          {"sigma3_Pa": 5e6, "poisson": 0.35, "poisson_bulk": 0.37, "poisson_10": 0.21, "poisson_bulk_10": 0.17},
          {"sigma3_Pa": 1e7, "poisson": 0.25, "poisson_bulk": 0.31, "poisson_10": 0.19, "poisson_bulk_10": 0.15}]}})";
};

TEST_F(MeasuredMaterialTest, SummaryGivesTheFitAndTheConfinedMeanPoissonRatio) {
  write(dir / "summary.json", summary);
  const MeasuredMaterial m = read_measured_material((dir / "summary.json").string(), PoissonSource::walls);
  EXPECT_TRUE(m.has_mohr_coulomb);
  EXPECT_DOUBLE_EQ(m.cohesion_Pa, 1.5e6);
  EXPECT_DOUBLE_EQ(m.friction_angle_deg, 41.0);
  EXPECT_DOUBLE_EQ(m.poisson_ratio, 0.30);
  EXPECT_EQ(m.poisson_sigma3_Pa, (std::vector<double>{5e6, 1e7}));
  EXPECT_DOUBLE_EQ(read_measured_material(dir.string(), PoissonSource::bulk).poisson_ratio, 0.34);
  EXPECT_DOUBLE_EQ(read_measured_material(dir.string(), PoissonSource::walls_10).poisson_ratio, 0.20);
  EXPECT_DOUBLE_EQ(read_measured_material(dir.string(), PoissonSource::bulk_10).poisson_ratio, 0.16);
}

TEST_F(MeasuredMaterialTest, CalibrationFolderGivesItsBestIteration) {
  write(dir / "summary.json", R"({"triaxial": {"peaks": []}})");  // a calibration.json takes precedence
  write(dir / "iteration_2" / "summary.json", summary);
  write(dir / "calibration.json", R"({"best_iteration": 2, "best_summary": "iteration_2/summary.json"})");
  const MeasuredMaterial m = read_measured_material(dir.string(), PoissonSource::walls);
  EXPECT_EQ(std::filesystem::path(m.summary), dir / "iteration_2" / "summary.json");
  EXPECT_DOUBLE_EQ(m.cohesion_Pa, 1.5e6);
  EXPECT_DOUBLE_EQ(read_measured_material((dir / "calibration.json").string(), PoissonSource::walls).poisson_ratio,
                   0.30);
}

TEST_F(MeasuredMaterialTest, RefitOverAConfinementRangeRecoversItsEnvelope) {
  // σ1 = C0 + N σ3 exactly at 0, 5 and 10 MPa (C0 = 5 MPa, N = 5: φ = asin(4/6), c = C0 / (2 √N));
  // the 20 MPa peak lies below that line, as on a concave envelope, and the stored fit is other.
  write(dir / "summary.json", R"({"triaxial": {"cohesion_Pa": 9e9, "friction_angle_deg": 10.0, "peaks": [
      {"sigma3_Pa": 0.0, "peak_sigma1_Pa": 5e6, "poisson": 1.0},
      {"sigma3_Pa": 5e6, "peak_sigma1_Pa": 30e6, "poisson": 0.3},
      {"sigma3_Pa": 1e7, "peak_sigma1_Pa": 55e6, "poisson": 0.3},
      {"sigma3_Pa": 2e7, "peak_sigma1_Pa": 80e6, "poisson": 0.3}]}})");
  const MeasuredMaterial m = read_measured_material(dir.string(), PoissonSource::walls, 10e6);
  EXPECT_NEAR(m.cohesion_Pa, 5e6 / (2.0 * std::sqrt(5.0)), 1e-6);
  EXPECT_NEAR(m.friction_angle_deg, std::asin(4.0 / 6.0) * 180.0 / std::numbers::pi, 1e-9);
  EXPECT_EQ(m.fit_sigma3_Pa, (std::vector<double>{0.0, 5e6, 1e7}));
  EXPECT_DOUBLE_EQ(read_measured_material(dir.string(), PoissonSource::walls).cohesion_Pa, 9e9);
  EXPECT_CONTAINS(error_of([&] { read_measured_material(dir.string(), PoissonSource::walls, 1e6); }),
                  "no Mohr-Coulomb fit of the 1 peaks with σ3 ≤ 1 MPa");
}

TEST_F(MeasuredMaterialTest, MissingPiecesAreNamed) {
  EXPECT_CONTAINS(error_of([&] { read_measured_material((dir / "none.json").string(), PoissonSource::walls); }),
                  "none.json': no such file");
  EXPECT_CONTAINS(error_of([&] { read_measured_material(dir.string(), PoissonSource::walls); }),
                  "neither calibration.json");
  write(dir / "summary.json", "{not json");
  EXPECT_CONTAINS(error_of([&] { read_measured_material(dir.string(), PoissonSource::walls); }),
                  "not valid JSON");
  write(dir / "summary.json", R"({"stages": []})");
  EXPECT_CONTAINS(error_of([&] { read_measured_material(dir.string(), PoissonSource::walls); }),
                  "has no triaxial block");
  write(dir / "summary.json", R"({"triaxial": {"peaks": [{"sigma3_Pa": 0.0, "poisson": 6.0}]}})");
  const std::string unconfined =
      error_of([&] { read_measured_material(dir.string(), PoissonSource::walls); });
  EXPECT_CONTAINS(unconfined, "no confined test");
  write(dir / "summary.json", R"({"triaxial": {"peaks": [{"sigma3_Pa": 5e6, "poisson": 0.3}]}})");
  EXPECT_FALSE(read_measured_material(dir.string(), PoissonSource::walls).has_mohr_coulomb);
  write(dir / "calibration.json", R"({"best_iteration": 2})");
  EXPECT_CONTAINS(error_of([&] { read_measured_material(dir.string(), PoissonSource::walls); }),
                  "has no best_summary");
}

}  // namespace
}  // namespace dembreak
