#include "stage/HistoryWriter.h"

#include <fmt/format.h>

#include "io/AtomicFile.h"

namespace dembreak {

HistoryWriter::HistoryWriter(std::filesystem::path path, const Simulation& sim) : path_(std::move(path)) {
  text_ = "step,time_s,stage,kinetic_energy_J,unbalanced_ratio,contacts,dt_s";
  for (const auto& w : sim.walls) text_ += ",stress_" + w.name + "_Pa";
  text_ += ",crushed,broken_bonds\n";
}

void HistoryWriter::record(const Simulation& sim, const std::string& stage, double unbalanced_ratio) {
  if (path_.empty()) return;
  fmt::format_to(std::back_inserter(text_), "{},{:.10e},{},{:.10e},{:.10e},{},{:.6e}", sim.step, sim.time, stage,
                 sim.kinetic_energy(), unbalanced_ratio, sim.touching_contacts(), sim.dt);
  for (std::size_t w = 0; w < sim.walls.size(); ++w) fmt::format_to(std::back_inserter(text_), ",{:.10e}", sim.wall_stress(w));
  // Damage so far: grains crushed (the crushing log) and bonds broken (the crack log).
  fmt::format_to(std::back_inserter(text_), ",{},{}\n", sim.crushing.events.size(), sim.bonds.breaks.size());
}

void HistoryWriter::restore(std::string text) {
  const std::size_t old_end = text.find('\n'), new_end = text_.find('\n');
  if (old_end != std::string::npos && new_end != std::string::npos) text.replace(0, old_end, text_, 0, new_end);
  text_ = std::move(text);
}

void HistoryWriter::flush_partial() const {
  if (!path_.empty()) write_file_atomically(path_.string() + ".part", text_);
}

void HistoryWriter::commit() const {
  if (path_.empty()) return;
  write_file_atomically(path_, text_);
  std::filesystem::remove(path_.string() + ".part");
}

}  // namespace dembreak
