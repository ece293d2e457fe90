# One GoogleTest executable per module: tests/<module>/*.cpp -> test_<module>.
find_package(GTest REQUIRED)
include(GoogleTest)

function(slipguard_test_suite module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${module} ${sources})
  target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR})
  target_link_libraries(test_${module} PRIVATE GTest::gtest_main)
  foreach(dep ${ARGN})
    if(TARGET ${dep})
      target_link_libraries(test_${module} PRIVATE ${dep})
    endif()
  endforeach()
  target_compile_definitions(test_${module} PRIVATE
    SLIPGUARD_SHARED_DATA_DIR="${SLIPGUARD_SHARED_DATA}"
    SLIPGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    SLIPGUARD_BINARY="$<TARGET_FILE:slipguard>")
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

slipguard_test_suite(core slipguard_core)
slipguard_test_suite(io slipguard_io)
slipguard_test_suite(gnss slipguard_gnss)
slipguard_test_suite(imu slipguard_imu)
slipguard_test_suite(ins slipguard_ins slipguard_imu)
slipguard_test_suite(sim slipguard_sim slipguard_ins slipguard_imu slipguard_gnss)
slipguard_test_suite(factors slipguard_factors)
slipguard_test_suite(graph slipguard_graph)
slipguard_test_suite(cli slipguard_gnss slipguard_io)  # gnss: the inject-slips tests read RINEX
foreach(suite test_cli test_graph)
  if(TARGET ${suite})
    add_dependencies(${suite} slipguard)  # these tests run the binary
  endif()
endforeach()

# Installation: cmake --install + a find_package(slipguard) consumer + the installed binary's
# plots; cpack -G DEB and the package's control file and file list.
add_test(NAME install.prefix_and_consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/install_test)
add_test(NAME install.debian_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/deb_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/deb_test)
set_tests_properties(install.prefix_and_consumer install.debian_package PROPERTIES TIMEOUT 300)

if(SLIPGUARD_FUZZ)
  add_subdirectory(fuzz)
endif()
