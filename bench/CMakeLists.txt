# Benchmarks print figures; they are built with the project but never run by
# the tests (run them by hand: build/bench/bench_analytic [repetitions]).
add_executable(bench_analytic bench_analytic.c load.c)
target_link_libraries(bench_analytic PRIVATE dogbox_static)
add_executable(bench_gears bench_gears.c load.c)
target_link_libraries(bench_gears PRIVATE dogbox_static)
add_executable(bench_lapsim bench_lapsim.c load.c)
target_link_libraries(bench_lapsim PRIVATE dogbox_static)
add_executable(bench_fea bench_fea.c load.c)
target_link_libraries(bench_fea PRIVATE dogbox_static OpenMP::OpenMP_C)
add_executable(bench_optimise bench_optimise.c load.c)
target_link_libraries(bench_optimise PRIVATE dogbox_static)
add_executable(bench_drum bench_drum.c load.c)
target_link_libraries(bench_drum PRIVATE dogbox_static)
add_executable(bench_ratio_scan bench_ratio_scan.c)
target_link_libraries(bench_ratio_scan PRIVATE dogbox_static OpenMP::OpenMP_C)
# 1 thread against the default, idle and with a background load (bench/load.c)
add_executable(bench_threads bench_threads.c load.c)
target_link_libraries(bench_threads PRIVATE dogbox_static OpenMP::OpenMP_C)
target_compile_definitions(bench_threads PRIVATE DOGBOX_EXE="$<TARGET_FILE:dogbox>")
add_dependencies(bench_threads dogbox)
# one `dogbox lap` process, the eq. (147) fit cache cold and warm
add_executable(bench_lapcmd bench_lapcmd.c load.c)
target_link_libraries(bench_lapcmd PRIVATE dogbox_static)
target_compile_definitions(bench_lapcmd PRIVATE DOGBOX_EXE="$<TARGET_FILE:dogbox>"
                           DOGBOX_TEST_TMP_DIR="${CMAKE_BINARY_DIR}/test-tmp")
target_include_directories(bench_lapcmd PRIVATE ${CMAKE_SOURCE_DIR}/tests) # test_util.h
add_dependencies(bench_lapcmd dogbox)
# `dogbox design -o DIR` stage by stage (results.json meta.stage_times)
add_executable(bench_design bench_design.c load.c)
target_link_libraries(bench_design PRIVATE dogbox_static)
target_compile_definitions(bench_design PRIVATE DOGBOX_EXE="$<TARGET_FILE:dogbox>"
                           DOGBOX_TEST_TMP_DIR="${CMAKE_BINARY_DIR}/test-tmp")
target_include_directories(bench_design PRIVATE ${CMAKE_SOURCE_DIR}/tests) # test_util.h
add_dependencies(bench_design dogbox)
