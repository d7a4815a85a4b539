# Tests of zoo-render as a program: it runs headless (DISPLAY is emptied, so no X server is used),
# each run in its own folder under Testing/Temporary, checked by ZooRunProgram.cmake (with
# ZooRenderChecks.cmake for the stats): exit status, messages, output files and the stats JSON (every image must be non-blank). Bad inputs must give
# exactly one "zoo-render: error: ..." line and a non-zero exit, never a crash.

set(_zoo_runner "${CMAKE_CURRENT_SOURCE_DIR}/ZooRunProgram.cmake")
set(_zoo_data "${PROJECT_SOURCE_DIR}/Testing/Data")
set(_zoo_bad "${_zoo_data}/BadInput")
set(_zoo_out "${CMAKE_BINARY_DIR}/Testing/Temporary/zoo-render")

# zoo_render_test(<name> EXPECT success|failure [ARGS ...] [CHECKS -DKEY=VALUE ...] [NEEDS file])
function (zoo_render_test name)
  cmake_parse_arguments(PARSE_ARGV 1 _t "" "EXPECT;NEEDS" "ARGS;CHECKS")
  string(REPLACE ";" "::" _args "${_t_ARGS}")
  set(_extra "")
  if (_t_NEEDS)
    list(APPEND _extra "-DREQUIRE_FILE=${_t_NEEDS}")
  endif ()
  add_test(NAME "ZooVolume::Programs-zoo-render-${name}"
    COMMAND "${CMAKE_COMMAND}"
      "-DPROGRAM=$<TARGET_FILE:zoo-render>"
      -DPROGRAM_NAME=zoo-render
      "-DPROGRAM_CHECKS=${CMAKE_CURRENT_SOURCE_DIR}/ZooRenderChecks.cmake"
      "-DARGS=${_args}"
      "-DWORKDIR=${_zoo_out}/${name}"
      "-DEXPECT=${_t_EXPECT}"
      ${_t_CHECKS} ${_extra}
      -P "${_zoo_runner}")
  set_tests_properties("ZooVolume::Programs-zoo-render-${name}" PROPERTIES
    ENVIRONMENT "DISPLAY="
    SKIP_REGULAR_EXPRESSION "ZOO_SKIP:"
    TIMEOUT 300)
endfunction ()

string(REPEAT "[" 2000 _zoo_nesting)
string(REPEAT "]" 2000 _zoo_closing)
file(MAKE_DIRECTORY "${_zoo_out}")
set(_stats --stats stats.json --output image.png --exr image.exr)
set(_files "-DEXPECT_FILES=image.png::image.exr::stats.json" -DSTATS=stats.json)

# --- runs that must succeed ---
zoo_render_test(Help EXPECT success ARGS --help
  CHECKS "-DEXPECT_STDOUT=--mapper NAME.*vtk-zsweep.*--window osmesa\\|x")

# No arguments: the bundled mixed hex/wedge/pyramid beam through vtk-bunyk (tetrahedralized by
# VTK's triangle filter), default file names.
zoo_render_test(Default EXPECT success
  CHECKS "-DEXPECT_FILES=zoo-render.png::zoo-render.exr::zoo-render.json" -DSTATS=zoo-render.json
    -DMAPPER=vtk-bunyk -DMIN_FRACTION=0.05 -DRENDERED_CELLS=42336 -DTETRAHEDRALIZED=true
    -DCELL_TYPE=hexahedron=3680 -DFRAMES=1 "-DEXPECT_STDOUT=zoo-render: vtk-bunyk.*wrote")

# Every peer on the same small tetrahedral mesh: nothing to convert, a clearly visible image.
foreach (_mapper zoo vtk-pt vtk-bunyk vtk-bunyk-ppi vtk-zsweep)
  zoo_render_test(PostTet-${_mapper} EXPECT success
    ARGS --input "${_zoo_data}/vtk_post_tet.vtu" --mapper ${_mapper} --size 256x256 ${_stats}
    CHECKS ${_files} -DMAPPER=${_mapper} -DMIN_FRACTION=0.2 -DRENDERED_CELLS=8750
      -DTETRAHEDRALIZED=false)
endforeach ()

# Hexahedra through the tetrahedra-only peers: split first, recorded in the stats.
foreach (_mapper vtk-pt vtk-bunyk)
  zoo_render_test(DiskHex-${_mapper} EXPECT success
    ARGS --input "${_zoo_data}/disk_out_ref_hex.vtu" --mapper ${_mapper} --size 256x256 ${_stats}
    CHECKS ${_files} -DMAPPER=${_mapper} -DMIN_FRACTION=0.05 -DMIN_RENDERED_CELLS=7472
      -DTETRAHEDRALIZED=true -DCELL_TYPE=hexahedron=7472)
