# Tests of zoo-reference: its pieces against closed forms (TestZooReferencePieces), and the
# program itself: options, errors, and agreement with the vtk-bunyk peer (RunReference.cmake).
add_executable(TestZooReferencePieces TestZooReferencePieces.cxx)
target_link_libraries(TestZooReferencePieces PRIVATE zooReference VTK::RenderingCore)
target_include_directories(TestZooReferencePieces PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Cxx)
add_test(NAME ZooVolume::Reference-Pieces COMMAND TestZooReferencePieces)
set_tests_properties(ZooVolume::Reference-Pieces PROPERTIES TIMEOUT 300)

set(_zoo_ref_runner "${CMAKE_CURRENT_SOURCE_DIR}/RunReference.cmake")
set(_zoo_ref_out "${CMAKE_BINARY_DIR}/Testing/Temporary/zoo-reference")
set(_zoo_ref_data "${PROJECT_SOURCE_DIR}/Testing/Data")

# zoo_reference_test(<name> [ARGS ...] [PEER_ARGS ...] [CHECKS -DKEY=VALUE ...])
function (zoo_reference_test name)
  cmake_parse_arguments(PARSE_ARGV 1 _t "" "" "ARGS;PEER_ARGS;CHECKS")
  string(REPLACE ";" "::" _args "${_t_ARGS}")
  string(REPLACE ";" "::" _peer_args "${_t_PEER_ARGS}")
  add_test(NAME "ZooVolume::Reference-${name}"
    COMMAND "${CMAKE_COMMAND}"
      "-DREFERENCE=$<TARGET_FILE:zoo-reference>"
      "-DRENDER=$<TARGET_FILE:zoo-render>"
      "-DCOMPARE=$<TARGET_FILE:zoo-compare>"
      "-DARGS=${_args}"
      "-DPEER_ARGS=${_peer_args}"
      "-DWORKDIR=${_zoo_ref_out}/${name}"
      ${_t_CHECKS}
      -P "${_zoo_ref_runner}")
  set_tests_properties("ZooVolume::Reference-${name}" PROPERTIES
    ENVIRONMENT "DISPLAY=" SKIP_REGULAR_EXPRESSION "ZOO_SKIP:" TIMEOUT 600)
endfunction ()

zoo_reference_test(Help ARGS --help CHECKS "-DEXPECT_STDOUT=--tolerance T.*--threads N")
zoo_reference_test(RejectsMapper ARGS --mapper vtk-bunyk
  CHECKS -DEXPECT=failure "-DEXPECT_STDERR=zoo-reference: error: option --mapper")
zoo_reference_test(RejectsBadTolerance ARGS --tolerance -1
  CHECKS -DEXPECT=failure "-DEXPECT_STDERR=zoo-reference: error: bad --tolerance")
zoo_reference_test(MissingInput ARGS --input no-such-file.vtu
  CHECKS -DEXPECT=failure "-DEXPECT_STDERR=zoo-reference: error: cannot open input file")

# The bundled default (hexahedra, wedges, pyramids), defaults everywhere.
zoo_reference_test(Default CHECKS -DSTATS=zoo-reference.json -DEXR=zoo-reference.exr
  -DMIN_PIXELS_HIT=5000)

# Camera inside the mesh (dolly 8 puts the eye in disk_out_ref's hexahedra): not blank.
zoo_reference_test(CameraInside
  ARGS --input "${_zoo_ref_data}/disk_out_ref_hex.vtu" --size 64x64 --dolly 8
    --exr inside.exr --stats inside.json
  CHECKS -DSTATS=inside.json -DEXR=inside.exr -DMIN_PIXELS_HIT=1000 -DMIN_BEHIND_EYE=1)

# Pentagonal and hexagonal prisms (native, no tetrahedra).
zoo_reference_test(PentaHexa
  ARGS --input "${_zoo_ref_data}/PentaHexa.vtk" --size 64x64 --exr p.exr --stats p.json
  CHECKS -DSTATS=p.json -DEXR=p.exr -DMIN_PIXELS_HIT=500)

