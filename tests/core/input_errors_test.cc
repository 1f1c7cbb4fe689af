// Bad input is refused with a message that names the value and the allowed range.
#include <gtest/gtest.h>
#include <omp.h>

#include "core/mix.h"
#include "core/world.h"

namespace sfrscc::core {
namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(InputErrors, TimeStepAboveStableLimitIsRefusedWithTheLimit) {
  World w(WorldConfig{});
  w.add_element(Vec3(0, 0, 0.01), 3e-3, 6e-3, 2e-3);
  const double limit = w.stable_time_step_s();
  EXPECT_NO_THROW(w.set_time_step(limit));
  const std::string msg = message_of([&] { w.set_time_step(1.5 * limit); });
  EXPECT_NE(msg.find("stable limit"), std::string::npos) << msg;
  std::ostringstream lim;
  lim << limit;
  EXPECT_NE(msg.find(lim.str()), std::string::npos) << msg;
  EXPECT_THROW(w.set_time_step(-1e-6), std::invalid_argument);
}

TEST(InputErrors, NegativeRadiusIsRefused) {
  World w(WorldConfig{});
  const std::string msg = message_of([&] { w.add_element(Vec3::Zero(), -1e-3, 2e-3, 1e-3); });
  EXPECT_NE(msg.find("core radius -0.001"), std::string::npos) << msg;
  EXPECT_EQ(w.elements().size(), 0u);
}

TEST(InputErrors, EmptyGradationIsRefused) {
  ElementGradation g;
  Rng rng(1);
  const std::string msg = message_of([&] { generate_elements(g, 1e-3, 1.0, rng); });
  EXPECT_NE(msg.find("empty gradation"), std::string::npos) << msg;
  g = ElementGradation::from_mix(MixDesign{}, 3e-3);
  g.fractions[0].d_min_m = -5e-3;
  const std::string msg2 = message_of([&] { generate_elements(g, 1e-3, 1.0, rng); });
  EXPECT_NE(msg2.find("gravel_10_20.d_min_m = -0.005"), std::string::npos) << msg2;
}

TEST(InputErrors, NonFiniteStateStopsWithDiagnostic) {
  World w(WorldConfig{});
  w.add_element(Vec3(0, 0, 0.01), 3e-3, 6e-3, 2e-3);
  w.set_time_step(1e-5);
  w.step(1);
  w.elements().velocity_m_per_s[0].x() = std::nan("");
  const std::string msg = message_of([&] { w.step(1); });
  EXPECT_NE(msg.find("non-finite state of element 0"), std::string::npos) << msg;
}

// The same in a bed large enough for the threads' owners (World::run_team): the team stops at
// the end of the step whose state went bad, not at the end of its list or of the call, at one
// thread and at two.
TEST(InputErrors, NonFiniteStateStopsTheTeamAtThatStep) {
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    World w(WorldConfig{});
    w.set_walls(open_box_walls(Vec3(0.11, 0.11, 0.2)));
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 10; ++j)
        for (int i = 0; i < 10; ++i)
          w.add_element(Vec3(0.0055 + 0.011 * i, 0.0055 + 0.011 * j, 0.006 + 0.011 * k), 3e-3, 6e-3, 2e-3);
    w.set_time_step(1e-5);
    w.step(20);
    ASSERT_GT(w.stats().pairs, 256u) << "too few pairs for owners";
    w.elements().velocity_m_per_s[200].x() = std::nan("");
    const std::string msg = message_of([&] { w.step(50); });
    EXPECT_NE(msg.find("non-finite state of element"), std::string::npos) << threads << " threads: " << msg;
    EXPECT_NE(msg.find("at step 21 "), std::string::npos) << threads << " threads: " << msg;
    EXPECT_EQ(w.step_count(), 21) << threads << " threads";
  }
  omp_set_num_threads(omp_get_num_procs());
}

}  // namespace
}  // namespace sfrscc::core
