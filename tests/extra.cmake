# Tests of the packaging and the binary interface, included by
# tests/CMakeLists.txt. Labels:
#   install  install into a scratch prefix; build and run a consumer with
#            pkg-config and with find_package(hevsim), shared and static, with
#            pkg-config from a moved copy of the prefix too, and a C++ consumer
#   abi      exported symbols (hev_ only, versioned, = the header) and SONAME
#   header   the public header compiles alone as C99 and as C++11 (with
#            -Wzero-as-null-pointer-constant)

set(HEV_EXTRA_WORK ${CMAKE_CURRENT_BINARY_DIR}/extra_work)
set(HEV_INSTALL_PREFIX ${HEV_EXTRA_WORK}/prefix)

# ------------------------------------------------------------------ install
set(HEV_NM ${CMAKE_NM})
if(NOT HEV_NM)
  find_program(HEV_NM nm)
endif()
set(HEV_READELF ${CMAKE_READELF})
if(NOT HEV_READELF)
  find_program(HEV_READELF readelf)
endif()
# The C++ compiler of the header test and of the C++ consumer (called
# directly, so the project itself stays C only).
if(CMAKE_CXX_COMPILER)
  set(HEV_CXX ${CMAKE_CXX_COMPILER})
else()
  find_program(HEV_CXX NAMES g++ c++ clang++)
