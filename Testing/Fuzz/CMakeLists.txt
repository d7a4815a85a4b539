# libFuzzer harnesses (ZOO_ENABLE_FUZZING, Clang): the transfer-function parser, the image readers
# (OpenEXR and PNG, as zoo-compare reads them) and a small mesh through the mapper's default path.
# Testing/Fuzz/run.sh SECONDS runs them; here each runs for ZOO_FUZZ_SECONDS as a test (the CI
# budget), its corpus kept in the build tree between runs and seeded from Testing/Data.
set(ZOO_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz harness runs as a ctest test")

set(_zoo_fuzzers FuzzTransferFunction FuzzImageReader FuzzMesh)
add_executable(FuzzTransferFunction FuzzTransferFunction.cxx)
target_link_libraries(FuzzTransferFunction PRIVATE ZooVolume::Rendering VTK::RenderingVolume)
add_executable(FuzzImageReader FuzzImageReader.cxx)
target_link_libraries(FuzzImageReader PRIVATE ZooVolume::Filters)
add_executable(FuzzMesh FuzzMesh.cxx)
target_link_libraries(FuzzMesh PRIVATE ZooVolume::Rendering VTK::IOLegacy VTK::IOXML
  VTK::RenderingOpenGL2 VTK::RenderingVolume)
zoovolume_link_osmesa_first(FuzzMesh)
vtk_module_autoinit(TARGETS FuzzMesh MODULES VTK::RenderingOpenGL2)
foreach (_fuzzer IN LISTS _zoo_fuzzers)
  target_link_options(${_fuzzer} PRIVATE -fsanitize=fuzzer)
  add_test(NAME ZooVolume::Fuzz-${_fuzzer}
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/run.sh" "${ZOO_FUZZ_SECONDS}" ${_fuzzer})
  set_tests_properties(ZooVolume::Fuzz-${_fuzzer} PROPERTIES
    ENVIRONMENT "ZOO_FUZZ_BUILD=${PROJECT_BINARY_DIR};DISPLAY="
    PASS_REGULAR_EXPRESSION "${_fuzzer}: [0-9]+ runs, no crash"
    TIMEOUT 900 RUN_SERIAL TRUE)
endforeach ()

# Every finding, once fixed, is kept in Regressions/<harness>/ and replayed here through its
# harness (libFuzzer runs each file given to it once): the sanitizers, set as for every test of
# this build (Testing/Sanitizers/environment.sh), must stay silent on it.
foreach (_fuzzer IN LISTS _zoo_fuzzers)
  file(GLOB _findings "${CMAKE_CURRENT_SOURCE_DIR}/Regressions/${_fuzzer}/*")
  if (_findings)
    add_test(NAME ZooVolume::Fuzz-${_fuzzer}-Regressions COMMAND ${_fuzzer} ${_findings})
    set_tests_properties(ZooVolume::Fuzz-${_fuzzer}-Regressions PROPERTIES
      ENVIRONMENT "DISPLAY="
      FAIL_REGULAR_EXPRESSION "ERROR: AddressSanitizer|ERROR: LeakSanitizer|ERROR: libFuzzer|runtime error")
  endif ()
endforeach ()