# Agreement with vtk-bunyk on vtk_post_tet.vtu at 128x128 (same camera, default TF).
# Measured (this machine, VTK 9.1, tolerance 1e-7): RMSE 0.0272, max 0.663 (4491 of 16384
# pixels off by more than 1/255). The large maximum is at the silhouette: the Bunyk caster appears
# to sample its rays at pixel corners, not centres (shifting zoo-reference's rays by half a pixel
# lowers the RMSE to 0.0187; the rest is not explained yet) and composites in 8 bits; vtk-bunyk-ppi agrees with vtk-bunyk to 1/255, while
# vtk-pt (rasterized at pixel centres) agrees with zoo-reference to RMSE 0.0074, max 0.151.
# Bounds a little above what was measured.
zoo_reference_test(AgreesWithBunyk
  ARGS --input "${_zoo_ref_data}/vtk_post_tet.vtu" --size 128x128 --exr ref.exr --stats ref.json
  CHECKS -DSTATS=ref.json -DEXR=ref.exr -DMIN_PIXELS_HIT=5000 -DPEER=vtk-bunyk
    -DMAX_RMSE=0.03 -DMAX_ABS=0.70)

# vtkZooProjectedCellMapper (zoo-render --mapper zoo, software projection) against zoo-reference.
# Scenes where the mapper's model is exact (tetrahedra; hexahedra with a field linear in space,
# so that trilinear is linear): one tetrahedron (perspective and parallel) and one hexahedron with
# a transfer function of four colour and four opacity nodes inside the scalar range, the slab of
# 16 hexahedra, and the tetrahedral vtk_post_tet.vtu from two views. Measured (this machine,
# 2026-12-15): the float EXRs are bit-identical (RMSE 0) in all six; the bounds leave room for
# rounding only.
set(_zoo_single_tf "${_zoo_ref_data}/single_cells_tf.json")
set(_zoo_exact_scenes
  "SingleTet|single_tet.vtu|--tf|${_zoo_single_tf}"
  "SingleTetParallel|single_tet.vtu|--tf|${_zoo_single_tf}|--parallel"
  "SingleHex|single_hex.vtu|--tf|${_zoo_single_tf}"
  "Slab|slab_hex.vtu|")
# zoo_mapper_scene_tests(<Projection> <max RMSE> <max abs> <name|mesh|extra|args> ...): one test
# ZooVolume::Reference-Zoo<Projection><name> per scene, 64x64 unless the extra args say otherwise.
function (zoo_mapper_scene_tests projection max_rmse max_abs)
  string(TOLOWER "${projection}" _mode)
  foreach (_case IN LISTS ARGN)
    string(REPLACE "|" ";" _parts "${_case}")
    list(GET _parts 0 _name)
    list(GET _parts 1 _mesh)
    list(SUBLIST _parts 2 -1 _extra)
    zoo_reference_test(Zoo${projection}${_name}
      ARGS --input "${_zoo_ref_data}/${_mesh}" --size 64x64 ${_extra} --exr ref.exr
        --stats ref.json
      PEER_ARGS --projection ${_mode}
      CHECKS -DSTATS=ref.json -DEXR=ref.exr -DMIN_PIXELS_HIT=200 -DPEER=zoo
        -DMAX_RMSE=${max_rmse} -DMAX_ABS=${max_abs})
  endforeach ()
endfunction ()
zoo_mapper_scene_tests(Software 1e-6 1e-5 ${_zoo_exact_scenes}
  "TetMesh|vtk_post_tet.vtu|--size|128x128"
  "TetMeshParallel|vtk_post_tet.vtu|--size|128x128|--parallel|--elevation|60")
# General polyhedra: 4x4x4 unit cubes, every other one a VTK_POLYHEDRON (the rest hexahedra),
# rendered by zoo in software against zoo-reference on the same cubes all written as hexahedra
# (zoo-reference does not integrate polyhedra). Measured (2026-12-15): bit-identical (RMSE 0).
zoo_reference_test(ZooSoftwarePolyhedra
  ARGS --input "${_zoo_ref_data}/polyhedra_cubes_hex.vtu" --size 64x64 --exr ref.exr
    --stats ref.json
  PEER_ARGS --projection software --input "${_zoo_ref_data}/polyhedra_cubes.vtu"
  CHECKS -DSTATS=ref.json -DEXR=ref.exr -DMIN_PIXELS_HIT=1000 -DPEER=zoo
    -DMAX_RMSE=1e-6 -DMAX_ABS=1e-5)
