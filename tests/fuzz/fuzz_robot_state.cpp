// The robot state reader (--load-state): JSON into a world of the default
// configuration.
#include "fuzz_support.hpp"
#include "stsp/robot/state.hpp"
#include "stsp/robot/world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return stsp_fuzz::refuse_only_with_toolkit_errors([&] {
    stsp::robot::World world{stsp::robot::WorldConfig{}};
    stsp::robot::restore_state_json(world, stsp_fuzz::text_of(data, size), "fuzz.json");
    world.step();  // a restored world must be able to go on
  });
}
