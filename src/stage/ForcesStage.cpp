// The `forces` stage: the contact and bond force tables (stage/VtkOutput.h).
#include <algorithm>

#include "io/AtomicFile.h"
#include "stage/StageRegistry.h"
#include "stage/VtkOutput.h"

namespace dembreak {

namespace {

class ForcesStage final : public Stage {
 public:
  std::string prefix;

  std::string type() const override { return "forces"; }
  nlohmann::json run(StageContext& ctx) override {
    const std::string p = prefix.empty() ? name : prefix;
    const std::string contacts = p + "_contacts.csv", bonds = p + "_bonds.csv";
    const std::string contact_table = contacts_csv(ctx.sim), bond_table = bonds_csv(ctx.sim);
    write_file_atomically(ctx.out_dir / contacts, contact_table);
    write_file_atomically(ctx.out_dir / bonds, bond_table);
    const auto rows = [](const std::string& t) { return std::count(t.begin(), t.end(), '\n') - 1; };
    return {{"files", {{"contacts", contacts}, {"bonds", bonds}}},
            {"contacts", rows(contact_table)},
            {"bonds", rows(bond_table)}};
  }
};

}  // namespace

std::unique_ptr<Stage> make_forces_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<ForcesStage>();
  // Default: the stage name (read after this factory returns), taken at run time.
  if (cfg.has("prefix")) s->prefix = cfg.output_name("prefix", std::nullopt);
  return s;
}

}  // namespace dembreak
