# Install the build tree into a fresh prefix and check the layout, the
# third-party code in the shared library and the notices installed with it.
#   cmake -DBUILD_DIR=... -DPREFIX=... -DLIBDIR=lib -DINCLUDEDIR=include
#         -DDOCDIR=share/doc/hevsim -DVERSION=x.y.z -DSOVERSION=x -DSOURCE_DIR=...
#         -DNM=nm -DREADELF=readelf -DHAVE_CVODE=0|1 -DHAVE_KLU=0|1 -P install.cmake
foreach(_v BUILD_DIR PREFIX LIBDIR INCLUDEDIR DOCDIR VERSION SOVERSION SOURCE_DIR NM READELF
           HAVE_CVODE HAVE_KLU)
  if(NOT DEFINED ${_v})
    message(FATAL_ERROR "install.cmake: -D${_v}= is required")
  endif()
endforeach()

file(REMOVE_RECURSE "${PREFIX}")
# cmake --install rewrites BUILD_DIR/install_manifest.txt, the list a user's
# `xargs rm < build/install_manifest.txt` uninstalls with (docs/building.md):
# this test's install into the scratch prefix leaves the user's list as it was.
set(_manifest "${BUILD_DIR}/install_manifest.txt")
set(_had_manifest 0)
if(EXISTS "${_manifest}")
  file(READ "${_manifest}" _saved_manifest)
  set(_had_manifest 1)
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(_had_manifest)
  file(WRITE "${_manifest}" "${_saved_manifest}")
else()
  file(REMOVE "${_manifest}")
endif()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc}):\n${out}\n${err}")
endif()

set(_lib "${PREFIX}/${LIBDIR}")
set(_expected
  "${PREFIX}/${INCLUDEDIR}/hevsim/hevsim.h"
  "${PREFIX}/${INCLUDEDIR}/hevsim/hevsim_export.h"
  "${PREFIX}/${INCLUDEDIR}/hevsim/hevsim_version.h"
  "${_lib}/libhevsim.so.${VERSION}"
  "${_lib}/libhevsim.so.${SOVERSION}"
  "${_lib}/libhevsim.so"
  "${_lib}/libhevsim.a"
  "${_lib}/pkgconfig/hevsim.pc"
  "${_lib}/cmake/hevsim/hevsimConfig.cmake"
  "${_lib}/cmake/hevsim/hevsimConfigVersion.cmake"
  "${_lib}/cmake/hevsim/hevsimTargets.cmake"
  "${PREFIX}/${DOCDIR}/LICENSE"
  "${PREFIX}/${DOCDIR}/data/LICENSES")
if(HAVE_CVODE)
  list(APPEND _expected "${PREFIX}/${DOCDIR}/LICENSES/SUNDIALS.txt")
endif()
set(_missing)
foreach(_f ${_expected})
  if(NOT EXISTS "${_f}")
    list(APPEND _missing "${_f}")
  endif()
endforeach()
if(_missing)
  string(REPLACE ";" "\n  " _missing "${_missing}")
  message(FATAL_ERROR "missing after install:\n  ${_missing}\ninstalled:\n${out}")
endif()

# The development names are links to the versioned file.
foreach(_link "libhevsim.so" "libhevsim.so.${SOVERSION}")
  if(NOT IS_SYMLINK "${_lib}/${_link}")
    message(FATAL_ERROR "${_lib}/${_link} should be a symbolic link")
  endif()
endforeach()
file(READ_SYMLINK "${_lib}/libhevsim.so.${SOVERSION}" _target)
if(NOT _target STREQUAL "libhevsim.so.${VERSION}")
  message(FATAL_ERROR "libhevsim.so.${SOVERSION} -> ${_target}, expected libhevsim.so.${VERSION}")
endif()

# The data READMEs name their licence texts in ../LICENSES/ (true in the
# source tree and installed): every text they name is there.
file(GLOB _data_readmes "${PREFIX}/${DOCDIR}/data/*/README.md")
if(NOT _data_readmes)
  message(FATAL_ERROR "no data README installed in ${PREFIX}/${DOCDIR}/data")
endif()
foreach(_readme ${_data_readmes})
  file(READ "${_readme}" _body)
  get_filename_component(_dir "${_readme}" DIRECTORY)
  string(REGEX MATCHALL "[A-Za-z0-9_]+_(LICENSE|license|NOTICE)\\.txt" _texts "${_body}")
  if(_texts)
    string(FIND "${_body}" "../LICENSES/" _at)
    if(_at EQUAL -1)
      message(FATAL_ERROR "${_readme} names licence texts but not where they are (../LICENSES/)")
    endif()
  endif()
  foreach(_t ${_texts})
    if(NOT EXISTS "${_dir}/../LICENSES/${_t}")
      message(FATAL_ERROR "${_readme} names ${_t}, not installed in ${_dir}/../LICENSES/")
    endif()
  endforeach()
