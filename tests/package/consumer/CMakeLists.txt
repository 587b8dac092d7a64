# A project outside the amcd tree that uses the installed C++ package, as a user would:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<where amcd is installed>
cmake_minimum_required(VERSION 3.16)
project(amcd_consumer LANGUAGES CXX)

find_package(amcd 0.1 REQUIRED)

# The short spin-up whose GPPP column the package test compares with `amcd simulate --csv`.
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE amcd::model)

# Every installed header compiles on its own in the consumer (with the consumer's compiler),
# and amcd::optimize with its dependency chain (amcd::linearize, Ceres, NLopt, ...) links.
get_target_property(amcd_include_dir amcd::model INTERFACE_INCLUDE_DIRECTORIES)
file(GLOB_RECURSE amcd_headers RELATIVE ${amcd_include_dir} ${amcd_include_dir}/amcd/*.hpp)
if(NOT amcd_headers)
  message(FATAL_ERROR "no headers found under ${amcd_include_dir}/amcd")
endif()
set(header_sources "")
foreach(header IN LISTS amcd_headers)
  string(MAKE_C_IDENTIFIER "${header}" stem)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/headers/${stem}.cpp)
  file(CONFIGURE OUTPUT ${source} CONTENT "#include <${header}>\n")
  list(APPEND header_sources ${source})
endforeach()
add_executable(consumer_headers headers_main.cpp ${header_sources})
target_link_libraries(consumer_headers PRIVATE amcd::optimize)
