add_executable(heavekit
  heavekit/main.cpp
  heavekit/cmd_variance.cpp
  heavekit/cmd_response.cpp
  heavekit/cmd_verify.cpp
  heavekit/cmd_optimize.cpp
  heavekit/cmd_sweep.cpp
  heavekit/cmd_lookup.cpp
  heavekit/cmd_simulate.cpp
  heavekit/cmd_replay.cpp
  heavekit/cmd_limit.cpp
  heavekit/cmd_observe.cpp
  heavekit/evaluation_cli.cpp
  heavekit/design_options_cli.cpp
  heavekit/filter_options.cpp
)
target_link_libraries(heavekit PRIVATE heavekit_design CLI11::CLI11 nlohmann_json::nlohmann_json heavekit_warnings)
set_target_properties(heavekit PROPERTIES UNITY_BUILD ${HEAVEKIT_UNITY_BUILD})

# The records and comparisons of `make embedded` (scripts/embedded.sh).
add_executable(heavekit_record embedded/record_tool.cpp)
target_link_libraries(heavekit_record PRIVATE heavekit_design CLI11::CLI11 heavekit_warnings)
