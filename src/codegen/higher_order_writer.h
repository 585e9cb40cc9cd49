#pragma once
// The higher-order family's table (sweep/higher_order_sweep.h) as a self-contained C++17
// header and a JSON file, and the JSON read back. Pure functions of the configuration and
// the results; line 1 of each says it is generated, by what, from what.
#include <optional>
#include <string>

#include "codegen/table_reader.h"
#include "sweep/higher_order_sweep.h"

namespace heavekit::codegen {

std::string higher_order_banner(const sweep::SweepConfig& config);
std::string higher_order_header(const sweep::SweepConfig& config, const sweep::HigherOrderSweepResult& result);
std::string higher_order_json(const sweep::SweepConfig& config, const sweep::HigherOrderSweepResult& result);

struct LoadedHigherOrder {
  std::string generated;  // line 1
  sweep::HigherOrderSweepResult result;  // points with filters and figures (no solver statistics)
  sweep::HigherOrderColumns columns;
};
// Throws std::invalid_argument naming the file and the problem.
LoadedHigherOrder load_higher_order(const std::string& json_text, const std::string& name);

// The four-family tables and, when a path is given, the higher-order table, read from their
// JSON files and viewed as one. The two must be for one sensor (the same drift q): a mismatch
// throws std::invalid_argument naming both files.
struct LoadedDesignTables {
  LoadedTables tables;
  std::optional<LoadedHigherOrder> higher_order;
  runtime::DesignTableView view() const;  // valid while this object lives and is not moved

 private:
  mutable runtime::HigherOrderTableView higher_view_;
};
LoadedDesignTables load_design_tables(const std::string& tables_path, const std::string& higher_order_path = "");

}  // namespace heavekit::codegen
