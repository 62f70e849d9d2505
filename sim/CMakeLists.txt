# sim — engine, tyre, vehicle, the analytical optimum, the lap simulator, the stochastic optimiser
add_library(sim OBJECT engine.c vehicle.c analytic.c roots.c)
target_include_directories(sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sim PUBLIC core PkgConfig::GSL ${MATH_LIB})
# Ipopt's headers only: analytic.c opens the library on first use (core/lazylib.h)
target_include_directories(sim SYSTEM PRIVATE ${IPOPT_INCLUDE_DIRS})
target_compile_options(sim PRIVATE ${IPOPT_CFLAGS_OTHER})
target_compile_definitions(sim PRIVATE DOGBOX_IPOPT_SONAME="${DOGBOX_IPOPT_SONAME}")
target_sources(sim PRIVATE tyre.c track.c lapsim.c lapsim_car.c lapsim_gearbox.c lapsim_plan.c
            lapsim_braking.c optimise.c optimise_sensitivity.c optimise_quadratic.c trackgen.c segments.c fitcache.c)
# The eq. (147) fit cache (fitcache.h): its key holds a hash of the code the
# fits run (sim/, core/ and the build files that set their flags) and of the
# build (compiler, flags), made again whenever one of those files changes.
target_link_libraries(sim PRIVATE PkgConfig::NETTLE)
file(GLOB DOGBOX_FIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c
     ${CMAKE_CURRENT_SOURCE_DIR}/*.h ${CMAKE_SOURCE_DIR}/core/*.c ${CMAKE_SOURCE_DIR}/core/*.h)
list(SORT DOGBOX_FIT_SOURCES)
list(APPEND DOGBOX_FIT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt
     ${CMAKE_SOURCE_DIR}/CMakeLists.txt)
list(JOIN DOGBOX_FIT_SOURCES "|" DOGBOX_FIT_SOURCE_ARG)
string(TOUPPER "${CMAKE_BUILD_TYPE}" DOGBOX_BUILD_UPPER)
set(DOGBOX_FIT_BUILD "${CMAKE_C_COMPILER_ID} ${CMAKE_C_COMPILER_VERSION} ${CMAKE_SYSTEM_PROCESSOR} ${CMAKE_BUILD_TYPE} ${CMAKE_C_FLAGS} ${CMAKE_C_FLAGS_${DOGBOX_BUILD_UPPER}} sanitize=${DOGBOX_SANITIZE}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fitcache_build.h
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fitcache_build.h
          "-DSOURCES=${DOGBOX_FIT_SOURCE_ARG}" "-DBUILD=${DOGBOX_FIT_BUILD}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/fitcache_build.cmake
  DEPENDS ${DOGBOX_FIT_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/fitcache_build.cmake
  COMMENT "the code hash of the eq. (147) fit cache" VERBATIM)
target_sources(sim PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/fitcache_build.h)
target_include_directories(sim PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
# OpenMP: the optimiser evaluates its candidates in parallel (optimise.c)
target_link_libraries(sim PUBLIC OpenMP::OpenMP_C PRIVATE parallel)
# The simulator never reads errno: without it GCC inlines sqrt (a single
# instruction) instead of calling libm to set errno on a negative argument.
# The values are the same bit for bit.
target_compile_options(sim PRIVATE -fno-math-errno)
