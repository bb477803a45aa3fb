#include "stsp/pipeline/compare.hpp"

#include "stsp/core/error.hpp"

namespace stsp {

signal::Oscillation track_oscillation(const robot::Track& tr, double from) {
  std::size_t k0 = 0;
  while (k0 < tr.t.size() && tr.t[k0] < from - 1e-12) ++k0;
  const std::vector<double> t(tr.t.begin() + static_cast<long>(k0), tr.t.end());
  const std::vector<std::array<double, 3>> xt(tr.xt.begin() + static_cast<long>(k0), tr.xt.end());
  return signal::oscillation(t, xt);
}

EmbodimentComparison compare_embodiment(const StspParameters& p, const robot::WorldConfig& air,
                                        const robot::WorldConfig& ground, double transient,
                                        double t_end, double sample) {
  EmbodimentComparison c;
  const auto iso_series = robot::isolated_targets(p, transient, t_end, sample);
  const signal::Oscillation iso = signal::oscillation(iso_series.t, iso_series.xt);
  const IsolatedNetwork net(p);
  c.cycle = find_attractor(net, net.default_initial_state(), OrbitOptions{});
  auto compared = [&](const std::string& system, const signal::Oscillation& osc) {
    ComparedSystem s;
    s.system = system;
    s.oscillation = osc;
    s.period_ratio = osc.period.period / iso.period.period;
    if (!osc.cycle[0].empty() && !iso.cycle[0].empty()) s.match = signal::match_waveforms(iso.cycle, osc.cycle);
    return s;
  };
  c.systems.push_back(compared("isolated", iso));
  for (const auto* config : {&air, &ground}) {
    const std::string name = config == &air ? "robot-air" : "robot-ground";
    robot::World world(*config);
    try {
      const auto rec = robot::run(world, t_end, sample);
      c.systems.push_back(compared(name, track_oscillation(rec.tracks.front(), transient)));
    } catch (const NumericalError& e) {
      ++c.failed;
      ComparedSystem s;
      s.system = name;
      s.failure = e.what();
      c.systems.push_back(std::move(s));
    }
  }
  return c;
}

}  // namespace stsp
