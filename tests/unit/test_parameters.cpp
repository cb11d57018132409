// Parameter descriptions (io/ParameterTable.h) and their reading (io/ParameterReader.h): the
// default from the struct's initializer, written back; the hard range refused with key, value and
// file position; the plausible range warned and recorded, with a unit hint for a bare number;
// quantities converted to SI. Then the scenario's own descriptions: each default inside its
// ranges, keys unique per table, and the warnings of a scenario in Scenario::input_warnings.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <memory>
#include <set>
#include <string>
#include <string_view>

#include "app/ParameterReference.h"
#include "app/Scenario.h"
#include "io/Config.h"
#include "io/ParameterReader.h"
#include "io/ParameterTable.h"
#include "input_error.h"

using namespace dembreak;
using dembreak::testing::error_of;

namespace {

struct Toy {
  double stress = 2e6;      ///< Pa
  double length = 1e-3;     ///< m
  double fraction = 0.5;
  std::uint64_t cycles = 10;
};

constexpr std::array<Parameter<Toy>, 4> toy_parameters{{
    {quantity_parameter("stress", Dimension::stress, "MPa", Range::positive(), Range::closed(1e5, 1e9), "a stress"),
     &Toy::stress},
    {quantity_parameter("length", Dimension::length, "mm", Range::positive(), Range::closed(1e-4, 1e-2), "a length"),
     &Toy::length},
    {number_parameter("fraction", {0.0, 1.0, true, false}, Range::closed(0.1, 0.9), "a fraction"), &Toy::fraction},
    {count_parameter("cycles", Range::closed(1.0, 1000.0), Range::closed(1.0, 100.0), "a count"), &Toy::cycles},
}};

struct Read {
  toml::table table;
  Toy toy;
  std::vector<std::string> warnings;
};

Read read_toy(std::string_view text) {
  Read r;
  r.table = toml::parse(text, std::string_view{"toy.toml"});
  Config cfg(r.table, "", std::make_shared<const std::string>("toy.toml"));
  Config sub = cfg.table("toy");
  ParameterReader read(sub, toy_parameters, r.toy);
  for (const char* key : {"stress", "length", "fraction", "cycles"}) read(key);
  sub.finish();
  r.warnings = cfg.warnings();
  return r;
}

}  // namespace

TEST(unitParameters, DefaultIsTheMembersInitializerAndIsWrittenBack) {
  const Read r = read_toy("[toy]\n");
  EXPECT_EQ(r.toy.stress, 2e6);
  EXPECT_EQ(r.toy.length, 1e-3);
  EXPECT_EQ(r.toy.cycles, 10u);
  EXPECT_EQ(r.table["toy"]["stress"].value<double>(), 2e6);
  EXPECT_EQ(r.table["toy"]["cycles"].value<std::int64_t>(), 10);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(unitParameters, QuantitiesAreConvertedToSI) {
  const Read r = read_toy("[toy]\nstress = \"50 MPa\"\nlength = \"2.5 mm\"\nfraction = \"40 %\"\ncycles = 20\n");
  EXPECT_DOUBLE_EQ(r.toy.stress, 50e6);
  EXPECT_DOUBLE_EQ(r.toy.length, 2.5e-3);
  EXPECT_DOUBLE_EQ(r.toy.fraction, 0.4);
  EXPECT_EQ(r.toy.cycles, 20u);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(unitParameters, HardRangeIsRefusedWithKeyValueAndPosition) {
  EXPECT_CONTAINS(error_of([] { (void)read_toy("[toy]\nstress = \"-5 MPa\"\n"); }),
                  "toy.toml:2:10: toy.stress: value -5000000 is out of range: allowed > 0");
  EXPECT_CONTAINS(error_of([] { (void)read_toy("[toy]\nfraction = 1.5\n"); }),
                  "toy.toml:2:12: toy.fraction: value 1.5 is out of range: allowed (0, 1]");
  EXPECT_CONTAINS(error_of([] { (void)read_toy("[toy]\ncycles = 0\n"); }),
                  "toy.cycles: value 0 is out of range: allowed [1, 1000]");
}

TEST(unitParameters, RefusalTextOfTheDescriptionNamesTheValue) {
  toml::table t = toml::parse("x = \"-5 MPa\"\n", std::string_view{"t.toml"});
  Config cfg(t, "targets", std::make_shared<const std::string>("t.toml"));
  const ParameterInfo p = refused_as(quantity_parameter("x", Dimension::stress, "MPa", Range::non_negative(), {},
                                                        "a target"),
                                     "is tensile");
  EXPECT_CONTAINS(error_of([&] { (void)read_parameter(cfg, p, std::nullopt); }),
                  "t.toml:1:5: targets.x: -5000000 Pa is tensile");
}

TEST(unitParameters, PlausibleRangeWarnsAndIsRecorded) {
  const Read r = read_toy("[toy]\nstress = \"5 GPa\"\n");
  EXPECT_DOUBLE_EQ(r.toy.stress, 5e9);  // runs with the value given
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0],
            "toy.toml:2:10: toy.stress: 5 GPa (5000000000 Pa) is outside the plausible range [0.1, 1000] MPa");
}

