// Checkpoints: a run of N + M cycles equals N cycles, save, load, M cycles, byte for byte (also
// with grain crushing and recovery under way); a format-2 file (before crushing) still loads, and
// a format-5 file's stage counters reach the stage as its progress record; a Hertz–Mindlin model
// keeps its law (format 7); a truncated,
// corrupted, foreign or unknown-version file is refused.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "checkpoint/Checkpoint.h"
#include "core/Error.h"
#include "core/Random.h"
#include "engine/Simulation.h"
#include "io/BinaryStream.h"
#include "specimen/BondInstaller.h"
#include "specimen/DensePacking.h"
#include "stage/StageProgress.h"

namespace dembreak {
namespace {

std::string state_bytes(const Simulation& sim) {
  BinaryWriter w;
  sim.save_state(w);
  return w.buffer;
}

/// Index of the first differing byte (or the shorter length), for readable failures.
std::size_t first_difference(const std::string& a, const std::string& b) {
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t k = 0; k < n; ++k)
    if (a[k] != b[k]) return k;
  return n;
}
#define EXPECT_SAME_STATE(a, b)                                                                      \
  do {                                                                                               \
    const std::string sa = state_bytes(a), sb = state_bytes(b);                                      \
    EXPECT_TRUE(sa == sb) << "states differ at byte " << first_difference(sa, sb) << " of " << sa.size() \
                          << " / " << sb.size();                                                      \
  } while (0)

std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::filesystem::path& p, const std::string& s) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << s;
}

/// A bonded packing with a servo wall, so that contacts, bonds and servo state all matter.
Simulation loaded_model() {
  Simulation sim;
  build_dense_packing(sim, 800, 21);
  BondSettings b;
  b.fraction = 0.3;
  b.cement_modulus = 20e9;
  b.tensile_strength = Distribution::constant(2e6);
  b.cohesion = Distribution::constant(4e6);
  Random rng(4);
  install_bonds(sim, b, rng);
  const std::size_t top = sim.wall_index("zmax");
  sim.walls[top].servo.start_ramp(sim.wall_stress(top), 3e6, 1500);
  return sim;
}

