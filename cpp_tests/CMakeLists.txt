# The OpenMesh harness: every cloud of LOT_DATA_DIR (and generated ones) triangulated through the
# C ABI and rebuilt in an OpenMesh TriMesh. Part of the root build (needs lot::lot).

# Debian's libopenmesh-dev installs no version file: ask for none.
find_package(OpenMesh REQUIRED CONFIG)

add_executable(lot_harness harness.cpp ply.hpp)
target_compile_features(lot_harness PRIVATE cxx_std_17)
set_target_properties(lot_harness PROPERTIES CXX_EXTENSIONS OFF)
# -Wno-maybe-uninitialized: GCC 12 flags OpenMesh's own PropertyT::push_back (a false positive in
# /usr/include, not in our code).
target_compile_options(lot_harness PRIVATE -Wall -Wextra -Wno-maybe-uninitialized)
target_link_libraries(lot_harness PRIVATE lot::lot OpenMeshCore Threads::Threads)

# The clouds: LOT_DATA_DIR (../shared/data beside the clone), else the small committed ones.
set(_clouds "")
if(IS_DIRECTORY "${LOT_DATA_DIR}")
  file(GLOB _clouds "${LOT_DATA_DIR}/*.ply")
endif()
if(NOT _clouds)
  message(WARNING
    "\n*** ${LOT_DATA_DIR} is absent or empty: the big test clouds are SKIPPED. ***\n"
    "*** Only the committed clouds under tests/data/ and the generated ones are judged. ***\n")
  file(GLOB _clouds "${PROJECT_SOURCE_DIR}/tests/data/*.ply")
endif()
list(FILTER _clouds EXCLUDE REGEX "_gt\\.ply$")
list(SORT _clouds)

set(_small_clouds "")
foreach(cloud IN LISTS _clouds)
  get_filename_component(name "${cloud}" NAME_WE)
  add_test(NAME openmesh_${name} COMMAND lot_harness cloud "${cloud}")
  set_tests_properties(openmesh_${name} PROPERTIES TIMEOUT 3000 LABELS openmesh)
  file(SIZE "${cloud}" _size)
  if(_size LESS 200000)
    list(APPEND _small_clouds "${cloud}")
  endif()
endforeach()
list(LENGTH _clouds _n_clouds)
message(STATUS "lot: the OpenMesh harness judges ${_n_clouds} clouds from ${LOT_DATA_DIR}")

add_test(NAME openmesh_generated COMMAND lot_harness generated)
add_test(NAME abi_cancel COMMAND lot_harness cancel)
add_test(NAME abi_progress COMMAND lot_harness progress)
add_test(NAME abi_errors COMMAND lot_harness errors)
add_test(NAME abi_threads COMMAND lot_harness threads ${_small_clouds})
set_tests_properties(openmesh_generated abi_cancel abi_progress abi_errors abi_threads
                     PROPERTIES TIMEOUT 1200 LABELS openmesh)
