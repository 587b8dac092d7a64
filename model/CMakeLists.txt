# The nonlinear AMCD plant and the listing's simulator; depends on nothing else here.
add_library(amcd_model
  src/case_parameters.cpp
  src/equilibrium.cpp
  src/interrupt.cpp
  src/simulator.cpp)
target_include_directories(amcd_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(amcd_model PUBLIC cxx_std_20)
# errno and FP-trap semantics are not used; dropping them lets GCC vectorize the limiter
# branches. Neither changes a result (no reassociation, no contraction).
target_compile_options(amcd_model PRIVATE -fno-math-errno -fno-trapping-math)
