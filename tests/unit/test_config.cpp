// Config: typed, validated reads of a TOML table. Errors name the dotted key and file:line;
// defaults are written back into the table; finish() rejects unread keys. apply_override: the
// `--set dotted.key=value` edits, on tables and arrays of tables, and how values are quoted.
//
// Suite names start with "unit" so that `ctest -R unit` selects them (gtest_discover_tests
// names tests Suite.Test without a prefix).
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "core/Error.h"
#include "io/Config.h"
#include "input_error.h"

using dembreak::apply_override;
using dembreak::Config;
using dembreak::Dimension;
using dembreak::InputError;
using dembreak::Range;
using dembreak::Vec3;

namespace {

constexpr const char* kFile = "scenario.toml";

toml::table parse(std::string_view text) { return toml::parse(text, std::string_view{kFile}); }

Config root_of(toml::table& t) { return Config(t, "", std::make_shared<const std::string>(kFile)); }

using dembreak::testing::error_of;

}  // namespace

// ------------------------------------------------------------------------------- Range -------

TEST(unitRange, ContainsHonoursOpenAndClosedBounds) {
  EXPECT_TRUE(Range::positive().contains(1e-300));
  EXPECT_FALSE(Range::positive().contains(0.0));
  EXPECT_FALSE(Range::positive().contains(-1.0));
  EXPECT_TRUE(Range::non_negative().contains(0.0));
  EXPECT_FALSE(Range::non_negative().contains(-1e-300));
  const Range r = Range::closed(0.0, 1.0);
  EXPECT_TRUE(r.contains(0.0));
  EXPECT_TRUE(r.contains(1.0));
  EXPECT_FALSE(r.contains(1.0000001));
  const Range half{0.0, 1.0, false, true};
  EXPECT_TRUE(half.contains(0.0));
  EXPECT_FALSE(half.contains(1.0));
  EXPECT_FALSE(Range{}.contains(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(Range{}.contains(-1e300));
}

TEST(unitRange, Describe) {
  EXPECT_EQ(Range::positive().describe(), "> 0");
  EXPECT_EQ(Range::non_negative().describe(), ">= 0");
  EXPECT_EQ(Range::closed(0.0, 1.0).describe(), "[0, 1]");
  EXPECT_EQ((Range{0.0, 1.0, true, false}).describe(), "(0, 1]");
  EXPECT_EQ((Range{0.0, 1.0, false, true}).describe(), "[0, 1)");
  EXPECT_EQ((Range{-std::numeric_limits<double>::infinity(), 5.0, false, true}).describe(), "< 5");
  EXPECT_EQ(Range{}.describe(), "any value");
}

// ------------------------------------------------------------------------------- reads -------

TEST(unitConfig, QuantitiesAreConvertedToSI) {
  toml::table t = parse(R"(
[material]
density = "2.65 g/cm3"
contact_modulus = "7 GPa"
kn = 5e6
count_like = 3
hi = ["2 cm", 0.02, 2]
)");
  Config root = root_of(t);
  Config m = root.table("material");
  EXPECT_DOUBLE_EQ(m.quantity("density", Dimension::density, std::nullopt), 2650.0);
  EXPECT_DOUBLE_EQ(m.quantity("contact_modulus", Dimension::stress, std::nullopt), 7e9);
  EXPECT_EQ(m.quantity("kn", Dimension::stiffness, std::nullopt), 5e6);
  EXPECT_EQ(m.number("count_like", std::nullopt), 3.0);  // integers are numbers too
  const Vec3 hi = m.vec3("hi", Dimension::length, std::nullopt);
  EXPECT_DOUBLE_EQ(hi.x, 0.02);
  EXPECT_EQ(hi.y, 0.02);
  EXPECT_EQ(hi.z, 2.0);
  EXPECT_NO_THROW(m.finish());
  EXPECT_NO_THROW(root.finish());
}

TEST(unitConfig, RangeErrorNamesDottedKeyAndFileLine) {
  toml::table t = parse("seed = 1\n\n[material]\nfriction = 0.5\ndensity = -2650\n");
  Config root = root_of(t);
  Config m = root.table("material");
  const std::string e = error_of([&] { (void)m.quantity("density", Dimension::density, 2650.0, Range::positive()); });
  EXPECT_CONTAINS(e, "scenario.toml:5:");
  EXPECT_CONTAINS(e, "material.density");
  EXPECT_CONTAINS(e, "out of range");
  EXPECT_CONTAINS(e, "> 0");
  EXPECT_EQ(e.rfind("scenario.toml:5:11: material.density: ", 0), 0u) << e;
}

TEST(unitConfig, RangeErrorInsideArrayOfTables) {
  toml::table t = parse(R"([[stages]]
type = "pack"
radius_min = "0.4 mm"

[[stages]]
type = "pack"
radius_min = "-0.4 mm"
)");
  Config root = root_of(t);
  auto stages = root.array_of_tables("stages");
  ASSERT_EQ(stages.size(), 2u);
  EXPECT_DOUBLE_EQ(stages[0].quantity("radius_min", Dimension::length, std::nullopt, Range::positive()), 4e-4);
  const std::string e =
      error_of([&] { (void)stages[1].quantity("radius_min", Dimension::length, std::nullopt, Range::positive()); });
  EXPECT_CONTAINS(e, "scenario.toml:7:");
  EXPECT_CONTAINS(e, "stages.1.radius_min");
}

TEST(unitConfig, TypeErrors) {
  toml::table t = parse(R"([material]
friction = "high"
damping = true
density = [1, 2]
seed = "one"
steps = 2.5
flag = 1
name = 42
hi = [1, 2]
periodic = [true, 1, false]
sub = 3
)");
  Config root = root_of(t);
  Config m = root.table("material");
  std::string e = error_of([&] { (void)m.number("friction", 0.0); });
  EXPECT_CONTAINS(e, "scenario.toml:2:");
  EXPECT_CONTAINS(e, "material.friction");
  EXPECT_CONTAINS(e, "not a number");
  e = error_of([&] { (void)m.number("damping", 0.0); });
  EXPECT_CONTAINS(e, "scenario.toml:3:");
  EXPECT_CONTAINS(e, "material.damping");
  e = error_of([&] { (void)m.quantity("density", Dimension::density, 1.0); });
  EXPECT_CONTAINS(e, "material.density");
  EXPECT_CONTAINS(e, "density");
  e = error_of([&] { (void)m.integer("seed", 1, 0); });
  EXPECT_CONTAINS(e, "material.seed: expected an integer");
  e = error_of([&] { (void)m.integer("steps", 1, 0); });
  EXPECT_CONTAINS(e, "scenario.toml:6:");
  EXPECT_CONTAINS(e, "material.steps: expected an integer");
  e = error_of([&] { (void)m.boolean("flag", false); });
  EXPECT_CONTAINS(e, "material.flag: expected true or false");
  e = error_of([&] { (void)m.string("name", "x"); });
  EXPECT_CONTAINS(e, "material.name: expected a string");
  e = error_of([&] { (void)m.vec3("hi", Dimension::length, std::nullopt); });
  EXPECT_CONTAINS(e, "material.hi: expected an array of 3 values");
  e = error_of([&] { (void)m.bool3("periodic", {false, false, false}); });
  EXPECT_CONTAINS(e, "material.periodic");
  e = error_of([&] { (void)m.table("sub"); });
  EXPECT_CONTAINS(e, "material.sub: expected a table");
}

TEST(unitConfig, UnitErrorsNameTheKey) {
  toml::table t = parse("[stage]\nradius = \"50 MPa\"\nlength = \"3 parsecs\"\nhi = [\"1 cm\", \"1 cm\", \"1 s\"]\n");
  Config root = root_of(t);
  Config s = root.table("stage");
  std::string e = error_of([&] { (void)s.quantity("radius", Dimension::length, std::nullopt); });
  EXPECT_CONTAINS(e, "scenario.toml:2:");
  EXPECT_CONTAINS(e, "stage.radius");
  EXPECT_CONTAINS(e, "\"50 MPa\"");
  EXPECT_CONTAINS(e, "length");
  e = error_of([&] { (void)s.quantity("length", Dimension::length, std::nullopt); });
  EXPECT_CONTAINS(e, "stage.length");
  EXPECT_CONTAINS(e, "unknown unit 'parsecs'");
  e = error_of([&] { (void)s.vec3("hi", Dimension::length, std::nullopt); });
  EXPECT_CONTAINS(e, "scenario.toml:4:");
  EXPECT_CONTAINS(e, "stage.hi");
  EXPECT_CONTAINS(e, "'s'");
}

TEST(unitConfig, IntegerRangeAndWholeFloats) {
  toml::table t = parse("a = 3.0\nb = 11\nc = -1\nd = 1e20\n");
  Config root = root_of(t);
  EXPECT_EQ(root.integer("a", std::nullopt, 0), 3);
  std::string e = error_of([&] { (void)root.integer("b", std::nullopt, 1, 10); });
  EXPECT_CONTAINS(e, "scenario.toml:2:");
  EXPECT_CONTAINS(e, "b: value 11 is out of range: allowed [1, 10]");
  e = error_of([&] { (void)root.integer("c", std::nullopt, 0); });
  EXPECT_CONTAINS(e, "c: value -1 is out of range");
  e = error_of([&] { (void)root.integer("d", std::nullopt, 0); });  // too big to be exact
  EXPECT_CONTAINS(e, "d: expected an integer");
}

TEST(unitConfig, IntegerLists) {
  toml::table t = parse("a = [3, 0, 7]\nb = [1, 2.5]\nc = [1, -4]\nd = []\ne = 5\n");
  Config root = root_of(t);
  EXPECT_EQ(root.integer_list("a", 0), (std::vector<std::int64_t>{3, 0, 7}));
  EXPECT_CONTAINS(error_of([&] { (void)root.integer_list("b", 0); }), "scenario.toml:2:5: b: element 1 is not an integer");
  EXPECT_CONTAINS(error_of([&] { (void)root.integer_list("c", 0); }), "c: element 1 = -4 is out of range: allowed [0, ");
  EXPECT_CONTAINS(error_of([&] { (void)root.integer_list("d", 0); }), "d: expected a non-empty array of integers");
  EXPECT_CONTAINS(error_of([&] { (void)root.integer_list("e", 0); }), "e: expected a non-empty array of integers");
  EXPECT_CONTAINS(error_of([&] { (void)root.integer_list("f", 0); }), "f: missing required key (array of integers)");
}

TEST(unitConfig, ChoiceListsTheAllowedValues) {
  toml::table t = parse("[material]\nstiffness_convention = \"pfc6\"\n");
  Config root = root_of(t);
  Config m = root.table("material");
  const std::string e = error_of([&] { (void)m.choice("stiffness_convention", "pfc4", {"pfc4", "pfc5", "constant"}); });
  EXPECT_CONTAINS(e, "scenario.toml:2:");
  EXPECT_CONTAINS(e, "material.stiffness_convention");
  EXPECT_CONTAINS(e, "\"pfc6\" is not one of \"pfc4\", \"pfc5\", \"constant\"");
  toml::table t2;
  Config r2 = root_of(t2);
  EXPECT_EQ(r2.choice("wall_length", "R", {"R", "2R"}), "R");
  EXPECT_EQ(t2["wall_length"].value<std::string>(), "R");
}

TEST(unitConfig, MissingRequiredKeyNamesKeyAndTablePosition) {
  toml::table t = parse("seed = 1\n\n[[stages]]\ntype = \"pack\"\n");
  Config root = root_of(t);
  auto stages = root.array_of_tables("stages");
  ASSERT_EQ(stages.size(), 1u);
  std::string e = error_of([&] { (void)stages[0].quantity("radius_min", Dimension::length, std::nullopt); });
  EXPECT_CONTAINS(e, "scenario.toml:3:");  // the [[stages]] header: the key has no position
  EXPECT_CONTAINS(e, "stages.0.radius_min: missing required key");
  e = error_of([&] { (void)stages[0].string("wall", std::nullopt); });
  EXPECT_CONTAINS(e, "stages.0.wall: missing required key");
  e = error_of([&] { (void)stages[0].integer("steps", std::nullopt, 0); });
  EXPECT_CONTAINS(e, "stages.0.steps: missing required key");
  e = error_of([&] { (void)stages[0].vec3("compression_rate", Dimension::rate, std::nullopt); });
  EXPECT_CONTAINS(e, "stages.0.compression_rate: missing required key");
}

TEST(unitConfig, UnknownKeys) {
  toml::table t = parse(R"(seed = 1
colour = "red"

[material]
friction = 0.5
poisson = 0.25

[[stages]]
type = "cycle"
steps = 10
radius_mean = 1
)");
  {
    Config root = root_of(t);
    (void)root.integer("seed", 1, 0);
    Config m = root.table("material");
    (void)m.number("friction", 0.0);
    std::string e = error_of([&] { m.finish(); });
    EXPECT_CONTAINS(e, "scenario.toml:6:");
    EXPECT_CONTAINS(e, "material.poisson: unknown key");
    EXPECT_CONTAINS(e, "known keys here: friction");
    auto stages = root.array_of_tables("stages");
    (void)stages[0].string("type", std::nullopt);
    (void)stages[0].integer("steps", std::nullopt, 0);
    e = error_of([&] { stages[0].finish(); });
    EXPECT_CONTAINS(e, "scenario.toml:11:");
    EXPECT_CONTAINS(e, "stages.0.radius_mean: unknown key");
    EXPECT_CONTAINS(e, "steps, type");
    e = error_of([&] { root.finish(); });
    EXPECT_CONTAINS(e, "scenario.toml:2:");
    EXPECT_CONTAINS(e, "colour: unknown key");
  }
  {
    // Once every key has been read, finish() is content; has() alone does not count as a read.
    Config root = root_of(t);
    EXPECT_TRUE(root.has("colour"));
    (void)root.string("colour", std::nullopt);
    (void)root.integer("seed", 1, 0);
    (void)root.table("material");
    (void)root.array_of_tables("stages");
    EXPECT_NO_THROW(root.finish());
  }
}

TEST(unitConfig, MisspeltKeysGetDidYouMean) {
  toml::table t = parse(R"(sede = 1

[domian]
lo = [0, 0, 0]

[material]
desnity = 2650
stiffness_convention = "pfc44"

[[stages]]
type = "pack"
radius_mni = "1 mm"
)");
  Config root = root_of(t);
  // A typo of a required key is reported as the unknown key it is, at its own position.
  auto stages = root.array_of_tables("stages");
  std::string e = error_of([&] { (void)stages[0].quantity("radius_min", Dimension::length, std::nullopt); });
  EXPECT_CONTAINS(e, "scenario.toml:12:");
  EXPECT_CONTAINS(e, "stages.0.radius_mni: unknown key; did you mean 'radius_min'? (stages.0.radius_min is required");
  // A misspelt table name: its required keys are missing because the table is, so the typo
  // in the parent is reported, not "missing domain.hi".
  Config d = root.table("domain");
  e = error_of([&] { (void)d.vec3("hi", Dimension::length, std::nullopt); });
  EXPECT_CONTAINS(e, "scenario.toml:3:");
  EXPECT_CONTAINS(e, "domian: unknown key; did you mean 'domain'? (domain.hi is required and missing");
  // Optional keys: finish() names the nearest key that was read.
  Config m = root.table("material");
  (void)m.number("density", 2650.0);
  e = error_of([&] { (void)m.choice("stiffness_convention", "pfc4", {"pfc4", "pfc5", "constant"}); });
  EXPECT_CONTAINS(e, "did you mean \"pfc4\"?");
  e = error_of([&] { m.finish(); });
  EXPECT_CONTAINS(e, "material.desnity: unknown key; did you mean 'density'?");
  (void)root.integer("seed", 1, 0);
  e = error_of([&] { root.finish(); });
  EXPECT_CONTAINS(e, "domian: unknown key; did you mean 'domain'?");
  t.erase("domian");
  e = error_of([&] { root.finish(); });
  EXPECT_CONTAINS(e, "sede: unknown key; did you mean 'seed'?");
  // A missing required key is not blamed on a sibling two slips away, which may be a valid key
  // read later (radius_max beside a missing radius_min).
  toml::table t3 = parse("radius_max = 1\n");
  Config r3 = root_of(t3);
  e = error_of([&] { (void)r3.number("radius_min", std::nullopt); });
  EXPECT_CONTAINS(e, "radius_min: missing required key");
  // No suggestion when nothing is close, and none between one-letter names (x, y, z).
  toml::table t2 = parse("colour = 1\ny = 2\n");
  Config r2 = root_of(t2);
  (void)r2.number("radius", 1.0);
  (void)r2.number("x", 1.0);
  e = error_of([&] { r2.finish(); });
  EXPECT_EQ(e.find("did you mean"), std::string::npos) << e;
  e = error_of([&] { (void)r2.number("z", std::nullopt); });
  EXPECT_CONTAINS(e, "z: missing required key");
}

TEST(unitConfig, ArrayOfTablesShapeErrors) {
  toml::table t = parse("stages = 5\nwalls = [1, 2]\n");
  Config root = root_of(t);
  std::string e = error_of([&] { (void)root.array_of_tables("stages"); });
  EXPECT_CONTAINS(e, "scenario.toml:1:");
  EXPECT_CONTAINS(e, "stages: expected an array of tables");
  e = error_of([&] { (void)root.array_of_tables("walls"); });
  EXPECT_CONTAINS(e, "walls: element 0 is not a table");
  EXPECT_TRUE(root.array_of_tables("absent").empty());
}

TEST(unitConfig, FailAndWhere) {
  toml::table t = parse("[domain]\nhi = [1, 2, 3]\n");
  Config root = root_of(t);
  Config d = root.table("domain");
  EXPECT_EQ(d.key_path("hi"), "domain.hi");
  EXPECT_EQ(root.key_path("seed"), "seed");
  EXPECT_EQ(d.where("hi"), "scenario.toml:2:6");
  EXPECT_EQ(d.where("lo"), "scenario.toml:1:1");  // absent: the table's own position
  const std::string e = error_of([&] { d.fail("hi", "must exceed domain.lo"); });
  EXPECT_EQ(e, "scenario.toml:2:6: domain.hi: must exceed domain.lo");
  toml::table built;  // no source at all (built in code, or from --set)
  built.insert("x", 1.0);
  Config b = root_of(built);
  EXPECT_EQ(b.where("x"), "scenario.toml (command line or default)");
}

// ------------------------------------------------------------------------- defaults ----------

TEST(unitConfig, DefaultsAreWrittenBackIntoTheTable) {
  toml::table t = parse("[material]\nfriction = 0.5\n");
  Config root = root_of(t);
  EXPECT_EQ(root.integer("seed", 42, 0), 42);
  Config m = root.table("material");
  EXPECT_EQ(m.number("friction", 0.0), 0.5);  // present: not overwritten
  EXPECT_EQ(m.quantity("density", Dimension::density, 2650.0, Range::positive()), 2650.0);
  EXPECT_EQ(m.string("wall_length", "R"), "R");
  EXPECT_TRUE(m.boolean("box_walls", true));
  const Vec3 g = m.vec3("gravity", Dimension::acceleration, Vec3{0.0, 0.0, -9.81});
  EXPECT_EQ(g.z, -9.81);
  const auto p = m.bool3("periodic", {true, false, true});
  EXPECT_TRUE(p[0] && !p[1] && p[2]);
  Config n = root.table("neighbor");  // absent table: created
  EXPECT_EQ(n.quantity("skin", Dimension::length, 0.0, Range::non_negative()), 0.0);
  EXPECT_NO_THROW(m.finish());
  EXPECT_NO_THROW(n.finish());
  EXPECT_NO_THROW(root.finish());

  EXPECT_EQ(t["seed"].value<std::int64_t>(), 42);
  EXPECT_TRUE(t["seed"].is_integer());
  EXPECT_EQ(t["material"]["friction"].value<double>(), 0.5);
  EXPECT_TRUE(t["material"]["density"].is_floating_point());
  EXPECT_EQ(t["material"]["density"].value<double>(), 2650.0);
  EXPECT_EQ(t["material"]["wall_length"].value<std::string>(), "R");
  EXPECT_EQ(t["material"]["box_walls"].value<bool>(), true);
  ASSERT_TRUE(t["material"]["gravity"].is_array());
  EXPECT_EQ(t["material"]["gravity"].as_array()->size(), 3u);
  EXPECT_EQ(t["material"]["gravity"][2].value<double>(), -9.81);
  ASSERT_TRUE(t["material"]["periodic"].is_array());
  EXPECT_EQ(t["material"]["periodic"][1].value<bool>(), false);
  ASSERT_TRUE(t["neighbor"].is_table());
  EXPECT_EQ(t["neighbor"]["skin"].value<double>(), 0.0);
}

TEST(unitConfig, DefaultsWrittenBackReadIdenticallyAfterARoundTrip) {
  toml::table t = parse("[integration]\nlocal_damping = 0.7\n");
  {
    Config root = root_of(t);
    Config i = root.table("integration");
    (void)i.number("local_damping", 0.7);
    (void)i.number("safety_factor", 0.8);
    (void)i.quantity("gravity_z", Dimension::acceleration, 1.0 / 3.0);
    (void)i.integer("timestep_interval", 100, 1);
  }
  std::ostringstream out;
  out << t;
  toml::table again = parse(out.str());
  Config root = root_of(again);
  Config i = root.table("integration");
  EXPECT_EQ(i.number("local_damping", std::nullopt), 0.7);
  EXPECT_EQ(i.number("safety_factor", std::nullopt), 0.8);
  EXPECT_EQ(i.quantity("gravity_z", Dimension::acceleration, std::nullopt), 1.0 / 3.0);  // bit-exact
  EXPECT_EQ(i.integer("timestep_interval", std::nullopt, 1), 100);
  EXPECT_NO_THROW(i.finish());
}

TEST(unitConfig, DefaultOutOfRangeIsStillAnError) {
  toml::table t;
  Config root = root_of(t);
  const std::string e = error_of([&] { (void)root.number("x", -1.0, Range::positive()); });
  EXPECT_CONTAINS(e, "x: value -1 is out of range");
}

TEST(unitConfig, NonFiniteNumbersAreRejected) {
  toml::table t = parse("nan_value = nan\ninf_value = inf\n");
  Config root = root_of(t);
  const std::string e = error_of([&] { (void)root.number("nan_value", std::nullopt, Range::positive()); });
  EXPECT_CONTAINS(e, "scenario.toml:1:");
  EXPECT_CONTAINS(e, "nan_value");
  // TOML 'inf' is a float; no physical quantity of a scenario may be infinite.
  const std::string e2 = error_of([&] { (void)root.quantity("inf_value", Dimension::stress, std::nullopt, Range::positive()); });
  EXPECT_CONTAINS(e2, "inf_value");
  EXPECT_CONTAINS(e2, "finite");
}

// ------------------------------------------------------------------------ apply_override ------

TEST(unitOverride, ScalarsOnTables) {
  toml::table t = parse("seed = 1\n[material]\nfriction = 0.5\n");
  apply_override(t, "seed=7");
  EXPECT_TRUE(t["seed"].is_integer());
  EXPECT_EQ(t["seed"].value<std::int64_t>(), 7);
  apply_override(t, "material.friction=0.25");
  EXPECT_TRUE(t["material"]["friction"].is_floating_point());
  EXPECT_EQ(t["material"]["friction"].value<double>(), 0.25);
  apply_override(t, "material.kn_over_ks=4");
  EXPECT_EQ(t["material"]["kn_over_ks"].value<std::int64_t>(), 4);
  apply_override(t, "domain.periodic=[true, false, true]");
  ASSERT_TRUE(t["domain"]["periodic"].is_array());
  EXPECT_EQ(t["domain"]["periodic"][2].value<bool>(), true);
  apply_override(t, "neighbor.deep.er.key=false");  // missing tables are created
  EXPECT_EQ(t["neighbor"]["deep"]["er"]["key"].value<bool>(), false);
  // And the overridden value reads through Config, with a command-line position.
  Config root = root_of(t);
  Config m = root.table("material");
  EXPECT_EQ(m.number("friction", std::nullopt), 0.25);
  EXPECT_EQ(root.integer("seed", std::nullopt, 0), 7);
  EXPECT_EQ(root.where("seed"), "scenario.toml (command line or default)");
}

TEST(unitOverride, ArraysOfTablesAndArrays) {
  toml::table t = parse(R"(
[domain]
hi = [0.01, 0.01, 0.01]

[[stages]]
type = "pack"
count = 100

[[stages]]
type = "cycle"
steps = 10
)");
  apply_override(t, "stages.1.steps=200");
  EXPECT_EQ(t["stages"][1]["steps"].value<std::int64_t>(), 200);
  EXPECT_EQ(t["stages"][0]["count"].value<std::int64_t>(), 100);
  EXPECT_FALSE(t["stages"][0]["steps"]);  // untouched
  apply_override(t, "stages.0.count=300");
  EXPECT_EQ(t["stages"][0]["count"].value<std::int64_t>(), 300);
  apply_override(t, "stages.0.radius_min=0.4 mm");  // new key in an existing stage
  EXPECT_EQ(t["stages"][0]["radius_min"].value<std::string>(), "0.4 mm");
  apply_override(t, "domain.hi.1=2 cm");  // element of a plain array
  EXPECT_EQ(t["domain"]["hi"][1].value<std::string>(), "2 cm");
  EXPECT_EQ(t["domain"]["hi"][0].value<double>(), 0.01);
  EXPECT_EQ(t["domain"]["hi"].as_array()->size(), 3u);

  Config root = root_of(t);
  auto stages = root.array_of_tables("stages");
  EXPECT_EQ(stages[1].integer("steps", std::nullopt, 0), 200);
  EXPECT_EQ(stages[0].quantity("radius_min", Dimension::length, std::nullopt), 4e-4);
  EXPECT_DOUBLE_EQ(root.table("domain").vec3("hi", Dimension::length, std::nullopt).y, 0.02);
}

TEST(unitOverride, StagesByName) {
  toml::table t = parse(R"(
[[stages]]
type = "servo"
name = "far-field"
targets = { x = "50 MPa" }

[[stages]]
type = "drill"
name = "drill"

[[stages]]
type = "cycle"
name = "twice"

[[stages]]
type = "cycle"
name = "twice"
)");
  apply_override(t, "stages.far-field.targets.x=60 MPa");
  EXPECT_EQ(t["stages"][0]["targets"]["x"].value<std::string>(), "60 MPa");
  apply_override(t, "stages.drill.radius=6 mm");
  EXPECT_EQ(t["stages"][1]["radius"].value<std::string>(), "6 mm");
  apply_override(t, "stages.3.steps=5");  // the index form still works
  EXPECT_EQ(t["stages"][3]["steps"].value<std::int64_t>(), 5);
  try {
    apply_override(t, "stages.far-feild.targets.x=60 MPa");
    FAIL() << "an unknown stage name was accepted";
  } catch (const dembreak::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'far-feild'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("far-field, drill, twice, twice"), std::string::npos) << e.what();
  }
  try {
    apply_override(t, "stages.twice.steps=5");
    FAIL() << "an ambiguous stage name was accepted";
  } catch (const dembreak::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("2 elements are named 'twice'"), std::string::npos) << e.what();
  }
}

