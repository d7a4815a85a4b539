#!/usr/bin/env python3
"""Example: ZooVolume's projected-cell mapper from Python, headless: any linear zoo mesh as it
is, exact visibility order, the float image of the volume written as EXR.

    /usr/bin/python3 projected_cells.py MESH.vtu OUTPUT.exr [auto|hardware|software|vertex-colors]

auto (the default, the mapper's): hardware unless OpenGL runs on the CPU (OSMesa's llvmpipe), then
software; hardware: triangle fans composited by OpenGL, each fragment integrating its own colour;
software: per pixel, exact; vertex-colors: hardware with the colour integrated at the fan vertices
and interpolated (mapper.FragmentColorsOff(): less exact).
"""
import sys

import zoovolume
zoovolume.use_osmesa()
import vtk  # noqa: E402  (must follow use_osmesa)


def main(mesh, output, projection="auto"):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(mesh)
    reader.Update()
    grid = reader.GetOutput()
    if grid.GetNumberOfCells() == 0 or grid.GetPointData().GetScalars() is None:
        sys.exit("projected_cells: error: no cells or no point scalars in %s" % mesh)

    # ZooVolume's default transfer function: cool-to-warm colours, an opacity ramp.
    transfer = zoovolume.vtkZooTransferFunction()
    transfer.SetDefault()
    transfer.SetUnitDistance(zoovolume.vtkZooTransferFunction.DefaultUnitDistance(grid.GetBounds()))
    prop = vtk.vtkVolumeProperty()
    transfer.Apply(prop, grid.GetPointData().GetScalars().GetRange(), False)

    mapper = zoovolume.vtkZooProjectedCellMapper()
    mapper.SetInputConnection(reader.GetOutputPort())
    if projection == "software":
        mapper.SetProjectionModeToSoftware()
    elif projection in ("hardware", "vertex-colors"):
        mapper.SetProjectionModeToHardware()
        if projection == "vertex-colors":
            mapper.FragmentColorsOff()
    elif projection != "auto":
        sys.exit("projected_cells: error: unknown projection '%s' (auto, hardware, software or "
                 "vertex-colors)" % projection)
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
    renderer.GetActiveCamera().Azimuth(30)
    renderer.GetActiveCamera().Elevation(25)
    window.Render()
    if window.GetContextError():
        sys.exit("projected_cells: error: " + window.GetContextError())

    image = mapper.GetFloatImage()
    covered = zoovolume.vtkZooRenderCapture.NonBackgroundFraction(image, 1e-4)
    decomposition = mapper.GetDecomposition()
    print("%s projection: %d cells in, %d after the decomposition, %d drawn; sort %.3f s, "
          "projection %.3f s; %.0f%% of the image covered" % (
              ("hardware (%s colours)" % ("fragment" if mapper.GetFragmentColors() else "vertex"))
              if mapper.GetLastProjectionMode() == mapper.PROJECTION_HARDWARE
              else "software", decomposition.GetNumberOfInputCells(),
              decomposition.GetNumberOfOutputCells(), mapper.GetNumberOfCellsDrawn(),
              mapper.GetSortSeconds(), mapper.GetProjectionSeconds(), 100 * covered))
    writer = zoovolume.vtkZooEXRWriter()
    writer.SetInputData(image)
    writer.SetFileName(output)
    writer.Write()
    print("wrote %s" % output)
    return 0 if covered > 0.05 else 1


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4) or (len(sys.argv) == 4 and
                                       sys.argv[3] not in ("auto", "hardware", "software",
                                                           "vertex-colors")):
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
