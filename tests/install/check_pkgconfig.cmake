# Build and run consumer.c against the installed library found with
# pkg-config, once with the shared library and once with the static one;
# then copy the prefix elsewhere and build and run both again from the copy
# (hevsim.pc is relocatable).
# With a C++ compiler, consumer.cpp is built (warnings as errors, among them
# -Wzero-as-null-pointer-constant) and run against the shared library too.
#   cmake -DPKG_CONFIG=... -DCC=... -DPREFIX=... -DLIBDIR=lib -DVERSION=x.y.z
#         -DSOURCE=consumer.c -DWORK=dir [-DSANITIZE=address,undefined]
#         [-DCXX=c++ -DCXX_SOURCE=consumer.cpp]
#         -DCHECK=check_output.cmake -P check_pkgconfig.cmake
foreach(_v PKG_CONFIG CC PREFIX LIBDIR VERSION SOURCE WORK CHECK)
  if(NOT DEFINED ${_v})
    message(FATAL_ERROR "check_pkgconfig.cmake: -D${_v}= is required")
  endif()
endforeach()
include("${CHECK}")

set(ENV{PKG_CONFIG_PATH} "${PREFIX}/${LIBDIR}/pkgconfig")
set(ENV{PKG_CONFIG_LIBDIR})
set(ENV{LD_LIBRARY_PATH} "${PREFIX}/${LIBDIR}")
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

function(pc out)
  execute_process(COMMAND "${PKG_CONFIG}" ${ARGN} hevsim RESULT_VARIABLE rc
                  OUTPUT_VARIABLE text ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pkg-config ${ARGN} hevsim failed (${rc}): ${err}")
  endif()
  separate_arguments(text UNIX_COMMAND "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

pc(_modversion --modversion)
if(NOT _modversion STREQUAL VERSION)
  message(FATAL_ERROR "pkg-config --modversion hevsim gives ${_modversion}, expected ${VERSION}")
endif()
pc(_flags --cflags --libs)
pc(_cflags --cflags)
pc(_static_libs --static --libs)
pc(_libdir --variable=libdir)
message(STATUS "pkg-config --cflags --libs hevsim: ${_flags}")
message(STATUS "pkg-config --static --libs hevsim: ${_static_libs}")

set(_extra -std=c99 -Wall -Wextra -Werror)
if(SANITIZE)
  list(APPEND _extra -fsanitize=${SANITIZE} -fno-omit-frame-pointer)
endif()

# Shared: exactly the documented command line, plus a run path.
compile_and_run(shared "${WORK}/consumer_pc_shared"
  "${CC}" ${_extra} "${SOURCE}" -o "${WORK}/consumer_pc_shared" ${_flags}
  "-Wl,-rpath,${_libdir}")
expect_needed("${WORK}/consumer_pc_shared" "libhevsim.so.")

# Static: the archive instead of -lhevsim, the private dependencies from --static.
list(TRANSFORM _static_libs REPLACE "^-lhevsim$" "-l:libhevsim.a")
compile_and_run(static "${WORK}/consumer_pc_static"
  "${CC}" ${_extra} -DHEVSIM_STATIC_DEFINE ${_cflags} "${SOURCE}" -o "${WORK}/consumer_pc_static"
  ${_static_libs})
expect_not_needed("${WORK}/consumer_pc_static" "libhevsim.so")
if(NOT "${HEVSIM_OUTPUT_shared}" STREQUAL "${HEVSIM_OUTPUT_static}")
  message(FATAL_ERROR "shared and static results differ:\n${HEVSIM_OUTPUT_shared}\n${HEVSIM_OUTPUT_static}")
endif()

# C++: the installed header with the INIT macros and `hev_summary s{};`.
if(CXX)
  set(_cxx_extra -std=c++11 -Wall -Wextra -pedantic -Werror -Wzero-as-null-pointer-constant
                 -Wmissing-field-initializers)
  if(SANITIZE)
    list(APPEND _cxx_extra -fsanitize=${SANITIZE} -fno-omit-frame-pointer)
  endif()
  compile_and_run(cxx "${WORK}/consumer_pc_cxx"
    "${CXX}" ${_cxx_extra} "${CXX_SOURCE}" -o "${WORK}/consumer_pc_cxx" ${_flags} "-Wl,-rpath,${_libdir}")
  if(NOT "${HEVSIM_OUTPUT_cxx}" STREQUAL "${HEVSIM_OUTPUT_shared}")
    message(FATAL_ERROR "C and C++ results differ:\n${HEVSIM_OUTPUT_shared}\n${HEVSIM_OUTPUT_cxx}")
  endif()
endif()

# The prefix moved: a copy of the tree, with the original out of every path.
# pkg-config must name the copy only, and the programs built from it run.
set(_moved "${WORK}/moved/elsewhere")
file(MAKE_DIRECTORY "${_moved}")
file(COPY "${PREFIX}/" DESTINATION "${_moved}")
if(NOT IS_SYMLINK "${_moved}/${LIBDIR}/libhevsim.so")
  message(FATAL_ERROR "the copy of the prefix lost its symbolic links")
endif()
set(ENV{PKG_CONFIG_PATH} "${_moved}/${LIBDIR}/pkgconfig")
set(ENV{LD_LIBRARY_PATH} "${_moved}/${LIBDIR}")
pc(_m_flags --cflags --libs)
pc(_m_cflags --cflags)
pc(_m_static_libs --static --libs)
pc(_m_libdir --variable=libdir)
message(STATUS "moved: pkg-config --cflags --libs hevsim: ${_m_flags}")
foreach(_f ${_m_flags} ${_m_static_libs} ${_m_libdir})
  string(FIND "${_f}" "${PREFIX}" _at)
  if(NOT _at EQUAL -1)
    message(FATAL_ERROR "the moved hevsim.pc still names the old prefix: ${_f}")
  endif()
endforeach()
get_filename_component(_m_libdir_real "${_m_libdir}" REALPATH)
get_filename_component(_m_expected "${_moved}/${LIBDIR}" REALPATH)
if(NOT _m_libdir_real STREQUAL _m_expected)
  message(FATAL_ERROR "the moved hevsim.pc gives libdir=${_m_libdir}, expected ${_moved}/${LIBDIR}")
endif()
compile_and_run(moved_shared "${WORK}/consumer_pc_moved_shared"
  "${CC}" ${_extra} "${SOURCE}" -o "${WORK}/consumer_pc_moved_shared" ${_m_flags}
  "-Wl,-rpath,${_m_libdir}")
list(TRANSFORM _m_static_libs REPLACE "^-lhevsim$" "-l:libhevsim.a")
compile_and_run(moved_static "${WORK}/consumer_pc_moved_static"
  "${CC}" ${_extra} -DHEVSIM_STATIC_DEFINE ${_m_cflags} "${SOURCE}" -o "${WORK}/consumer_pc_moved_static"
  ${_m_static_libs})
foreach(_k moved_shared moved_static)
  if(NOT "${HEVSIM_OUTPUT_${_k}}" STREQUAL "${HEVSIM_OUTPUT_shared}")
    message(FATAL_ERROR "${_k} differs:\n${HEVSIM_OUTPUT_${_k}}\n${HEVSIM_OUTPUT_shared}")
  endif()
endforeach()
