# lot: builds the Rust library with cargo, the C/C++ tests, and installs liblot.so (with a
# SONAME), liblot.a, lot.h, lot.hpp, lot.pc and the CMake package lot::lot.
#
#   cmake -S . -B build && cmake --build build && ctest --test-dir build
#   cmake --install build --prefix /usr/local
#
# scripts/test-cmake.sh does all of it, installing the tools it needs.

cmake_minimum_required(VERSION 3.18)

# The version comes from Cargo.toml, the one place it is written.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml" _lot_version_line
     REGEX "^version = \"[0-9]+\\.[0-9]+\\.[0-9]+\"" LIMIT_COUNT 1)
string(REGEX REPLACE "^version = \"([0-9]+\\.[0-9]+\\.[0-9]+)\".*" "\\1" LOT_CRATE_VERSION "${_lot_version_line}")
if(NOT LOT_CRATE_VERSION MATCHES "^[0-9]+\\.[0-9]+\\.[0-9]+$")
  message(FATAL_ERROR "cannot read the package version from Cargo.toml")
endif()

# CXX must be enabled before find_package(OpenMesh): its config lives in the multiarch folder.
project(lot VERSION ${LOT_CRATE_VERSION} DESCRIPTION "Local optimum triangulation" LANGUAGES C CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(LOT_BUILD_TESTS "Build the C and C++ tests (needs libopenmesh-dev)" ON)
set(LOT_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder of test clouds (*.ply) for the OpenMesh harness")

find_package(Threads REQUIRED)
find_program(CARGO cargo HINTS "$ENV{HOME}/.cargo/bin" REQUIRED)

# ---------------------------------------------------------------------------------------------
# The Rust library, built by cargo (release). CARGO_TARGET_DIR is honoured; otherwise cargo
# builds under this build folder.
if(DEFINED ENV{CARGO_TARGET_DIR} AND NOT "$ENV{CARGO_TARGET_DIR}" STREQUAL "")
  set(LOT_CARGO_TARGET_DIR "$ENV{CARGO_TARGET_DIR}")
else()
  set(LOT_CARGO_TARGET_DIR "${CMAKE_CURRENT_BINARY_DIR}/cargo-target")
endif()
set(LOT_SOVERSION ${PROJECT_VERSION_MAJOR})
set(LOT_SONAME "liblot.so.${LOT_SOVERSION}")
set(LOT_REALNAME "liblot.so.${PROJECT_VERSION}")
set(LOT_LIB_DIR "${CMAKE_CURRENT_BINARY_DIR}/lib")
set(_cargo_out "${LOT_CARGO_TARGET_DIR}/release")

add_custom_target(lot_cargo ALL
  # `cargo rustc` passes the SONAME to the final link of this crate only.
  COMMAND ${CMAKE_COMMAND} -E env "CARGO_TARGET_DIR=${LOT_CARGO_TARGET_DIR}"
          ${CARGO} rustc --release --lib --manifest-path "${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml"
          -- -C "link-arg=-Wl,-soname,${LOT_SONAME}"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${LOT_LIB_DIR}"
  COMMAND ${CMAKE_COMMAND} -E copy_if_different "${_cargo_out}/liblot.so" "${LOT_LIB_DIR}/${LOT_REALNAME}"
  COMMAND ${CMAKE_COMMAND} -E create_symlink "${LOT_REALNAME}" "${LOT_LIB_DIR}/${LOT_SONAME}"
  COMMAND ${CMAKE_COMMAND} -E create_symlink "${LOT_SONAME}" "${LOT_LIB_DIR}/liblot.so"
  COMMAND ${CMAKE_COMMAND} -E copy_if_different "${_cargo_out}/liblot.a" "${LOT_LIB_DIR}/liblot.a"
  BYPRODUCTS "${LOT_LIB_DIR}/${LOT_REALNAME}" "${LOT_LIB_DIR}/${LOT_SONAME}" "${LOT_LIB_DIR}/liblot.so"
             "${LOT_LIB_DIR}/liblot.a"
  WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
  USES_TERMINAL
  COMMENT "cargo: building liblot (release)")

# What a Rust static library needs from the system (`cargo rustc -- --print native-static-libs`
# on linux-gnu: gcc_s, util, rt, pthread, m, dl, c; the C runtime brings the rest).
set(LOT_STATIC_SYSTEM_LIBS Threads::Threads ${CMAKE_DL_LIBS} m)

add_library(lot_shared SHARED IMPORTED GLOBAL)
set_target_properties(lot_shared PROPERTIES
  IMPORTED_LOCATION "${LOT_LIB_DIR}/${LOT_REALNAME}"
  IMPORTED_SONAME "${LOT_SONAME}"
  INTERFACE_INCLUDE_DIRECTORIES "${CMAKE_CURRENT_SOURCE_DIR}/include")
add_dependencies(lot_shared lot_cargo)
add_library(lot::lot ALIAS lot_shared)

add_library(lot_static STATIC IMPORTED GLOBAL)
set_target_properties(lot_static PROPERTIES
  IMPORTED_LOCATION "${LOT_LIB_DIR}/liblot.a"
  INTERFACE_INCLUDE_DIRECTORIES "${CMAKE_CURRENT_SOURCE_DIR}/include"
  INTERFACE_LINK_LIBRARIES "${LOT_STATIC_SYSTEM_LIBS}")
add_dependencies(lot_static lot_cargo)
add_library(lot::lot_static ALIAS lot_static)

# ---------------------------------------------------------------------------------------------
# Install: the libraries, the headers, lot.pc and the CMake package.
install(FILES "${LOT_LIB_DIR}/${LOT_REALNAME}" DESTINATION ${CMAKE_INSTALL_LIBDIR}
        PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
install(FILES "${LOT_LIB_DIR}/${LOT_SONAME}" "${LOT_LIB_DIR}/liblot.so" "${LOT_LIB_DIR}/liblot.a"
        DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES include/lot.h include/lot.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# lot.pc locates the prefix from its own folder, so the installed tree can be moved.
file(RELATIVE_PATH LOT_PC_PREFIX_FROM_PCDIR "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
string(REGEX REPLACE "/$" "" LOT_PC_PREFIX_FROM_PCDIR "${LOT_PC_PREFIX_FROM_PCDIR}")
configure_file(cmake/lot.pc.in "${CMAKE_CURRENT_BINARY_DIR}/lot.pc" @ONLY)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/lot.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

set(LOT_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/lot")
configure_package_config_file(cmake/lotConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/lotConfig.cmake"
  INSTALL_DESTINATION "${LOT_CMAKE_DIR}"
  PATH_VARS CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_INCLUDEDIR)
# 0.x: every minor release may break the ABI, so 0.1 only satisfies requests for 0.1.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(_lot_compat SameMinorVersion)
else()
  set(_lot_compat SameMajorVersion)
endif()
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/lotConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY ${_lot_compat})
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/lotConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/lotConfigVersion.cmake"
        DESTINATION "${LOT_CMAKE_DIR}")

# ---------------------------------------------------------------------------------------------
if(LOT_BUILD_TESTS)
  enable_testing()
  set(LOT_C_WARNINGS -Wall -Wextra -Werror -pedantic)

  # The plain C99 program, against the shared and the static library.
  add_executable(lot_c_test tests/c/lot_c_test.c)
  add_executable(lot_c_test_static tests/c/lot_c_test.c)
  target_link_libraries(lot_c_test PRIVATE lot::lot)
  target_link_libraries(lot_c_test_static PRIVATE lot::lot_static)
  foreach(t lot_c_test lot_c_test_static)
    set_target_properties(${t} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
    target_compile_options(${t} PRIVATE ${LOT_C_WARNINGS})
    target_link_libraries(${t} PRIVATE m)
  endforeach()
  add_test(NAME c_abi COMMAND lot_c_test)
  add_test(NAME c_abi_static COMMAND lot_c_test_static)

  find_program(VALGRIND valgrind)
  if(VALGRIND)
    add_test(NAME c_abi_valgrind
             COMMAND ${VALGRIND} --tool=memcheck --error-exitcode=99 --leak-check=full
                     --show-leak-kinds=definite,indirect,possible
                     --errors-for-leak-kinds=definite,indirect,possible
                     "--suppressions=${CMAKE_CURRENT_SOURCE_DIR}/cpp_tests/valgrind.supp"
                     $<TARGET_FILE:lot_c_test>)
    set_tests_properties(c_abi_valgrind PROPERTIES TIMEOUT 900
      FAIL_REGULAR_EXPRESSION "ERROR SUMMARY: [1-9]|definitely lost: [1-9]|indirectly lost: [1-9]|possibly lost: [1-9]"
      PASS_REGULAR_EXPRESSION "ERROR SUMMARY: 0 errors")
  else()
    message(WARNING "valgrind not found: the c_abi_valgrind test will fail (apt-get install valgrind)")
    add_test(NAME c_abi_valgrind COMMAND ${CMAKE_COMMAND} -E false)
  endif()

  # The README examples compile as written and run.
  add_executable(readme_example_c examples/readme_example.c)
  set_target_properties(readme_example_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(readme_example_c PRIVATE ${LOT_C_WARNINGS})
  target_link_libraries(readme_example_c PRIVATE lot::lot)
  add_executable(readme_example_cpp examples/readme_example.cpp)
  target_compile_features(readme_example_cpp PRIVATE cxx_std_17)
  target_compile_options(readme_example_cpp PRIVATE -Wall -Wextra -Werror -pedantic)
  target_link_libraries(readme_example_cpp PRIVATE lot::lot)
  add_test(NAME readme_example_c COMMAND readme_example_c)
  add_test(NAME readme_example_cpp COMMAND readme_example_cpp)
  set_tests_properties(readme_example_c readme_example_cpp PROPERTIES PASS_REGULAR_EXPRESSION "162 triangles")

  # The OpenMesh harness.
  add_subdirectory(cpp_tests)

  # A consumer project outside the tree, built against the installed prefix with
  # find_package(lot) and with pkg-config.
  add_test(NAME consumer_installed
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/scripts/ctest-consumer.sh"
                   "${CMAKE_CURRENT_BINARY_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/examples/consumer"
                   "${CMAKE_CURRENT_BINARY_DIR}/consumer-test")
  set_tests_properties(consumer_installed PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "consumer: all passed")
endif()
add_subdirectory(plugins/python)  # the ctypes binding and the Blender/FreeCAD add-ons: tests only, under LOT_BUILD_TESTS
add_subdirectory(plugins/meshlab)  # the MeshLab 2020.09 plugin; guarded inside by LOT_BUILD_MESHLAB_PLUGIN (AUTO: skips loudly without install-deps.sh)