TEST(unitParameters, BareNumberOfADimensionedKeyGetsAUnitHint) {
  const Read r = read_toy("[toy]\nstress = 50\nlength = 2\nfraction = 0.95\ncycles = 500\n");
  ASSERT_EQ(r.warnings.size(), 4u);
  EXPECT_EQ(r.warnings[0],
            "toy.toml:2:10: toy.stress: 50 (50 Pa) is outside the plausible range [0.1, 1000] MPa; did you mean "
            "\"50 MPa\"?");
  EXPECT_CONTAINS(r.warnings[1], "toy.length: 2 (2 m) is outside the plausible range [0.1, 10] mm; did you mean "
                                 "\"2 mm\"?");
  // A dimensionless number or a count has no unit to have meant.
  EXPECT_EQ(r.warnings[2], "toy.toml:4:12: toy.fraction: 0.95 (0.95) is outside the plausible range [0.1, 0.9]");
  EXPECT_EQ(r.warnings[3], "toy.toml:5:10: toy.cycles: 500 (500) is outside the plausible range [1, 100]");
}

TEST(unitParameters, OnlyABareNumberOfADimensionedKeyGetsAHint) {
  const Read r = read_toy("[toy]\nstress = \"50 Pa\"\nfraction = 0.05\n");
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_EQ(r.warnings[0].find("did you mean"), std::string::npos) << r.warnings[0];
  // Not "0.05 %" or the like: a dimensionless value has no unit to have meant.
  EXPECT_EQ(r.warnings[1].find("did you mean"), std::string::npos) << r.warnings[1];
}

TEST(unitParameters, MarkdownRowShowsUnitDefaultAndRanges) {
  std::vector<DescribedParameter> rows;
  describe_parameters(rows, "`[toy]`", toy_parameters);
  const std::string md = parameters_markdown(rows);
  EXPECT_CONTAINS(md, "| `[toy]` `stress` | MPa | 2 | > 0 | [0.1, 1000] | a stress |\n");
  EXPECT_CONTAINS(md, "| `[toy]` `fraction` | – | 0.5 | (0, 1] | [0.1, 0.9] | a fraction |\n");
  EXPECT_CONTAINS(md, "| `[toy]` `cycles` | – | 10 | [1, 1000] | [1, 100] | a count |\n");
}

// The scenario's descriptions: a default outside its own ranges would refuse or warn on every
// scenario that leaves the key out.
TEST(unitParameters, EveryDefaultLiesInsideItsRanges) {
  std::set<std::string> seen;
  for (const DescribedParameter& r : scenario_parameters()) {
    const std::string name = r.table + " " + std::string(r.info.key);
    EXPECT_TRUE(seen.insert(name).second) << name << " is described twice";
    EXPECT_FALSE(r.info.meaning.empty()) << name;
    EXPECT_NO_THROW((void)unit_factor(r.info.unit, r.info.dimension)) << name;
    if (r.info.required || !r.info.default_text.empty()) continue;
    if (r.vector_fallback) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_TRUE(r.info.hard.contains((*r.vector_fallback)[k])) << name << " component " << k;
        EXPECT_TRUE(r.info.plausible.contains((*r.vector_fallback)[k])) << name << " component " << k;
      }
      continue;
    }
    EXPECT_TRUE(r.info.hard.contains(r.fallback)) << name << " = " << r.fallback;
    EXPECT_TRUE(r.info.plausible.contains(r.fallback)) << name << " = " << r.fallback;
  }
}

