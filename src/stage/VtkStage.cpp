// The `vtk` stage: the current state as ParaView XML PolyData (particles, bonds, walls, contacts) and the
// .pvd collection listing every piece written so far in the run (stage/VtkOutput.h).
#include <fmt/format.h>

#include <filesystem>

#include "stage/StageRegistry.h"
#include "stage/VtkOutput.h"

namespace dembreak {

namespace {

class VtkStage final : public Stage {
 public:
  VtkOutput output;
  std::string prefix;

  std::string type() const override { return "vtk"; }
  nlohmann::json run(StageContext& ctx) override {
    // A stage run outside a scenario's runner (no shared collections) starts its collection anew.
    VtkCollections own;
    return write_vtk_state(ctx.sim, ctx.out_dir, output, prefix.empty() ? name : prefix,
                           ctx.vtk_collections ? *ctx.vtk_collections : own);
  }
};

}  // namespace

std::unique_ptr<Stage> make_vtk_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<VtkStage>();
  s->output.directory = cfg.output_name("directory", "vtk");
  s->output.collection = cfg.output_name("collection", "series.pvd");
  if (std::filesystem::path(s->output.collection).extension() != ".pvd")
    cfg.fail("collection", fmt::format("'{}' must end in .pvd", s->output.collection));
  // Default: the stage name (read after this factory returns), taken at run time.
  if (cfg.has("prefix")) s->prefix = cfg.output_name("prefix", std::nullopt);
  s->output.cylinder_segments = static_cast<int>(cfg.integer("cylinder_segments", 64, 8, 4096));
  s->output.encoding = read_vtk_encoding(cfg, "format", "compress");
  s->output.contacts = cfg.boolean("contacts", true);
  return s;
}

}  // namespace dembreak
