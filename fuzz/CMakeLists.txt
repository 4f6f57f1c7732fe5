# Fuzz targets. Each target is a source file that defines LLVMFuzzerTestOneInput (fuzz/<name>.cpp, or beside the
# adapter it fuzzes, e.g. ros/fuzz/), with its seed corpus in fuzz/corpus/<name>/ and the inputs of past findings in
# fuzz/regressions/<name>/ (both committed).
#
# - Every build (GCC too) links each target with replay_main.cpp into fuzz_<name>_replay and registers the test
#   Fuzz.<name>.corpus, which runs the whole corpus and every regression input once; the sanitizer build runs them
#   under AddressSanitizer and UBSan.
# - A build with -DTENTACLES_BUILD_FUZZERS=ON (clang 14, see scripts/fuzz.sh) also links fuzz_<name> with libFuzzer;
#   `cmake --build <dir> --target fuzzers` builds them all.

add_custom_target(fuzzers)

# tentacles_add_fuzz_target(<name> SOURCES <sources...> LIBRARIES <targets...>): callable from any directory
# added after this one. Makes the object library fuzz_<name>_target, fuzz_<name>_replay and, when fuzzing,
# fuzz_<name> (set properties such as CXX_STANDARD on all three where needed).
set(TENTACLES_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")
function(tentacles_add_fuzz_target name)
  cmake_parse_arguments(FUZZ "" "" "LIBRARIES;SOURCES" ${ARGN})
  set(corpus ${TENTACLES_FUZZ_DIR}/corpus/${name})
  if(NOT EXISTS ${corpus})
    message(FATAL_ERROR "fuzz target ${name}: no seed corpus at ${corpus}")
  endif()
  add_library(fuzz_${name}_target OBJECT ${FUZZ_SOURCES})
  target_link_libraries(fuzz_${name}_target PUBLIC ${FUZZ_LIBRARIES})

  add_executable(fuzz_${name}_replay ${TENTACLES_FUZZ_DIR}/replay_main.cpp)
  target_link_libraries(fuzz_${name}_replay PRIVATE fuzz_${name}_target)
  set(inputs ${corpus})
  if(EXISTS ${TENTACLES_FUZZ_DIR}/regressions/${name})
    list(APPEND inputs ${TENTACLES_FUZZ_DIR}/regressions/${name})
  endif()
  add_test(NAME Fuzz.${name}.corpus COMMAND fuzz_${name}_replay ${inputs})
  set_tests_properties(Fuzz.${name}.corpus PROPERTIES PASS_REGULAR_EXPRESSION "replayed [1-9][0-9]* inputs")

  if(TENTACLES_BUILD_FUZZERS)
    add_executable(fuzz_${name} $<TARGET_OBJECTS:fuzz_${name}_target>)
    target_link_libraries(fuzz_${name} PRIVATE ${FUZZ_LIBRARIES})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzzers fuzz_${name})
  endif()
endfunction()

# The targets of the core's adapters. (The ROS nodes' message handlers are in ros/CMakeLists.txt.)
# The io readers: map_server YAML, PGM and PNG pictures, scenarios. Each reads from memory and writes nothing.
tentacles_add_fuzz_target(map_yaml SOURCES map_yaml.cpp LIBRARIES tentacles::io)
tentacles_add_fuzz_target(pgm SOURCES pgm.cpp LIBRARIES tentacles::io)
tentacles_add_fuzz_target(png SOURCES png.cpp LIBRARIES tentacles::io ZLIB::ZLIB)
tentacles_add_fuzz_target(scenario SOURCES scenario.cpp LIBRARIES tentacles::io)

# The command line, in-process and check-only (apps/cli.hpp).
tentacles_add_fuzz_target(command_line SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/command_line.cpp
                          LIBRARIES tentacles_cli_commands)