endforeach ()
zoo_render_test(DiskHex-vtk-zsweep EXPECT success
  ARGS --input "${_zoo_data}/disk_out_ref_hex.vtu" --mapper vtk-zsweep --size 256x256 ${_stats}
  CHECKS ${_files} -DMAPPER=vtk-zsweep -DMIN_FRACTION=0.05 -DRENDERED_CELLS=7472
    -DTETRAHEDRALIZED=false)
zoo_render_test(Beam-vtk-bunyk-ppi EXPECT success
  ARGS --mapper vtk-bunyk-ppi --size 256x256 ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.05 -DTETRAHEDRALIZED=true -DMIN_RENDERED_CELLS=11744)

# Cells beyond the four zoo types: pentagonal/hexagonal prisms and quadratic tetrahedra are split
# into linear tetrahedra for every peer (vtk-zsweep would keep three points of each face).
foreach (_mapper vtk-zsweep vtk-pt)
  zoo_render_test(PentaHexa-${_mapper} EXPECT success
    ARGS --input "${_zoo_data}/PentaHexa.vtk" --mapper ${_mapper} --size 256x256 ${_stats}
    CHECKS ${_files} -DMIN_FRACTION=0.05 -DTETRAHEDRALIZED=true -DMIN_RENDERED_CELLS=210
      -DCELL_TYPE=pentagonalprism=60)
endforeach ()
foreach (_mapper vtk-zsweep vtk-bunyk-ppi)
  zoo_render_test(QuadraticTet-${_mapper} EXPECT success
    ARGS --input "${_zoo_data}/Quadratic_CylinderQuadratic.vtk" --mapper ${_mapper}
      --size 256x256 ${_stats}
    CHECKS ${_files} -DMIN_FRACTION=0.05 -DTETRAHEDRALIZED=true -DMIN_RENDERED_CELLS=1522
      -DCELL_TYPE=quadratictetra=1522)
endforeach ()

# zoo takes every linear zoo cell as it is (its own decomposition splits only what it must):
# hexahedra, the mixed beam, pentagonal and hexagonal prisms, quadratic tetrahedra (drawn by their
# corners for now), NaN scalars, the camera inside the mesh, a parallel view, and the sorts.
zoo_render_test(DiskHex-zoo-software EXPECT success
  ARGS --input "${_zoo_data}/disk_out_ref_hex.vtu" --mapper zoo --projection software
    --size 256x256 ${_stats}
  CHECKS ${_files} -DMAPPER=zoo -DMIN_FRACTION=0.05 -DRENDERED_CELLS=7472)
zoo_render_test(DiskHex-zoo EXPECT success
  ARGS --input "${_zoo_data}/disk_out_ref_hex.vtu" --mapper zoo --projection hardware
    --size 256x256 ${_stats}
  CHECKS ${_files} -DMAPPER=zoo -DMIN_FRACTION=0.05 -DRENDERED_CELLS=7472 -DTETRAHEDRALIZED=false
    -DSORT=auto -DPROJECTION=hardware -DPROJECTION_MODE=hardware)
# The default projection, auto: software on OSMesa's llvmpipe, hardware on a GPU.
zoo_render_test(DiskHex-zoo-auto EXPECT success
  ARGS --input "${_zoo_data}/disk_out_ref_hex.vtu" --mapper zoo --size 128x128 ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.05 -DPROJECTION_MODE=auto -DAUTO_PROJECTION=ON)
zoo_render_test(Beam-zoo EXPECT success
  ARGS --mapper zoo --projection hardware --size 256x256 ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.05 -DTETRAHEDRALIZED=false -DRENDERED_CELLS=11744)
zoo_render_test(PentaHexa-zoo EXPECT success
  ARGS --input "${_zoo_data}/PentaHexa.vtk" --mapper zoo --projection hardware --size 256x256
    ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.05 -DTETRAHEDRALIZED=false -DRENDERED_CELLS=210
    -DCELL_TYPE=pentagonalprism=60)
zoo_render_test(QuadraticTet-zoo EXPECT success
  ARGS --input "${_zoo_data}/Quadratic_CylinderQuadratic.vtk" --mapper zoo --projection hardware
    --size 256x256 ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.05 -DTETRAHEDRALIZED=false -DRENDERED_CELLS=1522)
zoo_render_test(NaNScalars-zoo EXPECT success
  ARGS --input "${_zoo_bad}/nan_scalars.vtu" --mapper zoo --projection hardware --size 128x128
    ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.05 -DNON_FINITE=2
    "-DEXPECT_STDERR=zoo-render: warning: array s has 2 NaN or infinite values")
zoo_render_test(DollyInside-zoo EXPECT success
  ARGS --input "${_zoo_data}/disk_out_ref_hex.vtu" --mapper zoo --projection hardware --dolly 8
    --size 128x128 ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.2)
foreach (_sort mpvo sxmpvo centroid)
  zoo_render_test(PostTet-zoo-${_sort} EXPECT success
    ARGS --input "${_zoo_data}/vtk_post_tet.vtu" --mapper zoo --projection hardware --sort ${_sort}
      --parallel
      --threads 1 --size 128x128 ${_stats}
    CHECKS ${_files} -DMIN_FRACTION=0.2 -DSORT=${_sort})
