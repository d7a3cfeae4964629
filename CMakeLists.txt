cmake_minimum_required(VERSION 3.22)
project(bodyschema VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(BODYSCHEMA_TOP_LEVEL ON)
else()
  set(BODYSCHEMA_TOP_LEVEL OFF)
endif()
option(BODYSCHEMA_BUILD_TESTS "Build the tests" ${BODYSCHEMA_TOP_LEVEL})
option(BODYSCHEMA_BUILD_BENCHMARKS "Build the benchmarks" ${BODYSCHEMA_TOP_LEVEL})
option(BODYSCHEMA_BUILD_SIM "Build the MuJoCo simulator" ON)

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED CONFIG)

# -Wno-restrict: GCC 12 false positive on std::string concatenation (GCC bug 105329)
set(BODYSCHEMA_WARNINGS -Wall -Wextra -Wpedantic -Wno-restrict)

# --- core: the method, no I/O ------------------------------------------------
add_library(bodyschema_core
  src/core/lag_search.cpp
  src/core/estimator.cpp
  src/core/mds.cpp
  src/core/error_measures.cpp)
add_library(bodyschema::core ALIAS bodyschema_core)
target_include_directories(bodyschema_core
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(bodyschema_core PRIVATE Eigen3::Eigen)
target_compile_options(bodyschema_core PRIVATE ${BODYSCHEMA_WARNINGS})
set_target_properties(bodyschema_core PROPERTIES EXPORT_NAME core OUTPUT_NAME bodyschema_core
  POSITION_INDEPENDENT_CODE ON)

# --- io: file formats ----------------------------------------------------------
add_library(bodyschema_io src/io/csv.cpp)
add_library(bodyschema::io ALIAS bodyschema_io)
target_link_libraries(bodyschema_io PUBLIC bodyschema_core)
target_compile_options(bodyschema_io PRIVATE ${BODYSCHEMA_WARNINGS})
set_target_properties(bodyschema_io PROPERTIES EXPORT_NAME io OUTPUT_NAME bodyschema_io
  POSITION_INDEPENDENT_CODE ON)

# --- sim: MuJoCo worlds, sensors, behaviours -----------------------------------
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(mujoco CONFIG REQUIRED)
add_library(bodyschema_sim
  src/sim/scenario.cpp
  src/sim/simulation.cpp
  src/sim/behaviours.cpp)
add_library(bodyschema::sim ALIAS bodyschema_sim)
target_include_directories(bodyschema_sim PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(bodyschema_sim PUBLIC bodyschema_io PRIVATE mujoco::mujoco nlohmann_json::nlohmann_json)
target_compile_options(bodyschema_sim PRIVATE ${BODYSCHEMA_WARNINGS})
target_compile_definitions(bodyschema_sim PRIVATE
  BODYSCHEMA_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
set_target_properties(bodyschema_sim PROPERTIES EXPORT_NAME sim OUTPUT_NAME bodyschema_sim
  POSITION_INDEPENDENT_CODE ON)
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/bodyschema/models)

# --- report: the paper's experiment, figures, report ---------------------------
add_library(bodyschema_report
  src/report/experiment.cpp
  src/report/report_writer.cpp)
target_include_directories(bodyschema_report PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(bodyschema_report PUBLIC bodyschema_sim)
target_compile_options(bodyschema_report PRIVATE ${BODYSCHEMA_WARNINGS})
find_package(Threads REQUIRED)
target_link_libraries(bodyschema_report PRIVATE Threads::Threads)

# --- cli -----------------------------------------------------------------------
find_package(CLI11 CONFIG REQUIRED)
add_library(bodyschema_commands STATIC
  src/cli/estimate_command.cpp
  src/cli/simulate_command.cpp
  src/cli/experiment_command.cpp
  src/cli/progress.cpp)
target_include_directories(bodyschema_commands PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(bodyschema_commands PUBLIC bodyschema_io bodyschema_sim bodyschema_report)
target_compile_options(bodyschema_commands PRIVATE ${BODYSCHEMA_WARNINGS})

add_executable(bodyschema src/cli/main.cpp)
target_link_libraries(bodyschema PRIVATE bodyschema_commands CLI11::CLI11)
target_compile_options(bodyschema PRIVATE ${BODYSCHEMA_WARNINGS})
set_target_properties(bodyschema PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(bodyschema PRIVATE BODYSCHEMA_VERSION="${PROJECT_VERSION}")

# --- install + export (find_package(bodyschema)) ---------------------------------
install(TARGETS bodyschema_core bodyschema_io EXPORT bodyschemaTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS bodyschema RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/bodyschema DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT bodyschemaTargets NAMESPACE bodyschema::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bodyschema)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/bodyschemaConfig.cmake.in
  ${PROJECT_BINARY_DIR}/bodyschemaConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bodyschema)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/bodyschemaConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/bodyschemaConfig.cmake
  ${PROJECT_BINARY_DIR}/bodyschemaConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bodyschema)

if(BODYSCHEMA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BODYSCHEMA_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
