// The limit cycle of the isolated network at one of the paper's parameter
// sets (default C1) and its Floquet multipliers: the transient finds a first
// guess, shooting converges it, a periodic QR over the monodromy's factors
// resolves every multiplier, even those far below the round-off of the
// largest. The trivial multiplier's distance from 1 is the check.
//
// Output is rounded so that it is reproducible across platforms:
// cycle_multipliers.out is what it prints for C1.
#include <stsp/core/error.hpp>
#include <stsp/model/presets.hpp>
#include <stsp/model/stsp_network.hpp>
#include <stsp/orbit/attractor.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

namespace {

// Rounded to three decimals, without a "-0.000".
double rounded(double v) {
  const double r = std::round(v * 1000.0) / 1000.0;
  return r == 0.0 ? 0.0 : r;
}

const char* kind_of(double arg) {
  if (std::abs(arg) < 1e-9) return "real, positive";
  if (std::abs(std::abs(arg) - std::numbers::pi) < 1e-9) return "real, negative";
  return "complex";
}

}  // namespace

int main(int argc, char** argv) {
  const std::string name = argc > 1 ? argv[1] : "C1";
  try {
    // load_presets() reads presets.csv from the installation's share/stsp.
    const stsp::Preset preset = stsp::select_presets(stsp::load_presets(), name).front();
    const stsp::IsolatedNetwork network(preset.apply());
    const stsp::AttractorResult a =
        stsp::find_attractor(network, network.default_initial_state(), stsp::OrbitOptions{});
    if (a.kind != stsp::AttractorKind::Cycle) {
      std::fprintf(stderr, "%s: no cycle: %s: %s\n", name.c_str(),
                   stsp::attractor_kind_name(a.kind).c_str(), a.message.c_str());
      return 3;
    }
    const stsp::FloquetResult& f = a.floquet;
    std::printf("%s (U_max = %g, w0 = %g, z0 = %g): cycle of period %.8f s, %s, symmetry %s\n",
                preset.name.c_str(), preset.umax, preset.w0, preset.z0, a.orbit.period,
                stsp::stability_name(f.stability).c_str(), a.character.symmetry.c_str());
    std::printf("trivial multiplier: |mu - 1| %s 1e-6\n", f.trivial_distance < 1e-6 ? "<" : ">=");
    std::printf("%3s  %16s  %s\n", "k", "ln|mu|/T [1/s]", "multiplier");
    for (Eigen::Index k = 0; k < f.multipliers.size(); ++k)
      std::printf("%3d  %16.3f  %s%s\n", static_cast<int>(k + 1), rounded(f.exponents[k]),
                  kind_of(f.argument[k]), k == f.trivial ? " (trivial)" : "");
    return 0;
  } catch (const stsp::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const stsp::Error& e) {
    std::fprintf(stderr, "numerical failure: %s\n", e.what());
    return 3;
  }
}
