// Every invalid parameter of every algorithm gets std::invalid_argument with the message
// "<algo>.<param>: got <value>; allowed: <range>".
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <stdexcept>

#include "optim/boa.hpp"
#include "optim/ga.hpp"
#include "optim/hpsoboa.hpp"
#include "optim/iboa.hpp"
#include "optim/pso.hpp"
#include "optim/woa.hpp"

using namespace delta::optim;

namespace {
std::string message_of(const std::function<void()>& build) {
  try {
    build();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}
const double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

#define EXPECT_PARAM_ERROR(Algo, Params, field, value, text) \
  do {                                                       \
    Params p_;                                               \
    p_.field = value;                                        \
    EXPECT_EQ(message_of([&] { Algo a_(p_); }), text);       \
  } while (0)

TEST(Params, Iboa) {
  EXPECT_PARAM_ERROR(Iboa, IboaParams, population, 2,
                     "iboa.population: got 2; allowed: an integer in [3, 100000]");
  EXPECT_PARAM_ERROR(Iboa, IboaParams, sensory_modality, 0.0,
                     "iboa.sensory_modality: got 0; allowed: a number in (0, 1000]");
  EXPECT_PARAM_ERROR(Iboa, IboaParams, power_exponent, 1.5,
                     "iboa.power_exponent: got 1.5; allowed: a number in [0, 1]");
  EXPECT_PARAM_ERROR(Iboa, IboaParams, switch_probability, -0.1,
                     "iboa.switch_probability: got -0.1; allowed: a number in [0, 1]");
  EXPECT_PARAM_ERROR(Iboa, IboaParams, fractional_order, 1.0,
                     "iboa.fractional_order: got 1; allowed: a number in (0, 1)");
  EXPECT_PARAM_ERROR(Iboa, IboaParams, fractional_order, kNaN,
                     "iboa.fractional_order: got nan; allowed: a number in (0, 1)");
  EXPECT_PARAM_ERROR(Iboa, IboaParams, secondary_evaluations, 1,
                     "iboa.secondary_evaluations: got 1; allowed: an integer in [2, 100000]");
  EXPECT_PARAM_ERROR(Iboa, IboaParams, circle_a, 11.0, "iboa.circle_a: got 11; allowed: a number in [0, 10]");
  EXPECT_PARAM_ERROR(Iboa, IboaParams, circle_b, 2.0, "iboa.circle_b: got 2; allowed: a number in [0, 1]");
  EXPECT_NO_THROW(Iboa{});
}

TEST(Params, Boa) {
  EXPECT_PARAM_ERROR(Boa, BoaParams, population, 1,
                     "boa.population: got 1; allowed: an integer in [2, 100000]");
  EXPECT_PARAM_ERROR(Boa, BoaParams, sensory_modality, -1.0,
                     "boa.sensory_modality: got -1; allowed: a number in (0, 1000]");
  EXPECT_PARAM_ERROR(Boa, BoaParams, power_exponent, -0.5,
                     "boa.power_exponent: got -0.5; allowed: a number in [0, 1]");
  EXPECT_PARAM_ERROR(Boa, BoaParams, switch_probability, 1.01,
                     "boa.switch_probability: got 1.01; allowed: a number in [0, 1]");
  EXPECT_NO_THROW(Boa{});
}

TEST(Params, Hpsoboa) {
  EXPECT_PARAM_ERROR(Hpsoboa, HpsoboaParams, population, 0,
                     "hpsoboa.population: got 0; allowed: an integer in [2, 100000]");
  EXPECT_PARAM_ERROR(Hpsoboa, HpsoboaParams, sensory_modality, 2000.0,
                     "hpsoboa.sensory_modality: got 2000; allowed: a number in (0, 1000]");
  EXPECT_PARAM_ERROR(Hpsoboa, HpsoboaParams, a_first, 2.0,
                     "hpsoboa.a_first: got 2; allowed: a number in [0, 1]");
  EXPECT_PARAM_ERROR(Hpsoboa, HpsoboaParams, a_final, -1.0,
                     "hpsoboa.a_final: got -1; allowed: a number in [0, 1]");
  EXPECT_PARAM_ERROR(Hpsoboa, HpsoboaParams, mu, 0.5, "hpsoboa.mu: got 0.5; allowed: a number in [1, 100]");
  EXPECT_PARAM_ERROR(Hpsoboa, HpsoboaParams, switch_probability, 3.0,
                     "hpsoboa.switch_probability: got 3; allowed: a number in [0, 1]");
  EXPECT_PARAM_ERROR(Hpsoboa, HpsoboaParams, inertia_min, -0.2,
                     "hpsoboa.inertia_min: got -0.2; allowed: a number in [0, 1]");
  EXPECT_PARAM_ERROR(Hpsoboa, HpsoboaParams, inertia_max, 0.4,
                     "hpsoboa.inertia_max: got 0.4; allowed: a number in [0.5, 1]");
  EXPECT_PARAM_ERROR(Hpsoboa, HpsoboaParams, c1, 5.0, "hpsoboa.c1: got 5; allowed: a number in [0, 4]");
  EXPECT_PARAM_ERROR(Hpsoboa, HpsoboaParams, vmax_fraction, 0.0,
                     "hpsoboa.vmax_fraction: got 0; allowed: a number in (0, 1]");
  EXPECT_NO_THROW(Hpsoboa{});
}

TEST(Params, Woa) {
  EXPECT_PARAM_ERROR(Woa, WoaParams, population, 1,
                     "woa.population: got 1; allowed: an integer in [2, 100000]");
  EXPECT_PARAM_ERROR(Woa, WoaParams, spiral_b, 0.0, "woa.spiral_b: got 0; allowed: a number in (0, 10]");
  EXPECT_NO_THROW(Woa{});
}

TEST(Params, Ga) {
  EXPECT_PARAM_ERROR(Ga, GaParams, population, 1, "ga.population: got 1; allowed: an integer in [2, 100000]");
  EXPECT_PARAM_ERROR(Ga, GaParams, tournament_size, 0,
                     "ga.tournament_size: got 0; allowed: an integer in [1, 50]");
  EXPECT_PARAM_ERROR(Ga, GaParams, tournament_size, 51,
                     "ga.tournament_size: got 51; allowed: an integer in [1, 50]");
  EXPECT_PARAM_ERROR(Ga, GaParams, crossover_probability, 1.2,
                     "ga.crossover_probability: got 1.2; allowed: a number in [0, 1]");
  EXPECT_PARAM_ERROR(Ga, GaParams, eta_crossover, -1.0,
                     "ga.eta_crossover: got -1; allowed: a number in [0, 1000]");
  EXPECT_PARAM_ERROR(Ga, GaParams, mutation_probability, 2.0,
                     "ga.mutation_probability (or -1 for 1/dimension): got 2; allowed: a number in [0, 1]");
  EXPECT_PARAM_ERROR(Ga, GaParams, eta_mutation, 1e4,
                     "ga.eta_mutation: got 10000; allowed: a number in [0, 1000]");
  EXPECT_PARAM_ERROR(Ga, GaParams, elite, 50, "ga.elite: got 50; allowed: an integer in [0, 49]");
  EXPECT_PARAM_ERROR(Ga, GaParams, elite, -1, "ga.elite: got -1; allowed: an integer in [0, 49]");
  EXPECT_NO_THROW(Ga{});
}

TEST(Params, Pso) {
  EXPECT_PARAM_ERROR(Pso, PsoParams, population, 0,
                     "pso.population: got 0; allowed: an integer in [1, 100000]");
  EXPECT_PARAM_ERROR(Pso, PsoParams, w_start, 2.5, "pso.w_start: got 2.5; allowed: a number in [0, 2]");
  EXPECT_PARAM_ERROR(Pso, PsoParams, w_end, -0.1, "pso.w_end: got -0.1; allowed: a number in [0, 2]");
  EXPECT_PARAM_ERROR(Pso, PsoParams, c1, 4.5, "pso.c1: got 4.5; allowed: a number in [0, 4]");
  EXPECT_PARAM_ERROR(Pso, PsoParams, c2, -1.0, "pso.c2: got -1; allowed: a number in [0, 4]");
  EXPECT_PARAM_ERROR(Pso, PsoParams, vmax_fraction, 1.5,
                     "pso.vmax_fraction: got 1.5; allowed: a number in (0, 1]");
  EXPECT_NO_THROW(Pso{});
}
