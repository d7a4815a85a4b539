<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <!-- ParaView's UnstructuredGridVolumeRepresentation with vtkZooProjectedCellMapper added and
         selected. si_class is not inherited from the base proxy: without it the stock mappers
         are never registered with the representation. -->
    <RepresentationProxy name="ZooVolumeRepresentation"
      class="vtkZooVolumeRepresentation"
      processes="client|renderserver|dataserver"
      si_class="vtkSIUnstructuredGridVolumeRepresentationProxy"
      base_proxygroup="representations"
      base_proxyname="UnstructuredGridVolumeRepresentation">
      <Documentation>
        Volume rendering of unstructured grids with ZooVolume's projected-cell mapper: native
        zoo cells (tetrahedra, hexahedra, wedges, pyramids, prisms), exact visibility order and
        exact integration of the optical model along every ray segment.
      </Documentation>
      <StringVectorProperty name="SelectMapper"
        command="SetActiveVolumeMapper"
        default_values="Zoo projected cells"
        number_of_elements="1"
        override="1">
        <Documentation>
          The volume mapper. "Zoo projected cells" receives the cells as they are; the stock
          mappers receive the tetrahedralized grid as in ParaView's Volume representation.
        </Documentation>
        <StringListDomain name="list">
          <String value="Zoo projected cells" />
          <String value="Projected tetra" />
          <String value="Z sweep" />
          <String value="Bunyk ray cast" />
          <String value="Resample To Image" />
        </StringListDomain>
      </StringVectorProperty>
      <IntVectorProperty name="ZooProjectionMode"
        label="Projection"
        command="SetProjectionMode"
        default_values="2"
        number_of_elements="1">
        <EnumerationDomain name="enum">
          <Entry value="2" text="Automatic" />
          <Entry value="0" text="Hardware" />
          <Entry value="1" text="Software" />
        </EnumerationDomain>
        <Documentation>
          Hardware: triangle fans composited by OpenGL in a float framebuffer, exact per pixel.
          Software: per-pixel scan conversion and exact integration on the CPU. Automatic (the
          default): hardware, unless OpenGL itself runs on the CPU (Mesa's llvmpipe, as in
          pvbatch through OSMesa), where the software projection is the faster.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ZooSortMode"
        label="Visibility Sort"
        command="SetSortMode"
        default_values="0"
        number_of_elements="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Auto" />
          <Entry value="1" text="MPVO" />
          <Entry value="2" text="SXMPVO" />
          <Entry value="3" text="Cell Center" />
        </EnumerationDomain>
        <Documentation>
          Auto: MPVO for a convex mesh, SXMPVO otherwise (both exact). Cell Center: VTK's
          cell-centre depth sort, for comparison (not exact).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ZooNumberOfThreads"
        label="Projection Threads"
        command="SetNumberOfThreads"
        default_values="1"
        number_of_elements="1">
        <IntRangeDomain name="range" min="1" max="64" />
        <Documentation>Threads that build the fans or scan-convert the cells.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="ZooNumberOfCellsDrawn"
        command="GetNumberOfCellsDrawn"
        information_only="1"
        number_of_elements="1"
        default_values="0">
        <SimpleIdTypeInformationHelper />
        <Documentation>Cells this process's mapper drew in its last render.</Documentation>
      </IdTypeVectorProperty>
      <!-- End of ZooVolumeRepresentation -->
    </RepresentationProxy>

    <Extension name="UnstructuredGridRepresentation">
      <Documentation>Adds "Zoo Volume" to the representation types of unstructured grids.</Documentation>
      <RepresentationType subproxy="ZooVolumeRepresentation" text="Zoo Volume" />
      <SubProxy>
        <Proxy name="ZooVolumeRepresentation"
          proxygroup="representations" proxyname="ZooVolumeRepresentation" />
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
          <Exception name="SelectMapper" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Zoo Volume">
            <Property name="ZooProjectionMode" />
            <Property name="ZooSortMode" />
            <Property name="ZooNumberOfThreads" />
            <Property name="ZooNumberOfCellsDrawn" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator"
                mode="visibility" property="Representation" value="Zoo Volume" />
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
