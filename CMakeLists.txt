# Builds the bondgran styles against Debian's LAMMPS (29 Sep 2021 Update 2):
#   build/libbondgran.so   styles + bondgran_register(), loaded by the Python package
#   build/lmp_bondgran     launcher with the same command line as lmp
# liblammps-dev lacks most headers (and LAMMPS's bundled {fmt}); they are taken from the matching
# Debian source package by scripts/fetch_lammps_headers.sh into .cache/ (not in git).
cmake_minimum_required(VERSION 3.16)
project(bondgran LANGUAGES CXX)

# C++17 for std::to_chars, which formats the dumps' doubles (bondgran_dump_chunks.h)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(MPI REQUIRED COMPONENTS CXX)
find_library(LAMMPS_LIBRARY NAMES lammps REQUIRED)

set(LAMMPS_HEADERS "${CMAKE_SOURCE_DIR}/.cache/lammps-headers" CACHE PATH
    "folder whose src/ holds the headers of the installed LAMMPS version")
if(NOT EXISTS "${LAMMPS_HEADERS}/src/fmt/format.h")
  message(STATUS "Fetching LAMMPS headers into ${LAMMPS_HEADERS}")
  execute_process(COMMAND "${CMAKE_SOURCE_DIR}/scripts/fetch_lammps_headers.sh" "${LAMMPS_HEADERS}"
                  RESULT_VARIABLE fetch_result)
  if(NOT fetch_result EQUAL 0)
    message(FATAL_ERROR "could not fetch the LAMMPS headers (see above); run scripts/setup.sh")
  endif()
endif()

add_library(bondgran SHARED
  lammps_src/bond_bondgran.cpp
  lammps_src/bond_bondgran_base.cpp
  lammps_src/bond_bondgran_parallel.cpp
  lammps_src/bondgran_cells.cpp
  lammps_src/bondgran_contacts.cpp
  lammps_src/bondgran_create.cpp
  lammps_src/bondgran_pack.cpp
  lammps_src/bondgran_packing.cpp
  lammps_src/bondgran_data_file.cpp
  lammps_src/bondgran_store.cpp
  lammps_src/bondgran_util.cpp
  lammps_src/bondgran_wall_motion.cpp
  lammps_src/compute_bondgran_balance.cpp
  lammps_src/compute_bondgran_bond_local.cpp
  lammps_src/compute_bondgran_bonds_atom.cpp
  lammps_src/compute_bondgran_dt.cpp
  lammps_src/compute_bondgran_strain.cpp
  lammps_src/dump_bondgran_custom.cpp
  lammps_src/dump_bondgran_local.cpp
  lammps_src/fix_bondgran_breaks.cpp
  lammps_src/fix_bondgran_damping.cpp
  lammps_src/fix_bondgran_history.cpp
  lammps_src/fix_bondgran_orientation.cpp
  lammps_src/fix_bondgran_reference.cpp
  lammps_src/fix_bondgran_timestep.cpp
  lammps_src/fix_wall_bondgran.cpp
  lammps_src/pair_bondgran_contact.cpp
  lammps_src/pair_bondgran_friction.cpp
  lammps_src/register.cpp)
# the same compile-time flags as Debian's build ("lmp -h"), so class layouts match
target_compile_definitions(bondgran PUBLIC LAMMPS_SMALLBIG LAMMPS_GZIP LAMMPS_PNG LAMMPS_JPEG)
target_include_directories(bondgran PUBLIC lammps_src "${LAMMPS_HEADERS}/src")
# -fno-math-errno: sqrt() compiles to one instruction (nothing here reads errno)
target_compile_options(bondgran PRIVATE -Wall -Wextra -Wno-unused-parameter -fno-math-errno)
target_link_libraries(bondgran PUBLIC ${LAMMPS_LIBRARY} MPI::MPI_CXX)

# A second contact law in the central contact style's template, registered beside the styles by
# the tests (tests/cpp/): that a law is added without touching the first
add_library(bondgran_testlaws SHARED tests/cpp/pair_bondgran_hertz.cpp)
target_compile_options(bondgran_testlaws PRIVATE -Wall -Wextra -Wno-unused-parameter)
target_link_libraries(bondgran_testlaws PRIVATE bondgran)

add_executable(lmp_bondgran lammps_src/main.cpp)
target_link_libraries(lmp_bondgran PRIVATE bondgran)
set_target_properties(lmp_bondgran PROPERTIES BUILD_RPATH "${CMAKE_BINARY_DIR}")

# The styles as a plugin of a current LAMMPS (2022 or later, with the PLUGIN package), built against
# its source tree and build folder (for the headers it generates): scripts/build_current_lammps.sh
# sets both. libbondgran_plugin.so links no LAMMPS library: the lmp that loads it has the symbols.
set(BONDGRAN_LAMMPS_SOURCE "" CACHE PATH "a LAMMPS source tree (its src/) to build the plugin for")
set(BONDGRAN_LAMMPS_BUILD "" CACHE PATH "that tree's CMake build folder")
if(BONDGRAN_LAMMPS_SOURCE)
  file(GLOB bondgran_sources lammps_src/*.cpp)
  list(REMOVE_ITEM bondgran_sources "${CMAKE_SOURCE_DIR}/lammps_src/main.cpp"
       "${CMAKE_SOURCE_DIR}/lammps_src/register.cpp")
  add_library(bondgran_plugin MODULE ${bondgran_sources})
  set_target_properties(bondgran_plugin PROPERTIES CXX_STANDARD 17 PREFIX "lib")
  target_compile_definitions(bondgran_plugin PRIVATE LAMMPS_SMALLBIG)
  target_include_directories(bondgran_plugin PRIVATE lammps_src "${BONDGRAN_LAMMPS_SOURCE}/src"
                             "${BONDGRAN_LAMMPS_BUILD}/styles" "${BONDGRAN_LAMMPS_BUILD}")
  target_compile_options(bondgran_plugin PRIVATE -Wall -Wextra -Wno-unused-parameter
                         -fno-math-errno -DOMPI_SKIP_MPICXX=1)
  target_link_libraries(bondgran_plugin PRIVATE MPI::MPI_CXX)
endif()
