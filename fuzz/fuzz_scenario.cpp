// libFuzzer target: any bytes as a scenario file. The parser must accept the text or refuse it
// with an InputError (malformed TOML is toml++'s parse_error, which load_scenario turns into one);
// any other exception, a crash or a sanitizer report is a finding. Seed corpus: corpus/scenario.
#include <toml++/toml.h>

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "app/Scenario.h"
#include "core/Error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  toml::table table;
  try {
    table = toml::parse(text, std::string_view{"fuzz.toml"});
  } catch (const toml::parse_error&) {
    return 0;
  }
  try {
    (void)dembreak::parse_scenario(std::move(table), "fuzz.toml");
  } catch (const dembreak::InputError&) {
  }
  return 0;
}