endforeach ()

# Cell scalars are averaged to the points, with a warning.
zoo_render_test(CellArray EXPECT success
  ARGS --input "${_zoo_data}/PentaHexa.vtk" --array scalar1 --size 128x128 ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.05 "-DEXPECT_STDERR=warning: array scalar1 is cell data")

# Three frames: three frame times, the median of the last two.
zoo_render_test(Frames3 EXPECT success
  ARGS --input "${_zoo_data}/vtk_post_tet.vtu" --mapper vtk-bunyk --frames 3 --azimuth 10
    --size 128x128 ${_stats}
  CHECKS ${_files} -DFRAMES=3 -DMIN_FRACTION=0.2)

# Camera options: inside the mesh (dolly), parallel projection, zoom, elevation, background.
zoo_render_test(DollyInside EXPECT success
  ARGS --input "${_zoo_data}/vtk_post_tet.vtu" --mapper vtk-bunyk --dolly 3 --size 128x128
    ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.2)
zoo_render_test(ParallelZoom EXPECT success
  ARGS --mapper vtk-pt --parallel --zoom 1.5 --elevation 40 --background 1,1,1 --size 128x96
    ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.05 -DTETRAHEDRALIZED=true)

# NaN and infinite scalars: counted, reported, drawn transparent.
foreach (_mapper vtk-zsweep vtk-pt vtk-bunyk)
  zoo_render_test(NaNScalars-${_mapper} EXPECT success
    ARGS --input "${_zoo_bad}/nan_scalars.vtu" --mapper ${_mapper} --size 128x128 ${_stats}
    CHECKS ${_files} -DMIN_FRACTION=0.05 -DNON_FINITE=2
      "-DEXPECT_STDERR=zoo-render: warning: array s has 2 NaN or infinite values")
endforeach ()

# A transfer function from a file (a tent of opacity over the relative range).
zoo_render_test(TransferFunctionFile EXPECT success
  ARGS --input "${_zoo_data}/vtk_post_tet.vtu" --tf "${CMAKE_CURRENT_SOURCE_DIR}/tent_tf.json" --size 128x128 ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.05)

# Larger shared meshes, when ZOO_DATA_DIR has them.
get_filename_component(_zoo_shared "${ZOO_DATA_DIR}" ABSOLUTE BASE_DIR "${PROJECT_SOURCE_DIR}")
zoo_render_test(BluntFinHex-vtk-pt EXPECT success NEEDS "${_zoo_shared}/bluntfin_hex.vtu"
  ARGS --input "${_zoo_shared}/bluntfin_hex.vtu" --mapper vtk-pt --size 256x256 ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.05 -DTETRAHEDRALIZED=true -DMIN_RENDERED_CELLS=37479)
zoo_render_test(HeatingCoil-vtk-bunyk EXPECT success
  NEEDS "${_zoo_shared}/heating_coil_fluid_mixed.vtu"
  ARGS --input "${_zoo_shared}/heating_coil_fluid_mixed.vtu" --mapper vtk-bunyk --size 256x256
    ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.05 -DTETRAHEDRALIZED=true -DMIN_RENDERED_CELLS=93227)

# --- bad input: one clear error line, non-zero exit ---
set(_e "zoo-render: error: ")
zoo_render_test(MissingFile EXPECT failure ARGS --input "${_zoo_bad}/does_not_exist.vtu"
  CHECKS "-DEXPECT_STDERR=${_e}cannot open input file .*does_not_exist.vtu.: no such file")
zoo_render_test(CorruptVTU EXPECT failure ARGS --input "${_zoo_bad}/corrupt.vtu"
  CHECKS "-DEXPECT_STDERR=${_e}cannot read input file .*corrupt.vtu.: .*XML")
zoo_render_test(CorruptVTK EXPECT failure ARGS --input "${_zoo_bad}/corrupt.vtk"
  CHECKS "-DEXPECT_STDERR=${_e}cannot read input file .*corrupt.vtk.: not a legacy VTK file")
zoo_render_test(TruncatedVTK EXPECT failure ARGS --input "${_zoo_bad}/truncated.vtk"
  CHECKS "-DEXPECT_STDERR=${_e}.*truncated.vtk.* (is empty|cannot read)")
# Found by the fuzz harness FuzzMesh (RELIABILITY.md): polyhedron faces whose compressed data is
# broken. VTK's XML reader leaks what it had allocated, hence no leak check in the sanitizer build.
zoo_render_test(FuzzFacesZlibError EXPECT failure
  ARGS --input "${CMAKE_CURRENT_SOURCE_DIR}/../Fuzz/Regressions/FuzzMesh/faces_zlib_error.vtu"
  CHECKS "-DEXPECT_STDERR=${_e}cannot read input file .*faces_zlib_error.vtu.: .*Zlib error")
