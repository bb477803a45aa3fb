#pragma once
// Records of the commands whose results are plain tables: time series
// (`stsp simulate`), equilibria (`stsp equilibria`) and Lyapunov spectra
// (`stsp lyapunov`).
#include <string>
#include <vector>

#include "stsp/equilibria/search.hpp"
#include "stsp/integrate/integrator.hpp"
#include "stsp/lyapunov/spectrum.hpp"
#include "stsp/report/record.hpp"

namespace stsp::report {

// Sample k of a trajectory: t, the state, the model's observables.
Record trajectory_record(const Model& m, const Trajectory& tr, std::size_t k);

// One record per equilibrium of a search (one per symmetry class with
// up_to_symmetry), numbered from 0 within the set.
std::vector<Record> equilibria_records(const Model& m, const std::string& set,
                                       const EquilibriaResult& r, bool up_to_symmetry);
// The search's one-line summary for stderr.
std::string equilibria_summary(const std::string& set, const EquilibriaResult& r);

// The spectrum with its checks; `exponents` is the number of columns (the
// same for every set of one table).
Record lyapunov_record(const std::string& set, const LyapunovResult& r, double zero_tolerance);
// A set whose spectrum failed: its status says why.
Record lyapunov_failure(const std::string& set, const std::string& why);
// The Floquet cross-check of a spectrum: floquet_status is "cycle" or why
// there is no cycle to compare with; with a cycle, its Floquet exponents and
// their differences from the sorted Lyapunov exponents.
Record lyapunov_floquet_record(const std::string& floquet_status, double period,
                               const std::vector<double>& floquet_exponents,
                               const std::vector<double>& lyapunov_exponents);
// The running estimate.
std::vector<Record> lyapunov_running_records(const std::string& set, const LyapunovResult& r);

}  // namespace stsp::report
