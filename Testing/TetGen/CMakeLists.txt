# Tests of the optional TetGen mesh generator (ZooVolume::FiltersTetGen, zoo-mesh); registered by
# Testing/CMakeLists.txt only when the module is built (ZOO_ENABLE_TETGEN).

# --- C++: the shapes and the mesher ---
set(_vtk_build_test ZooVolume::FiltersTetGen)
set(tetgen_tests)
vtk_add_test_cxx(ZooVolumeFiltersTetGenCxxTests tetgen_tests
  NO_VALID
  TestZooNonConvexShapeSource.cxx
  TestZooTetGenMesher.cxx
  TestZooTetGenMesherErrors.cxx
  TestZooTetGenPolyhedra.cxx)
vtk_test_cxx_executable(ZooVolumeFiltersTetGenCxxTests tetgen_tests)
target_include_directories(ZooVolumeFiltersTetGenCxxTests PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Cxx)
foreach (test IN LISTS tetgen_tests)
  get_filename_component(name "${test}" NAME_WE)
  set_property(TEST "ZooVolume::FiltersTetGenCxx-${name}" PROPERTY TIMEOUT 600)
endforeach ()

# --- zoo-mesh as a program: exit status, one error line, the stats, nothing half-written ---
set(_zoo_mesh_runner "${PROJECT_SOURCE_DIR}/Testing/Programs/ZooRunProgram.cmake")
set(_zoo_mesh_out "${CMAKE_BINARY_DIR}/Testing/Temporary/zoo-mesh")

# zoo_mesh_test(<name> EXPECT success|failure [ARGS ...] [CHECKS -DKEY=VALUE ...])
function (zoo_mesh_test name)
  cmake_parse_arguments(PARSE_ARGV 1 _t "" "EXPECT" "ARGS;CHECKS")
  string(REPLACE ";" "::" _args "${_t_ARGS}")
  add_test(NAME "ZooVolume::Programs-zoo-mesh-${name}"
    COMMAND "${CMAKE_COMMAND}"
      "-DPROGRAM=$<TARGET_FILE:zoo-mesh>" -DPROGRAM_NAME=zoo-mesh "-DARGS=${_args}" "-DWORKDIR=${_zoo_mesh_out}/${name}"
      "-DEXPECT=${_t_EXPECT}" ${_t_CHECKS}
      "-DBEFORE=${CMAKE_CURRENT_SOURCE_DIR}/ZooWriteSurfaces.cmake"
      "-DPROGRAM_CHECKS=${CMAKE_CURRENT_SOURCE_DIR}/ZooMeshChecks.cmake"
      -P "${_zoo_mesh_runner}")
  set_tests_properties("ZooVolume::Programs-zoo-mesh-${name}" PROPERTIES TIMEOUT 300)
endfunction ()

zoo_mesh_test(Help EXPECT success ARGS --help
  CHECKS "-DEXPECT_STDOUT=--shape torus\\|hollow-sphere\\|coil\\|holes.*--cells N")
foreach (_shape torus hollow-sphere coil holes)
  zoo_mesh_test(${_shape}-5k EXPECT success
    ARGS --shape ${_shape} --cells 5000 --output mesh.vtu --stats stats.json
    CHECKS -DOUTPUT=mesh.vtu -DSTATS=stats.json -DNON_CONVEX=true
      "-DEXPECT_STDOUT=zoo-mesh: [0-9]+ tetrahedra.*wrote mesh.vtu")
endforeach ()
zoo_mesh_test(surface-vtp EXPECT success
  ARGS --surface closed.vtp --cells 2000 --output mesh.vtu --stats stats.json --quality 2
  CHECKS -DOUTPUT=mesh.vtu -DSTATS=stats.json -DNON_CONVEX=false)
zoo_mesh_test(surface-stl EXPECT success
  ARGS --surface closed.stl --cells 2000 --output mesh.vtu --stats stats.json
  CHECKS -DOUTPUT=mesh.vtu -DSTATS=stats.json -DNON_CONVEX=false)

# --- bad input: one error line, non-zero exit, no output ---
zoo_mesh_test(NoArguments EXPECT failure CHECKS "-DEXPECT_STDERR=exactly one of --shape")
zoo_mesh_test(UnknownShape EXPECT failure ARGS --shape cube --cells 5000 --output mesh.vtu
  CHECKS -DOUTPUT=mesh.vtu "-DEXPECT_STDERR=unknown shape 'cube'")
zoo_mesh_test(BothInputs EXPECT failure
  ARGS --shape torus --surface closed.vtp --cells 5000 --output mesh.vtu
  CHECKS -DOUTPUT=mesh.vtu "-DEXPECT_STDERR=exactly one of")
zoo_mesh_test(BadCells EXPECT failure ARGS --shape torus --cells many --output mesh.vtu
  CHECKS -DOUTPUT=mesh.vtu "-DEXPECT_STDERR=--cells expects a number")
zoo_mesh_test(NoOutput EXPECT failure ARGS --shape torus --cells 5000
  CHECKS "-DEXPECT_STDERR=--output FILE.vtu is required")
zoo_mesh_test(UnknownOption EXPECT failure ARGS --shape torus --cells 5000 --output m.vtu --fast
  CHECKS -DOUTPUT=m.vtu "-DEXPECT_STDERR=unknown option '--fast'")
zoo_mesh_test(MissingSurface EXPECT failure ARGS --surface absent.vtp --cells 5000 --output mesh.vtu
  CHECKS -DOUTPUT=mesh.vtu "-DEXPECT_STDERR=cannot read absent.vtp")
zoo_mesh_test(OpenSurface EXPECT failure ARGS --surface open.vtp --cells 5000 --output mesh.vtu
  CHECKS -DOUTPUT=mesh.vtu "-DEXPECT_STDERR=surface is open")
zoo_mesh_test(UnreachableTarget EXPECT failure ARGS --shape coil --cells 3 --output mesh.vtu
  CHECKS -DOUTPUT=mesh.vtu "-DEXPECT_STDERR=3 cells cannot be reached")

# --- Python: the source and the mesher from `import zoovolume` ---
if (ZOO_WRAP_PYTHON AND COMMAND zoo_add_python_test)
  zoo_add_python_test(tetgen_mesher test_tetgen_mesher.py)
endif ()
