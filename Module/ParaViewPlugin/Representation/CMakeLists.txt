vtk_module_add_module(ZooVolume::ParaView
  CLASSES vtkZooVolumeRepresentation)

paraview_add_server_manager_xmls(
  XMLS ZooVolumeRepresentation.xml)
