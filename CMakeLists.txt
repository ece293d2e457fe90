cmake_minimum_required(VERSION 3.16)
project(slipguard VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)

option(SLIPGUARD_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SLIPGUARD_TESTS "Build the GoogleTest suite" ON)
option(SLIPGUARD_BENCH "Build the benchmarks in tools/bench" OFF)
option(SLIPGUARD_FUZZ "Build libFuzzer targets (needs clang)" OFF)

add_compile_options(-Wall -Wextra)
if(SLIPGUARD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SLIPGUARD_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# GeographicLib ships only a find module on Debian.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GeographicLib REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
# gzip (.gz) and Unix compress (.Z) RINEX are read through libarchive (io/compressed_file).
find_package(LibArchive REQUIRED)
# Live streams read their bytes on a thread each (io/reconnecting_source, gnss/observation_stream).
find_package(Threads REQUIRED)
find_package(Ceres QUIET)

# Shared data (public recordings, independent simulations) lives beside the clone.
set(SLIPGUARD_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of ../shared/data")
set(SLIPGUARD_VERSION "${PROJECT_VERSION}")

# One static library per module, from src/<module>/*.cpp; modules in dependency order.
# slipguard_module(NAME DEP...) creates slipguard_NAME when the module has sources.
function(slipguard_module name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_library(slipguard_${name} STATIC ${sources})
  add_library(slipguard::${name} ALIAS slipguard_${name})
  set_target_properties(slipguard_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(slipguard_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  foreach(dep ${ARGN})
    # Project modules that do not exist yet are skipped; external libraries always link.
    if(TARGET ${dep} OR NOT dep MATCHES "^slipguard_")
      target_link_libraries(slipguard_${name} PUBLIC ${dep})
    endif()
  endforeach()
endfunction()

slipguard_module(core Eigen3::Eigen ${GeographicLib_LIBRARIES})
if(TARGET slipguard_core)
  target_include_directories(slipguard_core PUBLIC ${GeographicLib_INCLUDE_DIRS})
  target_compile_definitions(slipguard_core PUBLIC SLIPGUARD_VERSION="${SLIPGUARD_VERSION}")
endif()
slipguard_module(io slipguard_core yaml-cpp LibArchive::LibArchive Threads::Threads)
slipguard_module(gnss slipguard_io slipguard_core)
slipguard_module(imu slipguard_io slipguard_core)
slipguard_module(ins slipguard_imu slipguard_core)
slipguard_module(sim slipguard_gnss slipguard_imu slipguard_ins slipguard_io)

# factors/: Ceres cost functions; depend on core, ins and gnss types only.
file(GLOB factor_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/factors/*.cpp)
if(factor_sources AND Ceres_FOUND)
  add_library(slipguard_factors STATIC ${factor_sources})
  add_library(slipguard::factors ALIAS slipguard_factors)
  set_target_properties(slipguard_factors PROPERTIES EXPORT_NAME factors)
  # "factors/xxx.h" from the repository root; installed as include/slipguard/factors/xxx.h.
  target_include_directories(slipguard_factors PUBLIC
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/slipguard>)
  target_link_libraries(slipguard_factors PUBLIC Ceres::ceres slipguard_ins slipguard_gnss slipguard_core)
endif()
slipguard_module(graph slipguard_factors slipguard_sim slipguard_ins slipguard_imu slipguard_gnss slipguard_io)

add_subdirectory(tools)

# Install: bin/slipguard (tools/CMakeLists.txt), share/slipguard/*.py, and every module library
# that exists with its public headers, exported as slipguard::<module> for find_package(slipguard).
set(SLIPGUARD_MODULES core io gnss imu ins sim factors graph)
set(SLIPGUARD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/slipguard)
set(installed_modules "")
foreach(module ${SLIPGUARD_MODULES})
  if(NOT TARGET slipguard_${module})
    continue()
  endif()
  list(APPEND installed_modules ${module})
  install(TARGETS slipguard_${module} EXPORT slipguardTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
  if(module STREQUAL "factors")
    file(GLOB factor_headers CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/factors/*.h)
    install(FILES ${factor_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/slipguard/factors COMPONENT dev)
  elseif(EXISTS ${CMAKE_SOURCE_DIR}/include/slipguard/${module})
    install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/slipguard/${module}
            DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/slipguard COMPONENT dev FILES_MATCHING PATTERN "*.h")
  endif()
endforeach()
install(EXPORT slipguardTargets NAMESPACE slipguard:: DESTINATION ${SLIPGUARD_CMAKE_DIR} COMPONENT dev)
set(config_ceres "")
if("factors" IN_LIST installed_modules OR "graph" IN_LIST installed_modules)
  set(config_ceres "find_dependency(Ceres)\n")
endif()
file(WRITE ${CMAKE_BINARY_DIR}/slipguardConfig.cmake
  "# slipguard ${PROJECT_VERSION}: find_package(slipguard) gives the targets slipguard::<module>\n"
  "# (${installed_modules}); each links what it needs of the others.\n"
  "include(CMakeFindDependencyMacro)\n"
  "find_dependency(Eigen3 3.3 NO_MODULE)\n"
  "find_dependency(yaml-cpp)\n"
  "find_dependency(LibArchive)\n"
  "find_dependency(Threads)\n"
  "${config_ceres}"
  "include(\"\${CMAKE_CURRENT_LIST_DIR}/slipguardTargets.cmake\")\n"
  "set(slipguard_MODULES ${installed_modules})\n")
include(CMakePackageConfigHelpers)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/slipguardConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/slipguardConfig.cmake ${CMAKE_BINARY_DIR}/slipguardConfigVersion.cmake
        DESTINATION ${SLIPGUARD_CMAKE_DIR} COMPONENT dev)

# cpack -G DEB: one package with the binary, the scripts, headers, libraries and CMake config.
# Runtime dependencies come from the binary's shared libraries (dpkg-shlibdeps: yaml-cpp,
# GeographicLib, Ceres once the smoother links it, ...); plots need python3-matplotlib.
set(CPACK_PACKAGE_NAME slipguard)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "slipguard developers <slipguard@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "IMU-array-aided RTK factor-graph smoother with cycle-slip detection and repair")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3, python3-matplotlib, python3-numpy")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "cmake, libeigen3-dev, libyaml-cpp-dev, libgeographiclib-dev, libceres-dev, gpsbabel, rtklib")
include(CPack)

if(SLIPGUARD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(SLIPGUARD_FUZZ)
  add_subdirectory(tests/fuzz)  # fuzz-only build (tools/fuzz.sh): no GoogleTest needed
endif()
if(SLIPGUARD_BENCH)
  add_subdirectory(tools/bench)
endif()
