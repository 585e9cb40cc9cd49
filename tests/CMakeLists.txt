include(Catch)

add_library(heavekit_catch_main OBJECT catch_main.cpp)
target_link_libraries(heavekit_catch_main PUBLIC Catch2::Catch2)

# One executable per module; each registers its TEST_CASEs with CTest.
function(heavekit_test name)
  add_executable(${name} ${name}.cpp $<TARGET_OBJECTS:heavekit_catch_main>)
  target_link_libraries(${name} PRIVATE heavekit_design Catch2::Catch2 nlohmann_json::nlohmann_json heavekit_warnings ${ARGN})
  target_compile_definitions(${name} PRIVATE
    HEAVEKIT_BINARY="$<TARGET_FILE:heavekit>"
    HEAVEKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(${name} TEST_PREFIX "${name}: ")
endfunction()

heavekit_test(polynomial_test)
heavekit_test(variance_test)
heavekit_test(filters_test)
heavekit_test(laws_test)
heavekit_test(design_test)
heavekit_test(sweep_test)
heavekit_test(cli_test)
add_dependencies(cli_test heavekit)
heavekit_test(table_header_test)
heavekit_test(runtime_filter_test)
heavekit_test(sea_state_test)
heavekit_test(adaptive_test)
# The generated header must compile alone under the strictest warnings.
target_compile_options(table_header_test PRIVATE -Wall -Wextra -Wpedantic -Werror)
if(HEAVEKIT_SANITIZE)
  target_compile_definitions(sweep_test PRIVATE HEAVEKIT_SANITIZED)
endif()
# Real-time guarantees: no exceptions, no RTTI, no heap in the runtime's per-sample path.
add_executable(runtime_realtime_test runtime_realtime_test.cpp)
target_link_libraries(runtime_realtime_test PRIVATE heavekit_runtime heavekit_warnings)
target_compile_options(runtime_realtime_test PRIVATE -fno-exceptions -fno-rtti)
add_test(NAME runtime_realtime_test COMMAND runtime_realtime_test)
add_executable(readme_example_test readme_example_test.cpp)
target_include_directories(readme_example_test PRIVATE ${PROJECT_SOURCE_DIR}/tables)
target_link_libraries(readme_example_test PRIVATE heavekit_runtime)
add_test(NAME readme_example_test COMMAND readme_example_test)
add_test(NAME runtime_consumer_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh)
