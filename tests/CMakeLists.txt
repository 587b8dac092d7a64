# GoogleTest suite, one file per source file (model/ and apps/ mirrored).
add_executable(amcd_tests
  model/equilibrium_test.cpp
  model/simulator_test.cpp
  model/golden_test.cpp
  model/dynamics_test.cpp
  model/integrator_test.cpp
  model/bearings_test.cpp
  model/controller_test.cpp
  model/statistics_test.cpp
  model/warp_test.cpp
  linearize/linear_model_test.cpp
  linearize/modes_test.cpp
  linearize/frequency_test.cpp
  linearize/campbell_test.cpp
  optimize/minimizer_test.cpp
  optimize/tuner_test.cpp
  optimize/warp_fit_test.cpp
  apps/case_options_test.cpp
  apps/simulate_command_test.cpp
  apps/linearize_command_test.cpp
  apps/tune_command_test.cpp
  apps/fit_command_test.cpp
  apps/sweep_command_test.cpp)
target_include_directories(amcd_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(amcd_tests PRIVATE amcd_cli amcd_linearize amcd_optimize nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(amcd_tests PRIVATE
  AMCD_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  AMCD_BINARY="$<TARGET_FILE:amcd>")
add_dependencies(amcd_tests amcd)
include(GoogleTest)
gtest_discover_tests(amcd_tests DISCOVERY_TIMEOUT 60)
