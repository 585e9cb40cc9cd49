#pragma once
// The sweep's outputs: a self-contained C++17 header (constexpr axes and parameter arrays)
// and a JSON file with everything, including per-point diagnostics. Both are pure
// functions of the configuration and the results (no time stamps), so reruns and merged
// shards are byte-identical. Line 1 of each says it is generated, by what, from what.
#include <string>

#include "sweep/runner.h"

namespace heavekit::codegen {

std::string generated_banner(const sweep::SweepConfig& config);  // without comment markers
std::string table_header(const sweep::SweepConfig& config, const sweep::SweepResult& result);
std::string table_json(const sweep::SweepConfig& config, const sweep::SweepResult& result,
                       const sweep::InterpolationQuality& interpolation);

// A shard: the optimizer variables and solver statistics of the points it computed.
std::string shard_json(const sweep::SweepConfig& config, const sweep::SweepResult& result, int shard_index,
                       int shard_count);
// Adds a shard's points into `result` (sized for the full grid). Throws
// std::invalid_argument if the shard belongs to another configuration or overlaps.
void read_shard(const sweep::SweepConfig& config, const std::string& shard_text, const std::string& name,
                sweep::SweepResult& result, int& shard_count);

}  // namespace heavekit::codegen
