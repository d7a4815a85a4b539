"""Volume rendering of a mixed zoo mesh in ParaView with the ZooVolume plugin.

    PYTHONPATH=build-paraview/python3-paraview/usr/lib/python3/dist-packages \
    xvfb-run -a pvbatch Examples/ParaView/zoo_volume.py \
        build-paraview/lib/paraview-5.11/plugins/ZooVolume/ZooVolume.so \
        Testing/Data/su2_knowles_beam_mixed.vtu zoo_volume.png

The same lines work in the GUI's Python shell once the plugin is loaded (Tools > Manage
Plugins), and under `mpirun -np N pvbatch` (ParaView splits and composites the volume).
"""
import sys

from paraview.simple import (ColorBy, CreateView, GetOpacityTransferFunction, LoadPlugin,
                             OpenDataFile, Render, SaveScreenshot, Show)

plugin, mesh, image = sys.argv[1:4]
LoadPlugin(plugin, remote=False, ns=globals())

source = OpenDataFile(mesh)
view = CreateView("RenderView")
view.ViewSize = [400, 400]
display = Show(source, view)
display.SetRepresentationType("Zoo Volume")  # the mesh's own cells reach the mapper
array = source.PointData.keys()[0]
ColorBy(display, ("POINTS", array))
display.RescaleTransferFunctionToDataRange(True)
GetOpacityTransferFunction(array).Points = [0.0, 0.2, 0.5, 0.0, 1.0, 0.8, 0.5, 0.0]
display.RescaleTransferFunctionToDataRange(True)
display.ScalarOpacityUnitDistance = 0.02
display.ZooProjectionMode = 0  # 0 hardware, 1 software, 2 automatic (the default)
display.ZooSortMode = 0        # 0 auto (MPVO or SXMPVO), 1 MPVO, 2 SXMPVO, 3 cell centre
display.ZooNumberOfThreads = 2
view.ResetCamera()
view.CameraPosition = [2.0, 1.5, 2.5]
view.ResetCamera()
Render(view)
SaveScreenshot(image, view, ImageResolution=[400, 400])

display.UpdatePropertyInformation()
print("%s: %s cells drawn by the zoo mapper, image %s"
      % (mesh, display.GetPropertyValue("ZooNumberOfCellsDrawn"), image))
