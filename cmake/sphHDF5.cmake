# Chooses the HDF5 libsph links and provides it as the imported target sph::hdf5.
#
# Input: SPH_HAVE_MPI (MPI found by FindMPI) and the cache variable SPH_HDF5_FLAVOUR:
#   auto      parallel HDF5 with MPI, serial HDF5 without (the default)
#   parallel  a parallel HDF5 (needs MPI): all ranks write one snapshot collectively
#   serial    a serial HDF5, also with MPI (rank 0 then writes the gathered snapshot)
# Output: the target sph::hdf5, SPH_HDF5_PARALLEL (ON when the parallel I/O is compiled in).
#
# HDF5 is found with CMake's FindHDF5, so the usual hints work: HDF5_ROOT (variable or
# environment, as set by most HDF5 modules), HDF5_C_COMPILER_EXECUTABLE (h5pcc / h5cc),
# HDF5_PREFER_PARALLEL (default: ON when a parallel HDF5 is wanted). The result is checked:
# parallel or serial as wanted, and a parallel HDF5 built against the MPI FindMPI chose (an
# HDF5 needing another MPI library would crash at run time). When FindHDF5 finds nothing
# suitable, Debian's pkg-config names are the fallback: hdf5-openmpi or hdf5-mpich for the
# MPI found, hdf5-serial. (Debian's h5pcc and hdf5.pc are alternatives that point at
# whichever flavour has the highest priority or was chosen last, hence the check.)
set(SPH_HDF5_FLAVOUR auto CACHE STRING "HDF5 build to link: auto (parallel with MPI, serial without), parallel or serial")
set_property(CACHE SPH_HDF5_FLAVOUR PROPERTY STRINGS auto parallel serial)

if(SPH_HDF5_FLAVOUR STREQUAL "auto")
  set(_sph_want_parallel ${SPH_HAVE_MPI})
elseif(SPH_HDF5_FLAVOUR STREQUAL "parallel")
  if(NOT SPH_HAVE_MPI)
    message(FATAL_ERROR "SPH_HDF5_FLAVOUR=parallel needs MPI (SPH_WITH_MPI=ON and an MPI found)")
  endif()
  set(_sph_want_parallel ON)
elseif(SPH_HDF5_FLAVOUR STREQUAL "serial")
  set(_sph_want_parallel OFF)
else()
  message(FATAL_ERROR "SPH_HDF5_FLAVOUR='${SPH_HDF5_FLAVOUR}': use auto, parallel or serial")
endif()

# The MPI implementation, for Debian's pkg-config name of the matching HDF5.
set(_sph_mpi_flavour "")
if(SPH_HAVE_MPI)
  if("${MPI_C_LIBRARIES};${MPI_C_LIBRARY_VERSION_STRING}" MATCHES "mpich|MPICH")
    set(_sph_mpi_flavour mpich)
  elseif("${MPI_C_LIBRARIES};${MPI_C_LIBRARY_VERSION_STRING}" MATCHES "openmpi|Open MPI")
    set(_sph_mpi_flavour openmpi)
  endif()
endif()

# SONAMEs of the MPI libraries, and the MPI libraries a shared HDF5 library needs
# (objdump -p on ELF systems; without objdump the check is skipped).
function(_sph_elf_entries lib key out)
  set(result "")
  if(CMAKE_OBJDUMP AND EXISTS "${lib}" AND NOT lib MATCHES "\\.a$")
    execute_process(COMMAND ${CMAKE_OBJDUMP} -p "${lib}" OUTPUT_VARIABLE dump
                    ERROR_QUIET RESULT_VARIABLE rc)
    if(rc EQUAL 0)
      string(REGEX MATCHALL "${key}[ \t]+[^ \t\r\n]+" lines "${dump}")
      foreach(line IN LISTS lines)
        string(REGEX REPLACE "^${key}[ \t]+" "" name "${line}")
        list(APPEND result "${name}")
      endforeach()
    endif()
  endif()
  set(${out} "${result}" PARENT_SCOPE)
endfunction()