TEST(unitParameters, ScenarioWarningsAreListedAndTheScenarioRuns) {
  const char* text = R"(
[domain]
hi = ["1 cm", "1 cm", "1 cm"]

[material]
contact_modulus = "7 GPa"

[crushing]
mean_strength = 60

[[stages]]
name = "far-field"
type = "servo"
targets = { x = 50, y = "20 MPa", z = "30 MPa" }
)";
  const Scenario sc = parse_scenario(toml::parse(text, std::string_view{"w.toml"}), "w.toml");
  EXPECT_EQ(sc.prototype.crushing.settings.mean_strength, 60.0);
  ASSERT_EQ(sc.input_warnings.size(), 2u);
  EXPECT_EQ(sc.input_warnings[0],
            "w.toml:9:17: crushing.mean_strength: 60 (60 Pa) is outside the plausible range [1, 2000] MPa; did you "
            "mean \"60 MPa\"?");
  EXPECT_EQ(sc.input_warnings[1],
            "w.toml:14:17: stages.far-field.targets.x: 50 (50 Pa) is outside the plausible range [0.001, 1000] MPa; "
            "did you mean \"50 MPa\"?");
}

// A named stage's keys are named as --set addresses them; an unnamed stage's by its index.
TEST(unitParameters, MessagesNameAStageByItsNameOrItsIndex) {
  const std::string head = "[domain]\nhi = [\"1 cm\", \"1 cm\", \"1 cm\"]\n[material]\ncontact_modulus = \"7 GPa\"\n";
  EXPECT_CONTAINS(error_of([&] {
                    (void)parse_scenario(toml::parse(head + "[[stages]]\nname = \"settle\"\ntype = \"cycle\"\n"
                                                            "steps = -1\n"),
                                         "s.toml");
                  }),
                  "stages.settle.steps");
  EXPECT_CONTAINS(error_of([&] {
                    (void)parse_scenario(toml::parse(head + "[[stages]]\ntype = \"cycle\"\nsteps = -1\n"), "s.toml");
                  }),
                  "stages.0.steps");
}

// An [x, y, z] value is checked component by component and a list element by element, each
// message naming the component or element.
TEST(unitParameters, VectorsAndListsAreCheckedElementByElement) {
  const std::string head = "[domain]\nhi = [\"1 cm\", \"1 cm\", \"1 cm\"]\n[material]\ncontact_modulus = \"7 GPa\"\n";
  const Scenario sc = parse_scenario(toml::parse(head + "[integration]\ngravity = [0, 0, -9810]\n"
                                                        "[[stages]]\ntype = \"triaxial\"\nstrain_rate = 0.1\n"
                                                        "confining_stresses = [\"2 MPa\", \"2 GPa\"]\n"
                                                        "[[stages]]\ntype = \"cycle\"\nsteps = 1\n"),
                                     "v.toml");
  ASSERT_EQ(sc.input_warnings.size(), 2u);
  EXPECT_CONTAINS(sc.input_warnings[0], "integration.gravity: component z: -9810 (-9810 m/s2) is outside");
  EXPECT_CONTAINS(sc.input_warnings[1], "stages.0.confining_stresses: element 1: 2 GPa (2000000000 Pa) is outside the plausible range [0, 1000] MPa");
  EXPECT_CONTAINS(error_of([&] {
                    (void)parse_scenario(toml::parse(head + "[[walls]]\nname = \"w\"\npoint = [0, 0, 0]\n"
                                                            "normal = [0, 0, 1]\nhalf_extent = [1, -1, 0]\n"
                                                            "[[stages]]\ntype = \"cycle\"\nsteps = 1\n"),
                                         "v.toml");
                  }),
                  "walls.0.half_extent: component y = -1 m is out of range");
}
