# The tests of the ctypes binding and of the add-ons built on it (Blender, FreeCAD), against the
# liblot.so this build makes. Entered from the root CMakeLists.txt; tests only.
if(NOT LOT_BUILD_TESTS)
  return()
endif()

find_program(LOT_PYTHON3 python3 REQUIRED)
set(LOT_PLUGIN_LIBRARY "${LOT_LIB_DIR}/liblot.so")
# The reference face counts come from the lot command line. Empty: run_test.sh takes
# $CARGO_TARGET_DIR/release/lot (which `cargo test --release` leaves there) or builds it.
set(LOT_CLI "" CACHE FILEPATH "lot command line for the add-on tests' reference counts")
set(LOT_PLUGIN_TEST_ENV
    "LOT_LIBRARY=${LOT_PLUGIN_LIBRARY}"
    "CARGO_TARGET_DIR=${LOT_CARGO_TARGET_DIR}"
    "LOT_CARGO=${CARGO}")
if(LOT_CLI)
  list(APPEND LOT_PLUGIN_TEST_ENV "LOT_CLI=${LOT_CLI}")
endif()

# Two clouds per host: the committed kitten (closed, genus 1; also the rendered one) and an open
# scan with duplicates and holes, Beethoven from LOT_DATA_DIR, else the committed bunny sample.
set(LOT_PLUGIN_CLOUDS "${PROJECT_SOURCE_DIR}/tests/data/kitten.ply")
if(EXISTS "${LOT_DATA_DIR}/paper_beethoven_2655.ply")
  list(APPEND LOT_PLUGIN_CLOUDS "${LOT_DATA_DIR}/paper_beethoven_2655.ply")
else()
  list(APPEND LOT_PLUGIN_CLOUDS "${PROJECT_SOURCE_DIR}/tests/data/bun0.ply")
endif()

add_test(NAME python_binding
         COMMAND ${LOT_PYTHON3} "${CMAKE_CURRENT_SOURCE_DIR}/test_lot.py")
set_tests_properties(python_binding PROPERTIES TIMEOUT 300 LABELS plugins
  ENVIRONMENT "LOT_LIBRARY=${LOT_PLUGIN_LIBRARY};LOT_TEST_CLOUD=${PROJECT_SOURCE_DIR}/tests/data/kitten.ply")

add_subdirectory(../blender "${CMAKE_CURRENT_BINARY_DIR}/../blender")
add_subdirectory(../freecad "${CMAKE_CURRENT_BINARY_DIR}/../freecad")
