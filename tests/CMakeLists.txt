include(Catch)

file(GLOB SIGCL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(sigcl_tests ${SIGCL_TEST_SOURCES})
target_link_libraries(sigcl_tests PRIVATE sigcl_engine Catch2::Catch2)
target_compile_definitions(sigcl_tests PRIVATE
  SIGCL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SIGCL_CLI="$<TARGET_FILE:sigcl>")
add_dependencies(sigcl_tests sigcl)

# One ctest entry per Catch2 test case, so failures are reported by name and ctest -j spreads them.
catch_discover_tests(sigcl_tests)

# sigcl render and the glTF export (tests/test_render.cpp), and the checks of its outputs in real
# clients: ffprobe, headless Chromium and Blender (tests/render/).
target_link_libraries(sigcl_tests PRIVATE sigcl_render)
target_include_directories(sigcl_tests SYSTEM PRIVATE ${SIGCL_TINYGLTF_INCLUDE})
add_subdirectory(render)
