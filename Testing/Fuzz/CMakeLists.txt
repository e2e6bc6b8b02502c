# Robustness suite (label "fuzz"): a fixed, seeded budget of random and mutated inputs to every
# core algorithm (um_fuzz_cores) and of mutated files to the urbanmesh CLI (fuzz_cli.py), plus
# the inputs that once failed (Testing/Data/Fuzz). Its real run is in a build configured with
# -DURBANMESH_SANITIZE=ON (ASan + UBSan on our code; scripts/test.sh does it in CI); a normal
# build runs a short smoke version so a broken harness shows up in every ctest.
add_executable(um_fuzz_cores FuzzCores.cxx)
target_link_libraries(um_fuzz_cores PRIVATE UrbanMeshCore um_synthetic)

set(_corpus "${PROJECT_SOURCE_DIR}/Testing/Data/Fuzz")
set(_seed 20261219)
if(URBANMESH_SANITIZE)
  # Measured in this build (machine shared, so CPU times): the 4,019 core cases 165 s of CPU,
  # 1,287 CLI cases about 95 s, the cold build of both targets 194 s: about 5 minutes on 2 cores.
  set(_core_cases 4000)
  set(_cli_cases 1200)
else()
  set(_core_cases 300)
  set(_cli_cases 40)
endif()
math(EXPR _core_cases "${_core_cases} * ${URBANMESH_FUZZ_SCALE}")
math(EXPR _cli_cases "${_cli_cases} * ${URBANMESH_FUZZ_SCALE}")

# Sanitizer reports must fail a case whatever the exit code the tool would give: exit 86 and
# the report text (fuzz_cli.py looks for it); UBSan aborts, so that um_fuzz_cores' signal handler
# names the failing case. A failed huge allocation returns null as malloc
# does (the code must then report an error), instead of ASan's out-of-memory abort. Leaks are
# reported too, except inside VTK's readers (lsan.supp).
set(_san_env
  "ASAN_OPTIONS=exitcode=86:abort_on_error=0:allocator_may_return_null=1:detect_leaks=1:strict_string_checks=1"
  "UBSAN_OPTIONS=exitcode=86:print_stacktrace=1:halt_on_error=1:abort_on_error=1"
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")

add_test(NAME fuzz.cores
  COMMAND um_fuzz_cores --cases ${_core_cases} --seed ${_seed} --time-limit 20 --corpus "${_corpus}")
add_test(NAME fuzz.cli
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_cli.py"
    --exe "$<TARGET_FILE:urbanmesh>" --corpus "${_corpus}" --cases ${_cli_cases} --seed ${_seed}
    --time-limit 20 --jobs 2 --workdir "${CMAKE_CURRENT_BINARY_DIR}/cli-work")
set_tests_properties(fuzz.cores fuzz.cli PROPERTIES
  LABELS "fuzz" TIMEOUT 1200 ENVIRONMENT "${_san_env}")
