// libFuzzer harness: a trajectory CSV, read and checked as `deltactl verify --csv` does
// (planning::read_trajectory_csv, then planning::check_trajectory_samples against the paper's
// robot). Allowed outcomes: samples and a check, or IoError / std::invalid_argument (ConfigError
// included) with a message. Anything else is a finding.

#include <cstdint>
#include <stdexcept>

#include "fuzz_input.hpp"
#include "planning/config.hpp"
#include "planning/plan_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace delta;
  static const planning::TaskConfig cfg;  // the defaults: the paper's robot and limits
  fuzz::InputFile in(data, size);
  try {
    const auto samples = planning::read_trajectory_csv(in.path());
    (void)planning::check_trajectory_samples(samples, cfg.geometry, cfg.limits);
  } catch (const planning::IoError& e) {
    fuzz::require_message(e, "IoError");
  } catch (const std::invalid_argument& e) {
    fuzz::require_message(e, "invalid_argument");
  } catch (const std::exception& e) {
    fuzz::finding("read_trajectory_csv threw an undocumented exception", e.what());
  }
  return 0;
}