class CheckpointTest : public ::testing::Test {
 protected:
  std::filesystem::path dir = std::filesystem::temp_directory_path() /
                              ("dembreak_ckpt_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  void SetUp() override { std::filesystem::create_directories(dir); }
  void TearDown() override { std::filesystem::remove_all(dir); }
};

TEST_F(CheckpointTest, ResumeContinuesBitIdentically) {
  const std::uint64_t n = 700, m = 900;  // crosses neighbour rebuilds, Δt updates and the ramp
  Simulation straight = loaded_model();
  straight.cycle(n + m);

  Simulation first = loaded_model();
  first.cycle(n);
  RunPosition pos;
  pos.next_stage = 3;
  pos.stage_cycles = n;
  pos.rng_state = "rng";
  pos.max_inertial_number = 1.25e-3;
  pos.resolved_scenario = "seed = 5\n";
  pos.stage_state.store(DrillProgress{.reductions_applied = 3,
                                      .cycling_began_at = 600,
                                      .balls_deleted = 0,
                                      .axis_x = 0.09,
                                      .axis_y = -0.5,
                                      .axis_fixed = true});
  write_checkpoint(dir / "mid.ckpt", first, pos);
  Simulation resumed;
  RunPosition back;
  read_checkpoint(dir / "mid.ckpt", resumed, back);
  EXPECT_EQ(back.next_stage, 3u);
  EXPECT_EQ(back.stage_cycles, n);
  EXPECT_EQ(back.rng_state, "rng");
  // Format 5: the stage's running maximum and the writer's scenario; format 6: the stage's record.
  EXPECT_EQ(back.max_inertial_number, 1.25e-3);
  EXPECT_EQ(back.resolved_scenario, "seed = 5\n");
  EXPECT_EQ(back.stage_state.bytes(), pos.stage_state.bytes());
  const DrillProgress drill = back.stage_state.load<DrillProgress>();
  EXPECT_EQ(drill.reductions_applied, 3u);
  EXPECT_EQ(drill.cycling_began_at, 600u);
  EXPECT_EQ(drill.axis_x, 0.09);
  EXPECT_EQ(drill.axis_y, -0.5);
  EXPECT_TRUE(drill.axis_fixed);
  EXPECT_SAME_STATE(resumed, first);
  resumed.cycle(m);
  EXPECT_EQ(resumed.step, straight.step);
  EXPECT_GT(straight.counters.rebuilds, 1u);
  EXPECT_SAME_STATE(resumed, straight);
}

TEST_F(CheckpointTest, ResumeWithHertzMindlinContinuesBitIdentically) {
  // Format 7: the contact law travels with the model (a resumed run must not fall back to linear).
  auto hertz_model = [] {
    Simulation sim = loaded_model();
    sim.contact_law.model = ContactModel::hertz_mindlin;
    sim.contact_law.hertz.shear_modulus = 30e9;
    sim.contact_law.hertz.poisson_ratio = 0.2;
    sim.contact_law.hertz.timestep_overlap = 0.03;
    sim.update_time_step();
    return sim;
  };
  Simulation straight = hertz_model();
  straight.cycle(1200);
  Simulation first = hertz_model();
  first.cycle(500);
  write_checkpoint(dir / "hertz.ckpt", first, RunPosition{});
  Simulation resumed;
  RunPosition back;
  read_checkpoint(dir / "hertz.ckpt", resumed, back);
  EXPECT_EQ(resumed.contact_law.model, ContactModel::hertz_mindlin);
  EXPECT_EQ(resumed.contact_law.hertz.shear_modulus, 30e9);
  EXPECT_EQ(resumed.contact_law.hertz.poisson_ratio, 0.2);
  EXPECT_EQ(resumed.contact_law.hertz.timestep_overlap, 0.03);
  resumed.cycle(700);
  EXPECT_SAME_STATE(resumed, straight);
}

TEST_F(CheckpointTest, ResumeWithCrushingContinuesBitIdentically) {
  // The packing (at ~130 MPa) loaded further by the servo: crushing events and recoveries on both
  // sides of the save.
  auto crushing_model = [] {
    Simulation sim = loaded_model();
    const std::size_t top = sim.wall_index("zmax");
    sim.walls[top].servo.start_ramp(sim.wall_stress(top), 250e6, 1500);
    sim.crushing.settings.enabled = true;
    sim.crushing.settings.mean_strength = 800e6;
    sim.crushing.settings.check_interval = 100;
    sim.bonds.failure_enabled = false;
    return sim;
  };
  const std::uint64_t n = 700, m = 900;
  Simulation straight = crushing_model();
  straight.cycle(n + m);

  Simulation first = crushing_model();
  first.cycle(n);
  const std::size_t crushed_at_save = first.crushing.events.size();
  write_checkpoint(dir / "mid.ckpt", first, RunPosition{});
  Simulation resumed;
  RunPosition back;
  read_checkpoint(dir / "mid.ckpt", resumed, back);
  EXPECT_SAME_STATE(resumed, first);
  EXPECT_TRUE(resumed.crushing.settings.enabled);
  EXPECT_FALSE(resumed.bonds.failure_enabled);
  resumed.cycle(m);
  std::size_t recovered = 0;
  for (std::size_t i = 0; i < straight.particles.size(); ++i)
    recovered += has_flag(straight.particles.flags[i], ParticleFlag::crushed) && straight.particles.crush_factor[i] > 0.5;
  std::printf("  %zu grains crushed before the save, %zu in all, %zu of them stiffer again\n", crushed_at_save,
              straight.crushing.events.size(), recovered);
  EXPECT_GT(recovered, 0u);
  EXPECT_GT(crushed_at_save, 0u);
  EXPECT_GT(straight.crushing.events.size(), crushed_at_save);
  EXPECT_SAME_STATE(resumed, straight);
  ASSERT_EQ(resumed.crushing.events.size(), straight.crushing.events.size());
  for (std::size_t k = 0; k < straight.crushing.events.size(); ++k) {
    EXPECT_EQ(resumed.crushing.events[k].id, straight.crushing.events[k].id);
    EXPECT_EQ(resumed.crushing.events[k].sigma_ch, straight.crushing.events[k].sigma_ch);
  }
}

TEST_F(CheckpointTest, FormatTwoFileLoadsWithoutCrushingState) {
  // Written by dembreak before grain crushing (checkpoint-v2.toml in the same folder).
  const std::filesystem::path v2 = std::filesystem::path(DEMBREAK_TEST_DATA) / "checkpoint-v2.ckpt";
  const std::string bytes = read_bytes(v2);
  ASSERT_GT(bytes.size(), 20u) << v2;
  std::uint32_t version = 0;
  std::memcpy(&version, bytes.data() + 16, sizeof version);
  ASSERT_EQ(version, 2u);
  Simulation sim;
  RunPosition pos;
  read_checkpoint(v2, sim, pos);
  const auto& p = sim.particles;
  ASSERT_EQ(p.size(), 60u);
  EXPECT_EQ(sim.bonds.intact_count(), 35u);
  EXPECT_FALSE(sim.crushing.settings.enabled);
  EXPECT_TRUE(sim.bonds.failure_enabled);
  EXPECT_TRUE(sim.crushing.events.empty());
  EXPECT_EQ(sim.crushing.strengths_assigned_below, 0u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_FALSE(has_flag(p.flags[i], ParticleFlag::crushed));
    EXPECT_TRUE(std::isnan(p.crush_strength[i]));
    EXPECT_TRUE(std::isnan(p.crush_porosity[i]));
    EXPECT_EQ(p.crush_factor[i], 1.0);
    EXPECT_EQ(p.stiffness_factor[i], 1.0);
    EXPECT_EQ(p.contact_radius_factor[i], 1.0);
  }
  // Crushing switched on for the loaded specimen draws every strength once, from the seed.
  sim.crushing.settings.enabled = true;
  sim.crushing.settings.seed = 3;
  sim.cycle(10);
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_EQ(p.crush_strength[i], crushing_strength(sim.crushing.settings, p.id[i], p.radius[i]));
  // Saved again, it is a current-format file that reads back to the same state.
  write_checkpoint(dir / "v3.ckpt", sim, pos);
  std::memcpy(&version, read_bytes(dir / "v3.ckpt").data() + 16, sizeof version);
  EXPECT_EQ(version, checkpoint_format_version);
  Simulation again;
  read_checkpoint(dir / "v3.ckpt", again, pos);
  EXPECT_SAME_STATE(again, sim);
  again.cycle(20);
  sim.cycle(20);
  EXPECT_SAME_STATE(again, sim);
}

/// A checkpoint file as format 5 wrote it: the runner's position with three stage counters and the
/// stage's reals, then the model as format 5 wrote it.
std::string format_five_file(const Simulation& sim, std::uint64_t stage_cycles, const std::array<std::uint64_t, 3>& aux,
                             const std::vector<double>& values) {
  BinaryWriter payload;
  payload.put<std::uint64_t>(4);  // next stage
  payload.put(stage_cycles);
  payload.put(aux);
  for (const char* text : {"pack:a;remove_floaters:b;servo:c;drill:d;", "rng", "[]", "step\n"})
    payload.put_string(text);
  payload.put(2.5e-4);  // largest inertial number
  payload.put_string("seed = 5\n");
  payload.put_vector(values);
  sim.save_state(payload, 5);
  BinaryWriter file;
  file.buffer = std::string("DEMBREAK-CKPT\n\0\0", 16);
  file.put<std::uint32_t>(5);
  file.put<std::uint32_t>(0x01020304u);
  file.put<std::uint64_t>(payload.buffer.size());
  file.buffer += payload.buffer;
  file.put(checkpoint_checksum(payload.buffer));
  return file.buffer;
}

TEST_F(CheckpointTest, FormatFiveStageCountersReachTheStageAsItsRecord) {
  Simulation sim = loaded_model();
  sim.cycle(10);
  auto read = [&](std::uint64_t stage_cycles, const std::array<std::uint64_t, 3>& aux,
                  const std::vector<double>& values) {
    write_bytes(dir / "v5.ckpt", format_five_file(sim, stage_cycles, aux, values));
    Simulation loaded;
    RunPosition pos;
    read_checkpoint(dir / "v5.ckpt", loaded, pos);
    EXPECT_SAME_STATE(loaded, sim);
    EXPECT_EQ(pos.stage_cycles, stage_cycles);
    EXPECT_EQ(pos.max_inertial_number, 2.5e-4);
    return pos.stage_state;
  };
  // Mid-drill: the counters and the axis fixed when drilling began.
  const DrillProgress drill = read(1700, {4, 1500, 0}, {0.031, 0.029}).load<DrillProgress>();
  EXPECT_EQ(drill.reductions_applied, 4u);
  EXPECT_EQ(drill.cycling_began_at, 1500u);
  EXPECT_EQ(drill.balls_deleted, 0u);
  EXPECT_TRUE(drill.axis_fixed);
  EXPECT_EQ(drill.axis_x, 0.031);
  EXPECT_EQ(drill.axis_y, 0.029);
  const FloaterProgress floaters = read(2200, {2, 13, 1100}, {}).load<FloaterProgress>();
  EXPECT_EQ(floaters.passes_begun, 2u);
  EXPECT_EQ(floaters.balls_removed, 13u);
  EXPECT_EQ(floaters.pass_began_at, 1100u);
  // A pack stopped by a signal: no cycles, begun by its first counter.
  EXPECT_TRUE(read(0, {1, 0, 0}, {}).load<PackProgress>().insertion_begun);
  // Not begun and not cycled: format 5 began the stage afresh, dropping what it had kept.
  EXPECT_TRUE(read(0, {0, 7, 0}, {0.1, 0.2}).empty());
  EXPECT_TRUE(read(500, {0, 0, 0}, {}).empty());
}

TEST_F(CheckpointTest, DamagedFilesAreRefusedWithTheirFault) {
  Simulation sim = loaded_model();
  sim.cycle(10);
  write_checkpoint(dir / "good.ckpt", sim, RunPosition{});
  const std::string good = read_bytes(dir / "good.ckpt");
  auto refused_with = [&](const std::string& bytes, const std::string& fault) {
    write_bytes(dir / "bad.ckpt", bytes);
    Simulation target;
    RunPosition pos;
    try {
      read_checkpoint(dir / "bad.ckpt", target, pos);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fault), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted a checkpoint with " << fault;
  };
  refused_with(good.substr(0, good.size() / 2), "truncated");
  std::string flipped = good;
  flipped[good.size() / 3] ^= 0x10;
  refused_with(flipped, "checksum");
  refused_with("# Lx Ly Lz N\n0.1 0.1 0.1 2\n", "not a dembreak checkpoint");
  std::string other_version = good;
  other_version[16] = static_cast<char>(checkpoint_format_version + 1);  // the u32 after the magic
  refused_with(other_version, "format version");
  // Correctly signed files whose contents index out of their arrays (written from a tampered
  // model, so the checksum holds): refused, not loaded into a crash of the force loop.
  auto tampered = [&](auto&& change, const std::string& fault) {
    Simulation bad = sim;
    change(bad);
    write_checkpoint(dir / "signed.ckpt", bad, RunPosition{});
    refused_with(read_bytes(dir / "signed.ckpt"), fault);
  };
  ASSERT_GT(sim.contacts.size(), 4u);
  tampered([](Simulation& m) { m.contacts.owner_offset[1] += 3; }, "contact layout");
  tampered([](Simulation& m) { m.contacts.owner_offset.pop_back(); }, "contact layout");
  tampered([](Simulation& m) { m.contacts.incidence_offset.back() += 1; }, "contact layout");
  tampered([](Simulation& m) { std::swap(m.contacts.a[0], m.contacts.a[m.contacts.size() - 1]); }, "contact layout");
  tampered([](Simulation& m) { m.stage_index = 7; }, "stage index");
  tampered([](Simulation& m) { m.contact_law.model = static_cast<ContactModel>(5); }, "unknown contact law");
  tampered([](Simulation& m) { m.contact_law.linear.convention = static_cast<StiffnessConvention>(9); },
           "unknown stiffness convention");
  // Settings outside the allowed range of their scenario descriptions (io/ParameterTable.h).
  tampered([](Simulation& m) { m.crushing.settings.mean_strength = -1.0; },
           "[crushing] mean_strength = -1 Pa is outside its allowed range");
  tampered([](Simulation& m) { m.integration.local_damping = 1.5; }, "[integration] local_damping = 1.5");
  tampered([](Simulation& m) { m.neighbor.skin = -1e-3; }, "[neighbor] skin = -0.001 m");
  // The good file still loads.
  Simulation target;
  RunPosition pos;
  read_checkpoint(dir / "good.ckpt", target, pos);
  EXPECT_SAME_STATE(target, sim);
}

}  // namespace
}  // namespace dembreak
