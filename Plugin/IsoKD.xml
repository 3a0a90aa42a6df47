<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="IsoKDKdTree" class="vtkIsoKdTreeFilter" label="IsoKD kD-Tree">
      <Documentation short_help="Builds a min/max kD-tree for iso-surface ray casting."
                     long_help="Builds the min/max kD-tree of IsoKD over the point scalars of an image and attaches it to the image (as field data), so the IsoKD Ray Cast representation uses it instead of building its own.">
        Builds a min/max kD-tree over the chosen point array. The midpoint tree serves every
        iso-value alike; the SAH and hybrid trees tune their splits to one iso-value and still
        render all iso-values exactly.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1" />
        <Documentation>An image with point scalars.</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Scalars" command="SetInputArrayToProcess"
                            number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array the tree is built for.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="SplitMethod" label="Split Method" command="SetSplitMethod"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Midpoint" />
          <Entry value="1" text="Surface Area Heuristic" />
          <Entry value="2" text="Hybrid" />
        </EnumerationDomain>
        <Documentation>Where nodes split: the centre of the largest extent (midpoint), the least-cost plane for the SAH iso-value, or SAH near empty space and midpoint in dense regions (hybrid).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="LeafSize" label="Leaf Size" command="SetLeafSize" number_of_elements="1" default_values="8">
        <IntRangeDomain name="range" min="1" max="64" />
        <Documentation>A node becomes a leaf once no extent exceeds this many cells.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="IsoValue" label="SAH Iso-Value" command="SetIsoValue" number_of_elements="1" default_values="0">
        <ArrayRangeDomain name="range">
          <RequiredProperties>
            <Property name="Input" function="Input" />
            <Property name="SelectInputScalars" function="ArraySelection" />
          </RequiredProperties>
        </ArrayRangeDomain>
        <Documentation>The iso-value the SAH and hybrid splits are tuned to.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SahCostFormula" label="SAH Cost Formula" command="SetSahCostFormula"
                         number_of_elements="1" default_values="2" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="a: maximise SA^2/cells" />
          <Entry value="1" text="b: maximise SA/cells" />
          <Entry value="2" text="c: minimise SA x cells fraction" />
        </EnumerationDomain>
        <Documentation>The talk's three SAH cost formulas.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="HybridRatio" label="Hybrid Ratio" command="SetHybridRatio"
                            number_of_elements="1" default_values="0.5" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>Hybrid tree: nodes whose fraction of iso-value cells reaches this continue with midpoint splits.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NumberOfThreads" label="Threads" command="SetNumberOfThreads"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="256" />
        <Documentation>OpenMP threads for the build (0: all).</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="IsoKD" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>

  <ProxyGroup name="representations">
    <!-- IsoKDRepresentationProxy: the client-side class vtkSMIsoKDRepresentationProxy, which
         picks the colour array, shading and an iso-value on switching to this type. -->
    <IsoKDRepresentationProxy name="IsoKDRayCastRepresentation" class="vtkIsoRayCastRepresentation"
                         processes="client|renderserver|dataserver"
                         base_proxygroup="representations" base_proxyname="UniformGridVolumeRepresentation">
      <Documentation>The volume representation drawn by IsoKD's CPU iso-surface ray caster.</Documentation>
      <IntVectorProperty name="IsoKDIntersectionMethod" label="Intersection Method" command="SetIntersectionMethod"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Exact" />
          <Entry value="1" text="Neubauer" />
          <Entry value="2" text="Linear" />
          <Entry value="3" text="Midpoint" />
        </EnumerationDomain>
        <Documentation>Ray/cell intersection: exact (Marmitt et al.) or one of the approximations.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="IsoKDAcceleration" label="Acceleration" command="SetAcceleration"
                         number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="2" text="kD-Tree" />
          <Entry value="1" text="Uniform Grid" />
          <Entry value="0" text="None" />
        </EnumerationDomain>
        <Documentation>How cells are found; a tree from the IsoKD kD-Tree filter is used when present.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="IsoKDLeafSize" label="Leaf Size" command="SetLeafSize" number_of_elements="1" default_values="8">
        <IntRangeDomain name="range" min="1" max="64" />
        <Documentation>Leaf size of the tree the representation builds itself.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="IsoKDGridCellSize" label="Grid Cell Size" command="SetGridCellSize"
                         number_of_elements="1" default_values="8">
        <IntRangeDomain name="range" min="1" max="256" />
        <Documentation>Edge of the uniform grid's macro-cells, in cells (Acceleration: Uniform Grid).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="IsoKDThreads" label="Threads" command="SetNumberOfThreads" number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="256" />
        <Documentation>OpenMP threads (0: all).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="IsoKDImageSampleDistance" label="Image Sample Distance" command="SetImageSampleDistance"
                         number_of_elements="1" default_values="1">
        <IntRangeDomain name="range" min="1" max="16" />
        <Documentation>Trace one ray per N x N pixels.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="IsoKDShadows" label="Shadows" command="SetShadows" number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>Hard shadows from the view's lights on the exact surface (translucent surfaces let 1 - opacity through). Each MPI rank's shadow rays meet only its own piece of the volume.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="IsoKDAmbientOcclusionSamples" label="Ambient Occlusion Samples"
                         command="SetAmbientOcclusionSamples" number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="256" />
        <Documentation>Ambient-occlusion rays per hit over the normal's hemisphere (0: off).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="IsoKDAmbientOcclusionRadius" label="Ambient Occlusion Radius"
                            command="SetAmbientOcclusionRadius" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Length of the ambient-occlusion rays in world units (0: a tenth of the volume's diagonal).</Documentation>
      </DoubleVectorProperty>
    </IsoKDRepresentationProxy>

    <Extension name="UniformGridRepresentation">
      <Documentation>Adds "IsoKD Ray Cast" to the representations of image data.</Documentation>
      <RepresentationType subproxy="IsoKDRayCastRepresentation" text="IsoKD Ray Cast" />
      <SubProxy>
        <Proxy name="IsoKDRayCastRepresentation" proxygroup="representations" proxyname="IsoKDRayCastRepresentation" />
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
          <Exception name="Representation" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="IsoKD Ray Cast">
            <Property name="IsoKDIntersectionMethod" />
            <Property name="IsoKDAcceleration" />
            <Property name="IsoKDLeafSize" />
            <Property name="IsoKDGridCellSize" />
            <Property name="IsoKDThreads" />
            <Property name="IsoKDImageSampleDistance" />
            <Property name="IsoKDShadows" />
            <Property name="IsoKDAmbientOcclusionSamples" />
            <Property name="IsoKDAmbientOcclusionRadius" />
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
