# The MeshLab 2020.09 filter plugin "Surface Reconstruction: Local Optimum Triangulation"
# (libfilter_lot.so) and its headless tests. Added from the root CMakeLists.txt.
#
# LOT_BUILD_MESHLAB_PLUGIN: AUTO (the default) builds it when the MeshLab 2020.09 headers
# (plugins/meshlab/install-deps.sh puts them in a cache folder), Debian's libmeshlab-common.so
# and the Qt 5 development packages are found, and says SKIPPED loudly otherwise; ON makes a
# missing piece an error; OFF skips it.
#
#   cmake --install BUILD --component meshlab --prefix /usr   # into Debian's MeshLab

set(LOT_BUILD_MESHLAB_PLUGIN AUTO CACHE STRING "Build the MeshLab 2020.09 plugin: AUTO, ON or OFF")
set_property(CACHE LOT_BUILD_MESHLAB_PLUGIN PROPERTY STRINGS AUTO ON OFF)
if(LOT_BUILD_MESHLAB_PLUGIN STREQUAL "OFF")
  return()
endif()

# --- what the plugin is built against --------------------------------------------------------
set(_lot_meshlab_cache_dirs "")
foreach(_dir IN ITEMS "$ENV{LOT_MESHLAB_SRC_CACHE}" "$ENV{XDG_CACHE_HOME}/lot/meshlab-src"
                      "$ENV{HOME}/.cache/lot/meshlab-src")
  if(IS_DIRECTORY "${_dir}" AND NOT _dir MATCHES "^/lot/")
    file(GLOB _found LIST_DIRECTORIES true "${_dir}/meshlab-2020.09*")
    list(APPEND _lot_meshlab_cache_dirs ${_found})
  endif()
endforeach()
find_path(LOT_MESHLAB_SOURCE_DIR NAMES src/common/interfaces.h vcglib/vcg/complex/complex.h
  PATHS ${_lot_meshlab_cache_dirs} NO_DEFAULT_PATH
  DOC "Unpacked MeshLab 2020.09 source package (src/common and vcglib), see install-deps.sh")
set(LOT_MESHLAB_LIB_DIR "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/meshlab" CACHE PATH
    "Folder of Debian's libmeshlab-common.so and plugins/")
find_library(LOT_MESHLAB_COMMON_LIBRARY meshlab-common PATHS "${LOT_MESHLAB_LIB_DIR}" NO_DEFAULT_PATH)
find_package(Qt5 5.15 QUIET COMPONENTS Core Gui Widgets OpenGL Xml XmlPatterns)
find_package(GLEW QUIET)
find_package(Eigen3 QUIET NO_MODULE)

set(_lot_meshlab_missing "")
if(NOT LOT_MESHLAB_SOURCE_DIR)
  list(APPEND _lot_meshlab_missing "the MeshLab 2020.09 headers (LOT_MESHLAB_SOURCE_DIR)")
endif()
if(NOT LOT_MESHLAB_COMMON_LIBRARY)
  list(APPEND _lot_meshlab_missing "${LOT_MESHLAB_LIB_DIR}/libmeshlab-common.so (package meshlab)")
endif()
if(NOT Qt5_FOUND)
  list(APPEND _lot_meshlab_missing "Qt 5.15 (qtbase5-dev libqt5opengl5-dev libqt5xmlpatterns5-dev)")
endif()
if(NOT GLEW_FOUND)
  list(APPEND _lot_meshlab_missing "GLEW (libglew-dev)")
endif()
if(NOT Eigen3_FOUND)
  list(APPEND _lot_meshlab_missing "Eigen 3 (libeigen3-dev)")
endif()
if(_lot_meshlab_missing)
  string(REPLACE ";" ", " _lot_meshlab_missing "${_lot_meshlab_missing}")
  if(LOT_BUILD_MESHLAB_PLUGIN STREQUAL "ON")
    message(FATAL_ERROR "MeshLab plugin: missing ${_lot_meshlab_missing}; run plugins/meshlab/install-deps.sh")
  endif()
  message(WARNING "\n*** The MeshLab plugin and its tests are SKIPPED: missing ${_lot_meshlab_missing}. ***\n"
                  "*** Run plugins/meshlab/install-deps.sh to install them. ***\n")
  return()
