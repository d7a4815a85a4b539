# C++ unit and image tests, one test driver per module. A test source reads data through
# vtkTestUtilities (-D points at Testing/Data) and writes under Testing/Temporary (-T).

# --- ZooVolume::Filters (no OpenGL) ---
set(_vtk_build_test ZooVolume::Filters)
set(filters_tests)
vtk_add_test_cxx(ZooVolumeFiltersCxxTests filters_tests
  NO_VALID
  TestZooEXRRoundTrip.cxx
  TestZooEXRErrors.cxx
  TestZooImageComparison.cxx
  TestZooCellDecomposition.cxx
  TestZooCellDecompositionMeshes.cxx
  TestZooCellDecompositionPolyhedra.cxx
  TestZooFaceAdjacency.cxx
  TestZooMeshCheck.cxx
  TestZooVisibilitySort.cxx)
vtk_test_cxx_executable(ZooVolumeFiltersCxxTests filters_tests)
# The decomposition on the large shared meshes: the same test function with --shared, skipped
# (not passed) when the shared data folder lacks one.
add_test(NAME ZooVolume::FiltersCxx-TestZooCellDecompositionSharedMeshes
  COMMAND ZooVolumeFiltersCxxTests TestZooCellDecompositionMeshes --shared
    -D "${ZOO_TEST_DATA}" -T "${ZOO_TEST_OUTPUT}")
set_tests_properties(ZooVolume::FiltersCxx-TestZooCellDecompositionSharedMeshes PROPERTIES
  ENVIRONMENT "ZOO_DATA_DIR=${ZOO_DATA_DIR_ABS}" SKIP_REGULAR_EXPRESSION "ZOO_SKIP:"
  TIMEOUT 1500)

# TestZooEXRErrors writes the EXR files vtkZooEXRWriter never makes (missing and UINT channels).
target_link_libraries(ZooVolumeFiltersCxxTests PRIVATE OpenEXR::OpenEXR)

# The background sort running out of memory: a program of its own, as it replaces operator new.
add_executable(TestZooBackgroundSortFailure TestZooBackgroundSortFailure.cxx)
target_link_libraries(TestZooBackgroundSortFailure PRIVATE ZooVolume::Filters VTK::CommonCore
  VTK::FiltersCore VTK::FiltersGeneral)
add_test(NAME ZooVolume::FiltersCxx-TestZooBackgroundSortFailure
  COMMAND TestZooBackgroundSortFailure)

# --- ZooVolume::Rendering (headless through OSMesa) ---
set(_vtk_build_test ZooVolume::Rendering)
set(rendering_tests)
vtk_add_test_cxx(ZooVolumeRenderingCxxTests rendering_tests
  TestZooCaptureVolume.cxx
  TestZooCellFans.cxx,NO_VALID
  TestZooCellRasterizer.cxx,NO_VALID
  TestZooHardwareProjection.cxx,NO_VALID
  TestZooImageBuffer.cxx,NO_VALID
  TestZooOSMesaRenderWindow.cxx
  TestZooProjectedCellMapper.cxx
  TestZooRowKernels.cxx,NO_VALID
  TestZooSegmentIntegral.cxx,NO_VALID
  TestZooTransferFunction.cxx,NO_VALID)
vtk_test_cxx_executable(ZooVolumeRenderingCxxTests rendering_tests
  RENDERING_FACTORY DISABLE_FLOATING_POINT_EXCEPTIONS)
zoovolume_link_osmesa_first(ZooVolumeRenderingCxxTests)
foreach (test IN LISTS rendering_tests)
  get_filename_component(name "${test}" NAME_WE)
  set_property(TEST "ZooVolume::RenderingCxx-${name}" APPEND PROPERTY ENVIRONMENT "DISPLAY=")
endforeach ()

# The same window in a program linked without the preload must refuse loudly, not render black.
add_executable(ZooOSMesaWithoutPreload ZooOSMesaWithoutPreload.cxx)
target_link_libraries(ZooOSMesaWithoutPreload PRIVATE ZooVolume::Rendering VTK::RenderingOpenGL2
  VTK::FiltersSources)
vtk_module_autoinit(TARGETS ZooOSMesaWithoutPreload MODULES VTK::RenderingOpenGL2)
add_test(NAME ZooVolume::RenderingCxx-OSMesaWithoutPreloadFailsLoudly
  COMMAND ZooOSMesaWithoutPreload)
set_tests_properties(ZooVolume::RenderingCxx-OSMesaWithoutPreloadFailsLoudly PROPERTIES
  ENVIRONMENT "DISPLAY="
  PASS_REGULAR_EXPRESSION "Cannot render through OSMesa: .*(not loaded|resolve)")

# An ordinary X window under xvfb-run: nothing in the module may depend on OSMesa.
if (ZOO_XVFB_RUN)
  add_executable(ZooXWindowSmoke ZooXWindowSmoke.cxx)
  target_link_libraries(ZooXWindowSmoke PRIVATE ZooVolume::Rendering ZooVolume::Filters
    VTK::RenderingOpenGL2 VTK::FiltersSources VTK::InteractionStyle)
  vtk_module_autoinit(TARGETS ZooXWindowSmoke MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle)
  add_test(NAME ZooVolume::RenderingCxx-XWindowSmoke
    COMMAND "${ZOO_XVFB_RUN}" -a -s "-screen 0 1280x1024x24 -noreset" $<TARGET_FILE:ZooXWindowSmoke>)
  if (ZOO_ENABLE_SANITIZERS)
    set_property(TEST ZooVolume::RenderingCxx-XWindowSmoke APPEND PROPERTY ENVIRONMENT
      "${ZOO_SANITIZERS_NO_LEAKS_ENVIRONMENT}")
  endif ()
endif ()

