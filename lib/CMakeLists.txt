# octex_core: the octree and its algorithms. Pure C++: no file formats, no CLI (DESIGN.md §10).
configure_file(include/octex/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/octex/version.h @ONLY)
# lib/src by subsystem (docs/DESIGN.md §10); the public headers stay flat in include/octex.
set(OCTEX_CORE_SUBSYSTEMS
  core      # cells, channels, the octree, its assembler and its build from cells
  lookup    # the look-ups: the descents and the B-spline reconstruction
  geometry  # meshes, triangle-box tests, rasterizing, surface sampling, cameras
  image     # 2D maps in memory and their sampling, image comparison
  ops       # whole-tree operations: UV baking, adaptive merging, mip values, tree editing
  render    # the one Embree user: ray-traced frames of a textured model, visibility
  paint     # painting: paint projected from an image onto the surface, blended into a texture
  assets    # generated inputs: the sample asset, procedural textures
  atlas     # UV atlases: charts of a mesh, their parameterization
)
set(OCTEX_CORE_SOURCES)
foreach(subsystem ${OCTEX_CORE_SUBSYSTEMS})
  file(GLOB subsystem_sources CONFIGURE_DEPENDS src/${subsystem}/*.cpp)
  list(APPEND OCTEX_CORE_SOURCES ${subsystem_sources})
endforeach()
file(GLOB stray_sources CONFIGURE_DEPENDS src/*.cpp)
if(stray_sources)
  message(FATAL_ERROR "lib/src/*.cpp belongs in a subsystem folder (lib/CMakeLists.txt): ${stray_sources}")
endif()
add_library(octex_core ${OCTEX_CORE_SOURCES})
add_library(octex::core ALIAS octex_core)
set_target_properties(octex_core PROPERTIES EXPORT_NAME core OUTPUT_NAME octex_core)
target_include_directories(octex_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Eigen is header-only and used inside lib/src only: a build-time dependency, not an installed one.
target_link_libraries(octex_core PRIVATE Imath::Imath TBB::tbb embree $<BUILD_INTERFACE:Eigen3::Eigen>
  $<BUILD_INTERFACE:octex_warnings>)

# octex_subdiv: subdivision surfaces (DESIGN.md §9), the one OpenSubdiv user, in a target of its
# own so that octex_core does not depend on OpenSubdiv.
file(GLOB OCTEX_SUBDIV_SOURCES CONFIGURE_DEPENDS src/subdiv/*.cpp)
add_library(octex_subdiv ${OCTEX_SUBDIV_SOURCES})
add_library(octex::subdiv ALIAS octex_subdiv)
set_target_properties(octex_subdiv PROPERTIES EXPORT_NAME subdiv OUTPUT_NAME octex_subdiv)
target_link_libraries(octex_subdiv PUBLIC octex_core PRIVATE OpenSubdiv::osdCPU $<BUILD_INTERFACE:octex_warnings>)