endif()
message(STATUS "lot: MeshLab plugin against ${LOT_MESHLAB_SOURCE_DIR} and ${LOT_MESHLAB_COMMON_LIBRARY}")

# --- the plugin ------------------------------------------------------------------------------
add_library(filter_lot MODULE filter_lot.cpp filter_lot.h)
# As Debian built MeshLab 2020.09: g++ 12, -std=gnu++14, MESHLAB_SCALAR=float (the plugin ABI
# is MeshLab's C++ classes, so these must match).
set_target_properties(filter_lot PROPERTIES
  AUTOMOC ON CXX_STANDARD 14 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS ON
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
target_compile_definitions(filter_lot PRIVATE MESHLAB_SCALAR=float)
target_include_directories(filter_lot SYSTEM PRIVATE
  "${LOT_MESHLAB_SOURCE_DIR}/src" "${LOT_MESHLAB_SOURCE_DIR}/vcglib")
target_compile_options(filter_lot PRIVATE -Wall -Wextra)
# lot is linked statically (one self-contained file to drop into MeshLab's plugin folder), with
# its symbols kept inside the plugin; libmeshlab-common.so by name, as Debian's plugins do.
target_link_directories(filter_lot PRIVATE "${LOT_MESHLAB_LIB_DIR}")
target_link_libraries(filter_lot PRIVATE lot::lot_static meshlab-common
  Qt5::Core Qt5::Gui Qt5::Widgets Qt5::OpenGL Qt5::Xml Qt5::XmlPatterns GLEW::GLEW Eigen3::Eigen)
target_link_options(filter_lot PRIVATE "LINKER:--exclude-libs,ALL" "LINKER:--no-undefined" "LINKER:--as-needed")
install(TARGETS filter_lot LIBRARY DESTINATION "lib/${CMAKE_LIBRARY_ARCHITECTURE}/meshlab/plugins"
        COMPONENT meshlab EXCLUDE_FROM_ALL)

# --- a private MeshLab prefix for the tests and the screenshot --------------------------------
# MeshLab finds its plugins from its binary's location (bin/../lib/<arch>/meshlab/plugins) and
# has no option for it: copies of Debian's binaries in PREFIX/bin see only the plugins linked
# here (lot's, io_base for PLY).
set(LOT_MESHLAB_PREFIX "${CMAKE_CURRENT_BINARY_DIR}/prefix")
set(_prefix_lib "${LOT_MESHLAB_PREFIX}/lib/${CMAKE_LIBRARY_ARCHITECTURE}/meshlab")
file(MAKE_DIRECTORY "${LOT_MESHLAB_PREFIX}/bin" "${_prefix_lib}/plugins")
foreach(_exe meshlabserver meshlab)
  if(EXISTS "/usr/bin/${_exe}")
    file(COPY "/usr/bin/${_exe}" DESTINATION "${LOT_MESHLAB_PREFIX}/bin")
  endif()
endforeach()
file(CREATE_LINK "${LOT_MESHLAB_COMMON_LIBRARY}" "${_prefix_lib}/libmeshlab-common.so" SYMBOLIC)
file(CREATE_LINK "${LOT_MESHLAB_LIB_DIR}/plugins/libio_base.so" "${_prefix_lib}/plugins/libio_base.so" SYMBOLIC)
add_custom_command(TARGET filter_lot POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different "$<TARGET_FILE:filter_lot>" "${_prefix_lib}/plugins/"
  COMMENT "MeshLab plugin: into the private prefix ${LOT_MESHLAB_PREFIX}")

# --- tests -----------------------------------------------------------------------------------
if(NOT LOT_BUILD_TESTS)
  return()
endif()
find_package(OpenMesh REQUIRED CONFIG)
add_executable(lot_meshlab_check check/lot_meshlab_check.cpp)
target_compile_features(lot_meshlab_check PRIVATE cxx_std_17)
set_target_properties(lot_meshlab_check PROPERTIES CXX_EXTENSIONS OFF)
target_compile_options(lot_meshlab_check PRIVATE -Wall -Wextra -Wno-maybe-uninitialized)
target_link_libraries(lot_meshlab_check PRIVATE lot::lot OpenMeshCore)

# The `lot` CLI the plugin's meshes are compared with, built in a target folder of its own:
# `cargo build --bin` in the root build's folder would rebuild the library there without its
# SONAME flag, and the root build would then rebuild it back, every time.
set(LOT_MESHLAB_CLI_TARGET_DIR "${CMAKE_CURRENT_BINARY_DIR}/cargo-cli")
set(LOT_MESHLAB_CLI "${LOT_MESHLAB_CLI_TARGET_DIR}/release/lot")
add_custom_target(lot_meshlab_cli ALL
  COMMAND ${CMAKE_COMMAND} -E env "CARGO_TARGET_DIR=${LOT_MESHLAB_CLI_TARGET_DIR}"
          ${CARGO} build --release --bin lot --manifest-path "${PROJECT_SOURCE_DIR}/Cargo.toml"
  BYPRODUCTS "${LOT_MESHLAB_CLI}"
  USES_TERMINAL
  COMMENT "cargo: building the lot CLI for the MeshLab tests")
# the two cargo builds share nothing but the sources: one at a time on a small machine
add_dependencies(lot_meshlab_cli lot_cargo)

find_program(LOT_XVFB_RUN xvfb-run)
set(_mlx "${CMAKE_CURRENT_SOURCE_DIR}/lot.mlx")
set(_work "${CMAKE_CURRENT_BINARY_DIR}/test-output")
add_test(NAME meshlab_mlx_defaults COMMAND lot_meshlab_check mlx "${_mlx}")
set(_meshlab_tests "")
if(NOT LOT_XVFB_RUN OR NOT EXISTS "${LOT_MESHLAB_PREFIX}/bin/meshlabserver")
  message(WARNING "MeshLab plugin: xvfb-run or meshlabserver is missing: the meshlab_* tests fail "
                  "(run plugins/meshlab/install-deps.sh)")
  add_test(NAME meshlab_server_missing COMMAND ${CMAKE_COMMAND} -E false)
  return()
endif()
foreach(_cloud paper_ball_441 paper_beethoven_2655 cgal_kitten_5210 stanford_bunny_35947)
  string(REGEX REPLACE "^[a-z]+_([a-z]+)_.*" "\\1" _short "${_cloud}")
  add_test(NAME meshlab_${_short}
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/meshlab_cloud.sh" "${LOT_MESHLAB_PREFIX}"
                   $<TARGET_FILE:lot_meshlab_check> "${LOT_MESHLAB_CLI}" "${_mlx}"
                   "${LOT_DATA_DIR}/${_cloud}.ply" "${_work}")
  list(APPEND _meshlab_tests meshlab_${_short})
endforeach()
# "Denoise raw scans" on: the committed kitten (always there), against `lot --denoise`.
add_test(NAME meshlab_denoise
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/meshlab_cloud.sh" "${LOT_MESHLAB_PREFIX}"
                 $<TARGET_FILE:lot_meshlab_check> "${LOT_MESHLAB_CLI}" "${_mlx}"
                 "${PROJECT_SOURCE_DIR}/tests/data/kitten.ply" "${_work}" --denoise)
list(APPEND _meshlab_tests meshlab_denoise)
add_test(NAME meshlab_errors
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/meshlab_errors.sh" "${LOT_MESHLAB_PREFIX}"
                 $<TARGET_FILE:lot_meshlab_check> "${_mlx}" "${_work}/errors")
list(APPEND _meshlab_tests meshlab_errors)
set_tests_properties(${_meshlab_tests} meshlab_mlx_defaults PROPERTIES TIMEOUT 900 LABELS meshlab)
set_tests_properties(${_meshlab_tests} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED")
