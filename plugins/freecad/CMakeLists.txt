# freecad_addon: package the add-on, install it into a scratch FREECAD_USER_HOME/Mod, mesh the
# clouds with lot_freecad.triangulate in freecadcmd, check with FreeCAD's mesh checks, save and
# reopen an FCStd. Entered from plugins/python (which sets LOT_PLUGIN_*).
find_program(LOT_FREECADCMD freecadcmd)
if(NOT LOT_FREECADCMD)
  message(WARNING "freecadcmd not found: the freecad_addon test will fail "
                  "(plugins/install-deps-blender-freecad.sh installs it)")
endif()
add_test(NAME freecad_addon
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh" "${CMAKE_CURRENT_BINARY_DIR}/work"
                 ${LOT_PLUGIN_CLOUDS})
set_tests_properties(freecad_addon PROPERTIES TIMEOUT 900 LABELS plugins
  ENVIRONMENT "${LOT_PLUGIN_TEST_ENV}"
  PASS_REGULAR_EXPRESSION "freecad test: [0-9]+ passed, 0 failed"
  FAIL_REGULAR_EXPRESSION "freecad test: FAIL")

# freecad_addon_gui: the full FreeCAD under Xvfb: workbench, command, task panel, undo.
add_test(NAME freecad_addon_gui
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh" "${CMAKE_CURRENT_BINARY_DIR}/work-gui"
                 --gui ${LOT_PLUGIN_CLOUDS})
set_tests_properties(freecad_addon_gui PROPERTIES TIMEOUT 900 LABELS plugins
  ENVIRONMENT "${LOT_PLUGIN_TEST_ENV}"
  PASS_REGULAR_EXPRESSION "freecad gui test: [0-9]+ passed, 0 failed"
  FAIL_REGULAR_EXPRESSION "freecad test: FAIL")
