<ServerManagerConfiguration>
  <!-- RadGather: hierarchical radiosity and a per-pixel Monte Carlo final gather.
       Defaults and ranges suit the bundled Cornell box (Data/cornell_box.obj, millimetres). -->
  <ProxyGroup name="sources">
    <SourceProxy name="RadGatherSceneReader" class="vtkRGSceneReader" label="RadGather Scene Reader">
      <Documentation short_help="Read an OBJ + MTL scene with RadGather materials."
                     long_help="Reads an OBJ file and its MTL materials into polygons.">
        Reads an OBJ scene the RadGather way: MTL Kd is the diffuse reflectance (cell array
        Reflectance), Ke the emitted radiance in W/(m^2 sr) (cell array Emission). A camera line
        "# radgather-camera eye X Y Z target X Y Z up X Y Z fovy DEG" becomes the field arrays
        CameraEye, CameraTarget, CameraUp and CameraFovY, which the Gather filter uses.
      </Documentation>
      <StringVectorProperty name="FileName" label="File Name" command="SetFileName"
                            number_of_elements="1" animateable="0" panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The OBJ or MGF file to read.</Documentation>
      </StringVectorProperty>
      <Hints>
        <ReaderFactory extensions="obj mgf" file_description="RadGather scene (OBJ, MGF)"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="RadGatherEXRReader" class="vtkRGEXRReader" label="RadGather OpenEXR Reader">
      <Documentation short_help="Read an OpenEXR image (radiance, standard error, samples).">
        Reads an OpenEXR file into an image with point arrays Radiance (R, G, B), StdError
        (StdError.R/G/B) and Samples, as written by the Gather filter or radgather render.
      </Documentation>
      <StringVectorProperty name="FileName" label="File Name" command="SetFileName"
                            number_of_elements="1" animateable="0" panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The .exr file to read.</Documentation>
      </StringVectorProperty>
      <Hints>
        <ReaderFactory extensions="exr" file_description="RadGather OpenEXR image"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>

  <ProxyGroup name="filters">
    <SourceProxy name="RadGatherMesher" class="vtkRGMesher" label="RadGather Mesher">
      <Documentation short_help="Turn polygons into radiosity patches.">
        Meshes the input polygons into planar triangles and convex quads (CGAL). Materials come
        from the cell arrays Reflectance and Emission when present, else from the defaults
        below. The output has cell arrays Reflectance, Emission, Normals, Area, PatchId and
        SourceFace.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>Polygons to mesh.</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="PatchSize" label="Patch Size" command="SetPatchSize"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="560"/>
        <Documentation>Longest patch edge in scene units (mm for the Cornell box); 0 keeps the
        input polygons. 95 gives the paper's 366 patches (with Contact Gap 0).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ContactGap" label="Contact Gap" command="SetContactGap"
                            number_of_elements="1" default_values="0.001">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Cut into a polygon the edges of objects resting on it (within this
        distance of its plane, relative to the scene's diagonal), so that no patch straddles
        the line where they touch; 0: off.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="UseCellMaterials" label="Use Cell Materials"
                         command="SetUseCellMaterials" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Take materials from the Reflectance / Emission cell arrays when the input
        has them.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="DefaultReflectance" label="Default Reflectance"
                            command="SetDefaultReflectance" number_of_elements="3"
                            default_values="0.5 0.5 0.5">
        <DoubleRangeDomain name="range" min="0 0 0" max="0.999 0.999 0.999"/>
        <Documentation>Diffuse reflectance (RGB, each in [0,1)) of cells without material
        arrays.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="DefaultEmission" label="Default Emission"
                            command="SetDefaultEmission" number_of_elements="3"
                            default_values="0 0 0">
        <DoubleRangeDomain name="range" min="0 0 0" max="100 100 100"/>
        <Documentation>Emitted radiance (RGB, W/(m^2 sr)) of cells without material
        arrays.</Documentation>
      </DoubleVectorProperty>
    </SourceProxy>

    <SourceProxy name="RadGatherRadiosity" class="vtkRGRadiosity" label="RadGather Radiosity">
      <Documentation short_help="Hierarchical radiosity over the patches.">
        Solves hierarchical radiosity (Hanrahan, Salzman, Aupperle 1991) over the patches of the
        Mesher. Output 0 (Elements): leaf elements with Radiosity (RGB, pi times Radiance),
        Radiance, Reflectance, Emission, PatchId, Level. Output 1 (Links): one line per link
        with FormFactor, Visibility, VisClass, Receiver, Source. Output 2 (Hierarchy): every
        element with Parent, FirstChild, Level, PatchId, ElementId. Outputs 1 and 2 are the
        whole solution: save them (.vtp) and the Gather filter can render from the files.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <InputArrayDomain name="reflectance" attribute_type="cell" number_of_components="3"/>
        <Documentation>Patches with Reflectance and Emission cell arrays (the Mesher's output).</Documentation>
      </InputProperty>
      <OutputPort name="Elements" index="0"/>
      <OutputPort name="Links" index="1"/>
      <OutputPort name="Hierarchy" index="2"/>
      <DoubleVectorProperty name="Eps" label="Refinement Eps" command="SetEps"
                            number_of_elements="1" default_values="0.00005">
        <DoubleRangeDomain name="range" min="0.000001" max="0.01"/>
        <Documentation>Refine a link when its error estimate exceeds Eps times the total emitted
        power. Smaller is finer (2e-5: paper scale).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Oracle" label="Refinement Oracle" command="SetOracle"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="BFA (pi L F A)"/>
          <Entry value="1" text="Spread (of the point form factor)"/>
          <Entry value="2" text="Error (reflectance x kernel variation)"/>
        </EnumerationDomain>
        <Documentation>Error estimate of a link: brightness-weighted form factor (Hanrahan et
        al.), the spread of the point form factor over the receiver, or the error of the
        reflected power (the receiver's reflectance times the kernel's variation, as
        RenderPark's Galerkin solver).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Clustering" label="Clustering" command="SetClustering"
                         number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off (all pairs)"/>
          <Entry value="1" text="On (links from clusters)"/>
          <Entry value="2" text="Auto (on from 1000 patches)"/>
        </EnumerationDomain>
        <Documentation>Links may start from clusters of patches (a bounding-volume hierarchy),
        so that linking grows as n log n instead of n squared. Auto: on from 1000 patches.
        Clustered solutions render with every estimator.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Closure" label="Closure Correction" command="SetClosure"
                         number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off"/>
          <Entry value="1" text="On"/>
        </EnumerationDomain>
        <Documentation>Each leaf's gather is scaled by its own closure (the form factors of the
        links it gathers over, evaluated on the leaf) over the hierarchy's, so that a closed
        furnace is exact at every leaf. Off: classical hierarchical radiosity.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RefineOccluded" label="Refine Occluded Links" command="SetRefineOccluded"
                         number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off"/>
          <Entry value="1" text="On"/>
        </EnumerationDomain>
        <Documentation>Links whose shadow rays were all blocked carry nothing, but a gap the rays
        missed may pass light. On: they are refined by the oracle as if their visibility were
        1/(rays + 2), and their sub-pairs tested again. Off: never refined.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SourceDetail" label="Source Detail" command="SetSourceDetail"
                         number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off"/>
          <Entry value="1" text="On"/>
        </EnumerationDomain>
        <Documentation>A link carries its source's average radiance, but its receiver weighs the
        source's nearest parts most. On: after the solve, each link reads a subdivided source's
        radiance as its parts' average weighted by their point form factors from the receiver,
        and the system is solved again. Off: the average.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="PartialRefine" label="Partly Visible Cluster Refinement"
                            command="SetPartialRefine" number_of_elements="1" default_values="16">
        <DoubleRangeDomain name="range" min="1" max="1e6"/>
        <Documentation>Clustered solves: a partly visible cluster link is refined at this times
        its error bound (1: as any link). Higher is more accurate and slower.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MemoryLimit" label="Memory Limit (GiB)" command="SetMemoryLimit"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1e6"/>
        <Documentation>GiB the solver's links and elements may take; past it the filter reports an
        error and outputs nothing. 0: three quarters of the machine's memory.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ClusterOracle" label="Partly Visible Cluster Bound" command="SetClusterOracle"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Deviation (of the source cluster's radiance)"/>
          <Entry value="1" text="Max (the source's brightest patch)"/>
        </EnumerationDomain>
        <Documentation>Clustered solves: what the partly visible refinement factor multiplies.
        Deviation: how far the source cluster's patches' radiance strays from its mean (a uniform
        cluster's mean is right whichever patches the receiver sees). Max: its brightest patch,
        as for the link's own bound (more links).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MinArea" label="Minimum Element Area" command="SetMinArea"
                            number_of_elements="1" default_values="0.00001">
        <DoubleRangeDomain name="range" min="0" max="0.01"/>
        <Documentation>Smallest element area, relative to the total scene area.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Tolerance" label="Tolerance" command="SetTolerance"
                            number_of_elements="1" default_values="0.00001">
        <DoubleRangeDomain name="range" min="0.00000001" max="0.01"/>
        <Documentation>Stop iterating when the relative change of the total power is below
        this.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="VisRays" label="Shadow Rays Per Link" command="SetVisRays"
                         number_of_elements="1" default_values="16">
        <IntRangeDomain name="range" min="1" max="64"/>
        <Documentation>Stratified shadow rays per link (k x k).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="QuadOrder" label="Form Factor Quadrature Order" command="SetQuadOrder"
                         number_of_elements="1" default_values="3">
        <IntRangeDomain name="range" min="1" max="8"/>
        <Documentation>Gauss points per dimension on the receiver, for the link form factors.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Seed" label="Seed" command="SetSeed" number_of_elements="1"
                         default_values="1">
        <IntRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Seed of the shadow rays; results do not depend on the thread count.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Threads" label="Threads" command="SetThreads"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="64"/>
        <Documentation>Worker threads (0: all cores).</Documentation>
      </IntVectorProperty>
    </SourceProxy>

    <SourceProxy name="RadGatherGather" class="vtkRGGather" label="RadGather Final Gather">
      <Documentation short_help="Per-pixel Monte Carlo final gather of a radiosity solution.">
        Renders an image from the radiosity solution (Bekaert, Dutre, Willems 1996): point
        arrays Radiance (RGB), StdError (RGB, per-pixel standard error) and Samples. Connect
        Hierarchy to output 2 and Links to output 1 of the Radiosity filter, or to the same
        data read from files. The camera is the scene's when it has one (Use Scene Camera),
        else the properties below.
      </Documentation>
      <InputProperty name="Hierarchy" label="Hierarchy" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>All elements (Radiosity output 2, "Hierarchy").</Documentation>
      </InputProperty>
      <InputProperty name="Links" label="Links" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>The links (Radiosity output 1, "Links").</Documentation>
      </InputProperty>
      <IntVectorProperty name="Estimator" label="Estimator" command="SetEstimator"
                         number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Hemisphere (cosine)"/>
          <Entry value="1" text="Next-event estimation"/>
          <Entry value="2" text="Per-pixel form factors"/>
          <Entry value="3" text="Link importance sampling"/>
          <Entry value="4" text="Radiosity (flat)"/>
          <Entry value="5" text="Radiosity (Gouraud)"/>
          <Entry value="6" text="Emitters + links/hemisphere (MIS)"/>
        </EnumerationDomain>
        <Documentation>Monte Carlo estimator of the irradiance at each visible point.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Method" label="Link Sampling Method" command="SetMethod"
                         number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="A: area"/>
          <Entry value="1" text="B: solid angle"/>
          <Entry value="2" text="C: cosine-box rejection"/>
          <Entry value="3" text="D: analytic"/>
        </EnumerationDomain>
        <Documentation>How a point on the chosen link's source is sampled (links estimator).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Colour" label="Colour Handling" command="SetColour"
                         number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Sum of channels"/>
          <Entry value="1" text="Balance heuristic"/>
        </EnumerationDomain>
        <Documentation>How the link choice treats the three colour channels (links estimator).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Spp" label="Samples Per Pixel" command="SetSpp"
                         number_of_elements="1" default_values="16">
        <IntRangeDomain name="range" min="1" max="1024"/>
        <Documentation>Stratified, jittered samples per pixel.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="OccludedWeight" label="Occluded Link Weight" command="SetOccludedWeight"
                            number_of_elements="1" default_values="0.1">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Links estimator: the choice weight of links the solver found occluded,
          relative to F*L. Above 0 the estimator stays unbiased if the solver's rays missed a gap.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="LinkCandidates" label="Link Candidates" command="SetLinkCandidates"
                         number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="1024"/>
        <Documentation>Links estimator: resample the link choice from this many candidates by
          their point contribution, analytic and without a ray (0: the table's choice by F vis L,
          the paper's). Bounds the weights at creases and across near-coincident surfaces.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MaxRejection" label="Method C Tries" command="SetMaxRejection"
                         number_of_elements="1" default_values="16">
        <IntRangeDomain name="range" min="1" max="1024"/>
        <Documentation>Method C: tries of the cosine-box sampler before falling back to B.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NeeSumLimit" label="NEE Emitter Sum Limit" command="SetNeeSumLimit"
                         number_of_elements="1" default_values="8">
        <IntRangeDomain name="range" min="0" max="100000"/>
        <Documentation>Next-event estimation sums over all emitter patches up to this many, else
          picks one by power per sample.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MisHemisphere" label="MIS Hemisphere Probability" command="SetMisHemisphere"
                            number_of_elements="1" default_values="0.5">
        <DoubleRangeDomain name="range" min="0.01" max="1"/>
        <Documentation>MIS estimator: the probability that a sample takes the cosine-hemisphere
          strategy rather than a link (method B). The balance heuristic bounds every weight by
          pi L / this value.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Bounces" label="Gather Bounces (NEE)" command="SetBounces"
                         number_of_elements="1" default_values="1">
        <IntRangeDomain name="range" min="1" max="8"/>
        <Documentation>Next-event estimation: bounces before the gather reads the radiosity
          solution. 1 is the final gather; each further bounce multiplies the solution's error
          that reaches the image by the reflectance.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="NearFactor" label="Near Factor (NEE)" command="SetNearFactor"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Next-event estimation: a hemisphere hit closer than this times its
          element's size bounces once more instead of reading the radiosity solution there,
          where a constant element's average differs most from the radiance it is seen at
          (0: never).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Read" label="Read (NEE)" command="SetRead"
                         number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Flat"/>
          <Entry value="1" text="Linear"/>
          <Entry value="2" text="Gathered"/>
        </EnumerationDomain>
        <Documentation>Next-event estimation: how a hemisphere hit reads the radiosity solution
          on its element. Flat: the element's average. Linear: the average plus a limited linear
          term fitted through the element's corner values, which integrates to 0 over the
          element, so an element seen from close by gives the radiance where it is seen; the
          corners from the neighbouring elements' averages. Gathered: the same, with the corners
          from a point gather over the element's links (16 rays for each partly visible emitter),
          which follows creases, contacts and shadow edges.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="UnbiasedProbability" label="Unbiased Probability (NEE)"
                            command="SetUnbiasedProbability" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="0.9"/>
        <Documentation>Next-event estimation: the probability that a hit continues the path
          instead of reading the radiosity solution, which then serves as a control variate. The
          image converges to the path-traced one, free of the solution's bias, at the price of
          more noise (0: off).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LightAreaBeyond" label="Light By Area Beyond (NEE, MIS)"
                            command="SetLightAreaBeyond" number_of_elements="1" default_values="2">
        <DoubleRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Next-event estimation and MIS: an emitter patch is sampled uniformly in
          area rather than in solid angle where the point is farther from its centre than this
          many of its radii. Both are unbiased; area samples are cheaper (0: always by solid
          angle; default 2).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ControlTerms" label="Control Variates (NEE)" command="SetControlTerms"
                         number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="1024"/>
        <Documentation>Next-event estimation: control variates for the hemisphere sample. Up to
          this many fully visible links per element, those carrying the most indirect light, are
          integrated analytically and subtracted where the hemisphere ray meets them (0: none).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="IndirectSamples" label="Indirect Samples (NEE)" command="SetIndirectSamples"
                         number_of_elements="1" default_values="4">
        <IntRangeDomain name="range" min="1" max="1024"/>
        <Documentation>Next-event estimation: hemisphere samples of the indirect light L - Le per
          gather sample, each on its own stratum of the pixel, against one emitter sample. The
          emitters' part is the better stratified and the cheaper; the hemisphere's is the
          noisier (1: the paper's one sample).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Guide" label="Guided Hemisphere (NEE)" command="SetGuide"
                            number_of_elements="1" default_values="0.1">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Next-event estimation: the hemisphere sample of the indirect light is
          drawn from a density that follows the radiosity solution's L - Le, measured once per
          element by rays, this many per gather sample expected there (0: the cosine
          hemisphere). Unbiased; the weight stays within 1/floor of the cosine sample's.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="GuideCells" label="Guide Cells (NEE)" command="SetGuideCells"
                         number_of_elements="1" default_values="16">
        <IntRangeDomain name="range" min="2" max="64"/>
        <Documentation>Next-event estimation, guided: the most cells per side of an element's
          grid over the hemisphere.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="GuideFloor" label="Guide Floor (NEE)" command="SetGuideFloor"
                            number_of_elements="1" default_values="0.25">
        <DoubleRangeDomain name="range" min="0.01" max="1"/>
        <Documentation>Next-event estimation, guided: the share of the density spread evenly
          over the hemisphere; bounds the weight at 1/floor of the cosine sample's.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="HitSamples" label="Gather Samples Per Hit" command="SetHitSamples"
                         number_of_elements="1" default_values="1">
        <IntRangeDomain name="range" min="1" max="256"/>
        <Documentation>Gather samples per camera sample. They share its ray and look-ups, and
          their shadow rays are traced as packets: cheaper per sample, less anti-aliasing.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Seed" label="Seed" command="SetSeed" number_of_elements="1"
                         default_values="1">
        <IntRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Seed of the pixel samples.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Width" label="Width" command="SetWidth" number_of_elements="1"
                         default_values="256">
        <IntRangeDomain name="range" min="16" max="2048"/>
        <Documentation>Image width in pixels.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Height" label="Height" command="SetHeight" number_of_elements="1"
                         default_values="256">
        <IntRangeDomain name="range" min="16" max="2048"/>
        <Documentation>Image height in pixels.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseSceneCamera" label="Use Scene Camera" command="SetUseSceneCamera"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Use the camera stored in the scene (CameraEye etc. field arrays) when
        there is one.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Eye" label="Camera Eye" command="SetEye" number_of_elements="3"
                            default_values="0 0 0">
        <DoubleRangeDomain name="range"/>
        <Documentation>Camera position (scene units).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Target" label="Camera Target" command="SetTarget"
                            number_of_elements="3" default_values="0 0 1">
        <DoubleRangeDomain name="range"/>
        <Documentation>Point the camera looks at.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Up" label="Camera Up" command="SetUp" number_of_elements="3"
                            default_values="0 1 0">
        <DoubleRangeDomain name="range"/>
        <Documentation>Up direction of the camera.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FovY" label="Vertical Field Of View" command="SetFovY"
                            number_of_elements="1" default_values="40">
        <DoubleRangeDomain name="range" min="1" max="170"/>
        <Documentation>Vertical field of view in degrees.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Threads" label="Threads" command="SetThreads"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="64"/>
        <Documentation>Worker threads (0: all cores); the image does not depend on it.</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Camera">
        <Property name="UseSceneCamera"/>
        <Property name="Eye"/>
        <Property name="Target"/>
        <Property name="Up"/>
        <Property name="FovY"/>
      </PropertyGroup>
    </SourceProxy>
  </ProxyGroup>

  <ProxyGroup name="writers">
    <WriterProxy name="RadGatherEXRWriter" class="vtkRGEXRWriter" label="RadGather OpenEXR Writer">
      <Documentation short_help="Write an image as OpenEXR (radiance, standard error, samples).">
        Writes the Radiance, StdError and Samples point arrays of a 2-D image as 32-bit float
        OpenEXR channels R, G, B, StdError.R/G/B and Samples.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" panel_visibility="never">
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
                            panel_visibility="never">
        <Documentation>The .exr file to write.</Documentation>
      </StringVectorProperty>
      <Hints>
        <WriterFactory extensions="exr" file_description="RadGather OpenEXR image"/>
      </Hints>
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