if (ZOO_ENABLE_SANITIZERS)
  set_property(TEST ZooVolume::Programs-zoo-render-FuzzFacesZlibError APPEND PROPERTY ENVIRONMENT
    "${ZOO_SANITIZERS_NO_LEAKS_ENVIRONMENT}")
endif ()
# Two more of FuzzMesh's findings, faults of VTK 9.1's readers (RELIABILITY.md): a legacy cell
# count running past its CELLS section (read beyond by the reader; AddressSanitizer stops there,
# hence not in that build), and an XML compression header asking for 6 GB, given 4 GB of address
# space: std::bad_alloc from inside the reader becomes the program's one error line.
if (NOT ZOO_ENABLE_SANITIZERS)
  zoo_render_test(FuzzLegacyCellsOverrun EXPECT failure
    ARGS --input "${_zoo_bad}/fuzz/legacy_cells_overrun.vtk"
    CHECKS "-DEXPECT_STDERR=${_e}.*legacy_cells_overrun.vtk.* (is empty|cannot read)")
  add_test(NAME ZooVolume::Programs-zoo-render-FuzzOutOfMemory
    COMMAND bash -c "ulimit -v 4000000 && \"$0\" \"$@\"; echo \"exit status $?\"" $<TARGET_FILE:zoo-render>
      --input "${_zoo_bad}/fuzz/xml_compression_header_huge.vtu" --size 32x32 --output ""
      --exr "" --stats "")
  set_tests_properties(ZooVolume::Programs-zoo-render-FuzzOutOfMemory PROPERTIES
    ENVIRONMENT "DISPLAY="
    PASS_REGULAR_EXPRESSION "zoo-render: error: out of memory while reading the input.*exit status 1"
    FAIL_REGULAR_EXPRESSION "terminate called|crashed")
endif ()
zoo_render_test(UnsupportedExtension EXPECT failure ARGS --input "${_zoo_bad}/tf_bad_syntax.json"
  CHECKS "-DEXPECT_STDERR=${_e}input file .* has an unsupported extension")
zoo_render_test(EmptyMesh EXPECT failure ARGS --input "${_zoo_bad}/empty.vtk"
  CHECKS "-DEXPECT_STDERR=${_e}the input mesh .*empty.vtk. is empty \\(0 points, 0 cells\\)")
zoo_render_test(SurfaceOnly-vtk-zsweep EXPECT failure
  ARGS --input "${_zoo_bad}/surface_only.vtk" --mapper vtk-zsweep
  CHECKS "-DEXPECT_STDERR=${_e}mapper vtk-zsweep cannot render: no 3D cells")
zoo_render_test(SurfaceOnly-vtk-pt EXPECT failure
  ARGS --input "${_zoo_bad}/surface_only.vtk" --mapper vtk-pt
  CHECKS "-DEXPECT_STDERR=${_e}mapper vtk-pt cannot render: no 3D cells")
# Malformed meshes (issue 20: VTK's own mappers crash on them): refused by the one validation
# before any mapper, zoo's or a peer, reads a cell; so are zoo-reference and zoo-sortcheck.
# (The expected lines as regular expressions: "." stands for the brackets and semicolons.)
set(_zoo_malformed_files point_id_beyond.vtk point_id_negative.vtk point_id_huge.vtk
  cell_size_mismatch.vtk unknown_cell_type.vtk nan_points.vtu)
set(_zoo_malformed_said
  "cell 1 .vtkTetra. has point id 5, outside .0, 5."
  "cell 1 .vtkTetra. has point id -1, outside .0, 5."
  "cell 1 .vtkTetra. has point id 2147483647, outside .0, 5."
  "cell 1 .vtkTetra. has 3 points, but its type has 4"
  "cell 1 has cell type 200, which is not a VTK cell type"
  "point 4 has a non-finite coordinate .nan, 1, 1.")
foreach (_file _said IN ZIP_LISTS _zoo_malformed_files _zoo_malformed_said)
  get_filename_component(_stem "${_file}" NAME_WE)
  string(REPLACE "_" "" _stem "${_stem}")
  foreach (_mapper zoo vtk-pt vtk-bunyk vtk-zsweep)
    zoo_render_test(Malformed-${_stem}-${_mapper} EXPECT failure
      ARGS --input "${_zoo_bad}/${_file}" --mapper ${_mapper} --size 64x64
      CHECKS "-DEXPECT_STDERR=${_e}the input mesh .*${_file}. is malformed: ${_said}")
  endforeach ()
  foreach (_program zoo-reference zoo-sortcheck)
    add_test(NAME ZooVolume::Programs-${_program}-Malformed-${_stem}
      COMMAND ${_program} --input "${_zoo_bad}/${_file}" --size 32x32)
    set_tests_properties(ZooVolume::Programs-${_program}-Malformed-${_stem} PROPERTIES
      PASS_REGULAR_EXPRESSION "${_program}: error: the input mesh .*${_file}. is malformed: ${_said}")
  endforeach ()