TEST(unitOverride, QuotingOfStrings) {
  toml::table t;
  apply_override(t, "a=5 GPa");  // not TOML: a bare string
  EXPECT_EQ(t["a"].value<std::string>(), "5 GPa");
  apply_override(t, "b=\"5 GPa\"");  // a TOML string
  EXPECT_EQ(t["b"].value<std::string>(), "5 GPa");
  apply_override(t, "c='my stage'");  // a TOML literal string
  EXPECT_EQ(t["c"].value<std::string>(), "my stage");
  apply_override(t, "d=hello");
  EXPECT_EQ(t["d"].value<std::string>(), "hello");
  apply_override(t, "e=\"45\"");  // quoted: a string, not a number
  EXPECT_TRUE(t["e"].is_string());
  EXPECT_EQ(t["e"].value<std::string>(), "45");
  apply_override(t, "f=45");
  EXPECT_TRUE(t["f"].is_integer());
  apply_override(t, "g=true");
  EXPECT_TRUE(t["g"].is_boolean());
  apply_override(t, "h=a=b");  // only the first '=' separates key and value
  EXPECT_EQ(t["h"].value<std::string>(), "a=b");
  apply_override(t, "i=");  // empty value: an empty string
  EXPECT_EQ(t["i"].value<std::string>(), "");
  apply_override(t, "j=\"say \\\"hi\\\"\"");  // TOML escapes inside a quoted string
  EXPECT_EQ(t["j"].value<std::string>(), "say \"hi\"");
  apply_override(t, "k=2.5e-3");
  EXPECT_TRUE(t["k"].is_floating_point());
  EXPECT_EQ(t["k"].value<double>(), 2.5e-3);
  apply_override(t, "a=7");  // replacing a value changes its type
  EXPECT_TRUE(t["a"].is_integer());
  // A unit string set either way reads as the same quantity.
  Config root = root_of(t);
  EXPECT_EQ(root.quantity("b", Dimension::stress, std::nullopt), 5e9);
}

