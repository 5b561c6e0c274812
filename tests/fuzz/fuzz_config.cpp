// libFuzzer harness: a task config file (YAML), read as `deltactl plan --config` reads it
// (planning::load_config: strict YAML, every field, then planning::validate). Allowed outcomes:
// a config, or planning::ConfigError / IoError with a message. Anything else is a finding.

#include <cstdint>

#include "fuzz_input.hpp"
#include "planning/config.hpp"
#include "planning/plan_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace delta;
  fuzz::InputFile in(data, size);
  try {
    const planning::TaskConfig cfg = planning::load_config(in.path());
    planning::validate(cfg);
  } catch (const planning::ConfigError& e) {
    fuzz::require_message(e, "ConfigError");
  } catch (const planning::IoError& e) {
    fuzz::require_message(e, "IoError");
  } catch (const std::exception& e) {
    fuzz::finding("load_config threw an undocumented exception", e.what());
  }
  return 0;
}
