#include "stsp/report/scan.hpp"

namespace stsp::report {

namespace {
Cell text(const std::string& s) { return s.empty() ? Cell() : Cell(s); }
}  // namespace

Record phase_point_record(const PhaseScan& scan, const PhasePoint& p) {
  Record r;
  r.set_var("{parameter}", scan.outer().name, p.outer)
      .set_var("{parameter}", scan.inner().name, p.inner)
      .set("kind", text(p.kind))
      .set("source", text(p.source))
      .num("period_s", p.period)
      .num("mu_lead_abs", p.lead_abs)
      .num("mu_lead_arg", p.lead_arg)
      .set("mu_lead_kind", text(p.lead_kind))
      .set("stability", p.stability ? Cell(stability_name(*p.stability)) : Cell())
      .num("mu_trivial_err", p.trivial_distance)
      .set("symmetry", text(p.symmetry))
      .set("peak_order", text(p.peak_order))
      .num("amplitude", p.amplitude)
      .set("eq_symmetry", text(p.eq_symmetry))
      .num("eig_lead_re", p.eq_max_re)
      .set("attractors", p.attractors ? Cell(std::int64_t{*p.attractors}) : Cell())
      .set("note", text(p.note));
  return r;
}

std::vector<std::string> phase_scan_text_columns() {
  return {"kind", "source", "mu_lead_kind", "stability", "symmetry", "peak_order", "eq_symmetry",
          "note"};
}

std::vector<std::string> phase_scan_columns(const PhaseScan& scan) {
  return phase_point_record(scan, PhasePoint{}).names();
}

}  // namespace stsp::report
