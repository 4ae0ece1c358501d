# The C++ half of carcase's kernel. Driven by build.rs through the `cmake` crate; the cxx
# bridge headers come in through CXXBRIDGE_INCLUDE.
cmake_minimum_required(VERSION 3.16)
project(carcase_kernel CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# CGAL's interval filters need IEEE rounding modes to be honoured.
add_compile_options(-frounding-math -O2)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)

find_package(CGAL 5.5 QUIET)
if(NOT CGAL_FOUND)
  message(FATAL_ERROR "CGAL 5.5 not found: install the Debian package libcgal-dev (scripts/setup.sh)")
endif()
find_path(GMP_INCLUDE gmp.h)
find_library(GMP_LIB gmp)
find_library(MPFR_LIB mpfr)
if(NOT GMP_LIB OR NOT GMP_INCLUDE)
  message(FATAL_ERROR "GMP not found: install the Debian package libgmp-dev (scripts/setup.sh)")
endif()
if(NOT MPFR_LIB)
  message(FATAL_ERROR "MPFR not found: install the Debian package libmpfr-dev (scripts/setup.sh)")
endif()
find_package(embree 3 CONFIG QUIET)
if(NOT embree_FOUND)
  message(FATAL_ERROR "Embree 3 not found: install the Debian package libembree-dev (scripts/setup.sh)")
endif()
find_package(OpenMesh CONFIG QUIET)  # CONFIG: CGAL ships a FindOpenMesh that fails here
if(NOT OpenMesh_FOUND)
  message(FATAL_ERROR "OpenMesh not found: install the Debian package libopenmesh-dev (scripts/setup.sh)")
endif()

if(NOT CXXBRIDGE_INCLUDE)
  message(FATAL_ERROR "CXXBRIDGE_INCLUDE is not set: build through cargo (build.rs)")
endif()

# One translation unit per heavy CGAL concern, so an edit recompiles only its own file.
add_library(carcase_kernel STATIC
  predicates.cpp
  mesh_index.cpp
  openmesh_io.cpp
  baselines_afsr.cpp
  baselines_delaunay.cpp
  delaunay.cpp)
target_include_directories(carcase_kernel PRIVATE ${CXXBRIDGE_INCLUDE} ${GMP_INCLUDE})
target_compile_definitions(carcase_kernel PRIVATE CGAL_DISABLE_GMPXX=1 _USE_MATH_DEFINES)
target_link_libraries(carcase_kernel PRIVATE CGAL::CGAL embree OpenMeshCore)

install(TARGETS carcase_kernel ARCHIVE DESTINATION lib)
