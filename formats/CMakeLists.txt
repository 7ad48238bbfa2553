# octex: the library other programs link (octex::octex). Every byte on disk lives here:
# the .oct/.octr readers and writers next to their specs, glTF and image adapters.
# It links octex_core; octex_core never includes anything from here (DESIGN.md §10).
file(GLOB OCTEX_FORMAT_SOURCES CONFIGURE_DEPENDS */*.cpp)
add_library(octex ${OCTEX_FORMAT_SOURCES})
add_library(octex::octex ALIAS octex)
set_target_properties(octex PROPERTIES EXPORT_NAME octex)
target_include_directories(octex PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(octex
  PUBLIC octex_core
  PRIVATE octex_subdiv tinyobjloader::tinyobjloader
  PRIVATE zstd::libzstd_shared PkgConfig::XXHASH nlohmann_json::nlohmann_json
          TinyGLTF::TinyGLTF OpenImageIO::OpenImageIO TBB::tbb $<BUILD_INTERFACE:octex_warnings>)