endforeach()

# Third-party code (docs/building.md, "Third-party code in the binaries"):
# SUNDIALS is inside libhevsim.so, hidden; SuiteSparse (KLU and BTF are
# LGPL-2.1+) is not: the library needs libklu.so.1 and defines none of its
# functions, not even as local symbols.
set(_so "${_lib}/libhevsim.so.${VERSION}")
execute_process(COMMAND "${READELF}" -d "${_so}" RESULT_VARIABLE rc OUTPUT_VARIABLE _dyn)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "readelf -d ${_so} failed (${rc})")
endif()
string(REGEX MATCHALL "Shared library: \\[[^]]+\\]" _needed "${_dyn}")
execute_process(COMMAND "${NM}" "${_so}" RESULT_VARIABLE rc OUTPUT_VARIABLE _symtab ERROR_VARIABLE _err)
if(NOT rc EQUAL 0 OR NOT _symtab MATCHES " [Tt] hev_")
  message(FATAL_ERROR "nm ${_so} failed or lists no symbol table (${rc}): ${_err}")
endif()
execute_process(COMMAND "${NM}" -D "${_so}" RESULT_VARIABLE rc OUTPUT_VARIABLE _dynsym)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm -D ${_so} failed (${rc})")
endif()
string(REGEX MATCHALL "\n[0-9a-f]+ [A-Za-z] (klu|btf|amd|colamd|symamd|SuiteSparse)_[A-Za-z0-9_]*"
       _suitesparse "\n${_symtab}")
if(_suitesparse)
  string(REPLACE ";" "" _suitesparse "${_suitesparse}")
  message(FATAL_ERROR "${_so} contains SuiteSparse code (LGPL: link it dynamically):${_suitesparse}")
endif()
if(_needed MATCHES "\\[lib(klu|btf|amd|colamd|suitesparseconfig)\\.so" AND NOT HAVE_KLU)
  message(FATAL_ERROR "${_so} needs SuiteSparse in a build without KLU: ${_needed}")
endif()
if(HAVE_KLU)
  if(NOT _needed MATCHES "\\[libklu\\.so\\.")
    message(FATAL_ERROR "${_so} does not need libklu.so.*: ${_needed}")
  endif()
  if(NOT _dynsym MATCHES " U klu_")
    message(FATAL_ERROR "${_so} does not import klu_* from libklu")
  endif()
endif()
if(_needed MATCHES "\\[libsundials")
  message(FATAL_ERROR "${_so} needs a SUNDIALS library (it embeds CVODE): ${_needed}")
endif()
if(HAVE_CVODE)
  if(NOT "\n${_symtab}" MATCHES "\n[0-9a-f]+ t CVodeCreate\n")
    message(FATAL_ERROR "${_so} does not embed CVODE as a local symbol (CVodeCreate)")
  endif()
  if(_dynsym MATCHES "CVode")
    message(FATAL_ERROR "${_so} exports or imports CVODE's symbols")
  endif()
endif()

# The installed text files must not point back into the source or build tree
# (the prefix itself is inside the build tree here, so it is taken out first).
file(GLOB_RECURSE _texts "${_lib}/cmake/hevsim/*.cmake" "${_lib}/pkgconfig/*.pc")
foreach(_f ${_texts})
  file(READ "${_f}" _body)
  string(REPLACE "${PREFIX}" "<prefix>" _body "${_body}")
  foreach(_dir "${SOURCE_DIR}" "${BUILD_DIR}")
    string(FIND "${_body}" "${_dir}" _at)
    if(NOT _at EQUAL -1)
      message(FATAL_ERROR "${_f} mentions ${_dir}")
    endif()
  endforeach()
endforeach()
# hevsim.pc finds the prefix from its own directory (relocatable; a literal
# prefix only for /usr or an absolute LIBDIR). check_pkgconfig.cmake moves it.
if(IS_ABSOLUTE "${LIBDIR}")
  set(_pc_expected "prefix=${PREFIX}")
else()
  file(RELATIVE_PATH _up "/${LIBDIR}/pkgconfig" "/")
  string(REGEX REPLACE "/$" "" _up "${_up}")
  set(_pc_expected "prefix=\${pcfiledir}/${_up}")
endif()
file(STRINGS "${_lib}/pkgconfig/hevsim.pc" _pc_prefix REGEX "^prefix=")
if(NOT _pc_prefix STREQUAL _pc_expected)
  message(FATAL_ERROR "hevsim.pc has '${_pc_prefix}', expected '${_pc_expected}'")
endif()
message(STATUS "installed into ${PREFIX}")
