#pragma once
// The report `simulate` and `replay` print: one entry per filter, in the form of the
// paper's Table 1 (errors also as % of the standard filter's), as JSON or as a table.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/evaluation.h"
#include "sim/scenario.h"

namespace heavekit::sim {

// {"filters": {"standard": {"rms_m", "max_m", "rms_pct_of_standard", ...}, ...}}; percentages
// are null when the standard filter was not run or did not settle.
nlohmann::json filters_report(const std::vector<FilterRun>& runs, const std::vector<Score>& scores);

nlohmann::json scenario_json(const Scenario& s);

// The paper's Table 1 (% of the standard filter's error), for the comparison.
nlohmann::json paper_table1();

std::string report_text(const nlohmann::json& report);

// Time series for plotting: time, reference, then each filter's heave, ωp and Ap
// estimates, status and delayed heaves, every `every`-th sample; and the offline
// smoother's heave when given.
std::string time_series_csv(const std::vector<FilterRun>& runs, const std::vector<double>& reference_m,
                            double sample_rate_hz, std::size_t every, const std::vector<double>* offline_heave_m = nullptr);

}  // namespace heavekit::sim
