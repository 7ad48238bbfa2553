# The command-line tools: one thin main per executable over the octex library,
# sharing the conventions of DESIGN.md §11 from cli/common.
file(GLOB OCTEX_CLI_COMMON_SOURCES CONFIGURE_DEPENDS common/*.cpp)
add_library(octex_cli STATIC ${OCTEX_CLI_COMMON_SOURCES})
target_include_directories(octex_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common/include)
target_link_libraries(octex_cli PUBLIC octex octex_subdiv CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb octex_warnings)

# Every cli/<tool>/main.cpp is a tool named <tool>.
file(GLOB OCTEX_TOOL_MAINS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/main.cpp)
set(OCTEX_TOOLS "")
foreach(main ${OCTEX_TOOL_MAINS})
  get_filename_component(dir ${main} DIRECTORY)
  get_filename_component(tool ${dir} NAME)
  add_executable(${tool} ${main})
  target_link_libraries(${tool} PRIVATE octex_cli octex_warnings)
  set_target_properties(${tool} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  list(APPEND OCTEX_TOOLS ${tool})
endforeach()
set(OCTEX_TOOLS ${OCTEX_TOOLS} PARENT_SCOPE)
