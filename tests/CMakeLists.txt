# One test program per module (cmocka), plus end-to-end tests of the CLI.
# Every test links the static libdogbox (the tests of a module may use its
# internal headers: the modules' folders are on the include path).
# Each test makes its scratch folders (unique: mkdtemp) in the build tree's
# test-tmp, never in the shared /tmp (test_util.h: test_scratch_dir).
set(DOGBOX_TEST_TMP ${CMAKE_BINARY_DIR}/test-tmp)
file(MAKE_DIRECTORY ${DOGBOX_TEST_TMP})
function(dogbox_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE dogbox_static PkgConfig::CMOCKA ${ARGN})
  target_compile_definitions(${name} PRIVATE DOGBOX_TEST_TMP_DIR="${DOGBOX_TEST_TMP}")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

# An end-to-end test of the dogbox binary: it runs DOGBOX_BIN and reads the
# source tree's data and checkers.
function(dogbox_cli_test name)
  dogbox_test(${name})
  target_compile_definitions(${name} PRIVATE DOGBOX_BIN="$<TARGET_FILE:dogbox>"
                                             DOGBOX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(${name} dogbox)
endfunction()

dogbox_test(test_engine)
dogbox_test(test_analytic)
dogbox_test(test_optimise OpenMP::OpenMP_C Threads::Threads)
# the plots' axis ranges; a hang in PLplot's tick loop is a failure, not a wait
dogbox_test(test_plot)
set_tests_properties(test_plot PROPERTIES TIMEOUT 120)
dogbox_test(test_config)
# every refusal of the track, cone map, spectrum and material readers
dogbox_test(test_readers)
target_compile_definitions(test_config PRIVATE DOGBOX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
dogbox_cli_test(test_cli)
# the output folder under injected faults: renames, a file-size limit, signals, concurrent runs
dogbox_cli_test(test_outdir)
dogbox_test(test_geartooth)
# assimp's importer reads the meshes back (the library opens assimp itself only to write)
dogbox_test(test_cad_out PkgConfig::ASSIMP)
target_compile_definitions(test_cad_out PRIVATE DOGBOX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
dogbox_test(test_fea)
dogbox_test(test_parallel ${CMAKE_DL_LIBS})
dogbox_test(test_tyre)
dogbox_test(test_lapsim)
# the eq. (147) fit cache (sim/fitcache.h); nettle for the checksums it forges
dogbox_test(test_fitcache PkgConfig::NETTLE)
target_compile_definitions(test_lapsim PRIVATE DOGBOX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
dogbox_cli_test(test_cli_lap)
dogbox_test(test_strength)
dogbox_cli_test(test_cli_strength)
dogbox_cli_test(test_cli_optimise)
dogbox_test(test_teeth)
dogbox_cli_test(test_cli_teeth)
dogbox_test(test_trackgen)
dogbox_cli_test(test_cli_track)
dogbox_test(test_shiftdrum PkgConfig::ASSIMP)
target_compile_definitions(test_shiftdrum PRIVATE DOGBOX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
dogbox_cli_test(test_cli_drum)
# issue 14: every car in data/cars and the issue's car design at a coarse setting
dogbox_cli_test(test_cli_cars)
# the option table, its help, the man page, the progress printer (cli/)
dogbox_cli_test(test_cli_help)
target_link_libraries(test_cli_help PRIVATE dogbox_cli)
# the design steps through the library, on two cars (design_cars.h)
dogbox_test(test_core)
dogbox_test(test_design)
dogbox_test(test_design_laps)

# The fuzz targets' replay of their seed and regression corpora (tests/fuzz/).
add_subdirectory(fuzz)

# The installed package: `cmake --install` into a temporary prefix, a program
# outside the tree built against it (CMake and pkg-config) runs a design step.
if(DOGBOX_SANITIZE)
  set(DOGBOX_CONSUMER_FLAGS "-fsanitize=address,undefined -fno-omit-frame-pointer")
endif()
if(CMAKE_C_FLAGS MATCHES "--coverage") # scripts/coverage.sh: the library needs gcov's runtime
  string(APPEND DOGBOX_CONSUMER_FLAGS " --coverage")
endif()
add_test(NAME test_install
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_COMMAND} $<TARGET_FILE:dogbox> "${DOGBOX_CONSUMER_FLAGS}")

# The acceleration event against an independent quasi-steady model (issue 14).
add_test(NAME test_accel_budget
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_accel_budget.sh $<TARGET_FILE:dogbox>
                 ${CMAKE_SOURCE_DIR} ${DOGBOX_TEST_TMP})

# The Python binding against the built library and the command.
add_test(NAME test_python COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_python.py)
set(DOGBOX_PYTHON_ENV DOGBOX_LIB=$<TARGET_FILE:dogbox_shared> DOGBOX_BIN=$<TARGET_FILE:dogbox>)
if(DOGBOX_SANITIZE)
  # an instrumented library in an uninstrumented interpreter: its runtimes
  # first, and no leak report of the interpreter's own allocations
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE DOGBOX_ASAN_RT OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libubsan.so
                  OUTPUT_VARIABLE DOGBOX_UBSAN_RT OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND DOGBOX_PYTHON_ENV "LD_PRELOAD=${DOGBOX_ASAN_RT} ${DOGBOX_UBSAN_RT}"
       ASAN_OPTIONS=detect_leaks=0:abort_on_error=1)
endif()
set_tests_properties(test_python PROPERTIES ENVIRONMENT "${DOGBOX_PYTHON_ENV}")
add_dependencies(dogbox dogbox_shared) # the tests run both

# Fault injection into the writers: every write(2), fsync(2) and rename(2) of
# gear, lap --telemetry, drum and track generate failing in turn (an
# LD_PRELOAD shim); each run exits 1 and leaves none of its files.
add_library(fault_shim SHARED fault/fault_shim.c)
target_link_libraries(fault_shim PRIVATE dl)
# the shim must export write, fsync and rename (the tree's default is hidden)
set_target_properties(fault_shim PROPERTIES C_VISIBILITY_PRESET default)
# every allocation of each reader failing in turn (malloc_shim.so, which
# test_oom preloads into itself)
add_library(malloc_shim SHARED fault/malloc_shim.c)
target_link_libraries(malloc_shim PRIVATE dl)
set_target_properties(malloc_shim PROPERTIES C_VISIBILITY_PRESET default)
# the shim must not be instrumented: it stands in front of the allocator
target_compile_options(malloc_shim PRIVATE -fno-sanitize=all)
target_link_options(malloc_shim PRIVATE -fno-sanitize=all)
dogbox_test(test_oom ${CMAKE_DL_LIBS})
target_compile_definitions(test_oom PRIVATE DOGBOX_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                            DOGBOX_MALLOC_SHIM="$<TARGET_FILE:malloc_shim>")
add_dependencies(test_oom malloc_shim)
# the same through the command line: exit 1, a message, nothing written
add_test(NAME test_oom_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault/oom.sh $<TARGET_FILE:dogbox>
                 $<TARGET_FILE:malloc_shim> ${CMAKE_SOURCE_DIR}/data)
add_test(NAME test_faults
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault/faults.sh $<TARGET_FILE:dogbox>
                 $<TARGET_FILE:fault_shim>)
# The report of a design (tests/test_report.py) and report.html in a real
# browser (tests/test_report_browser.py, Chromium through chromedriver), on
# two designs made once for both: the default car with every stage (the
# optimiser and the FE coarse, to keep it quick) and report.pdf, and the
# RGP007 YFZ450 car (a 450 cc single) with the car file's gearbox and no FE,
# both with report.pdf.
# Their stderr (not a terminal: one line per stage) is kept in DIR.stderr.
# (The MUR 2014 CBR600 car spins on FSG, the report track, with main's
# simulator: branch lap's driver fixes are not in yet.)
set(DOGBOX_REPORT_DIR ${CMAKE_BINARY_DIR}/test-report)
add_test(NAME report_design
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_logged.sh ${DOGBOX_REPORT_DIR}/default.stderr
                 $<TARGET_FILE:dogbox> design -o ${DOGBOX_REPORT_DIR}/default
                 --set fea.mesh_size_mm=10 --set fea.root_size_mm=4 --set fea.layers=2
                 --set optimiser.evaluations=4 --set optimiser.sensitivity_loss=1e-6
                 "--set" "optimiser.tracks=[{name: FSI, reference_lap_s: 15.6}]")
add_test(NAME report_design_light
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_logged.sh ${DOGBOX_REPORT_DIR}/rgp007.stderr
                 $<TARGET_FILE:dogbox> design ${CMAKE_SOURCE_DIR}/data/cars/rgp007_yfz450.yaml
                 --gears 3 -o ${DOGBOX_REPORT_DIR}/rgp007 --set optimiser.in_design=no
                 --set fea.in_design=no)
set_tests_properties(report_design report_design_light PROPERTIES FIXTURES_SETUP report)
add_test(NAME test_report
         COMMAND sh -c "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_report.py ${DOGBOX_REPORT_DIR}/default && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_report.py ${DOGBOX_REPORT_DIR}/rgp007")
add_test(NAME test_report_browser
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_report_browser.py
                 ${DOGBOX_REPORT_DIR}/default ${DOGBOX_REPORT_DIR}/rgp007)
# The shop files of both designs read back by independent readers: every
# gear's and dog ring's DXF (ezdxf), STL (numpy-stl: closed, its volume) and
# STEP (tests/step_read.cpp: OpenCASCADE's STEPControl_Reader without
# libdogbox), each volume against results.json's exact one.
find_package(OpenCASCADE REQUIRED COMPONENTS FoundationClasses ModelingData ModelingAlgorithms
             Visualization ApplicationFramework DataExchange)
add_executable(step_read step_read.cpp)
target_include_directories(step_read SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(step_read PRIVATE TKernel TKMath TKG3d TKBRep TKGeomAlgo TKTopAlgo TKXSBase
                      TKSTEP)
# One test per design folder, so that ctest -j reads the two folders' STEP
# files (most of the time: ~1.2 s to parse and ~1.7 s to transfer a gear's
# 2.5 MB file under load) side by side.
add_test(NAME test_shop_files
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_shop_files.py
                 ${DOGBOX_REPORT_DIR}/default $<TARGET_FILE:step_read>)
add_test(NAME test_shop_files_rgp007
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_shop_files.py
                 ${DOGBOX_REPORT_DIR}/rgp007 $<TARGET_FILE:step_read>)
set_tests_properties(test_report test_report_browser test_shop_files test_shop_files_rgp007
                     PROPERTIES FIXTURES_REQUIRED report)
# Sliding gears that engage gears on both sides (issue 15): with a 14 mm
# bore the default car keeps its car file's own arrangement (slider 3-1
# engages 5 and 4, slider 4-2 engages 3 and 1), each with dogs on both
# faces; its shop files and FE load cases read back the same way (the
# check insists on the two two-faced sliders, so it cannot pass vacuously).
add_test(NAME report_design_sliders
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_logged.sh ${DOGBOX_REPORT_DIR}/sliders.stderr
                 $<TARGET_FILE:dogbox> design -o ${DOGBOX_REPORT_DIR}/sliders
                 --set gear_body.bore_diameter_mm=14 --set optimiser.in_design=no
                 --set fea.mesh_size_mm=10 --set fea.root_size_mm=4 --set fea.layers=2)
set_tests_properties(report_design_sliders PROPERTIES FIXTURES_SETUP report_sliders)
add_test(NAME test_shop_files_sliders
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_shop_files.py
                 ${DOGBOX_REPORT_DIR}/sliders $<TARGET_FILE:step_read> --two-faced 2)
set_tests_properties(test_shop_files_sliders PROPERTIES FIXTURES_REQUIRED report_sliders)

# Every code block of the README and docs/ runs as written (tests/test_docs.py)
add_test(NAME test_docs COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_docs.py
                                ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
# the blocks include searches and designs of minutes each (more under ASan)
set_tests_properties(test_docs report_design PROPERTIES TIMEOUT 3600)
if(DOGBOX_SANITIZE)
  set_tests_properties(test_docs PROPERTIES ENVIRONMENT
                       "DOGBOX_PYTHON_LD_PRELOAD=${DOGBOX_ASAN_RT} ${DOGBOX_UBSAN_RT}")
endif()

# The eq. (147) fit cache of every test in the build tree, never in the
# user's $XDG_CACHE_HOME (test_fitcache sets its own folder); the scratch
# folders too: DOGBOX_TEST_TMP for the C and shell tests, TMPDIR for the
# Python ones (tempfile) and mktemp
get_property(DOGBOX_ALL_TESTS DIRECTORY PROPERTY TESTS)
set_property(TEST ${DOGBOX_ALL_TESTS} APPEND PROPERTY ENVIRONMENT
             "DOGBOX_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/cache"
             "DOGBOX_TEST_TMP=${DOGBOX_TEST_TMP}" "TMPDIR=${DOGBOX_TEST_TMP}")
