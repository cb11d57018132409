// The `save` stage: a checkpoint of the model (the specimen, or the pre-drilling state of
// docs/model.md §9 step 0) that a later scenario or stage reads.
#include <filesystem>

#include "stage/StageRegistry.h"

namespace dembreak {

namespace {

class SaveStage final : public Stage {
 public:
  std::string file;
  std::string type() const override { return "save"; }
  nlohmann::json run(StageContext& ctx) override {
    const std::filesystem::path path = ctx.out_dir / file;  // an absolute `file` replaces out_dir
    nlohmann::json report{{"file", file}};  // as given: outputs must not depend on --out
    ctx.save_checkpoint(path, &report);
    return report;
  }
};

}  // namespace

std::unique_ptr<Stage> make_save_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<SaveStage>();
  s->file = cfg.output_name("file", "specimen.ckpt");
  if (s->file.empty()) cfg.fail("file", "must not be empty");
  return s;
}

}  // namespace dembreak
