# Tuning (NLopt, Ceres) with every candidate verified in the nonlinear simulation.
add_library(amcd_optimize
  src/design.cpp
  src/metrics.cpp
  src/minimizer.cpp
  src/tuner.cpp
  src/measured_data.cpp
  src/warp_fit.cpp)
target_include_directories(amcd_optimize PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(amcd_optimize PUBLIC amcd_linearize amcd_model Ceres::ceres ${AMCD_NLOPT_TARGET})
