# Tests: one executable per C file, the folder is the ctest label.
#   unit/        component functions against independent numbers (cmocka)
#   integration/ whole runs through the public API (cmocka)
#   regression/  reference vehicles against published results (cmocka)
#   cli/         the hevsim tool, driven by cmake -P scripts
#   python/      the Python package, under pytest (python/CMakeLists.txt)
#   docs/        the documentation: Doxygen without warnings (docs/CMakeLists.txt)
# The C programs of examples/ are built and run too (label examples).
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

set(HEV_TEST_ENV "HEVSIM_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data")

foreach(_label unit integration regression)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_label}/*.c)
  foreach(_src ${_srcs})
    get_filename_component(_name ${_src} NAME_WE)
    add_executable(${_name} ${_src})
    target_include_directories(${_name} PRIVATE ${PROJECT_SOURCE_DIR}/lib ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_options(${_name} PRIVATE ${HEV_WARNINGS})
    target_link_libraries(${_name} PRIVATE hevsim_static PkgConfig::CMOCKA m)
    add_test(NAME ${_name} COMMAND ${_name})
    set_tests_properties(${_name} PROPERTIES LABELS ${_label} ENVIRONMENT "${HEV_TEST_ENV}")
  endforeach()
endforeach()

# A locale whose decimal point is a comma, for test_decimal: built into the
# build tree (LOCPATH), so that the machine's own locales do not matter.
find_program(HEV_LOCALEDEF localedef)
find_file(HEV_LOCALE_SOURCE de_DE PATHS /usr/share/i18n/locales NO_DEFAULT_PATH)
if(HEV_LOCALEDEF AND HEV_LOCALE_SOURCE)
  set(_locdir ${CMAKE_CURRENT_BINARY_DIR}/locale)
  add_custom_command(OUTPUT ${_locdir}/de_DE.UTF-8/LC_NUMERIC
                     COMMAND ${CMAKE_COMMAND} -E make_directory ${_locdir}
                     COMMAND ${HEV_LOCALEDEF} -i de_DE -f UTF-8 ${_locdir}/de_DE.UTF-8
                     COMMENT "Building the test locale de_DE.UTF-8" VERBATIM)
  add_custom_target(hev_test_locale ALL DEPENDS ${_locdir}/de_DE.UTF-8/LC_NUMERIC)
  set_property(TEST test_decimal APPEND PROPERTY ENVIRONMENT "LOCPATH=${_locdir}" "HEVSIM_TEST_LOCPATH=${_locdir}")
endif()

if(TARGET hevsim_cli)
  file(GLOB _cli CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cmake)
  foreach(_script ${_cli})
    get_filename_component(_name ${_script} NAME_WE)
    add_test(NAME cli_${_name}
             COMMAND ${CMAKE_COMMAND} -DHEVSIM=$<TARGET_FILE:hevsim_cli>
                     -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work
                     -P ${_script})
    set_tests_properties(cli_${_name} PROPERTIES LABELS cli)
  endforeach()
  # hevsim fleet under mpirun (the launcher is found whether or not the
  # build has MPI: without it, the refusal is tested)
  if(NOT MPIEXEC_EXECUTABLE)
    find_program(MPIEXEC_EXECUTABLE NAMES mpirun mpiexec)
  endif()
  if(MPIEXEC_EXECUTABLE)
    add_test(NAME cli_fleet_mpi
             COMMAND ${CMAKE_COMMAND} -DHEVSIM=$<TARGET_FILE:hevsim_cli> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
                     -DHAVE_MPI=${HEVSIM_HAVE_MPI}
                     -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi/fleet_mpi.cmake)
    set_tests_properties(cli_fleet_mpi PROPERTIES LABELS cli)
    if(HEVSIM_SANITIZE)
      # LeakSanitizer reports Open MPI's own allocations left at MPI_Finalize
      set_tests_properties(cli_fleet_mpi PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
    endif()
  endif()
endif()

add_subdirectory(python)
add_subdirectory(docs)
add_subdirectory(${PROJECT_SOURCE_DIR}/examples ${CMAKE_CURRENT_BINARY_DIR}/examples)

# Extra tests (install, symbols, header) are added by tests/extra.cmake when present.
include(${CMAKE_CURRENT_SOURCE_DIR}/extra.cmake OPTIONAL)
