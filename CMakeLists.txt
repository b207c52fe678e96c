cmake_minimum_required(VERSION 3.25)
project(camboost VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Radial-piston cam-lobe hydraulic transformer simulator")

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_CXX_STANDARD 17) # examples/*.cpp: the public headers from C++
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(CAMBOOST_WERROR "Treat warnings as errors" OFF)
option(CAMBOOST_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CAMBOOST_WERROR)
  add_compile_options(-Werror)
endif()
if(CAMBOOST_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# ---- fuzzing and memcheck (make fuzz, make memcheck) ---------------------------
# CAMBOOST_FUZZ: everything instrumented for libFuzzer with ASan + UBSan (clang
# only), and the targets of tests/fuzz built (see the end of this file).
# CAMBOOST_VALGRIND: the CLI tests run the tool under valgrind memcheck, one
# log per process in BUILD/memcheck/ (make memcheck reads them).
option(CAMBOOST_FUZZ "Build the libFuzzer targets of tests/fuzz (clang, ASan + UBSan)" OFF)
option(CAMBOOST_VALGRIND "Run the CLI tests under valgrind memcheck" OFF)
if(CAMBOOST_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CAMBOOST_FUZZ needs clang: cmake -DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
set(CAMBOOST_CLI_UNDER_TEST $<TARGET_FILE:camboost>)
if(CAMBOOST_VALGRIND)
  find_program(VALGRIND valgrind REQUIRED)
  # a wrapper in place of the binary, beside it (tests find the library there)
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/memcheck)
  file(WRITE ${CMAKE_BINARY_DIR}/camboost-memcheck
       "#!/bin/sh\n"
       "# camboost under valgrind memcheck (CAMBOOST_VALGRIND=ON): errors and definite\n"
       "# leaks go to memcheck/PID.log; exit 99 on an error\n"
       "exec ${VALGRIND} --tool=memcheck -q --error-exitcode=99 --leak-check=full \\\n"
       "  --errors-for-leak-kinds=definite --show-leak-kinds=definite \\\n"
       "  --log-file=${CMAKE_BINARY_DIR}/memcheck/%p.log ${CMAKE_BINARY_DIR}/camboost \"$@\"\n")
  file(CHMOD ${CMAKE_BINARY_DIR}/camboost-memcheck
       PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  set(CAMBOOST_CLI_UNDER_TEST ${CMAKE_BINARY_DIR}/camboost-memcheck)
endif()

# M_PI and friends under -std=c17
add_compile_definitions(_POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)

find_package(GSL REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS C)
find_package(PkgConfig REQUIRED)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
# NLopt for design optimisation (camboost optimize)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)

# SUNDIALS CVODES (CVODE with quadratures; Debian's libsundials-dev, 6.4:
# no CMake package config there, so the libraries one by one) for the
# time-domain model.
find_path(SUNDIALS_INCLUDE_DIR cvodes/cvodes.h REQUIRED)
set(SUNDIALS_LIBRARIES)
foreach(lib sundials_cvodes sundials_nvecserial sundials_sunmatrixdense sundials_sunlinsoldense)
  find_library(SUNDIALS_${lib} ${lib} REQUIRED)
  list(APPEND SUNDIALS_LIBRARIES ${SUNDIALS_${lib}})
endforeach()

# HDF5 output (cb_hdf5_write_table, map --hdf5) with the serial HDF5 C
# library (Debian's libhdf5-dev: pkg-config module hdf5-serial; plain `hdf5`
# elsewhere). Optional: ON when found; without it the library is built and
# cb_hdf5_available() says 0.
pkg_check_modules(CB_HDF5 QUIET IMPORTED_TARGET hdf5-serial)
if(NOT CB_HDF5_FOUND)
  pkg_check_modules(CB_HDF5 QUIET IMPORTED_TARGET hdf5)
endif()
option(CAMBOOST_HDF5 "HDF5 output (libhdf5-dev)" ${CB_HDF5_FOUND})
if(CAMBOOST_HDF5 AND NOT CB_HDF5_FOUND)
  message(FATAL_ERROR "CAMBOOST_HDF5=ON needs the HDF5 C library (Debian: libhdf5-dev)")
endif()
set(CAMBOOST_HDF5_LIBRARIES)
if(CAMBOOST_HDF5)
  set(CAMBOOST_HDF5_LIBRARIES PkgConfig::CB_HDF5)
  set_property(SOURCE ${PROJECT_SOURCE_DIR}/src/output_hdf5.c APPEND PROPERTY
               COMPILE_DEFINITIONS CAMBOOST_HAVE_HDF5=1)
endif()
message(STATUS "camboost: HDF5 output ${CAMBOOST_HDF5}")

# The one version: camboost/version.h is generated from it.
configure_file(${PROJECT_SOURCE_DIR}/include/camboost/version.h.in
               ${PROJECT_BINARY_DIR}/include/camboost/version.h @ONLY)
set(CAMBOOST_INCLUDE_DIRS ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include)

# The library: every src/*.c (one file per sub-model). Hidden visibility by
# default: only the declarations of the public headers are exported
# (camboost/export.h).
file(GLOB CAMBOOST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.c)
# Open MPI for sweeps over several machines (src/sweep_mpi.c, only with it).
find_package(MPI COMPONENTS C QUIET)
option(CAMBOOST_MPI "Build the sweep's MPI distribution (Open MPI)" ${MPI_C_FOUND})
if(CAMBOOST_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
else()
  list(REMOVE_ITEM CAMBOOST_SOURCES ${PROJECT_SOURCE_DIR}/src/sweep_mpi.c)
endif()
add_library(camboost_objects OBJECT ${CAMBOOST_SOURCES})
set_target_properties(camboost_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
  C_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(camboost_objects
  PUBLIC ${CAMBOOST_INCLUDE_DIRS}
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(camboost_objects PUBLIC GSL::gsl PkgConfig::JANSSON OpenMP::OpenMP_C m)
target_include_directories(camboost_objects PRIVATE ${SUNDIALS_INCLUDE_DIR})
target_link_libraries(camboost_objects PUBLIC ${SUNDIALS_LIBRARIES})
target_link_libraries(camboost_objects PUBLIC ${CAMBOOST_HDF5_LIBRARIES})
target_link_libraries(camboost_objects PUBLIC PkgConfig::NLOPT)
if(CAMBOOST_MPI)
  target_link_libraries(camboost_objects PUBLIC MPI::MPI_C)
  target_compile_definitions(camboost_objects PRIVATE CAMBOOST_HAVE_MPI=1)
endif()

add_library(camboost_static STATIC $<TARGET_OBJECTS:camboost_objects>)
add_library(camboost_shared SHARED $<TARGET_OBJECTS:camboost_objects>)
foreach(lib camboost_static camboost_shared)
  set_target_properties(${lib} PROPERTIES OUTPUT_NAME camboost)
  target_include_directories(${lib} PUBLIC ${CAMBOOST_INCLUDE_DIRS})
  target_link_libraries(${lib} PUBLIC GSL::gsl PkgConfig::JANSSON OpenMP::OpenMP_C m)
  target_link_libraries(${lib} PUBLIC ${SUNDIALS_LIBRARIES})
  target_link_libraries(${lib} PUBLIC ${CAMBOOST_HDF5_LIBRARIES})
  target_link_libraries(${lib} PUBLIC PkgConfig::NLOPT)
  if(CAMBOOST_MPI)
    target_link_libraries(${lib} PUBLIC MPI::MPI_C)
  endif()
endforeach()
set_target_properties(camboost_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

# The command-line tool, build/camboost.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.c)
add_executable(camboost ${CLI_SOURCES})
target_include_directories(camboost PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src/cli)
target_link_libraries(camboost PRIVATE camboost_static)
# option tables list only the members they use; the rest are zero
target_compile_options(camboost PRIVATE -Wno-missing-field-initializers)
set_target_properties(camboost PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Benchmark (make bench), not a test.
add_executable(camboost_bench ${PROJECT_SOURCE_DIR}/bench/bench.c)
target_include_directories(camboost_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(camboost_bench PRIVATE camboost_static)

# Tests: one cmocka program per tests/test_*.c, and the CLI scripts.
enable_testing()

# Examples double as regression tests: each prints a result compared with
# its stored answer file examples/NAME.out.
file(GLOB EXAMPLE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.c
     ${PROJECT_SOURCE_DIR}/examples/*.cpp)
foreach(src ${EXAMPLE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE camboost_static)
  add_test(NAME example_${name}
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/answer.sh
                   $<TARGET_FILE:example_${name}> ${PROJECT_SOURCE_DIR}/examples/${name}.out)
endforeach()
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/test_*.c)
foreach(src ${TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE camboost_static PkgConfig::CMOCKA)
  target_compile_definitions(${name} PRIVATE
    CB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CB_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")
endforeach()
if(CAMBOOST_HDF5) # test_hdf5 reads the files back with the HDF5 C API
  target_compile_definitions(test_hdf5 PRIVATE CAMBOOST_HAVE_HDF5=1)
endif()
file(GLOB CLI_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/cli/test_*.sh)
foreach(script ${CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli_${name} COMMAND bash ${script} ${CAMBOOST_CLI_UNDER_TEST} ${PROJECT_SOURCE_DIR})
endforeach()

# ---- Install and find ---------------------------------------------------------
# `cmake --install build [--prefix DIR]` (or `make install PREFIX=DIR`), the
# GNU layout: bin/camboost; lib/libcamboost.so.0 and libcamboost.a;
# include/camboost/*.h; share/camboost/{designs,examples}; the docs in
# share/doc/camboost; lib/pkgconfig/camboost.pc; and lib/cmake/camboost, the
# CMake package (find_package(camboost): camboost::camboost, the shared
# library, and camboost::camboost_static). The installed tree is relocatable:
# the library finds its data beside itself (src/datadir.c).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# What the library needs to find its data (the order is in camboost/datadir.h):
# the data directory relative to the installed program and library, the
# configured one, and this source and build tree.
file(RELATIVE_PATH CAMBOOST_DATADIR_FROM_BINDIR ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/camboost)
file(RELATIVE_PATH CAMBOOST_DATADIR_FROM_LIBDIR ${CMAKE_INSTALL_FULL_LIBDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/camboost)
set_property(SOURCE ${PROJECT_SOURCE_DIR}/src/datadir.c APPEND PROPERTY COMPILE_DEFINITIONS
  CAMBOOST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CAMBOOST_BINARY_DIR="${PROJECT_BINARY_DIR}"
  CAMBOOST_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/camboost"
  CAMBOOST_DATADIR_FROM_BINDIR="${CAMBOOST_DATADIR_FROM_BINDIR}"
  CAMBOOST_DATADIR_FROM_LIBDIR="${CAMBOOST_DATADIR_FROM_LIBDIR}")

# The interfaces the installed targets carry: the include directories of the
# build tree only while building (an installed target gets include/ from
# install(TARGETS ... INCLUDES)); the shared library's dependencies stay
# private (it carries them itself), the static library's go with it.
foreach(lib camboost_static camboost_shared)
  set_property(TARGET ${lib} PROPERTY INTERFACE_INCLUDE_DIRECTORIES
               "$<BUILD_INTERFACE:${CAMBOOST_INCLUDE_DIRS}>")
endforeach()
set_property(TARGET camboost_shared PROPERTY INTERFACE_LINK_LIBRARIES "")

# The static library's dependencies, as the build found them, in the forms
# camboost.pc (Requires.private, Libs.private) and camboostConfig.cmake
# (find_dependency, pkg-config modules) give them to its users.
set(CAMBOOST_PC_REQUIRES "")
set(CAMBOOST_PC_LIBS_PRIVATE "")
set(CAMBOOST_CONFIG_FIND "")
set(CAMBOOST_CONFIG_PKG_MODULES "")
get_target_property(CAMBOOST_STATIC_DEPS camboost_static INTERFACE_LINK_LIBRARIES)
foreach(dep IN LISTS CAMBOOST_STATIC_DEPS)
  string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" dep "${dep}")
  if(dep STREQUAL "GSL::gsl")
    list(APPEND CAMBOOST_PC_REQUIRES gsl)
    string(APPEND CAMBOOST_CONFIG_FIND "find_dependency(GSL)\n")
  elseif(dep STREQUAL "OpenMP::OpenMP_C")
    list(APPEND CAMBOOST_PC_LIBS_PRIVATE ${OpenMP_C_FLAGS})
    string(APPEND CAMBOOST_CONFIG_FIND "find_dependency(OpenMP COMPONENTS C)\n")
  elseif(dep STREQUAL "MPI::MPI_C") # CAMBOOST_MPI: the libraries FindMPI found
    foreach(mpilib IN LISTS MPI_C_LIBRARIES)
      get_filename_component(dir "${mpilib}" DIRECTORY)
      get_filename_component(name "${mpilib}" NAME_WE)
      string(REGEX REPLACE "^lib" "" name "${name}")
      if(NOT dir IN_LIST CMAKE_C_IMPLICIT_LINK_DIRECTORIES)
        list(APPEND CAMBOOST_PC_LIBS_PRIVATE "-L${dir}")
      endif()
      list(APPEND CAMBOOST_PC_LIBS_PRIVATE "-l${name}")
    endforeach()
    string(APPEND CAMBOOST_CONFIG_FIND "find_dependency(MPI COMPONENTS C)\n")
  elseif(dep MATCHES "^PkgConfig::(.+)$") # pkg_check_modules(PREFIX ... module)
    set(module "${${CMAKE_MATCH_1}_MODULE_NAME}")
    list(APPEND CAMBOOST_PC_REQUIRES ${module})
    list(APPEND CAMBOOST_CONFIG_PKG_MODULES "${CMAKE_MATCH_1}:${module}")
  elseif(IS_ABSOLUTE "${dep}") # a library file found by find_library
    get_filename_component(dir "${dep}" DIRECTORY)
    get_filename_component(name "${dep}" NAME_WE)
    string(REGEX REPLACE "^lib" "" name "${name}")
    if(NOT dir IN_LIST CMAKE_C_IMPLICIT_LINK_DIRECTORIES)
      list(APPEND CAMBOOST_PC_LIBS_PRIVATE "-L${dir}")
    endif()
    list(APPEND CAMBOOST_PC_LIBS_PRIVATE "-l${name}")
  elseif(dep MATCHES "^-") # a flag
    list(APPEND CAMBOOST_PC_LIBS_PRIVATE "${dep}")
  elseif(NOT TARGET "${dep}" AND NOT dep MATCHES "[:$<>]") # a plain name: m
    list(APPEND CAMBOOST_PC_LIBS_PRIVATE "-l${dep}")
  else()
    message(FATAL_ERROR "camboost_static links ${dep}: say in this block how its "
                        "users find it (camboost.pc, camboostConfig.cmake)")
  endif()
endforeach()
list(JOIN CAMBOOST_PC_REQUIRES " " CAMBOOST_PC_REQUIRES)
list(JOIN CAMBOOST_PC_LIBS_PRIVATE " " CAMBOOST_PC_LIBS_PRIVATE)

set(CAMBOOST_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/camboost)
set_target_properties(camboost_shared PROPERTIES EXPORT_NAME camboost)
set_target_properties(camboost_static PROPERTIES EXPORT_NAME camboost_static)
install(TARGETS camboost_shared camboost_static EXPORT camboostTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS camboost RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/camboost
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/include/camboost/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/camboost)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/designs ${PROJECT_SOURCE_DIR}/examples
        DESTINATION ${CMAKE_INSTALL_DATADIR}/camboost)
file(GLOB CAMBOOST_DOCS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/COPYING ${CAMBOOST_DOCS}
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The man page and the bash completion.
install(FILES ${PROJECT_SOURCE_DIR}/docs/camboost.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${PROJECT_SOURCE_DIR}/completion/camboost.bash RENAME camboost
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
# The Python package (python/camboost) in CAMBOOST_INSTALL_PYTHONDIR, by
# default lib/python3/dist-packages (on sys.path for PREFIX=/usr on Debian;
# PYTHONPATH=PREFIX/lib/python3/dist-packages otherwise), with _install.py
# telling it where the shared library is, relative to the package.
set(CAMBOOST_INSTALL_PYTHONDIR "lib/python3/dist-packages" CACHE STRING
    "Python package directory, relative to the prefix")
file(RELATIVE_PATH CAMBOOST_LIBDIR_FROM_PYTHON
     ${CMAKE_INSTALL_PREFIX}/${CAMBOOST_INSTALL_PYTHONDIR}/camboost ${CMAKE_INSTALL_FULL_LIBDIR})
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/python/_install.py
     CONTENT "# written by the install: the shared library, relative to this package\nLIBDIR = \"@CAMBOOST_LIBDIR_FROM_PYTHON@\"\n" @ONLY)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/camboost
        DESTINATION ${CAMBOOST_INSTALL_PYTHONDIR} FILES_MATCHING PATTERN "*.py"
        PATTERN "__pycache__" EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/python/_install.py
        DESTINATION ${CAMBOOST_INSTALL_PYTHONDIR}/camboost)
# The API reference (Doxygen HTML) in share/doc/camboost/api when it has been
# built into this build tree (`make docs BUILD=...`, or the target `docs`
# where doxygen is found: cmake --build BUILD --target docs); a plain install
# needs no doxygen and then has no api/.
set(CAMBOOST_API_HTML ${PROJECT_BINARY_DIR}/docs/api/html)
find_program(DOXYGEN_EXECUTABLE doxygen)
if(DOXYGEN_EXECUTABLE)
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/docs/api
    COMMAND ${CMAKE_COMMAND} -E env CAMBOOST_DOCS_OUT=${PROJECT_BINARY_DIR}/docs/api
            ${DOXYGEN_EXECUTABLE} docs/Doxyfile
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "API reference: ${CAMBOOST_API_HTML}/index.html" VERBATIM)
endif()
install(DIRECTORY ${CAMBOOST_API_HTML}/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/api OPTIONAL)

# pkg-config: camboost.pc, written at install time so that its prefix is the
# one installed into (`cmake --install --prefix` included). The static
# library's dependencies go in the .private fields: `pkg-config --static`.
foreach(dir LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${dir}}")
    set(CAMBOOST_PC_${dir} "${CMAKE_INSTALL_${dir}}")
  else()
    set(CAMBOOST_PC_${dir} "\${prefix}/${CMAKE_INSTALL_${dir}}")
  endif()
endforeach()
set(CAMBOOST_PC_PREFIX "@CAMBOOST_PC_PREFIX@") # kept for the install step
configure_file(${PROJECT_SOURCE_DIR}/camboost.pc.in ${PROJECT_BINARY_DIR}/camboost.pc.stage @ONLY)
install(CODE "set(CAMBOOST_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
  configure_file(\"${PROJECT_BINARY_DIR}/camboost.pc.stage\" \"${PROJECT_BINARY_DIR}/camboost.pc\" @ONLY)")
install(FILES ${PROJECT_BINARY_DIR}/camboost.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# CMake package: the targets, and a config that finds what the static
# library links (camboost.pc's Requires.private, as CMake targets).
install(EXPORT camboostTargets NAMESPACE camboost:: DESTINATION ${CAMBOOST_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/camboostConfig.cmake.in
  ${PROJECT_BINARY_DIR}/camboostConfig.cmake INSTALL_DESTINATION ${CAMBOOST_CMAKEDIR})
# 0.x: a new minor version may change the API
write_basic_package_version_file(${PROJECT_BINARY_DIR}/camboostConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/camboostConfig.cmake
              ${PROJECT_BINARY_DIR}/camboostConfigVersion.cmake
        DESTINATION ${CAMBOOST_CMAKEDIR})
# ---- fuzz targets (CAMBOOST_FUZZ=ON; make fuzz runs them) ----------------------
if(CAMBOOST_FUZZ)
  file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/fuzz/fuzz_*.c)
  set(FUZZ_TARGETS)
  foreach(src ${FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src/cli)
    if(name STREQUAL "fuzz_options") # the CLI's option parser
      target_sources(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src/cli/cli.c)
      target_compile_options(${name} PRIVATE -Wno-missing-field-initializers)
    endif()
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${name} PRIVATE camboost_static)
    list(APPEND FUZZ_TARGETS ${name})
  endforeach()
  add_custom_target(fuzz_targets DEPENDS ${FUZZ_TARGETS})
endif()