endif()
# install_tree puts the build into the prefix (a fixture), the consumers use it.
add_test(NAME install_tree
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${HEV_INSTALL_PREFIX}
                 -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
                 -DDOCDIR=${CMAKE_INSTALL_DOCDIR}
                 -DVERSION=${PROJECT_VERSION} -DSOVERSION=${PROJECT_VERSION_MAJOR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DNM=${HEV_NM} -DREADELF=${HEV_READELF}
                 -DHAVE_CVODE=${HEVSIM_HAVE_CVODE} -DHAVE_KLU=${HEVSIM_HAVE_KLU}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install.cmake)
set_tests_properties(install_tree PROPERTIES LABELS install FIXTURES_SETUP hevsim_installed)

add_test(NAME install_pkgconfig
         COMMAND ${CMAKE_COMMAND} -DPKG_CONFIG=${PKG_CONFIG_EXECUTABLE} -DCC=${CMAKE_C_COMPILER}
                 -DPREFIX=${HEV_INSTALL_PREFIX} -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                 -DVERSION=${PROJECT_VERSION} -DSANITIZE=${HEVSIM_SANITIZE}
                 -DREADELF=${CMAKE_READELF}
                 -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer.c
                 -DCXX=${HEV_CXX} -DCXX_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer.cpp
                 -DWORK=${HEV_EXTRA_WORK}/pkgconfig
                 -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/install/check_output.cmake
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_pkgconfig.cmake)
add_test(NAME install_find_package
         COMMAND ${CMAKE_COMMAND} -DPREFIX=${HEV_INSTALL_PREFIX} -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                 -DPROJECT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/cmake
                 -DWORK=${HEV_EXTRA_WORK}/find_package
                 -DGENERATOR=${CMAKE_GENERATOR} -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
                 -DCC=${CMAKE_C_COMPILER} -DSANITIZE=${HEVSIM_SANITIZE}
                 -DREADELF=${CMAKE_READELF}
                 -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/install/check_output.cmake
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_cmake.cmake)
set_tests_properties(install_pkgconfig install_find_package PROPERTIES
                     LABELS install FIXTURES_REQUIRED hevsim_installed)

# ---------------------------------------------------------------------- abi
add_test(NAME abi_exports
         COMMAND ${CMAKE_COMMAND} -DNM=${HEV_NM} -DLIB=$<TARGET_FILE:hevsim>
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_exports.cmake)
add_test(NAME abi_exports_match_header
         COMMAND ${CMAKE_COMMAND} -DNM=${HEV_NM} -DLIB=$<TARGET_FILE:hevsim>
                 -DHEADER=${PROJECT_SOURCE_DIR}/include/hevsim/hevsim.h
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_exports.cmake)
add_test(NAME abi_soname
         COMMAND ${CMAKE_COMMAND} -DREADELF=${HEV_READELF} -DLIB=$<TARGET_FILE:hevsim>
                 -DSONAME=libhevsim.so.${PROJECT_VERSION_MAJOR}
                 -DFILENAME=libhevsim.so.${PROJECT_VERSION}
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_soname.cmake)
set_tests_properties(abi_exports abi_exports_match_header abi_soname PROPERTIES LABELS abi)

# The ABI against the committed 1.0 baseline (abi/, docs/abi.md): abidiff
# from abigail-tools, which `make deps` installs.
find_program(HEV_ABIDIFF abidiff)
find_program(HEV_ABIDW abidw)
if(HEV_ABIDIFF AND HEV_ABIDW)
  add_test(NAME abi_baseline
           COMMAND ${CMAKE_COMMAND} -DABIDW=${HEV_ABIDW} -DABIDIFF=${HEV_ABIDIFF} -DOUT=${CMAKE_CURRENT_BINARY_DIR}
                   -DBASELINE=${PROJECT_SOURCE_DIR}/abi/hevsim-1.0.xml
                   -DSUPPRESSIONS=${PROJECT_SOURCE_DIR}/abi/hevsim.abignore -DLIB=$<TARGET_FILE:hevsim>
                   -DHEADERS=${PROJECT_SOURCE_DIR}/include/hevsim
                   -P ${PROJECT_SOURCE_DIR}/tests/abi/check_abi.cmake)
  set_tests_properties(abi_baseline PROPERTIES LABELS abi)
else()
  message(WARNING "abidw/abidiff not found (apt-get install abigail-tools): the test abi_baseline is not built")
endif()
# A program built against the frozen 1.0 header, run on this library.
add_executable(abi_client_1_0 ${PROJECT_SOURCE_DIR}/tests/abi/client_1_0.c)
target_include_directories(abi_client_1_0 BEFORE PRIVATE ${PROJECT_SOURCE_DIR}/abi/1.0/include)
target_link_libraries(abi_client_1_0 PRIVATE hevsim m)
add_test(NAME abi_client_1_0 COMMAND abi_client_1_0)
set_tests_properties(abi_client_1_0 PROPERTIES LABELS abi)

# ------------------------------------------------------------------- header
# The compilers are called directly, so the project itself stays C only.
set(HEV_HEADER_INCLUDES)
foreach(_dir ${HEV_BUILD_INCLUDE_DIRS})          # include/ of the source and build trees
  list(APPEND HEV_HEADER_INCLUDES -I${_dir})
endforeach()
set(HEV_HEADER_FLAGS -Wall -Wextra -pedantic -Werror)
add_test(NAME header_c99
         COMMAND ${CMAKE_C_COMPILER} -std=c99 ${HEV_HEADER_FLAGS} -Wstrict-prototypes
                 ${HEV_HEADER_INCLUDES} -c ${CMAKE_CURRENT_SOURCE_DIR}/header/c99.c
                 -o ${HEV_EXTRA_WORK}/header_c99.o)
if(HEV_CXX)
  add_test(NAME header_cxx11
           COMMAND ${HEV_CXX} -std=c++11 ${HEV_HEADER_FLAGS} -Wzero-as-null-pointer-constant
                   ${HEV_HEADER_INCLUDES}
                   -c ${CMAKE_CURRENT_SOURCE_DIR}/header/cxx.cpp -o ${HEV_EXTRA_WORK}/header_cxx11.o)
else()
  message(WARNING "no C++ compiler found (apt-get install g++): test header_cxx11 will fail")
  add_test(NAME header_cxx11 COMMAND ${CMAKE_COMMAND} -E false)
endif()
set_tests_properties(header_c99 header_cxx11 PROPERTIES LABELS header)
file(MAKE_DIRECTORY ${HEV_EXTRA_WORK})
