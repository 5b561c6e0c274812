// libFuzzer harness: a plan file (plan.yaml), read as `deltactl execute --plan` and
// `deltactl verify` read it (planning::load_plan_file). Allowed outcomes: a plan, or
// planning::ConfigError / IoError with a message. Anything else is a finding.

#include <cstdint>

#include "fuzz_input.hpp"
#include "planning/config.hpp"
#include "planning/plan_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace delta;
  fuzz::InputFile in(data, size);
  try {
    (void)planning::load_plan_file(in.path());
  } catch (const planning::ConfigError& e) {
    fuzz::require_message(e, "ConfigError");
  } catch (const planning::IoError& e) {
    fuzz::require_message(e, "IoError");
  } catch (const std::exception& e) {
    fuzz::finding("load_plan_file threw an undocumented exception", e.what());
  }
  return 0;
}
