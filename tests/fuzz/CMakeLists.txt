# Fuzz targets, one per parser of untrusted input: case TOML, study TOML, measured CSV and the
# rows --resume keeps. Each is LLVMFuzzerTestOneInput in its own file, built
#   - always (with the tests) as fuzz_<target>: replay_main.cpp runs it on every file of the
#     directories given; the CTest fuzz.replay.<target> replays corpus/<target>/;
#   - with -DAMCD_BUILD_FUZZERS=ON and Clang (where -fsanitize=fuzzer links) also as a libFuzzer
#     binary fuzz_<target>_libfuzzer (ASan + UBSan), e.g.
#       build/tests/fuzz/fuzz_case_toml_libfuzzer -max_len=4096 NEW_DIR tests/fuzz/corpus/case_toml
#     Only the target's own file (and the headers it includes) is instrumented for coverage;
#     for the libraries' coverage too, configure the whole build with Clang and
#     CMAKE_CXX_FLAGS="-fsanitize=address,fuzzer-no-link" (not done here: it changes every binary).
set(amcd_fuzz_targets case_toml study_toml measured_csv resume_rows command_line)

foreach(target IN LISTS amcd_fuzz_targets)
  add_executable(fuzz_${target} ${target}_fuzz.cpp replay_main.cpp)
  target_include_directories(fuzz_${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${target} PRIVATE amcd_cli amcd_optimize)
  add_test(NAME fuzz.replay.${target}
    COMMAND fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set_tests_properties(fuzz.replay.${target} PROPERTIES TIMEOUT 300)
endforeach()

if(AMCD_BUILD_FUZZERS)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
  set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer")
  check_cxx_source_compiles([=[
    #include <cstddef>
    #include <cstdint>
    extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
  ]=] AMCD_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND AMCD_HAVE_LIBFUZZER)
    set(amcd_fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    foreach(target IN LISTS amcd_fuzz_targets)
      add_executable(fuzz_${target}_libfuzzer ${target}_fuzz.cpp)
      target_include_directories(fuzz_${target}_libfuzzer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
      target_link_libraries(fuzz_${target}_libfuzzer PRIVATE amcd_cli amcd_optimize)
      target_compile_options(fuzz_${target}_libfuzzer PRIVATE -fsanitize=fuzzer ${amcd_fuzz_sanitizers})
      target_link_options(fuzz_${target}_libfuzzer PRIVATE -fsanitize=fuzzer ${amcd_fuzz_sanitizers})
    endforeach()
  else()
    message(WARNING "AMCD_BUILD_FUZZERS: libFuzzer needs Clang with -fsanitize=fuzzer "
                    "(this is ${CMAKE_CXX_COMPILER_ID}); only the replay executables are built")
  endif()
endif()