# The eye inside the slab (dolly 30): the cells around the eye cross the near plane and are
# clipped at it (traced per pixel), while zoo-reference integrates from the eye itself. Measured
# (2026-12-15): RMSE 4.6e-4, max 1.0e-3, the same order over all pixels (the stretch between the
# eye and the near plane missing); the bounds are a little above.
zoo_reference_test(ZooSoftwareCameraInside
  ARGS --input "${_zoo_ref_data}/slab_hex.vtu" --size 64x64 --dolly 30 --exr ref.exr
    --stats ref.json
  PEER_ARGS --projection software
  CHECKS -DSTATS=ref.json -DEXR=ref.exr -DMIN_PIXELS_HIT=4000 -DMIN_BEHIND_EYE=1 -DPEER=zoo
    -DMAX_RMSE=6e-4 -DMAX_ABS=1.3e-3)

# Hardware projection, each fragment integrating its colour over the transfer
# function's nodes (FragmentColors, on by default): the scenes above, where the model is exact.
# Measured (llvmpipe, 2026-12-15, the fragments deciding coverage by exact edges): RMSE 1e-7 to
# 5e-7 and max 1e-6 to 3.6e-6 on the single cells and the slab (float arithmetic in the
# fragments), RMSE 2.2e-7 and max 8.5e-6 on vtk_post_tet at 256x256 (with the rasterizer
# deciding coverage: 2.5e-6 and 5.4e-4); the bounds are a little above.
zoo_mapper_scene_tests(Hardware 1e-6 1e-5 ${_zoo_exact_scenes})
zoo_reference_test(ZooHardwareTetMesh
  ARGS --input "${_zoo_ref_data}/vtk_post_tet.vtu" --size 256x256 --exr ref.exr --stats ref.json
  PEER_ARGS --projection hardware
  CHECKS -DSTATS=ref.json -DEXR=ref.exr -DMIN_PIXELS_HIT=20000 -DPEER=zoo
    -DMAX_RMSE=1e-6 -DMAX_ABS=5e-5)
# The same with --fragment-colors off: colour integrated at the fan vertices and interpolated,
# opacity exact per fragment. Its target is a fifth of vtk-pt's RMSE on the same scene (0.00733,
# see AgreesWithBunyk above), 0.00147. Measured (2026-12-15): RMSE 0.00086, max 0.044.
zoo_reference_test(ZooHardwareVertexColorsTetMesh
  ARGS --input "${_zoo_ref_data}/vtk_post_tet.vtu" --size 256x256 --exr ref.exr --stats ref.json
  PEER_ARGS --projection hardware --fragment-colors off
  CHECKS -DSTATS=ref.json -DEXR=ref.exr -DMIN_PIXELS_HIT=20000 -DPEER=zoo
    -DMAX_RMSE=0.00147 -DMAX_ABS=0.06)

# PentaHexa's 210 pentagonal and hexagonal prisms (42 with a face collapsed), split by the
# decomposition: each prism from its centre, its pentagons and hexagons fanned from theirs, a
# pyramid on each side quad; the collapsed ones as polyhedra. The issue's target for the hardware
# projection is a fifth of vtk-pt's RMSE on every dataset; vtk-pt here (128x128, the default
# view) 0.00959, max 0.871, so at most 0.0019. Measured (2026-12-15): software RMSE 6.6e-4, max 0.0043; hardware
# (llvmpipe) the same to 1e-7 (with vertex colours 1.1e-3, max 0.011); the corner fans before gave
# 3.1e-3, max 0.51. The max bound is a little above what was measured.
foreach (_projection IN ITEMS Software Hardware)
  string(TOLOWER "${_projection}" _mode)
  zoo_reference_test(Zoo${_projection}PentaHexa
    ARGS --input "${_zoo_ref_data}/PentaHexa.vtk" --size 128x128 --exr ref.exr --stats ref.json
    PEER_ARGS --projection ${_mode}
    CHECKS -DSTATS=ref.json -DEXR=ref.exr -DMIN_PIXELS_HIT=3000 -DPEER=zoo
      -DMAX_RMSE=0.0019 -DMAX_ABS=0.006)
endforeach ()
