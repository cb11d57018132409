// The `vtk` stage: the current state as ParaView XML PolyData (particles, bonds, walls, contacts) and the
// .pvd collection listing every piece written so far in the run (stage/VtkOutput.h).
#include <fmt/format.h>

#include <filesystem>

#include "io/ParameterReader.h"
#include "stage/StageParameters.h"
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

constexpr std::array<Parameter<VtkOutput>, 1> vtk_parameters{{
    {count_parameter("cylinder_segments", Range::closed(8.0, 4096.0), Range::closed(8.0, 1024.0),
                     "quads around a cylindrical wall"),
     &VtkOutput::cylinder_segments},
}};

}  // namespace

std::unique_ptr<Stage> make_vtk_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<VtkStage>();
  s->output.directory = cfg.output_name("directory", "vtk");
  s->output.collection = cfg.output_name("collection", "series.pvd");
  if (std::filesystem::path(s->output.collection).extension() != ".pvd")
    cfg.fail("collection", fmt::format("'{}' must end in .pvd", s->output.collection));
  // Default: the stage name (read after this factory returns), taken at run time.
  if (cfg.has("prefix")) s->prefix = cfg.output_name("prefix", std::nullopt);
  ParameterReader(cfg, vtk_parameters, s->output)("cylinder_segments");
  s->output.encoding = read_vtk_encoding(cfg, "format", "compress");
  s->output.contacts = cfg.boolean("contacts", true);
  return s;
}

void describe_vtk_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`vtk`", vtk_parameters);
}

}  // namespace dembreak
