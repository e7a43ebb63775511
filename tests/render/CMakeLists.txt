# What `sigcl render` and `generate --bvh --gltf` write, opened by the programs users open them
# with. One fixture generates the demo on the tiny model and renders it; each check reads it.
set(SIGCL_RENDER_OUT ${CMAKE_BINARY_DIR}/render-check)
set(SIGCL_RENDER_DIR ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME render.outputs
  COMMAND bash ${SIGCL_RENDER_DIR}/make_outputs.sh $<TARGET_FILE:sigcl> ${CMAKE_SOURCE_DIR}
          ${SIGCL_RENDER_OUT})
set_tests_properties(render.outputs PROPERTIES FIXTURES_SETUP sigcl_render_outputs)
# The checks read files and run no code of ours: in the normal build only (the sanitizer build
# runs render.outputs, which is where its checks apply).
if(NOT SIGCL_SANITIZE)
  add_test(NAME render.video
    COMMAND /usr/bin/python3 ${SIGCL_RENDER_DIR}/check_outputs.py video ${SIGCL_RENDER_OUT})
  add_test(NAME render.chromium
    COMMAND /usr/bin/python3 ${SIGCL_RENDER_DIR}/check_outputs.py html ${SIGCL_RENDER_OUT})
  add_test(NAME render.blender
    COMMAND blender -b --factory-startup --python-exit-code 1
            --python ${SIGCL_RENDER_DIR}/blender_import.py
            -- ${SIGCL_RENDER_OUT}/demo.bvh ${SIGCL_RENDER_OUT}/demo.glb ${SIGCL_RENDER_OUT}/demo.json)
  set_tests_properties(render.video render.chromium render.blender PROPERTIES
    FIXTURES_REQUIRED sigcl_render_outputs TIMEOUT 180)
  # Blender's own messages do not fail a run; only the script's checks (exit code) do.
  set_tests_properties(render.blender PROPERTIES FAIL_REGULAR_EXPRESSION "blender_import: FAIL")
endif()
