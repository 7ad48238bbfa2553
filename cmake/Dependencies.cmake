# Every dependency comes from a Debian package (scripts/install-deps.sh installs them).
find_package(TBB CONFIG REQUIRED)
find_package(Imath CONFIG REQUIRED)
find_package(zstd CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(embree 3 CONFIG REQUIRED)  # target `embree` (no namespace)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # header-only: lib's fitted values (uv_fit.cpp)
# OpenSubdiv (lib/src/subdiv only, target octex_subdiv): Debian's CMake config names static
# libraries the package does not ship, so the shared library is found directly.
find_path(OPENSUBDIV_INCLUDE_DIR opensubdiv/far/topologyRefiner.h REQUIRED)
find_library(OPENSUBDIV_CPU_LIBRARY osdCPU REQUIRED)
if(NOT TARGET OpenSubdiv::osdCPU)
  add_library(OpenSubdiv::osdCPU SHARED IMPORTED)
  set_target_properties(OpenSubdiv::osdCPU PROPERTIES IMPORTED_LOCATION "${OPENSUBDIV_CPU_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${OPENSUBDIV_INCLUDE_DIR}")
endif()
find_package(tinyobjloader CONFIG REQUIRED)  # formats/obj only
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

# Debian's OpenImageIO config needs openimageio-tools installed, and lists
# /usr/include/opencv4 (absent without libopencv-dev): strip that path.
find_package(OpenImageIO CONFIG REQUIRED)
foreach(_prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(_dirs OpenImageIO::OpenImageIO ${_prop})
  if(_dirs)
    list(FILTER _dirs EXCLUDE REGEX "opencv4")
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${_prop} "${_dirs}")
  endif()
endforeach()

if(OCTEX_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
if(OCTEX_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
endif()
