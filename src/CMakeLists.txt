# The runtime: header-only, standard library only. Never depends on the design side.
add_subdirectory(runtime)
# The design side: transfer functions, variances, laws, optimization, sweep, codegen.
add_library(heavekit_design STATIC
  core/polynomial.cpp
  core/fft.cpp
  core/transfer_function.cpp
  core/state_space.cpp
  variance/variance.cpp
  variance/quadrature.cpp
  variance/lyapunov.cpp
  variance/impulse_ode.cpp
  filters/families.cpp
  core/step_response.cpp
  laws/numeric.cpp
  laws/verify.cpp
  laws/verify_standard.cpp
  laws/verify_lead_lag.cpp
  laws/verify_zero_displacement.cpp
  laws/verify_drift.cpp
  design/cost.cpp
  design/options.cpp
  design/point_design.cpp
  design/spectral_cost.cpp
  design/shaping_filter.cpp
  design/higher_order.cpp
  limit/wiener.cpp
  limit/from_start.cpp
  limit/observer_check.cpp
  codegen/design_json.cpp
  design/ipopt_solver.cpp
  io/sha256.cpp
  sweep/config.cpp
  sweep/runner.cpp
  sweep/higher_order_sweep.cpp
  codegen/cpp_emit.cpp
  codegen/higher_order_writer.cpp
  codegen/table_writer.cpp
  codegen/table_reader.cpp
  sea/synthesis.cpp
  sim/imu.cpp
  sim/scenario.cpp
  sim/evaluation.cpp
  sim/report.cpp
  sim/offline.cpp
  sim/realized_limit.cpp
  sim/record.cpp
  sim/noise_estimate.cpp
  sim/welch.cpp
  sim/events.cpp
  io/csv.cpp
  io/parse.cpp
  io/atomic_file.cpp
)
add_library(heavekit::design ALIAS heavekit_design)
# Unity batches: Eigen, Boost and nlohmann parsed once per eight files, not once per file
# (a third of the library's compile time, in each of CI's three builds).
set_target_properties(heavekit_design PROPERTIES UNITY_BUILD ${HEAVEKIT_UNITY_BUILD})
target_include_directories(heavekit_design PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(heavekit_design PUBLIC HEAVEKIT_VERSION="${PROJECT_VERSION}")
target_link_libraries(heavekit_design
  PUBLIC Eigen3::Eigen Boost::headers NLopt::nlopt nlohmann_json::nlohmann_json
  PRIVATE heavekit_warnings)
# Third-party headers as SYSTEM: Ipopt's warn under -Wextra.
target_include_directories(heavekit_design SYSTEM PRIVATE ${IPOPT_INCLUDE_DIRS})
target_link_libraries(heavekit_design PRIVATE PkgConfig::IPOPT)
target_link_libraries(heavekit_design PUBLIC heavekit_runtime)