# Why the HDF5 FindHDF5 found does not fit (empty when it does).
function(_sph_hdf5_misfit out)
  set(why "")
  if(NOT HDF5_FOUND)
    set(why "FindHDF5 found no HDF5")
  elseif(_sph_want_parallel AND NOT HDF5_IS_PARALLEL)
    set(why "the HDF5 found is serial, a parallel one is wanted")
  elseif(NOT _sph_want_parallel AND HDF5_IS_PARALLEL AND NOT SPH_HAVE_MPI)
    set(why "the HDF5 found is parallel, the build has no MPI")
  elseif(NOT _sph_want_parallel AND HDF5_IS_PARALLEL AND SPH_HDF5_FLAVOUR STREQUAL "serial")
    set(why "the HDF5 found is parallel, SPH_HDF5_FLAVOUR=serial")
  elseif(HDF5_IS_PARALLEL AND SPH_HAVE_MPI)
    set(mpi_sonames "")
    foreach(lib IN LISTS MPI_C_LIBRARIES)
      _sph_elf_entries("${lib}" SONAME s)
      list(APPEND mpi_sonames ${s})
    endforeach()
    foreach(lib IN LISTS HDF5_C_LIBRARIES)
      get_filename_component(name "${lib}" NAME)
      if(name MATCHES "hdf5" AND NOT name MATCHES "hl")
        _sph_elf_entries("${lib}" NEEDED needed)
        foreach(n IN LISTS needed)
          if(n MATCHES "^libmpi" AND mpi_sonames AND NOT n IN_LIST mpi_sonames)
            set(why "${lib} needs ${n}, the MPI found is ${mpi_sonames} (${MPI_C_LIBRARIES})")
          endif()
        endforeach()
      endif()
    endforeach()
  endif()
  set(${out} "${why}" PARENT_SCOPE)
endfunction()

if(NOT DEFINED HDF5_PREFER_PARALLEL)
  set(HDF5_PREFER_PARALLEL ${_sph_want_parallel})
endif()
find_package(HDF5 COMPONENTS C)
_sph_hdf5_misfit(_sph_misfit)

add_library(sph::hdf5 INTERFACE IMPORTED)
if(NOT _sph_misfit)
  if(TARGET hdf5::hdf5)
    set_target_properties(sph::hdf5 PROPERTIES INTERFACE_LINK_LIBRARIES hdf5::hdf5)
  else()
    set_target_properties(sph::hdf5 PROPERTIES INTERFACE_LINK_LIBRARIES HDF5::HDF5)
  endif()
  set(_sph_hdf5_parallel ${HDF5_IS_PARALLEL})
  set(_sph_hdf5_libs ${HDF5_C_LIBRARIES})
  list(GET _sph_hdf5_libs 0 _sph_hdf5_lib)
  set(_sph_hdf5_what "FindHDF5 ${HDF5_VERSION}, ${_sph_hdf5_lib}")
else()
  # Debian's pkg-config names. HDF5_ROOT naming one of Debian's multiarch flavour folders
  # (/usr/lib/<triplet>/hdf5/<flavour>) picks that flavour.
  if(_sph_want_parallel)
    set(_sph_pc_flavour ${_sph_mpi_flavour})
  else()
    set(_sph_pc_flavour serial)
  endif()
  set(_sph_root "${HDF5_ROOT}")
  if(NOT _sph_root)
    set(_sph_root "$ENV{HDF5_ROOT}")
  endif()
  if(_sph_root MATCHES "/hdf5/(serial|openmpi|mpich)/?$")
    set(_sph_pc_flavour ${CMAKE_MATCH_1})
  endif()
  find_package(PkgConfig QUIET)
  if(_sph_pc_flavour AND PKG_CONFIG_FOUND)
    pkg_check_modules(SPH_HDF5 QUIET IMPORTED_TARGET hdf5-${_sph_pc_flavour})
  endif()
  if(NOT SPH_HDF5_FOUND)
    message(FATAL_ERROR "No suitable HDF5: ${_sph_misfit}; no pkg-config fallback"
      " (hdf5-${_sph_pc_flavour}). Point CMake at an HDF5 with -DHDF5_ROOT=<prefix> or"
      " -DHDF5_C_COMPILER_EXECUTABLE=<h5pcc or h5cc>, or set -DSPH_HDF5_FLAVOUR=serial|parallel.")
  endif()
  set_target_properties(sph::hdf5 PROPERTIES INTERFACE_LINK_LIBRARIES PkgConfig::SPH_HDF5)
  if(_sph_pc_flavour STREQUAL "serial")
    set(_sph_hdf5_parallel OFF)
  else()
    set(_sph_hdf5_parallel ON)
  endif()
  set(_sph_hdf5_what "pkg-config hdf5-${_sph_pc_flavour} ${SPH_HDF5_VERSION} (FindHDF5: ${_sph_misfit})")
endif()

# The parallel I/O is compiled in only with MPI and a parallel HDF5.
if(SPH_HAVE_MPI AND _sph_hdf5_parallel)
  set(SPH_HDF5_PARALLEL ON)
else()
  set(SPH_HDF5_PARALLEL OFF)
endif()
message(STATUS "HDF5: ${_sph_hdf5_what}; parallel: ${SPH_HDF5_PARALLEL} (SPH_HDF5_FLAVOUR=${SPH_HDF5_FLAVOUR}, MPI: ${SPH_HAVE_MPI} ${_sph_mpi_flavour})")
