# The nonlinear AMCD plant and the listing's simulator; depends on nothing else here.
add_library(amcd_model
  src/equilibrium.cpp
  src/simulator.cpp)
target_include_directories(amcd_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(amcd_model PUBLIC cxx_std_20)
