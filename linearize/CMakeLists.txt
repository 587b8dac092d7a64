# Linear models of the AMCD (automatic differentiation of the model's templated physics),
# modes versus spin rate, frequency response and stability margins.
add_library(amcd_linearize
  src/linear_model.cpp
  src/stiffness.cpp
  src/modes.cpp
  src/frequency.cpp
  src/campbell.cpp
  src/report.cpp)
add_library(amcd::linearize ALIAS amcd_linearize)
target_include_directories(amcd_linearize PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(amcd_linearize PROPERTIES EXPORT_NAME linearize POSITION_INDEPENDENT_CODE ON)
target_link_libraries(amcd_linearize PUBLIC amcd_model Eigen3::Eigen Ceres::ceres nlohmann_json::nlohmann_json)
