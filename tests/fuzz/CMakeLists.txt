# libFuzzer targets for the RINEX readers, the UBX and RTCM 3 decoders and the NTRIP client (clang only): configure with
#   cmake -DCMAKE_CXX_COMPILER=clang++ -DSLIPGUARD_FUZZ=ON -DSLIPGUARD_TESTS=OFF
# and build just these targets; tools/fuzz.sh does that and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "SLIPGUARD_FUZZ needs clang (libFuzzer); fuzz targets not added")
  return()
endif()
foreach(target fuzz_rinex_obs fuzz_rinex_nav fuzz_ubx fuzz_compact_rinex fuzz_rtcm3 fuzz_ntrip)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE slipguard_gnss)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
