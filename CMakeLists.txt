cmake_minimum_required(VERSION 3.16)
project(hevsim VERSION 1.0.0 DESCRIPTION "Fuel consumption and CO2 of hybrid electric vehicles"
        HOMEPAGE_URL "https://example.invalid/libhevsim" LANGUAGES C)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
find_package(PkgConfig REQUIRED)

# ---------------------------------------------------------------- options
set(HEVSIM_WITH_CVODE AUTO CACHE STRING "SUNDIALS CVODE integrator (AUTO, ON, OFF)")
set(HEVSIM_WITH_KLU AUTO CACHE STRING "SuiteSparse KLU sparse solver (AUTO, ON, OFF)")
set_property(CACHE HEVSIM_WITH_CVODE PROPERTY STRINGS AUTO ON OFF)
set_property(CACHE HEVSIM_WITH_KLU PROPERTY STRINGS AUTO ON OFF)
set(HEVSIM_WITH_OPENMP AUTO CACHE STRING "OpenMP threads of fleet runs (AUTO, ON, OFF)")
set(HEVSIM_WITH_MPI AUTO CACHE STRING "MPI ranks of `hevsim fleet` (AUTO, ON, OFF)")
set_property(CACHE HEVSIM_WITH_OPENMP PROPERTY STRINGS AUTO ON OFF)
set_property(CACHE HEVSIM_WITH_MPI PROPERTY STRINGS AUTO ON OFF)
option(HEVSIM_WERROR "Treat warnings as errors" OFF)
option(HEVSIM_BUILD_TESTS "Build the tests" ON)
option(HEVSIM_BUILD_CLI "Build the hevsim command-line tool" ON)
option(HEVSIM_BUILD_BENCH "Build the benchmarks in bench/ (not run by the tests)" ON)
option(HEVSIM_LTO "Link-time optimisation of the shared library (GCC, optimised builds)" ON)
set(HEVSIM_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
set(HEVSIM_WITH_AVX2 AUTO CACHE STRING "AVX2 candidate search, used when the processor has AVX2 (AUTO, ON, OFF)")
set_property(CACHE HEVSIM_WITH_AVX2 PROPERTY STRINGS AUTO ON OFF)
set(HEVSIM_WITH_AVX512 AUTO CACHE STRING
    "AVX-512 candidate search (eight lanes), used on processors where it was measured faster (AUTO, ON, OFF)")
set_property(CACHE HEVSIM_WITH_AVX512 PROPERTY STRINGS AUTO ON OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

set(HEV_WARNINGS -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wformat=2)
if(HEVSIM_WERROR)
  list(APPEND HEV_WARNINGS -Werror)
endif()
if(HEVSIM_SANITIZE)
  add_compile_options(-fsanitize=${HEVSIM_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${HEVSIM_SANITIZE})
endif()

# ---------------------------------------------------------- dependencies
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
find_path(CSV_INCLUDE_DIR csv.h)
find_library(CSV_LIBRARY NAMES csv)
if(NOT CSV_INCLUDE_DIR OR NOT CSV_LIBRARY)   # (find_* REQUIRED needs CMake 3.18)
  message(FATAL_ERROR "libcsv not found: csv.h=${CSV_INCLUDE_DIR} libcsv=${CSV_LIBRARY} (apt-get install libcsv-dev)")
endif()
add_library(hev_dep_csv INTERFACE)
target_include_directories(hev_dep_csv SYSTEM INTERFACE ${CSV_INCLUDE_DIR})
target_link_libraries(hev_dep_csv INTERFACE ${CSV_LIBRARY})

# CVODE and KLU: the options exist from 0.1.0; the integrator that uses them
# arrives in a later release. AUTO finds them when installed.
foreach(_dep CVODE KLU)
  set(HEVSIM_HAVE_${_dep} 0)
endforeach()
if(NOT HEVSIM_WITH_KLU STREQUAL "OFF")
  find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse)
  # The shared library only (libklu.so, SONAME libklu.so.1): KLU and BTF are
  # LGPL-2.1+, so libhevsim links SuiteSparse dynamically and embeds none of
  # it (docs/building.md, "Third-party code in the binaries"). The library
  # calls klu_* only; libklu.so.1 brings AMD, COLAMD, BTF and
  # SuiteSparse_config through its own DT_NEEDED entries.
  find_library(KLU_LIBRARY NAMES ${CMAKE_SHARED_LIBRARY_PREFIX}klu${CMAKE_SHARED_LIBRARY_SUFFIX})
  if(KLU_LIBRARY AND NOT KLU_LIBRARY MATCHES "\\${CMAKE_SHARED_LIBRARY_SUFFIX}(\\.[0-9]+)*$")
    message(FATAL_ERROR "KLU_LIBRARY=${KLU_LIBRARY} is not a shared library: libhevsim must not embed "
                        "SuiteSparse (LGPL); point it at libklu${CMAKE_SHARED_LIBRARY_SUFFIX}")
  endif()
  if(KLU_INCLUDE_DIR AND KLU_LIBRARY)
    set(HEVSIM_HAVE_KLU 1)
  elseif(HEVSIM_WITH_KLU STREQUAL "ON")
    message(FATAL_ERROR "HEVSIM_WITH_KLU=ON but klu.h / libklu${CMAKE_SHARED_LIBRARY_SUFFIX} were not found (apt-get install libsuitesparse-dev)")
  endif()
endif()
if(NOT HEVSIM_WITH_CVODE STREQUAL "OFF")
  find_path(CVODE_INCLUDE_DIR cvode/cvode.h)
  find_library(CVODE_LIBRARY sundials_cvode)
  # the archive, embedded in the shared library (no SUNDIALS at run time;
  # BSD-3-Clause with the LLNS notice, installed as LICENSES/SUNDIALS.txt)
  find_library(CVODE_STATIC_LIBRARY libsundials_cvode.a)
  if(CVODE_INCLUDE_DIR AND CVODE_LIBRARY AND CVODE_STATIC_LIBRARY)
    set(HEVSIM_HAVE_CVODE 1)
  elseif(HEVSIM_WITH_CVODE STREQUAL "ON")
    message(FATAL_ERROR "HEVSIM_WITH_CVODE=ON but cvode/cvode.h / libsundials_cvode were not found (apt-get install libsundials-dev)")
  endif()
endif()
message(STATUS "hevsim: CVODE found=${HEVSIM_HAVE_CVODE} (the integrator), KLU found=${HEVSIM_HAVE_KLU} (the calibration, CVODE's sparse solver)")

# Fleet runs (docs/fleet.md): OpenMP threads in the library, MPI ranks in
# the hevsim tool only. Without them `hevsim fleet` runs on one thread and
# one process.
set(HEVSIM_HAVE_OPENMP 0)
if(NOT HEVSIM_WITH_OPENMP STREQUAL "OFF")
  find_package(OpenMP COMPONENTS C)
  if(OpenMP_C_FOUND)
    set(HEVSIM_HAVE_OPENMP 1)
  elseif(HEVSIM_WITH_OPENMP STREQUAL "ON")
    message(FATAL_ERROR "HEVSIM_WITH_OPENMP=ON but the compiler has no OpenMP")
  endif()
endif()
set(HEVSIM_HAVE_MPI 0)
if(NOT HEVSIM_WITH_MPI STREQUAL "OFF")
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    set(HEVSIM_HAVE_MPI 1)
  elseif(HEVSIM_WITH_MPI STREQUAL "ON")
    message(FATAL_ERROR "HEVSIM_WITH_MPI=ON but MPI was not found (apt-get install libopenmpi-dev openmpi-bin)")
  endif()
endif()
message(STATUS "hevsim: OpenMP found=${HEVSIM_HAVE_OPENMP} (fleet threads), MPI found=${HEVSIM_HAVE_MPI} (hevsim fleet ranks)")

# ------------------------------------------------------ generated sources
configure_file(include/hevsim/hevsim_version.h.in
               ${PROJECT_BINARY_DIR}/include/hevsim/hevsim_version.h @ONLY)

# Every data file under lib/data/ becomes a constant table in the library.
add_executable(hev_embed cmake/embed.c)
set_target_properties(hev_embed PROPERTIES C_VISIBILITY_PRESET default)
file(GLOB_RECURSE HEV_DATA_FILES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/lib/data/*.csv ${PROJECT_SOURCE_DIR}/lib/data/*.json)
set(HEV_EMBED_ARGS)
foreach(_f ${HEV_DATA_FILES})
  file(RELATIVE_PATH _rel ${PROJECT_SOURCE_DIR}/lib/data ${_f})
  string(REGEX REPLACE "\\.[a-z]+$" "" _name ${_rel})
  list(APPEND HEV_EMBED_ARGS "${_name}=${_f}")
endforeach()
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/generated/hev_tables.c
                   COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/generated
                   COMMAND hev_embed ${PROJECT_BINARY_DIR}/generated/hev_tables.c ${HEV_EMBED_ARGS}
                   DEPENDS hev_embed ${HEV_DATA_FILES}
                   COMMENT "Embedding data tables" VERBATIM)

# -------------------------------------------------------------- library
file(GLOB_RECURSE HEV_LIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/*.c)
# Installed, all public headers sit in include/hevsim. In the build tree the
# generated hevsim_version.h is in the binary dir: its include/ and
# include/hevsim are both searched, so it is found as "hevsim/hevsim_version.h"
# and as "hevsim_version.h".
set(HEV_BUILD_INCLUDE_DIRS ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include
                           ${PROJECT_BINARY_DIR}/include/hevsim)
# The candidate search in AVX2 lanes (lib/powertrain/column_avx2.c,
# lib/control/optimiser_avx2.c): those files are built with -mavx2 and
# called only when the processor has AVX2 (__builtin_cpu_supports);
# everything else stays baseline, and other compilers and targets get the
# scalar search, with the same results.
set(HEVSIM_HAVE_AVX2 0)
if(NOT HEVSIM_WITH_AVX2 STREQUAL "OFF" AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang"
   AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  include(CheckCCompilerFlag)
  check_c_compiler_flag(-mavx2 HEV_CC_HAS_MAVX2)
  if(HEV_CC_HAS_MAVX2)
    set(HEVSIM_HAVE_AVX2 1)
    set_source_files_properties(${PROJECT_SOURCE_DIR}/lib/powertrain/column_avx2.c
                                ${PROJECT_SOURCE_DIR}/lib/control/optimiser_avx2.c PROPERTIES COMPILE_OPTIONS -mavx2)
  endif()
endif()
if(HEVSIM_WITH_AVX2 STREQUAL "ON" AND NOT HEVSIM_HAVE_AVX2)
  message(FATAL_ERROR "HEVSIM_WITH_AVX2=ON needs GCC or Clang on x86-64 with -mavx2")
endif()
# The same search in eight AVX-512 lanes (lib/powertrain/column_avx512.c,
# built with -mavx512f -mavx512vl -mavx512dq; -ffp-contract=off keeps FMA
# out), beside the AVX2 unit: a vehicle uses it where the processor has
# those and eight lanes were measured faster (hev__hybrid_lanes_available).
set(HEVSIM_HAVE_AVX512 0)
if(HEVSIM_HAVE_AVX2 AND NOT HEVSIM_WITH_AVX512 STREQUAL "OFF")
  check_c_compiler_flag("-mavx2 -mavx512f -mavx512vl -mavx512dq" HEV_CC_HAS_MAVX512)
  if(HEV_CC_HAS_MAVX512)
    set(HEVSIM_HAVE_AVX512 1)
    set_source_files_properties(${PROJECT_SOURCE_DIR}/lib/powertrain/column_avx512.c PROPERTIES COMPILE_OPTIONS
                                "-mavx2;-mavx512f;-mavx512vl;-mavx512dq")
  endif()
endif()
if(HEVSIM_WITH_AVX512 STREQUAL "ON" AND NOT HEVSIM_HAVE_AVX512)
  message(FATAL_ERROR "HEVSIM_WITH_AVX512=ON needs the AVX2 unit and a compiler with -mavx512f -mavx512vl -mavx512dq")
endif()
message(STATUS "hevsim: AVX2 candidate search=${HEVSIM_HAVE_AVX2}, AVX-512=${HEVSIM_HAVE_AVX512}")
# Block moves and clears of a few hundred bytes (an operating point, a
# column, a memo's record: one of each or more a step) as SSE loops, not
# `rep stos`/`rep movs`, whose start-up costs more than the move at these
# sizes on the x86-64 machines measured (docs/performance.md); larger ones
# call the C library. Code only: the results are the same bits.
set(HEV_STRINGOP_FLAGS "")
if(CMAKE_C_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(_strategy "vector_loop:2048:noalign,libcall:-1:noalign")
  include(CheckCCompilerFlag)
  check_c_compiler_flag("-mmemset-strategy=${_strategy} -mmemcpy-strategy=${_strategy}" HEV_CC_HAS_STRINGOP_STRATEGY)
  if(HEV_CC_HAS_STRINGOP_STRATEGY)
    set(HEV_STRINGOP_FLAGS -mmemset-strategy=${_strategy} -mmemcpy-strategy=${_strategy})
  endif()
endif()

# The library's objects, as target tgt (the archive's and the tests'; with
# link-time optimisation the shared library's again, below).
function(hev_library_objects tgt)
  add_library(${tgt} OBJECT ${HEV_LIB_SOURCES} ${PROJECT_BINARY_DIR}/generated/hev_tables.c)
  target_include_directories(${tgt}
    PUBLIC "$<BUILD_INTERFACE:${HEV_BUILD_INCLUDE_DIRS}>"
    PRIVATE ${PROJECT_SOURCE_DIR}/lib)
  target_compile_options(${tgt} PRIVATE ${HEV_WARNINGS} ${HEV_STRINGOP_FLAGS})
  # No fused multiply-add contraction: the candidate search and the full
  # evaluation of the chosen candidate are the same code inlined twice, and
  # must give the same numbers to the last bit (tests/unit/test_candidates.c).
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${tgt} PRIVATE -ffp-contract=off)
    # DWARF in every build type (it changes no code): the ABI check reads the
    # library's types from it (abi/, docs/abi.md); `cmake --install --strip`
    # removes it.
    target_compile_options(${tgt} PRIVATE -g)
  endif()
  target_compile_definitions(${tgt} PRIVATE HEVSIM_HAVE_CVODE=${HEVSIM_HAVE_CVODE}
                                            HEVSIM_HAVE_KLU=${HEVSIM_HAVE_KLU} HEVSIM_HAVE_AVX2=${HEVSIM_HAVE_AVX2}
                                            HEVSIM_HAVE_AVX512=${HEVSIM_HAVE_AVX512})
  target_link_libraries(${tgt} PRIVATE PkgConfig::JANSSON hev_dep_csv)
  if(HEVSIM_HAVE_OPENMP)
    target_link_libraries(${tgt} PRIVATE OpenMP::OpenMP_C)
  endif()
  if(HEVSIM_HAVE_CVODE)
    target_include_directories(${tgt} SYSTEM PRIVATE ${CVODE_INCLUDE_DIR})
  endif()
  if(HEVSIM_HAVE_KLU)
    target_include_directories(${tgt} SYSTEM PRIVATE ${KLU_INCLUDE_DIR})
  endif()
endfunction()
hev_library_objects(hevsim_obj)

# Link-time optimisation of the shared library (GCC, an optimised build, no
# sanitizers): a step's small functions in other files (the battery's
# limits, the machines' and the ICE's look-ups) are inlined into it; the
# results are the same to the bit, about 6 % faster (docs/performance.md).
# Its objects are built a second time, with -flto: objects with LTO code in
# the static archive would make a program linked with it run the link-time
# optimiser, under its own warning flags.
set(HEVSIM_HAVE_LTO 0)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _build_type)
if(HEVSIM_LTO AND CMAKE_C_COMPILER_ID STREQUAL "GNU" AND NOT HEVSIM_SANITIZE
   AND _build_type MATCHES "^(RELEASE|RELWITHDEBINFO|MINSIZEREL)$")
  include(CheckIPOSupported)
  check_ipo_supported(RESULT HEV_IPO_OK LANGUAGES C)
  if(HEV_IPO_OK)
    set(HEVSIM_HAVE_LTO 1)
  endif()
endif()
message(STATUS "hevsim: link-time optimisation of the shared library=${HEVSIM_HAVE_LTO}")
set(HEV_SHARED_OBJECTS hevsim_obj)
if(HEVSIM_HAVE_LTO)
  hev_library_objects(hevsim_lto_obj)
  target_compile_options(hevsim_lto_obj PRIVATE -flto=auto -fno-fat-lto-objects)
  set(HEV_SHARED_OBJECTS hevsim_lto_obj)
endif()

set(HEV_VERSION_SCRIPT ${PROJECT_SOURCE_DIR}/lib/hevsim.map)
add_library(hevsim SHARED $<TARGET_OBJECTS:${HEV_SHARED_OBJECTS}>)
target_link_libraries(hevsim PRIVATE PkgConfig::JANSSON hev_dep_csv m)
if(HEVSIM_HAVE_OPENMP)
  target_link_libraries(hevsim PRIVATE OpenMP::OpenMP_C)
endif()
if(HEVSIM_HAVE_CVODE)
  # SUNDIALS' archive inside the shared library, its symbols hidden: the
  # library needs no SUNDIALS package at run time (docs/building.md).
  target_link_libraries(hevsim PRIVATE ${CVODE_STATIC_LIBRARY})
endif()
if(HEVSIM_HAVE_KLU)
  # KLU dynamically (LGPL-2.1+): libhevsim.so.1 needs libklu.so.1 at run time.
  target_link_libraries(hevsim PRIVATE ${KLU_LIBRARY})
endif()
# No symbol of any archive linked in (SUNDIALS') is exported.
target_link_options(hevsim PRIVATE "LINKER:--exclude-libs,ALL")
target_link_options(hevsim PRIVATE "LINKER:--version-script=${HEV_VERSION_SCRIPT}")
if(NOT HEVSIM_SANITIZE)
  target_link_options(hevsim PRIVATE "LINKER:--no-undefined")
endif()
set_target_properties(hevsim PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                        LINK_DEPENDS ${HEV_VERSION_SCRIPT})
if(HEVSIM_HAVE_LTO)
  target_link_options(hevsim PRIVATE -flto=auto -ffp-contract=off ${HEV_WARNINGS} ${HEV_STRINGOP_FLAGS}) # the link compiles
endif()

add_library(hevsim_static STATIC $<TARGET_OBJECTS:hevsim_obj>)
set_target_properties(hevsim_static PROPERTIES OUTPUT_NAME hevsim)
# A static library carries its dependencies to the final link. In the build
# tree they are the targets found above; installed, they are hevsim::dep_jansson
# and hevsim::dep_csv, which hevsimConfig.cmake defines on the consumer's
# machine (so no path of this machine ends up in the installed files).
target_link_libraries(hevsim_static INTERFACE
  $<BUILD_INTERFACE:PkgConfig::JANSSON> $<BUILD_INTERFACE:hev_dep_csv>
  $<INSTALL_INTERFACE:hevsim::dep_jansson> $<INSTALL_INTERFACE:hevsim::dep_csv> m)
if(HEVSIM_HAVE_CVODE)
  target_link_libraries(hevsim_static INTERFACE
    $<BUILD_INTERFACE:${CVODE_LIBRARY}> $<INSTALL_INTERFACE:hevsim::dep_sundials_cvode>)
endif()
if(HEVSIM_HAVE_KLU)
  # Installed: KLU and the libraries it needs, so that a fully static link
  # works too (hevsimConfig.cmake finds them on the consumer's machine).
  target_link_libraries(hevsim_static INTERFACE $<BUILD_INTERFACE:${KLU_LIBRARY}>)
  foreach(_l klu amd colamd btf suitesparseconfig)
    target_link_libraries(hevsim_static INTERFACE $<INSTALL_INTERFACE:hevsim::dep_${_l}>)
  endforeach()
endif()
if(HEVSIM_HAVE_OPENMP)
  target_link_libraries(hevsim_static INTERFACE
    $<BUILD_INTERFACE:OpenMP::OpenMP_C> $<INSTALL_INTERFACE:hevsim::dep_gomp>)
endif()
target_compile_definitions(hevsim_static INTERFACE HEVSIM_STATIC_DEFINE)

foreach(_t hevsim hevsim_static)
  target_include_directories(${_t} PUBLIC
    "$<BUILD_INTERFACE:${HEV_BUILD_INCLUDE_DIRS}>"
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endforeach()
add_library(hevsim::hevsim ALIAS hevsim)
add_library(hevsim::hevsim_static ALIAS hevsim_static)

# ------------------------------------------------------------------ CLI
if(HEVSIM_BUILD_CLI)
  file(GLOB HEV_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.c)
  if(HEV_CLI_SOURCES)
    # The tool links the public API only; it compiles the library's one
    # reader of decimal numbers too, so that both read numbers alike.
    add_executable(hevsim_cli ${HEV_CLI_SOURCES} ${PROJECT_SOURCE_DIR}/lib/core/decimal.c)
    target_include_directories(hevsim_cli PRIVATE ${PROJECT_SOURCE_DIR}/lib)
    set_target_properties(hevsim_cli PROPERTIES OUTPUT_NAME hevsim)
    # The installed tool finds the installed library relative to itself.
    if(NOT IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
      file(RELATIVE_PATH _bin_to_lib "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}")
      set_target_properties(hevsim_cli PROPERTIES INSTALL_RPATH "$ORIGIN/${_bin_to_lib}")
    endif()
    target_compile_options(hevsim_cli PRIVATE ${HEV_WARNINGS})
    target_link_libraries(hevsim_cli PRIVATE hevsim hev_dep_csv) # libcsv: the samples of `hevsim calibrate`
    target_compile_definitions(hevsim_cli PRIVATE HEVSIM_HAVE_MPI=${HEVSIM_HAVE_MPI})
    if(HEVSIM_HAVE_MPI)
      target_link_libraries(hevsim_cli PRIVATE MPI::MPI_C)
    endif()
    install(TARGETS hevsim_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endif()

# -------------------------------------------------------------- install
install(FILES include/hevsim/hevsim.h include/hevsim/hevsim_export.h
              ${PROJECT_BINARY_DIR}/include/hevsim/hevsim_version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hevsim)
install(TARGETS hevsim hevsim_static EXPORT hevsimTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT hevsimTargets NAMESPACE hevsim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hevsim)
configure_package_config_file(cmake/hevsimConfig.cmake.in
  ${PROJECT_BINARY_DIR}/hevsimConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hevsim)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hevsimConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/hevsimConfig.cmake ${PROJECT_BINARY_DIR}/hevsimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hevsim)
# hevsim.pc finds the prefix from its own directory, ${pcfiledir}/.. up
# from LIBDIR/pkgconfig, so a moved (or relocated) tree still works, as the
# CMake files do. It is written at install time, when the prefix is known:
# installed to /usr (a system install) it names prefix=/usr literally, which
# lets pkg-config drop -I/usr/include and -L/usr/lib/...; so it does when
# CMAKE_INSTALL_LIBDIR is absolute (the file cannot find the prefix from
# there). A literal prefix is made absolute (`--prefix rel` gives the
# directory it installed to); DESTDIR is never part of it.
set(HEV_PC_RELOCATABLE "")
if(NOT IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  file(RELATIVE_PATH _pc_to_prefix "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")  # ../.. for lib
  string(REGEX REPLACE "/$" "" _pc_to_prefix "${_pc_to_prefix}")
  set(HEV_PC_RELOCATABLE "\\\${pcfiledir}/${_pc_to_prefix}")  # \${pcfiledir} in the install script
endif()
foreach(_d LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${_d}}")
    set(HEV_PC_${_d} "${CMAKE_INSTALL_${_d}}")
  else()
    set(HEV_PC_${_d} "\${prefix}/${CMAKE_INSTALL_${_d}}")
  endif()
endforeach()
set(HEV_PC_PREFIX "@HEV_PC_PREFIX@")     # left for the install step
set(HEV_PC_CVODE "")
if(HEVSIM_HAVE_CVODE)
  set(HEV_PC_CVODE " -lsundials_cvode")   # the static library's; the shared one embeds it
endif()
if(HEVSIM_HAVE_KLU)
  # the static library's; the shared one records libklu.so.1 itself. All
  # five, in link order: SuiteSparse 5 has no .pc files, and a fully static
  # link needs KLU's own dependencies.
  string(APPEND HEV_PC_CVODE " -lklu -lamd -lcolamd -lbtf -lsuitesparseconfig")
endif()
if(HEVSIM_HAVE_OPENMP)
  string(APPEND HEV_PC_CVODE " -lgomp -lpthread")  # the static library's fleet runs
endif()
configure_file(pkgconfig/hevsim.pc.in ${PROJECT_BINARY_DIR}/pkgconfig/hevsim.pc.in @ONLY)
install(CODE "
  get_filename_component(HEV_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\" ABSOLUTE)
  if(NOT HEV_PC_PREFIX STREQUAL \"/usr\" AND NOT \"${HEV_PC_RELOCATABLE}\" STREQUAL \"\")
    set(HEV_PC_PREFIX \"${HEV_PC_RELOCATABLE}\")
  endif()
  configure_file(\"${PROJECT_BINARY_DIR}/pkgconfig/hevsim.pc.in\"
                 \"${PROJECT_BINARY_DIR}/pkgconfig/hevsim.pc\" @ONLY)")
install(FILES ${PROJECT_BINARY_DIR}/pkgconfig/hevsim.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The library embeds public data under their own terms: ship the notices.
# With CVODE it embeds SUNDIALS too, whose licence asks for its notice in the
# documentation of a binary distribution (LICENSES/SUNDIALS.txt).
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
if(HEVSIM_HAVE_CVODE)
  install(FILES LICENSES/SUNDIALS.txt DESTINATION ${CMAKE_INSTALL_DOCDIR}/LICENSES)
endif()
install(DIRECTORY lib/data/LICENSES DESTINATION ${CMAKE_INSTALL_DOCDIR}/data)
install(DIRECTORY lib/data/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/data FILES_MATCHING PATTERN "README.md"
        PATTERN "presets" EXCLUDE) # no README there: it would be an empty directory

# ----------------------------------------------------------- benchmarks
if(HEVSIM_BUILD_BENCH)
  file(GLOB HEV_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.c)
  foreach(_src ${HEV_BENCH_SOURCES})
    get_filename_component(_name ${_src} NAME_WE)
    add_executable(${_name} ${_src})
    target_compile_options(${_name} PRIVATE ${HEV_WARNINGS})
    target_link_libraries(${_name} PRIVATE hevsim)
    set_target_properties(${_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  endforeach()
endif()

# ------------------------------------------------------- documentation
# The API reference from the public header and docs/api.md: `cmake --build
# build --target doc` writes build/doc/html. The test doxygen_zero_warnings
# (tests/docs) runs the same configuration and fails on any warning.
find_package(Doxygen QUIET)
set(HEV_DOC_OUTPUT_DIR ${PROJECT_BINARY_DIR}/doc)
set(HEV_DOXYFILE ${PROJECT_BINARY_DIR}/docs/Doxyfile)
configure_file(docs/Doxyfile.in ${HEV_DOXYFILE} @ONLY)
if(DOXYGEN_EXECUTABLE)
  add_custom_target(doc COMMAND ${DOXYGEN_EXECUTABLE} ${HEV_DOXYFILE}
                    DEPENDS include/hevsim/hevsim.h docs/api.md ${HEV_DOXYFILE}
                    WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
                    COMMENT "API reference: ${HEV_DOC_OUTPUT_DIR}/html/index.html" VERBATIM)
endif()

# ---------------------------------------------------------------- tests
if(HEVSIM_BUILD_TESTS)
  # CTest also gives `ctest -T memcheck`: valgrind with these options, so that
  # any memory error or leak fails the test (make test uses it).
  find_program(MEMORYCHECK_COMMAND valgrind)
  set(MEMORYCHECK_COMMAND_OPTIONS "-q --leak-check=full --error-exitcode=9 --num-callers=40")
  # libgomp's worker threads at exit (the file says why). A cache entry:
  # CTest declares this one in the cache, which on a first configure would
  # hide a plain variable of the same name; a build tree configured before
  # the file existed has it empty, which is set here too.
  if(NOT MEMORYCHECK_SUPPRESSIONS_FILE)
    set(MEMORYCHECK_SUPPRESSIONS_FILE ${PROJECT_SOURCE_DIR}/tests/valgrind.supp
        CACHE FILEPATH "valgrind suppressions of ctest -T memcheck" FORCE)
  endif()
  set(BUILD_TESTING ON)                                  # HEVSIM_BUILD_TESTS decides
  set_property(GLOBAL PROPERTY CTEST_TARGETS_ADDED 1)   # no Nightly/Experimental targets
  include(CTest)
  add_subdirectory(tests)
endif()
