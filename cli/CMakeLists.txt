# cli — the dogbox command: argument parsing and the commands, over libdogbox
add_executable(dogbox main.c input_error.c cli_value.c signals.c results.c cmd_drum.c cmd_lap.c cmd_optimise.c cmd_strength.c
               cmd_teeth.c cmd_track.c)
target_compile_definitions(dogbox PRIVATE DOGBOX_VERSION="${PROJECT_VERSION}")
target_link_libraries(dogbox PRIVATE dogbox_static)
# the executable sits at the top of the build tree: build/dogbox
set_target_properties(dogbox PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS dogbox)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/data/ DESTINATION share/dogbox)
