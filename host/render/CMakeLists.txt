# sigcl_render: drawing motions with cairo, encoding video with the ffmpeg program (spawned, so
# there is no link to libav*), the three.js viewer page. Used by `sigcl render` and the tests.
pkg_check_modules(SIGCL_RENDER_DEPS REQUIRED IMPORTED_TARGET cairo fontconfig)
file(GLOB SIGCL_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sigcl_render STATIC ${SIGCL_RENDER_SOURCES})
target_link_libraries(sigcl_render PUBLIC sigcl_engine PkgConfig::SIGCL_RENDER_DEPS)
