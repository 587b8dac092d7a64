# Tuning (NLopt, Ceres) with every candidate verified in the nonlinear simulation.
add_library(amcd_optimize
  src/design.cpp
  src/metrics.cpp
  src/minimizer.cpp
  src/tuner.cpp
  src/measured_data.cpp
  src/warp_fit.cpp
  src/tune_report.cpp
  src/fit_report.cpp
  src/study.cpp)
add_library(amcd::optimize ALIAS amcd_optimize)
target_include_directories(amcd_optimize PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(amcd_optimize PROPERTIES EXPORT_NAME optimize POSITION_INDEPENDENT_CODE ON)
target_link_libraries(amcd_optimize PUBLIC amcd_linearize amcd_model Ceres::ceres ${AMCD_NLOPT_TARGET} nlohmann_json::nlohmann_json)
# MAT-files (matio: v5, v7, v7.3) and HDF5 files as measured data (measured_mat.cpp,
# measured_hdf5.cpp): Debian's libmatio-dev and libhdf5-dev.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_package(HDF5 REQUIRED COMPONENTS C)
target_sources(amcd_optimize PRIVATE src/measured_mat.cpp src/measured_hdf5.cpp)
target_link_libraries(amcd_optimize PRIVATE PkgConfig::MATIO HDF5::HDF5)