endforeach ()
zoo_render_test(NoScalars EXPECT failure ARGS --input "${_zoo_bad}/no_scalars.vtk"
  CHECKS "-DEXPECT_STDERR=${_e}the input has no scalars at all")
zoo_render_test(UnknownArray EXPECT failure ARGS --array Bogus
  CHECKS "-DEXPECT_STDERR=${_e}unknown array 'Bogus' \\(available: point: .*Von_Mises_Stress")
zoo_render_test(UnknownMapper EXPECT failure ARGS --mapper vtk-raycast
  CHECKS "-DEXPECT_STDERR=${_e}unknown mapper 'vtk-raycast' \\(known: zoo, vtk-pt")
zoo_render_test(BadSize EXPECT failure ARGS --size 512
  CHECKS "-DEXPECT_STDERR=${_e}bad --size '512'")
zoo_render_test(BadSizeZero EXPECT failure ARGS --size 0x512
  CHECKS "-DEXPECT_STDERR=${_e}bad --size '0x512'")
zoo_render_test(BadFrames EXPECT failure ARGS --frames 0
  CHECKS "-DEXPECT_STDERR=${_e}bad --frames '0'")
zoo_render_test(BadBackground EXPECT failure ARGS --background 1,2
  CHECKS "-DEXPECT_STDERR=${_e}bad --background '1,2'")
zoo_render_test(BadWindow EXPECT failure ARGS --window wayland
  CHECKS "-DEXPECT_STDERR=${_e}bad --window 'wayland'")
zoo_render_test(UnknownOption EXPECT failure ARGS --colour red
  CHECKS "-DEXPECT_STDERR=${_e}unknown option '--colour'")
zoo_render_test(MissingValue EXPECT failure ARGS --input
  CHECKS "-DEXPECT_STDERR=${_e}option --input needs a value")
zoo_render_test(TFMissing EXPECT failure ARGS --tf "${_zoo_bad}/no_such_tf.json"
  CHECKS "-DEXPECT_STDERR=${_e}bad --tf: .*no_such_tf.json: cannot open")
zoo_render_test(TFBadSyntax EXPECT failure ARGS --tf "${_zoo_bad}/tf_bad_syntax.json"
  CHECKS "-DEXPECT_STDERR=${_e}bad --tf: .*tf_bad_syntax.json: not valid JSON")
zoo_render_test(TFNotIncreasing EXPECT failure ARGS --tf "${_zoo_bad}/tf_not_increasing.json"
  CHECKS "-DEXPECT_STDERR=${_e}bad --tf: .*\"opacity\" node positions must be strictly increasing")
# A transfer function that is transparent everywhere draws nothing: an error, not a success.
zoo_render_test(BlankImage EXPECT failure ARGS --tf "${_zoo_bad}/tf_transparent.json" ${_stats}
  CHECKS "-DEXPECT_STDERR=${_e}the rendered image is blank")

# --window x: no display named, and a display no X server answers (VTK's window aborted there).
add_test(NAME ZooVolume::Programs-zoo-render-XNoDisplay
  COMMAND "${CMAKE_COMMAND}" -E env DISPLAY= $<TARGET_FILE:zoo-render> --window x --size 32x32)
set_tests_properties(ZooVolume::Programs-zoo-render-XNoDisplay PROPERTIES
  PASS_REGULAR_EXPRESSION "zoo-render: error: --window x needs an X display .DISPLAY is not set.")
add_test(NAME ZooVolume::Programs-zoo-render-XUnreachable
  COMMAND "${CMAKE_COMMAND}" -E env DISPLAY=:4711 $<TARGET_FILE:zoo-render> --window x
    --size 32x32)
set_tests_properties(ZooVolume::Programs-zoo-render-XUnreachable PROPERTIES
  PASS_REGULAR_EXPRESSION "zoo-render: error: --window x: cannot open the X display ':4711'"
  FAIL_REGULAR_EXPRESSION "crashed|bad X server")

# A transfer function nested deeper than any needs: refused as JSON, no longer an abort.
file(WRITE "${_zoo_out}/tf_nested.json"
  "{\"color\": [[0, 0, 0, 0]], \"opacity\": ${_zoo_nesting}[[0, 1]]${_zoo_closing}}")
zoo_render_test(TFNestedDeep EXPECT failure ARGS --tf "${_zoo_out}/tf_nested.json"
  CHECKS "-DEXPECT_STDERR=${_e}bad --tf: .*tf_nested.json: not valid JSON: .*nested more than 64")

# Outputs: written whole or not at all, earlier ones kept by a failed run (a late failure and
# writes that all fail), a symlink's target written, a device or folder refused
# (Testing/Programs/OutputSafety.sh).
set(_zoo_output_programs zoo-render zoo-reference zoo-sortcheck zoo-compare)
if (TARGET zoo-mesh)
  list(APPEND _zoo_output_programs zoo-mesh)
