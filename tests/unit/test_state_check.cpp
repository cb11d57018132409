// The state check of every cycling stage (docs/user-guide.md, exit 3): a model whose state turns
// inf or NaN stops with a SimulationError naming the step, the quantity and the ball, and leaves
// no summary. The parser refuses non-finite values and magnitudes the arithmetic cannot hold, so
// the diverging model is made here by a NaN gravity set past that guard, which turns every
// velocity NaN in the first cycle.
//
// Suite names start with "unit" so that `ctest -R unit` selects them.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <filesystem>
#include <limits>
#include <string>

#include "app/Scenario.h"
#include "core/Error.h"
#include "input_error.h"

namespace {

using namespace dembreak;

constexpr const char* kScenario = R"(
seed = 3
[domain]
hi = ["1 cm", "1 cm", "1 cm"]
[material]
contact_modulus = "7 GPa"
[output]
history_interval = 0
[[stages]]
type = "pack"
name = "pack"
radius_min = "0.6 mm"
radius_max = "0.9 mm"
radius_scale = 0.5
target_porosity = 0.5
[[stages]]
type = "cycle"
name = "settle"
steps = 500
)";

Scenario parse(const std::string& text) {
  return parse_scenario(toml::parse(text, std::string_view{"state.toml"}), "state.toml");
}

TEST(unitStateCheck, DivergingStateStopsNamingStepQuantityAndBall) {
  const auto out = std::filesystem::temp_directory_path() / "dembreak-unit-state-check";
  std::filesystem::remove_all(out);
  Scenario sc = parse(kScenario);
  sc.prototype.integration.gravity = {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0};
  std::string message;
  try {
    run_scenario(sc, RunOptions{out, false, {}});
  } catch (const SimulationError& e) {
    message = e.what();
  }
  EXPECT_CONTAINS(message, "stage 'settle': step 100: ");
  EXPECT_CONTAINS(message, "non-finite");
  EXPECT_FALSE(std::filesystem::exists(out / "summary.json"));
  std::filesystem::remove_all(out);
}

TEST(unitStateCheck, MagnitudesBeyondTheArithmeticAreRefusedByName) {
  const std::string base(kScenario);
  EXPECT_CONTAINS(dembreak::testing::error_of([&] { parse(base + "[integration]\ngravity = [1e308, 0, 0]\n"); }),
                  "integration.gravity: value 1e+308");
  EXPECT_CONTAINS(dembreak::testing::error_of([&] {
                    std::string t = base;
                    t.replace(t.find("\"7 GPa\""), 7, "1e-300");
                    parse(t);
                  }),
                  "material.contact_modulus: value 1e-300");
  EXPECT_CONTAINS(dembreak::testing::error_of([&] {
                    std::string t = base;
                    t.replace(t.find("\"0.6 mm\""), 8, "\"1e-40 m\"");
                    parse(t);
                  }),
                  "outside the magnitudes the engine holds");
}

}  // namespace
