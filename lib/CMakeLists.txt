# octex_core: the octree and its algorithms. Pure C++: no file formats, no CLI (DESIGN.md §10).
configure_file(include/octex/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/octex/version.h @ONLY)
file(GLOB OCTEX_CORE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(octex_core ${OCTEX_CORE_SOURCES})
add_library(octex::core ALIAS octex_core)
set_target_properties(octex_core PROPERTIES EXPORT_NAME core OUTPUT_NAME octex_core)
target_include_directories(octex_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(octex_core PRIVATE Imath::Imath TBB::tbb embree $<BUILD_INTERFACE:octex_warnings>)