endif ()
foreach (_program IN LISTS _zoo_output_programs)
  add_test(NAME ZooVolume::Programs-${_program}-OutputSafety
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/OutputSafety.sh" ${_program}
      "$<TARGET_FILE:${_program}>" "${_zoo_data}"
      "${CMAKE_BINARY_DIR}/Testing/Temporary/output-safety/${_program}"
      "$<TARGET_FILE:zoo-render>")
  set_tests_properties(ZooVolume::Programs-${_program}-OutputSafety PROPERTIES
    ENVIRONMENT "DISPLAY=" PASS_REGULAR_EXPRESSION "all checks passed"
    FAIL_REGULAR_EXPRESSION "FAILED" TIMEOUT 300)
endforeach ()

# The same picture through X (xvfb-run) and through OSMesa.
if (ZOO_XVFB_RUN)
  add_test(NAME ZooVolume::Programs-zoo-render-XMatchesOSMesa
    COMMAND "${CMAKE_COMMAND}" "-DZOO_RENDER=$<TARGET_FILE:zoo-render>"
      "-DZOO_COMPARE=$<TARGET_FILE:zoo-compare>" "-DXVFB_RUN=${ZOO_XVFB_RUN}"
      "-DWORK_DIR=${CMAKE_BINARY_DIR}/Testing/Temporary/x-matches-osmesa"
      "-DINPUT=${ZOO_TEST_DATA}/vtk_post_tet.vtu"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/XMatchesOSMesa.cmake")
  if (ZOO_ENABLE_SANITIZERS)
    set_property(TEST ZooVolume::Programs-zoo-render-XMatchesOSMesa APPEND PROPERTY ENVIRONMENT
      "${ZOO_SANITIZERS_NO_LEAKS_ENVIRONMENT}")
  endif ()
endif ()

# A peer that crashes inside VTK (partial pre-integration on a slab seen head-on, where every side
# face is edge-on) still ends with one error line and a non-zero exit.
zoo_render_test(PeerCrashReported EXPECT failure
  ARGS --input "${_zoo_data}/slab_hex.vtu" --mapper vtk-bunyk-ppi --parallel --start-azimuth 0
    --elevation 0 --size 96x96
  CHECKS "-DEXPECT_STDERR=${_e}crashed \\(fatal signal\\) while rendering with vtk-bunyk-ppi")

# zoo-sortcheck: the exact visibility sort (auto: MPVO on a convex mesh, SXMPVO otherwise) must put
# no pair of cells out of order on any pixel's ray, from several views, perspective and parallel,
# the camera outside and inside. VTK's centroid sort runs alongside as the negative control: it is
# out of order on each of these views (2 to 12138 violating pixels, 2026-12-22), so the check
# must find at least one violation there; a check that found none anywhere would pass every
# auto test in silence.
set(_zoo_sortcheck_out "${CMAKE_BINARY_DIR}/Testing/Temporary/zoo-sortcheck")
file(MAKE_DIRECTORY "${_zoo_sortcheck_out}")
set(_zoo_sortcheck_views
  "Front::--start-azimuth::30::--elevation::25"
  "Parallel::--parallel::--start-azimuth::110::--elevation::-35"
  "Below::--start-azimuth::200::--elevation::-70"
  "ParallelTop::--parallel::--start-azimuth::0::--elevation::89"
  "Inside::--dolly::6")
foreach (_mesh vtk_post_tet su2_knowles_beam_mixed disk_out_ref_hex)
  foreach (_view IN LISTS _zoo_sortcheck_views)
    string(REPLACE "::" ";" _view_args "${_view}")
    list(POP_FRONT _view_args _view_name)
    foreach (_sort auto centroid)
      set(_name "ZooVolume::Programs-zoo-sortcheck-${_mesh}-${_view_name}-${_sort}")
      set(_limit "")
      set(_pass "zoo-sortcheck: centroid .*violating_pixels [1-9][0-9]* of [1-9]")
      if (_sort STREQUAL "auto")
        set(_limit --max-violating-pixels 0)
        set(_pass "zoo-sortcheck: auto .*violating_pixels 0 of [1-9]")
      endif ()
      add_test(NAME "${_name}"
        COMMAND zoo-sortcheck --input "${_zoo_data}/${_mesh}.vtu" --sort ${_sort} --size 128x96
          --threads 2 ${_view_args} ${_limit}
          --json "${_zoo_sortcheck_out}/${_mesh}-${_view_name}-${_sort}.json")
      set_tests_properties("${_name}" PROPERTIES
        PASS_REGULAR_EXPRESSION "${_pass}"
        FAIL_REGULAR_EXPRESSION "error:|more than the"
        TIMEOUT 300)
    endforeach ()
  endforeach ()
endforeach ()
# The same for auto on the large shared meshes (ZOO_DATA_DIR), each from the five views; skipped,
# saying so, when a mesh is absent. (Testing/Benchmarks/sortcheck_shared.py adds the centre sort's
# violations beside them.)
foreach (_mesh bluntfin_hex.vtu bluntfin_tet5.vtu comb_hex.vtu heating_coil_fluid_mixed.vtu
    lox_post_tet6.vtu)
  foreach (_view IN LISTS _zoo_sortcheck_views)
    string(REPLACE "::" ";" _view_args "${_view}")
    list(POP_FRONT _view_args _view_name)
    get_filename_component(_stem "${_mesh}" NAME_WE)
    set(_name "ZooVolume::Programs-zoo-sortcheck-shared-${_stem}-${_view_name}-auto")
    if (EXISTS "${_zoo_shared}/${_mesh}")
      add_test(NAME "${_name}"
        COMMAND zoo-sortcheck --input "${_zoo_shared}/${_mesh}" --sort auto --size 128x96
          --threads 2 ${_view_args} --max-violating-pixels 0
          --json "${_zoo_sortcheck_out}/shared-${_stem}-${_view_name}.json")
      set_tests_properties("${_name}" PROPERTIES
        PASS_REGULAR_EXPRESSION "zoo-sortcheck: auto .*violating_pixels 0 of [1-9]"
        FAIL_REGULAR_EXPRESSION "error:|more than the"
        TIMEOUT 300)
    else ()
      add_test(NAME "${_name}"
        COMMAND "${CMAKE_COMMAND}" -E echo "ZOO_SKIP: ${_zoo_shared}/${_mesh} is absent")
      set_tests_properties("${_name}" PROPERTIES SKIP_REGULAR_EXPRESSION "ZOO_SKIP:")
    endif ()
  endforeach ()
endforeach ()

add_test(NAME ZooVolume::Programs-zoo-sortcheck-Help COMMAND zoo-sortcheck --help)
set_tests_properties(ZooVolume::Programs-zoo-sortcheck-Help PROPERTIES
  PASS_REGULAR_EXPRESSION "--sort NAME.*centroid")
# A camera that sees no cell checks nothing: an error, never a pass.
add_test(NAME ZooVolume::Programs-zoo-sortcheck-NothingChecked
  COMMAND zoo-sortcheck --input "${_zoo_data}/vtk_post_tet.vtu" --size 32x32 --dolly 0.01)
set_tests_properties(ZooVolume::Programs-zoo-sortcheck-NothingChecked PROPERTIES
  PASS_REGULAR_EXPRESSION "zoo-sortcheck: error: no ray met a cell, so nothing was checked")
add_test(NAME ZooVolume::Programs-zoo-sortcheck-LimitWithoutCheck
  COMMAND zoo-sortcheck --no-check --max-violating-pixels 0)
set_tests_properties(ZooVolume::Programs-zoo-sortcheck-LimitWithoutCheck PROPERTIES
  PASS_REGULAR_EXPRESSION "zoo-sortcheck: error: --max-violating-pixels needs the check")
add_test(NAME ZooVolume::Programs-zoo-sortcheck-UnknownSort COMMAND zoo-sortcheck --sort bsp)
set_tests_properties(ZooVolume::Programs-zoo-sortcheck-UnknownSort PROPERTIES
  PASS_REGULAR_EXPRESSION "zoo-sortcheck: error: unknown sort 'bsp'")

# vtk-pt with ZooVolume's exact visibility sort dropped in through SetVisibilitySort: it renders
# the non-convex seamed mesh, non-blank, and says which sort it used; --sort is refused elsewhere.
zoo_render_test(PostTet-vtk-pt-sort-auto EXPECT success
  ARGS --input "${_zoo_data}/vtk_post_tet.vtu" --mapper vtk-pt --sort auto --size 256x256 ${_stats}
  CHECKS ${_files} -DMAPPER=vtk-pt -DMIN_FRACTION=0.2 -DRENDERED_CELLS=8750
    -DTETRAHEDRALIZED=false -DSORT=auto)
zoo_render_test(SortNeedsPT EXPECT failure ARGS --mapper vtk-bunyk --sort auto
  CHECKS "-DEXPECT_STDERR=${_e}--sort applies to zoo and to vtk-pt")
zoo_render_test(ThreadsNeedZoo EXPECT failure ARGS --mapper vtk-pt --threads 2
  CHECKS "-DEXPECT_STDERR=${_e}--threads applies to zoo")
zoo_render_test(BadThreads EXPECT failure ARGS --mapper zoo --threads 0
  CHECKS "-DEXPECT_STDERR=${_e}bad --threads '0'")
zoo_render_test(BadProjection EXPECT failure ARGS --mapper zoo --projection gpu
  CHECKS "-DEXPECT_STDERR=${_e}bad --projection 'gpu': expected auto, hardware or software")
zoo_render_test(ProjectionNeedsZoo EXPECT failure ARGS --mapper vtk-pt --projection software
  CHECKS "-DEXPECT_STDERR=${_e}--projection applies to zoo")
zoo_render_test(BadOverlap EXPECT failure ARGS --mapper zoo --overlap maybe
  CHECKS "-DEXPECT_STDERR=${_e}bad --overlap 'maybe': expected on or off")
zoo_render_test(OverlapNeedsZoo EXPECT failure ARGS --mapper vtk-pt --overlap off
  CHECKS "-DEXPECT_STDERR=${_e}--overlap applies to zoo")
# --fragment-colors reaches the mapper: on by default, off when asked (both draw the mesh).
zoo_render_test(PostTet-zoo-fragment-colors-default EXPECT success
  ARGS --input "${_zoo_data}/vtk_post_tet.vtu" --mapper zoo --projection hardware --size 128x128
    ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.2 -DFRAGMENT_COLORS=ON)
zoo_render_test(PostTet-zoo-fragment-colors-off EXPECT success
  ARGS --input "${_zoo_data}/vtk_post_tet.vtu" --mapper zoo --projection hardware
    --fragment-colors off --size 128x128 ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.2 -DFRAGMENT_COLORS=OFF)
zoo_render_test(BadFragmentColors EXPECT failure ARGS --mapper zoo --fragment-colors yes
  CHECKS "-DEXPECT_STDERR=${_e}bad --fragment-colors 'yes': expected on or off")
zoo_render_test(FragmentColorsNeedZoo EXPECT failure ARGS --mapper vtk-bunyk --fragment-colors off
  CHECKS "-DEXPECT_STDERR=${_e}--fragment-colors applies to zoo")
# --planarity: 1 keeps every cell of disk_out_ref whole, 0 splits more than the default 1e-3.
zoo_render_test(DiskHex-zoo-planarity-1 EXPECT success
  ARGS --input "${_zoo_data}/disk_out_ref_hex.vtu" --mapper zoo --projection software
    --planarity 1 --size 128x128 ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.05 -DCELLS_SPLIT=0 -DPLANARITY=1.0)
zoo_render_test(DiskHex-zoo-planarity-default EXPECT success
  ARGS --input "${_zoo_data}/disk_out_ref_hex.vtu" --mapper zoo --projection software
    --size 128x128 ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.05 -DMIN_CELLS_SPLIT=100 -DPLANARITY=0.001)
# A real mesher's polyhedral mesh: drawn, the polyhedra no centre point splits dropped (zoo-render
# sets no tetrahedralizer), counted in the stats and said in a warning.
zoo_render_test(DualPolyhedra-zoo EXPECT success
  ARGS --input "${_zoo_data}/dual_L_polyhedra.vtu" --mapper zoo --projection software
    --size 128x128 ${_stats}
  CHECKS ${_files} -DMIN_FRACTION=0.2 -DCELLS_DROPPED=18
    "-DEXPECT_STDERR=zoo-render: warning: VTK: vtkZooCellDecomposition: Dropped 18 non-convex polyhedra")
zoo_render_test(BadPlanarity EXPECT failure ARGS --mapper zoo --planarity 2
  CHECKS "-DEXPECT_STDERR=${_e}bad --planarity '2': expected a number from 0 to 1")
zoo_render_test(PlanarityNeedsZoo EXPECT failure ARGS --mapper vtk-pt --planarity 0.01
  CHECKS "-DEXPECT_STDERR=${_e}--planarity applies to zoo")
zoo_render_test(BadSort EXPECT failure ARGS --mapper vtk-pt --sort random
  CHECKS "-DEXPECT_STDERR=${_e}bad --sort 'random'")

# The drop-in removes the centre sort's ordering error in the image (see the script's header).
add_test(NAME ZooVolume::Programs-zoo-render-DropInSortRemovesOrderErrors
  COMMAND "${CMAKE_COMMAND}" "-DZOO_RENDER=$<TARGET_FILE:zoo-render>"
    "-DZOO_REFERENCE=$<TARGET_FILE:zoo-reference>" "-DZOO_COMPARE=$<TARGET_FILE:zoo-compare>"
    "-DDATA=${_zoo_data}" "-DWORK_DIR=${_zoo_out}/DropInSort"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/DropInSortRemovesErrors.cmake")
set_tests_properties(ZooVolume::Programs-zoo-render-DropInSortRemovesOrderErrors PROPERTIES
  ENVIRONMENT "DISPLAY=")

# zooProgramReport: the process's peak memory across a reset of the high-water mark.
add_executable(TestZooPeakRSS TestZooPeakRSS.cxx)
target_link_libraries(TestZooPeakRSS PRIVATE zooPrograms)
add_test(NAME ZooVolume::Programs-PeakRSSAcrossReset COMMAND TestZooPeakRSS)
set_tests_properties(ZooVolume::Programs-PeakRSSAcrossReset PROPERTIES SKIP_RETURN_CODE 77)
