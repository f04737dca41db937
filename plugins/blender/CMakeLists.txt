# blender_addon: package the add-on, install it into a scratch BLENDER_USER_SCRIPTS, mesh the
# clouds with bpy.ops.mesh.lot_triangulate in `blender -b`, check with bmesh, render with Cycles.
# Entered from plugins/python (which sets LOT_PLUGIN_*).
find_program(LOT_BLENDER blender)
if(NOT LOT_BLENDER)
  message(WARNING "blender not found: the blender_addon test will fail "
                  "(plugins/install-deps-blender-freecad.sh installs it)")
endif()
add_test(NAME blender_addon
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh" "${CMAKE_CURRENT_BINARY_DIR}/work"
                 --render "${CMAKE_CURRENT_BINARY_DIR}/blender_kitten.png" ${LOT_PLUGIN_CLOUDS})
set_tests_properties(blender_addon PROPERTIES TIMEOUT 900 LABELS plugins
  ENVIRONMENT "${LOT_PLUGIN_TEST_ENV}"
  PASS_REGULAR_EXPRESSION "blender test: [0-9]+ passed, 0 failed"
  FAIL_REGULAR_EXPRESSION "blender test: FAIL")
