find_package(benchmark CONFIG REQUIRED)

add_executable(lag_search_benchmark lag_search_benchmark.cpp)
target_link_libraries(lag_search_benchmark PRIVATE bodyschema_core benchmark::benchmark_main)
add_executable(mapping_benchmark mapping_benchmark.cpp)
target_link_libraries(mapping_benchmark PRIVATE bodyschema_core benchmark::benchmark_main)
# the similarity's running products: an internal stage, so src/ too
add_executable(products_benchmark products_benchmark.cpp)
target_link_libraries(products_benchmark PRIVATE bodyschema_core benchmark::benchmark_main)
target_include_directories(products_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/src)

if(BODYSCHEMA_BUILD_SIM)
  add_executable(sim_benchmark sim_benchmark.cpp)
  target_link_libraries(sim_benchmark PRIVATE bodyschema_sim benchmark::benchmark_main)
endif()

if(BODYSCHEMA_BUILD_TESTS)
  # keep the benchmarks running, not just building: one short pass each
  add_test(NAME benchmarks_smoke_lag_search
    COMMAND lag_search_benchmark --benchmark_filter=/8/60/90 --benchmark_min_time=0.01)
  set_tests_properties(benchmarks_smoke_lag_search PROPERTIES LABELS bench)
  add_test(NAME benchmarks_smoke_mapping
    COMMAND mapping_benchmark --benchmark_filter=/256/ --benchmark_min_time=0.01)
  set_tests_properties(benchmarks_smoke_mapping PROPERTIES LABELS bench)
  add_test(NAME benchmarks_smoke_products
    COMMAND products_benchmark --benchmark_filter=/256/ --benchmark_min_time=0.01)
  set_tests_properties(benchmarks_smoke_products PROPERTIES LABELS bench)
  if(BODYSCHEMA_BUILD_SIM)
    add_test(NAME benchmarks_smoke_sim
      COMMAND sim_benchmark --benchmark_filter=khepera_rotate --benchmark_min_time=0.01)
    set_tests_properties(benchmarks_smoke_sim PROPERTIES LABELS bench)
  endif()
endif()
