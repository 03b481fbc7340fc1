# Every .c under src/ is part of the library (one module a file pair, in folders by job).
file(GLOB_RECURSE SPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
list(APPEND SPH_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/default_scene.c)

set(SPH_DEFAULT_SCENE ${PROJECT_SOURCE_DIR}/drivers/scenes/dam_break_3d.yaml)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/default_scene.c
  COMMAND ${CMAKE_COMMAND} -DINPUT=${SPH_DEFAULT_SCENE} -DINPUT_NAME=dam_break_3d.yaml
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/default_scene.c -DSYMBOL=scene_default_yaml
          -P ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${SPH_DEFAULT_SCENE} ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
  COMMENT "Embedding the default scene")

# One object library, two products: the shared libsph that is installed, and a static copy
# the tests link so they can reach internal modules through lib/src headers.
add_library(sph_objects OBJECT ${SPH_SOURCES})
target_include_directories(sph_objects PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_compile_options(sph_objects PRIVATE ${SPH_C_FLAGS})
target_compile_definitions(sph_objects PRIVATE _POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
# HDF5's headers for io.c (and comm.c in the parallel build); the library is linked below.
target_link_libraries(sph_objects PRIVATE sph::hdf5)
if(SPH_HDF5_PARALLEL)
  target_compile_definitions(sph_objects PRIVATE SPH_HDF5_PARALLEL=1)
endif()
# xxHash (the snapshot seal, io/digest.c) is used header-only (XXH_INLINE_ALL): its header
# is needed to build, no library to link. Debian: libxxhash-dev; elsewhere point
# XXHASH_INCLUDE_DIR at a directory holding xxhash.h (0.8 or newer).
find_path(XXHASH_INCLUDE_DIR xxhash.h)
if(NOT XXHASH_INCLUDE_DIR)
  message(FATAL_ERROR "xxhash.h not found (Debian: libxxhash-dev; or -DXXHASH_INCLUDE_DIR=DIR)")
endif()
target_include_directories(sph_objects PRIVATE ${XXHASH_INCLUDE_DIR})
target_link_libraries(sph_objects PUBLIC PkgConfig::YAML GSL::gsl PkgConfig::ADMESH)
set(SPH_PRIVATE_LIBS sph::hdf5 GSL::gsl PkgConfig::YAML PkgConfig::ADMESH m)
if(SPH_WITH_OPENMP)
  target_link_libraries(sph_objects PUBLIC OpenMP::OpenMP_C)
  list(APPEND SPH_PRIVATE_LIBS OpenMP::OpenMP_C)
endif()
if(SPH_HAVE_MPI)
  target_compile_definitions(sph_objects PRIVATE SPH_HAVE_MPI=1)
  target_link_libraries(sph_objects PUBLIC MPI::MPI_C)
  list(APPEND SPH_PRIVATE_LIBS MPI::MPI_C)
endif()

add_library(sph SHARED $<TARGET_OBJECTS:sph_objects>)
target_link_libraries(sph PRIVATE ${SPH_PRIVATE_LIBS})
target_include_directories(sph PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(sph PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

add_library(sph_static STATIC $<TARGET_OBJECTS:sph_objects>)
target_link_libraries(sph_static PUBLIC ${SPH_PRIVATE_LIBS})
target_include_directories(sph_static PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src)

install(TARGETS sph EXPORT sphTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/sph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