TEST(unitOverride, BadPathsAreInputErrorsNamingThePath) {
  toml::table t = parse("seed = 1\n[domain]\nhi = [1, 2, 3]\n[[stages]]\ntype = \"cycle\"\nsteps = 1\n");
  std::string e = error_of([&] { apply_override(t, "seed"); });
  EXPECT_CONTAINS(e, "seed");
  EXPECT_CONTAINS(e, "key=value");
  e = error_of([&] { apply_override(t, "=3"); });
  EXPECT_CONTAINS(e, "key=value");
  e = error_of([&] { apply_override(t, "stages.3.steps=5"); });
  EXPECT_CONTAINS(e, "stages.3.steps");
  EXPECT_CONTAINS(e, "past the end");
  e = error_of([&] { apply_override(t, "stages.first.steps=5"); });
  EXPECT_CONTAINS(e, "stages.first.steps");
  EXPECT_CONTAINS(e, "'first' is neither an array index (0, 1, ...) nor the name of an element");
  e = error_of([&] { apply_override(t, "seed.x=1"); });
  EXPECT_CONTAINS(e, "seed.x");
  e = error_of([&] { apply_override(t, "seed.x.y=1"); });
  EXPECT_CONTAINS(e, "seed.x.y");
  e = error_of([&] { apply_override(t, "domain.hi.3=1"); });
  EXPECT_CONTAINS(e, "domain.hi");
  EXPECT_CONTAINS(e, "past the end");
  // Nothing was changed by the failed overrides.
  EXPECT_EQ(t["seed"].value<std::int64_t>(), 1);
  EXPECT_EQ(t["stages"].as_array()->size(), 1u);
  EXPECT_EQ(t["domain"]["hi"].as_array()->size(), 3u);
}

TEST(unitOverride, NonNumericLastIndexIsAnInputError) {
  toml::table t = parse("[domain]\nhi = [1, 2, 3]\n");
  try {
    apply_override(t, "domain.hi.x=1");
  } catch (const InputError& e) {
    EXPECT_CONTAINS(std::string(e.what()), "domain.hi");
    return;
  }
  ADD_FAILURE() << "'domain.hi.x=1' was accepted";
}

TEST(unitOverride, IndexWithTrailingJunkIsAnInputError) {
  toml::table t = parse("[[stages]]\ntype = \"cycle\"\nsteps = 1\n[[stages]]\ntype = \"cycle\"\nsteps = 1\n");
  try {
    apply_override(t, "stages.1x.steps=5");
  } catch (const InputError& e) {
    EXPECT_CONTAINS(std::string(e.what()), "stages.1x");
    return;
  }
  ADD_FAILURE() << "'stages.1x.steps=5' was accepted";
}
