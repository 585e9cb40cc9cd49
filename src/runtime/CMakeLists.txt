# The runtime on its own: header-only, C++17, standard library only. Usable from an
# outside project by add_subdirectory(<heavekit>/src/runtime) or, once installed,
# find_package(heavekit_runtime) — either way the target is heavekit::runtime.
cmake_minimum_required(VERSION 3.18)
project(heavekit_runtime VERSION 0.1.0 LANGUAGES CXX)

add_library(heavekit_runtime INTERFACE)
add_library(heavekit::runtime ALIAS heavekit_runtime)
target_include_directories(heavekit_runtime INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(heavekit_runtime INTERFACE cxx_std_17)
set_target_properties(heavekit_runtime PROPERTIES EXPORT_NAME runtime)

include(GNUInstallDirs)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The C interface: its header, and the one source a C firmware compiles with its own tables.
install(FILES c/heavekit_runtime.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES c/heavekit_runtime.cpp DESTINATION ${CMAKE_INSTALL_DATADIR}/heavekit_runtime)
install(TARGETS heavekit_runtime EXPORT heavekit_runtime_targets)
install(EXPORT heavekit_runtime_targets NAMESPACE heavekit:: FILE heavekit_runtimeConfig.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/heavekit_runtime)
