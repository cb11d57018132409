// The sweep file read into its runs (src/sweep/SweepPlan.h): folder names from the values, the
// grid's combinations, the runs a value enters (genesis, control, case) and so which cases share a
// genesis or a control run, the commands in dependency order, and bad input naming its key. No
// scenario is run or parsed: the base files only have to exist.
//
// Suite names start with "unit" so that `ctest -R unit` selects them.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "input_error.h"
#include "sweep/SweepPlan.h"

using dembreak::plan_sweep;
using dembreak::SweepPlan;
using dembreak::SweepRun;
using dembreak::SweepRunKind;
using dembreak::testing::error_of;

namespace {

/// A folder with empty base and genesis scenarios and the sweep file `text`.
class SweepFile {
 public:
  explicit SweepFile(const std::string& text) {
    dir_ = std::filesystem::temp_directory_path() /
           ("dembreak-sweep-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    std::ofstream(dir_ / "base.toml") << "# base\n";
    std::ofstream(dir_ / "genesis.toml") << "# genesis\n";
    std::ofstream(dir_ / "sweep.toml") << text;
  }
  ~SweepFile() { std::filesystem::remove_all(dir_); }
  std::filesystem::path file() const { return dir_ / "sweep.toml"; }
  std::filesystem::path dir() const { return dir_; }
  SweepPlan plan() const { return plan_sweep(file(), dir_ / "out"); }

 private:
  std::filesystem::path dir_;
};

const char* const stresses = R"(
base = "base.toml"
seeds = [2024, 7]
[control]
set = ["stages.crushing-on.enabled=false", "stages.bond-failure.failure=false"]
[[parameters]]
name = "sigmaH"
key = "stages.far-field.targets.x"
unit = "MPa"
[[parameters]]
name = "strength"
key = "crushing.mean_strength"
unit = "MPa"
applies_to = ["case"]
[grid]
sigmaH = ["45 MPa", 60e6]
strength = ["144 MPa", "120 MPa"]
)";

std::vector<std::string> names_of(const SweepPlan& plan, SweepRunKind kind) {
  std::vector<std::string> out;
  for (const SweepRun& r : plan.runs)
    if (r.kind == kind) out.push_back(r.name);
  return out;
}

bool has(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

}  // namespace

TEST(unitSweep, GridTimesSeedsNamesFoldersFromTheValues) {
  const SweepFile f(stresses);
  const SweepPlan plan = f.plan();
  // Cases: sigmaH slowest, the seed fastest; a plain number is SI (60e6 Pa shows as 60 MPa).
  EXPECT_EQ(names_of(plan, SweepRunKind::case_run),
            (std::vector<std::string>{"sigmaH-45MPa_strength-144MPa_seed-2024", "sigmaH-45MPa_strength-144MPa_seed-7",
                                      "sigmaH-45MPa_strength-120MPa_seed-2024", "sigmaH-45MPa_strength-120MPa_seed-7",
                                      "sigmaH-60MPa_strength-144MPa_seed-2024", "sigmaH-60MPa_strength-144MPa_seed-7",
                                      "sigmaH-60MPa_strength-120MPa_seed-2024", "sigmaH-60MPa_strength-120MPa_seed-7"}));
  // The strength enters the case only: cases that differ in it share a control run.
  EXPECT_EQ(names_of(plan, SweepRunKind::control),
            (std::vector<std::string>{"sigmaH-45MPa_seed-2024", "sigmaH-45MPa_seed-7", "sigmaH-60MPa_seed-2024",
                                      "sigmaH-60MPa_seed-7"}));
  EXPECT_TRUE(names_of(plan, SweepRunKind::genesis).empty());
  ASSERT_EQ(plan.case_runs.size(), 8u);
  EXPECT_EQ(plan.runs[plan.case_runs[0]].dir, f.dir() / "out" / "cases" / "sigmaH-45MPa_strength-144MPa_seed-2024");
}

TEST(unitSweep, OverridesGoWhereTheParameterApplies) {
  const SweepFile f(stresses);
  const SweepPlan plan = f.plan();
  const SweepRun& c = plan.runs[plan.case_runs[2]];  // 45 MPa, 120 MPa, seed 2024
  ASSERT_EQ(c.needs.size(), 1u);
  const SweepRun& control = plan.runs[c.needs[0]];
  EXPECT_EQ(control.kind, SweepRunKind::control);
  EXPECT_EQ(control.name, "sigmaH-45MPa_seed-2024");
  EXPECT_EQ(c.overrides, (std::vector<std::string>{
                             "output.checkpoint_interval=10000", "stages.far-field.targets.x=\"45 MPa\"",
                             "crushing.mean_strength=\"120 MPa\"", "seed=2024",
                             "stages.breakout.control=" + control.dir.string()}));
  EXPECT_EQ(control.overrides,
            (std::vector<std::string>{"output.checkpoint_interval=10000", "stages.far-field.targets.x=\"45 MPa\"",
                                      "seed=2024", "stages.crushing-on.enabled=false",
                                      "stages.bond-failure.failure=false"}));
  // Dependency order: every run after the runs it needs.
  for (std::size_t k = 0; k < plan.runs.size(); ++k)
    for (const std::size_t n : plan.runs[k].needs) EXPECT_LT(n, k);
}

TEST(unitSweep, GenesisIsSharedByTheCasesOfOneSpecimen) {
  const SweepFile f(R"(
base = "base.toml"
seeds = [1, 2]
checkpoint_interval = 0
set = ["stages.drill.final_cycles=100"]
[genesis]
base = "genesis.toml"
set = ["stages.settle.max_cycles=5000"]
[control]
set = ["stages.bond-failure.failure=false"]
[[parameters]]
name = "a"
key = "stages.drill.radius"
unit = "mm"
[[parameters]]
name = "W"
keys = ["domain.hi.0", "domain.hi.1"]
unit = "mm"
applies_to = ["genesis"]
[[cases]]
a = { value = "6 mm", set = ["stages.drill.ratio_radius=18 mm"] }
W = "86.4 mm"
[[cases]]
a = "9 mm"
W = 0.0864
)");
  const SweepPlan plan = f.plan();
  // One specimen per (W, seed): both hole radii start from it; a control per (a, W, seed).
  EXPECT_EQ(names_of(plan, SweepRunKind::genesis), (std::vector<std::string>{"W-86.4mm_seed-1", "W-86.4mm_seed-2"}));
  EXPECT_EQ(names_of(plan, SweepRunKind::control).size(), 4u);
  EXPECT_TRUE(has(names_of(plan, SweepRunKind::case_run), "a-9mm_W-86.4mm_seed-2"));
  const SweepRun& g = plan.runs[0];
  EXPECT_EQ(g.scenario, f.dir() / "genesis.toml");
  EXPECT_EQ(g.overrides, (std::vector<std::string>{"stages.settle.max_cycles=5000", "domain.hi.0=\"86.4 mm\"",
                                                   "domain.hi.1=\"86.4 mm\"", "seed=1"}));
  const SweepRun& c = plan.runs[plan.case_runs[0]];
  ASSERT_EQ(c.needs.size(), 2u);
  EXPECT_EQ(c.needs[0], 0u);
  EXPECT_EQ(c.overrides.front(), "specimen=" + (g.dir / "specimen.ckpt").string());
  EXPECT_TRUE(has(c.overrides, "stages.drill.ratio_radius=18 mm"));
  EXPECT_TRUE(has(c.overrides, "stages.drill.final_cycles=100"));
  EXPECT_FALSE(has(c.overrides, "domain.hi.0=\"86.4 mm\""));
  // The control run starts from the same specimen.
  EXPECT_EQ(plan.runs[c.needs[1]].overrides.front(), c.overrides.front());
  EXPECT_EQ(plan.runs[c.needs[1]].needs, (std::vector<std::size_t>{0}));
}

TEST(unitSweep, CommandsAreSelfContained) {
  const SweepFile f(stresses);
  const SweepPlan plan = f.plan();
  const SweepRun& c = plan.runs[plan.case_runs[0]];
  const auto cmd = dembreak::sweep_run_command(c, "/opt/dembreak", 2);
  ASSERT_GE(cmd.size(), 10u);
  EXPECT_EQ(cmd[1], "run");
  EXPECT_EQ(cmd[2], (f.dir() / "base.toml").string());
  EXPECT_EQ(cmd[4], c.dir.string());
  EXPECT_CONTAINS(dembreak::shell_command(cmd), "--threads 2 --set output.checkpoint_interval=10000 --set "
                                                "'stages.far-field.targets.x=\"45 MPa\"'");
}

TEST(unitSweep, DuplicateCasesAreOneCase) {
  const SweepFile f(R"(
base = "base.toml"
[[parameters]]
name = "sigmaH"
key = "stages.far-field.targets.x"
unit = "MPa"
[[cases]]
sigmaH = "50 MPa"
[grid]
sigmaH = ["45 MPa", "50 MPa"]
)");
  EXPECT_EQ(names_of(f.plan(), SweepRunKind::case_run), (std::vector<std::string>{"sigmaH-50MPa", "sigmaH-45MPa"}));
}

TEST(unitSweep, BadInputNamesTheKey) {
  const auto error = [](const std::string& text) { return error_of([&] { SweepFile(text).plan(); }); };
  EXPECT_CONTAINS(error("base = \"nothing.toml\"\n[[cases]]\n"), "base: no scenario file");
  EXPECT_CONTAINS(error("base = \"base.toml\"\ncolour = 1\n[[cases]]\n"), "colour: unknown key");
  EXPECT_CONTAINS(error("base = \"base.toml\"\n"), "no cases");
  const std::string p = "base = \"base.toml\"\n[[parameters]]\nname = \"sigmaH\"\nkey = \"stages.x.targets.x\"\n";
  EXPECT_CONTAINS(error(p + "[grid]\nsigmaH = []\n"), "grid.sigmaH: an empty list");
  EXPECT_CONTAINS(error(p + "[grid]\n"), "grid: names no parameter");
  EXPECT_CONTAINS(error(p + "[grid]\nsigmah = [1]\n"), "grid.sigmah: unknown key; did you mean 'sigmaH'?");
  EXPECT_CONTAINS(error(p + "unit = \"MPaa\"\n[[cases]]\n"), "parameters.0.unit: unknown unit 'MPaa'");
  EXPECT_CONTAINS(error(p + "unit = \"MPa\"\n[[cases]]\nsigmaH = \"5 mm\"\n"), "cases.0.sigmaH: \"5 mm\": unit 'mm'");
  EXPECT_CONTAINS(error(p + "applies_to = [\"genesis\"]\n[[cases]]\n"), "parameters.0.applies_to: \"genesis\" needs");
  EXPECT_CONTAINS(error("base = \"base.toml\"\n[[parameters]]\nname = \"sigma_H\"\nkey = \"k\"\n[[cases]]\n"),
                  "parameters.0.name: 'sigma_H'");
  EXPECT_CONTAINS(error("base = \"base.toml\"\n[[parameters]]\nname = \"s\"\n[[cases]]\n"),
                  "parameters.0.key: missing required key");
  EXPECT_CONTAINS(error("base = \"base.toml\"\n[control]\nset = []\n[[cases]]\n"), "control.set: an empty list");
  EXPECT_CONTAINS(error("base = \"base.toml\"\nset = [\"seed\"]\n[[cases]]\n"), "set: element 0 'seed' is not an override");
  EXPECT_CONTAINS(error("base = \"base.toml\"\nseeds = [1, 1]\n[[cases]]\n"), "seeds: seed 1 is listed twice");
  EXPECT_CONTAINS(error("base = \"base.toml\"\n[genesis]\nbase = \"none.toml\"\n[[cases]]\n"),
                  "genesis.base: no scenario file");
}
