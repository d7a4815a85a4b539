#!/usr/bin/env python3
"""Example: volume-render an unstructured grid headless from Python and save a float EXR.

    /usr/bin/python3 headless_volume.py MESH.vtu OUTPUT.exr

zoovolume.use_osmesa() must run before vtk is imported.
"""
import sys

import zoovolume
zoovolume.use_osmesa()
import vtk  # noqa: E402  (must follow use_osmesa)


def main(mesh, output):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(mesh)
    reader.Update()
    grid = reader.GetOutput()
    if grid.GetNumberOfCells() == 0:
        sys.exit("headless_volume: error: no cells in %s" % mesh)
    low, high = grid.GetPointData().GetScalars().GetRange()

    color = vtk.vtkColorTransferFunction()
    color.AddRGBPoint(low, 0.2, 0.3, 0.9)
    color.AddRGBPoint(high, 0.9, 0.3, 0.1)
    opacity = vtk.vtkPiecewiseFunction()
    opacity.AddPoint(low, 0.0)
    opacity.AddPoint(high, 0.6)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(grid.GetLength() / 50)

    mapper = vtk.vtkUnstructuredGridVolumeZSweepMapper()
    mapper.SetInputData(grid)
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)

    renderer = vtk.vtkRenderer()
    renderer.AddVolume(volume)
    renderer.SetBackgroundAlpha(0)
    window = zoovolume.vtkZooOSMesaRenderWindow()
    window.SetAlphaBitPlanes(1)
    window.SetSize(256, 256)
    window.AddRenderer(renderer)
    renderer.ResetCamera()
    window.Render()
    if window.GetContextError():
        sys.exit("headless_volume: error: " + window.GetContextError())

    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.SetInputBufferTypeToRGBA()
    grab.Update()
    alpha = grab.GetOutput().GetPointData().GetScalars()
    covered = sum(1 for i in range(alpha.GetNumberOfTuples()) if alpha.GetComponent(i, 3) > 0)
    writer = zoovolume.vtkZooEXRWriter()
    writer.SetInputConnection(grab.GetOutputPort())
    writer.SetFileName(output)
    writer.Write()
    print("covered pixels: %d of %d; wrote %s" % (covered, alpha.GetNumberOfTuples(), output))
    return 0 if covered > alpha.GetNumberOfTuples() // 20 else 1


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
