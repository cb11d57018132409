#include "app/HistoryWriter.h"

#include <fmt/format.h>

namespace dembreak {

HistoryWriter::HistoryWriter(const std::filesystem::path& path, const Simulation& sim)
    : out_(std::make_unique<AtomicStream>(path)) {
  auto& o = out_->stream();
  o << "step,time,stage,kinetic_energy,unbalanced_ratio,contacts,dt";
  for (const auto& w : sim.walls) o << ",stress_" << w.name;
  o << '\n';
}

void HistoryWriter::record(const Simulation& sim, const std::string& stage, double unbalanced_ratio) {
  if (!out_) return;
  auto& o = out_->stream();
  o << fmt::format("{},{:.10e},{},{:.10e},{:.10e},{},{:.6e}", sim.step, sim.time, stage, sim.kinetic_energy(),
                   unbalanced_ratio, sim.touching_contacts(), sim.dt);
  for (std::size_t w = 0; w < sim.walls.size(); ++w) o << fmt::format(",{:.10e}", sim.wall_stress(w));
  o << '\n';
}

void HistoryWriter::commit() {
  if (out_) out_->commit();
}

}  // namespace dembreak
