<ServerManagerConfiguration>
  <ProxyGroup name="filters">

    <!-- ================================================================== Poisson Surface -->
    <SourceProxy name="PoissonSurface" class="vtkPoissonSurface" label="Poisson Surface">
      <Documentation
        short_help="Screened Poisson reconstruction of a point cloud."
        long_help="Reconstructs a triangle mesh from a point cloud by screened Poisson surface reconstruction (Kazhdan and Hoppe 2013).">
        Screened Poisson surface reconstruction (thesis section 4.2). Normals are taken from the
        input when present (and their orientation repaired), estimated and oriented otherwise.
        The output carries SampleDistance (distance to the nearest input point) and SampleDensity;
        Trim Distance removes the surface that no sample supports (airborne scans see roofs, not
        walls).
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkPointSet"/></DataTypeDomain>
        <Documentation>The point cloud: any point set, with or without a normals array.</Documentation>
      </InputProperty>
      <IntVectorProperty name="Depth" command="SetDepth" number_of_elements="1" default_values="8">
        <IntRangeDomain name="range" min="1" max="12"/>
        <Documentation>Maximum octree depth. The finest cells are (Scale x the samples' bounding cube) / 2^Depth: one more level halves the cell size, about quadruples the faces. 8-9 for previews, 10-11 for seed-scale meshes.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SamplesPerNode" label="Samples Per Node" command="SetSamplesPerNode" number_of_elements="1" default_values="1.5">
        <DoubleRangeDomain name="range" min="0" max="20"/>
        <Documentation>An octree node is refined only while it holds more than this many samples (counted as in PCL's Poisson, so the same value gives about the same depths). Larger values smooth noisy scans, smaller ones keep detail (0.5 at depth 11 gives seed-scale meshes).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="PointWeight" label="Point Weight" command="SetPointWeight" number_of_elements="1" default_values="4">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Screening weight: how strongly the surface is pulled through the samples. 0 gives the unscreened Poisson reconstruction.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Scale" command="SetScale" number_of_elements="1" default_values="1.1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1" max="4"/>
        <Documentation>Ratio between the reconstruction cube and the bounding cube of the samples.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TrimDistance" label="Trim Distance" command="SetTrimDistance" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Remove the faces whose vertices all lie farther than this from every input point (input units). 0 keeps the whole closed surface. About 2-3 times the point spacing removes the invented walls and blobs under an airborne scan.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="OutputNormals" label="Output Normals" command="SetOutputNormals" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Write point normals computed from the gradient of the implicit function.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseInputNormals" label="Use Input Normals" command="SetUseInputNormals" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Use the input's normals when it has them; otherwise they are estimated.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="NormalsArrayName" label="Normals Array Name" command="SetNormalsArrayName" number_of_elements="1" default_values="Normals" panel_visibility="advanced">
        <Documentation>Point array holding the input normals when the input has no active normals.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="RepairNormals" label="Repair Normals" command="SetRepairNormals" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Repair input normals: zero or NaN normals are replaced, normals that disagree with their neighbourhood are re-oriented from the ones that agree. A normal that agrees with its neighbours is kept as given (patches of them flip only as a whole, e.g. a roof face given pointing down in an airborne scan).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NormalOrientation" label="Normal Orientation" command="SetNormalOrientation" number_of_elements="1" default_values="3">
        <EnumerationDomain name="enum">
          <Entry value="3" text="Auto"/>
          <Entry value="0" text="Up (airborne)"/>
          <Entry value="1" text="Toward viewpoint (scanner station)"/>
          <Entry value="2" text="Consistent propagation"/>
        </EnumerationDomain>
        <Documentation>The rule that seeds the orientation of estimated normals and of repaired ones with no trusted neighbour; the rest follows by propagation over a neighbour graph. Auto: toward the Viewpoint when Use Viewpoint is on; Up when the cloud looks airborne or closed (near-horizontal surfaces with nothing above them face up); otherwise consistent propagation with an outward test. Up: the airborne rule. Toward viewpoint: a terrestrial scan from one station. Consistent propagation: from each part's highest point.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Viewpoint" command="SetViewpoint" number_of_elements="3" default_values="0 0 0" panel_visibility="advanced">
        <Documentation>Scanner position used by the viewpoint orientation (and by Auto when Use Viewpoint is on).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="UseViewpoint" label="Use Viewpoint" command="SetUseViewpoint" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Auto orientation: the cloud is a terrestrial scan from Viewpoint; normals without a trusted sign are oriented toward it.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NormalNeighbours" label="Normal Neighbours" command="SetNormalNeighbours" number_of_elements="1" default_values="16" panel_visibility="advanced">
        <IntRangeDomain name="range" min="3" max="256"/>
        <Documentation>Nearest neighbours used to estimate a normal by PCA.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" label="Number Of Threads" command="SetNumberOfThreads" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1024"/>
        <Documentation>Threads to use; 0 uses every core. The result does not depend on it.</Documentation>
      </IntVectorProperty>
      <Hints><ShowInMenu category="UrbanMesh"/></Hints>
    </SourceProxy>

    <!-- ======================================================== Structure Tensor Features -->
    <SourceProxy name="StructureTensorFeatures" class="vtkStructureTensorFeatures" label="Structure Tensor Features">
      <Documentation
        short_help="Marks corners, edges and boundaries of facade elements."
        long_help="Per-point confidence, its gradient, a gradient structure tensor and a dual threshold mark the feature points of a building (thesis section 4.3).">
        Computes Confidence (thesis eq. 4.2) at several scales, its gradient, a smoothed gradient
        structure tensor, the response R = e0 e1 e2 - K (e0+e1+e2)^3, and marks a point as a
        feature when both the gradient and the response pass their thresholds. Writes Confidence,
        ConfidenceGradient, TensorEigenvalues, FeatureResponse, FeatureClass (0 none, 1 boundary,
        2 edge, 3 corner) and IsFeature, the mask Feature Preserving Decimate reads.
        The second output, Feature Lines, chains the feature vertices of a mesh along its edges
        into thin crease lines: one polyline per line (FeatureLineId), the corners (IsCorner) and
        the crease angle at scale (CreaseAngle); it shares the mesh's points, so each segment is
        an edge of the mesh.
      </Documentation>
      <OutputPort name="Output" index="0"/>
      <OutputPort name="Feature Lines" index="1"/>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkPointSet"/></DataTypeDomain>
        <Documentation>A surface mesh (its vertices are analysed) or a point cloud.</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="Scales" command="SetScale" set_number_command="SetNumberOfScales" use_index="1" repeat_command="1" number_of_elements_per_command="1" number_of_elements="3" default_values="1.0 1.5 2.0">
        <DoubleRangeDomain name="range" min="0.1" max="20"/>
        <Documentation>Neighbourhood radii in units of the mean point spacing (thesis: 1.0, 1.5, 2.0). Larger scales find coarser features and cost more time.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MeanSpacing" label="Mean Spacing" command="SetMeanSpacing" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Mean point spacing in input units; 0 measures it from the data.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SpacingNeighbours" label="Spacing Neighbours" command="SetSpacingNeighbours" number_of_elements="1" default_values="6" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="64"/>
        <Documentation>Nearest neighbours used to measure the mean spacing.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="K" command="SetK" number_of_elements="1" default_values="0.04" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>K of the response R = e0 e1 e2 - K (e0 + e1 + e2)^3 (Harris-like, 0.04 as usual).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ThresholdMode" label="Threshold Mode" command="SetThresholdMode" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Relative (unit-free)"/>
          <Entry value="1" text="Absolute (thesis)"/>
        </EnumerationDomain>
        <Documentation>Relative thresholds give the same classes whatever the units, density or position of the scan. Absolute uses Gradient Threshold and Response Threshold as given (thesis: 2.25 and 25), whose meaning depends on units and density.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="GradientThreshold" label="Gradient Threshold" command="SetGradientThreshold" number_of_elements="1" default_values="2.25">
        <Documentation>Absolute mode: T_G, the minimum confidence gradient of a feature (per input unit).</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="ThresholdMode" value="1"/></Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ResponseThreshold" label="Response Threshold" command="SetResponseThreshold" number_of_elements="1" default_values="25">
        <Documentation>Absolute mode: T_M, the minimum structure tensor response of a feature.</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="ThresholdMode" value="1"/></Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RelativeGradientThreshold" label="Relative Gradient Threshold" command="SetRelativeGradientThreshold" number_of_elements="1" default_values="0.2">
        <Documentation>Relative mode: the gradient threshold, unit-free (see the user guide for its definition). Lower marks more points.</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="ThresholdMode" value="0"/></Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RelativeResponseThreshold" label="Relative Response Threshold" command="SetRelativeResponseThreshold" number_of_elements="1" default_values="2e-5">
        <Documentation>Relative mode: the response threshold, unit-free (see the user guide for its definition). Lower marks more points.</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="ThresholdMode" value="0"/></Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="NumberOfThreads" label="Number Of Threads" command="SetNumberOfThreads" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1024"/>
        <Documentation>Threads to use; 0 uses every core. The result does not depend on it.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ExtractFeatureLines" label="Extract Feature Lines" command="SetExtractFeatureLines" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Chain the feature vertices of a mesh into crease lines on the second output (Feature Lines). Point clouds give no lines.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="CreaseAngle" label="Crease Angle" command="SetCreaseAngle" number_of_elements="1" default_values="25">
        <DoubleRangeDomain name="range" min="0" max="180"/>
        <Documentation>Smallest angle (degrees) between the normals of the two sides of a crease, measured over Crease Scale spacings, for a line vertex. Lower finds gentler creases (and more noise).</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="ExtractFeatureLines" value="1"/></Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CreaseScale" label="Crease Scale" command="SetCreaseScale" number_of_elements="1" default_values="2" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.1" max="100"/>
        <Documentation>Radius, in mesh spacings (mean edge lengths), over which the crease angle is measured. Two spacings see past the rounding of a Poisson crease.</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="ExtractFeatureLines" value="1"/></Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinimumLineLength" label="Minimum Line Length" command="SetMinimumLineLength" number_of_elements="1" default_values="6">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Connected lines shorter than this many mesh spacings are dropped (specks, stubs).</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="ExtractFeatureLines" value="1"/></Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CornerAngle" label="Corner Angle" command="SetCornerAngle" number_of_elements="1" default_values="60" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="180"/>
        <Documentation>A line that turns by at least this angle (degrees, over three spacings on each side) has a corner there; line ends and junctions are corners too.</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="ExtractFeatureLines" value="1"/></Hints>
      </DoubleVectorProperty>
      <Hints><ShowInMenu category="UrbanMesh"/></Hints>
    </SourceProxy>

    <!-- ===================================================== Feature Preserving Decimate -->
    <SourceProxy name="FeaturePreservingDecimate" class="vtkFeaturePreservingDecimate" label="Feature Preserving Decimate">
      <Documentation
        short_help="Edge-collapse decimation that keeps creases and feature vertices."
        long_help="Edge collapse with a Lindstrom-Turk (default, lazy updates) or Garland-Heckbert cost, in which crease lines are simplified as curves (default) or feature vertices carry a penalty (the thesis' Garland-Heckbert + Additive mode, eq. 4.5), with manifold, flip, quality, boundary and topology safeguards.">
        Decimates a triangle mesh by quadric edge collapse. Vertices marked in the Feature Mask
        array (default IsFeature, from Structure Tensor Features) cost more to move or remove
        (Additive: plus the mean vertex cost, thesis eq. 4.5), so facades keep their triangles and
        walls lose theirs. The output is a clean manifold triangle mesh with no holes.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkPolyData"/></DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1" optional="1"/>
        <Documentation>A triangle surface (polygons are triangulated).</Documentation>
      </InputProperty>
      <InputProperty name="FeatureLines" label="Feature Lines" command="SetInputConnection" port_index="1" null_on_empty="1">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkPolyData"/></DataTypeDomain>
        <Hints><Optional/></Hints>
        <Documentation>Optional, Feature Penalty Lines: line or polyline cells along the creases whose point ids index the mesh's points. Without it the feature edges are the mesh edges between two feature vertices whose dihedral angle exceeds Feature Angle; on an input without IsFeature there are none (the plain cost).</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="TargetReduction" label="Target Reduction" command="SetTargetReduction" number_of_elements="1" default_values="0.9">
        <DoubleRangeDomain name="range" min="0" max="0.999"/>
        <Documentation>Fraction of the faces to remove: 0.9 keeps 10% of them.</Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="TargetNumberOfFaces" label="Target Number Of Faces" command="SetTargetNumberOfFaces" number_of_elements="1" default_values="-1">
        <Documentation>When 0 or more, the number of faces to reach instead of Target Reduction.</Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="MaximumError" label="Maximum Error" command="SetMaximumError" number_of_elements="1" default_values="-1" panel_visibility="advanced">
        <Documentation>When 0 or more, also stop once the cheapest collapse costs more than this (a quadric error: squared input units). -1: off.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="CostFunction" label="Cost Function" command="SetCostFunction" number_of_elements="1" default_values="2" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Garland-Heckbert (quadrics)"/>
          <Entry value="1" text="Lindstrom-Turk (memoryless)"/>
          <Entry value="2" text="Lindstrom-Turk, lazy updates"/>
        </EnumerationDomain>
        <Documentation>Cost and placement of a collapse. Garland-Heckbert: the quadrics of the input planes accumulated in the vertices, fast and parallel (the thesis). Lindstrom-Turk: from the current faces around the edge (volume and boundary terms), with its volume-preserving placement; lower mean distance at small budgets, 10-20x slower (serial). Lindstrom-Turk, lazy updates (default): the same costs, re-priced when they reach the top of the queue instead of around every collapse; parallel, about 3x Garland-Heckbert's time. Maximum Error is then a squared volume. All work with every Feature Penalty, Lines included.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FeaturePenalty" label="Feature Penalty" command="SetFeaturePenalty" number_of_elements="1" default_values="4">
        <EnumerationDomain name="enum">
          <Entry value="0" text="None (plain QEM)"/>
          <Entry value="1" text="Additive (thesis)"/>
          <Entry value="2" text="Multiplicative"/>
          <Entry value="3" text="Lock"/>
          <Entry value="4" text="Lines"/>
        </EnumerationDomain>
        <Documentation>How features are protected: Lines (default) simplifies the feature lines as curves (their vertices slide along them, junctions stay, line ends too with Lock Line Ends, the rest is plain decimation); Additive adds Penalty Scale times the mean vertex cost to feature vertices (thesis eq. 4.5); Multiplicative multiplies their cost by Feature Weight; Lock never moves nor removes them; None ignores the mask.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="FeatureAngle" label="Feature Angle" command="SetFeatureAngle" number_of_elements="1" default_values="30" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="180"/>
        <Documentation>Lines without a Feature Lines input: a mesh edge between two feature vertices is a feature edge when the normals of its two faces differ by more than this (degrees).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MinimumLineEdges" label="Minimum Line Edges" command="SetMinimumLineEdges" number_of_elements="1" default_values="5" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>Lines without a Feature Lines input: connected pieces of fewer feature edges than this are dropped (their ends would be corners, which never move).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FeatureEdgeMask" label="Feature Edge Mask" command="SetFeatureEdgeMask" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Both Ends"/>
          <Entry value="1" text="One End"/>
          <Entry value="2" text="All Sharp"/>
        </EnumerationDomain>
        <Documentation>Lines without a Feature Lines input: which ends of an edge sharper than Feature Angle the feature mask must mark for it to be a feature edge. All Sharp does not read the mask (every sharp edge: more crease recall, more mean distance at the same face count).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LineEdgeBudget" label="Line Edge Budget" command="SetLineEdgeBudget" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Lines without a Feature Lines input: more than 0 keeps at most this many feature edges per face of the target, the sharpest ones, so that the lines do not hold most of a small budget. 0: no cap.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="LockLineEnds" label="Lock Line Ends" command="SetLockLineEnds" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Lines: a line end never moves (on), or may slide into its neighbour on the line so that lines shorten from their ends (off, default: locked ends cost mean distance at small budgets). Junctions always stay.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LineApexRadius" label="Line Apex Radius" command="SetLineApexRadius" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Lines: more than 0 moves every line vertex, before decimating, onto the intersection of the two side planes of its crease, fit from the faces up to this many mean edge lengths away, so that a crease the reconstruction rounded comes out sharp. 0 (default): line vertices keep their positions (on the Poisson scans measured the move costs crease recall and mean distance).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="FitIterations" label="Fit Iterations" command="SetFitIterations" number_of_elements="1" default_values="3" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="100"/>
        <Documentation>Rounds of a final fit: after the collapses the output points (not the faces) move closer to the input's points, each by a least-squares step toward the planes of the input points nearest its faces. Locked points and feature-line points stay; a move that would flip or degenerate a face is refused. Default 3 (lower mean distance at every budget measured); 0: off.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="FitFeatureWeight" label="Fit Feature Weight" command="SetFitFeatureWeight" number_of_elements="1" default_values="4" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Weight in the final fit of an input point the Feature Mask marks, against 1 for the others: the output follows the feature vertices more closely (lower feature-vertex error) at a small cost of mean distance. Default 4; 1 weights every point the same.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FitNormalWeight" label="Fit Normal Weight" command="SetFitNormalWeight" number_of_elements="1" default_values="0.05" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>More than 0: the final fit also turns each output face toward the mean normal of the input points nearest it, with this weight against their distance: sharper creases (higher crease recall, lower normal deviation) for a higher mean distance. Input vertices on a crease (faces turning more than 20 degrees) give no normal. Default 0.05 (on the scans measured: +0.2 to +0.7 points of crest recall and 0.02-0.05 degrees less normal deviation for up to 1.2% of mean); 0: off.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FeatureEdgeWeight" label="Feature Edge Weight" command="SetFeatureEdgeWeight" number_of_elements="1" default_values="10" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Lines: weight of the constraint planes along the feature edges (through the edge, perpendicular to each face at it), as Boundary Weight for boundaries.</Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="FeatureMask" label="Feature Mask" command="SetInputArrayToProcess" number_of_elements="5" element_types="0 0 0 0 2" default_values="0;0;0;0;IsFeature" default_values_delimiter=";">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties><Property name="Input" function="Input"/></RequiredProperties>
        </ArrayListDomain>
        <Documentation>Point array whose non-zero values mark feature vertices. Default IsFeature (written by Structure Tensor Features), by name: another array is never picked for you (an input without IsFeature is an error with Additive, Multiplicative and Lock; Lines then decimates without lines).</Documentation>
        <Hints><NoDefault/></Hints>
      </StringVectorProperty>
      <DoubleVectorProperty name="PenaltyScale" label="Penalty Scale" command="SetPenaltyScale" number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Additive: multiple of the mean vertex cost added to a feature vertex's cost (1 = thesis eq. 4.5). Raise it to keep more facade detail.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="FeatureSnap" label="Feature Snap" command="SetFeatureSnap" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>A collapse of a feature vertex with another vertex moves the other onto it, so feature points keep their exact position. Off: the optimal quadric placement, only the cost is penalised.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PenaltyReference" label="Penalty Reference" command="SetPenaltyReference" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Input mean cost (thesis, literal)"/>
          <Entry value="1" text="Current cost"/>
        </EnumerationDomain>
        <Documentation>Additive: the mean cost the penalty is a multiple of. The thesis' mean over the input's vertices is computed once and soon stops mattering (quadric costs grow by orders of magnitude while decimating); Current cost follows the collapses being done now, so features stay protected to small budgets.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="FeatureWeight" label="Feature Weight" command="SetFeatureWeight" number_of_elements="1" default_values="10" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1" max="1e6"/>
        <Documentation>Multiplicative: the factor on a feature vertex's cost.</Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="LockedArrayName" label="Locked Array" command="SetLockedArrayName" number_of_elements="1" default_values="(none)" panel_visibility="advanced">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array" none_string="(none)">
          <RequiredProperties><Property name="Input" function="Input"/></RequiredProperties>
        </ArrayListDomain>
        <Documentation>Optional point array whose non-zero values lock vertices: they keep their position and survive. Default (none): no locked vertices (never the input's active scalars, which would lock every feature vertex).</Documentation>
        <Hints><NoDefault/></Hints>
      </StringVectorProperty>
      <DoubleVectorProperty name="VirtualPairDistance" label="Virtual Pair Distance" command="SetVirtualPairDistance" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Garland-Heckbert virtual pairs: vertices closer than this (input positions) may merge even without an edge, which joins nearby separate parts. 0 (default): edges only. A value &gt; 0 needs Prevent Non Manifold and Preserve Topology both off and a Feature Penalty other than Lines (the filter reports an error otherwise), so the output may be non-manifold; the decimation then runs serially after the initial costs, and a distance giving more than 16 candidate pairs per vertex on average is refused (memory).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AreaWeighting" label="Area Weighting" command="SetAreaWeighting" number_of_elements="1" default_values="0.5" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Weight of each face's plane quadric: this share of it is the face's area, the rest the mean face area of the input. 1: pure area weighting (Garland-Heckbert; small-area parts such as thin spikes are cheap to remove whatever their height), 0: every face alike. The default 0.5 gave lower mean and maximum distances than both ends on building meshes.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="PreventNonManifold" label="Prevent Non Manifold" command="SetPreventNonManifold" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Refuse collapses that would make the mesh non-manifold (link condition).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CutHandles" label="Cut Handles" command="SetCutHandles" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>With Prevent Non Manifold: where a collapse is refused because its two ends share a neighbour with no face between the three (a loop of three edges around a handle or a neck of the surface), cut the surface along that loop and close both sides with a triangle, so the handle opens or the neck splits into two closed pieces and the collapse can go on. The output stays manifold; it gets copies of the loop's points. Off (default): handles and necks are kept, which at small budgets holds faces back (and may stop above the target).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MaximumNormalDeviation" label="Maximum Normal Deviation" command="SetMaximumNormalDeviation" number_of_elements="1" default_values="60" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="180"/>
        <Documentation>Refuse collapses that rotate a face normal by more than this many degrees (no flipped faces). 0: off.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinimumTriangleQuality" label="Minimum Triangle Quality" command="SetMinimumTriangleQuality" number_of_elements="1" default_values="0.05" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Refuse collapses creating triangles of quality below this (4 sqrt(3) area / sum of squared edges: 1 equilateral, 0 degenerate). 0: off.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaximumValence" label="Maximum Valence" command="SetMaximumValence" number_of_elements="1" default_values="64" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Refuse collapses after which a vertex would have more faces than this (a guard against degenerate input, e.g. many points at one position, which would otherwise take quadratic time). 0: no limit.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="BoundaryConstraints" label="Boundary Constraints" command="SetBoundaryConstraints" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Add constraint planes along boundary edges so that boundaries keep their shape.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="BoundaryWeight" label="Boundary Weight" command="SetBoundaryWeight" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Weight of the boundary constraint planes, times the squared edge length (1: about 2.3 times an equilateral face on the edge). Higher keeps ragged boundaries in place at the cost of the interior.</Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="MinimumComponentFaces" label="Minimum Component Faces" command="SetMinimumComponentFaces" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <Documentation>Remove every connected piece of the input with fewer faces than this before decimating (0: off). Small closed pieces keep at least 4 faces each and take a share of small budgets.</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="LockBoundary" label="Lock Boundary" command="SetLockBoundary" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Never move nor remove boundary vertices.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PreserveTopology" label="Preserve Topology" command="SetPreserveTopology" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Keep the topology: no holes appear and none is closed (thesis: no holes).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" label="Number Of Threads" command="SetNumberOfThreads" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1024"/>
        <Documentation>Threads to use; 0 uses every core. The result does not depend on it.</Documentation>
      </IntVectorProperty>
      <Hints><ShowInMenu category="UrbanMesh"/></Hints>
    </SourceProxy>

    <!-- ================================================================ Hausdorff Compare -->
    <!-- Every property of Feature Preserving Decimate (base proxy: its defaults are those of the
         decimator), plus the levels; the face budget properties are hidden (the levels give it). -->
    <SourceProxy name="FeaturePreservingLODChain" class="vtkFeaturePreservingLODChain" label="Feature Preserving LOD Chain" base_proxygroup="filters" base_proxyname="FeaturePreservingDecimate">
      <Documentation
        short_help="Levels of detail from one feature-preserving decimation run."
        long_help="Decimates once with the properties of Feature Preserving Decimate and takes a snapshot of the collapse sequence at each level: one block a level, each a further decimation of the finer ones.">
        Decimates the mesh once, with every property of Feature Preserving Decimate, and outputs
        a multiblock with one block a level (Levels: fractions of the faces to keep). The levels
        are snapshots of one collapse sequence: a coarser level is a further decimation of every
        finer one, and the chain costs about one decimation to its smallest level. Each block's
        field data holds its KeepFraction and its distances to the input (InputToLevelMean, RMS,
        Max, and the symmetric Hausdorff).
      </Documentation>
      <DoubleVectorProperty name="Levels" label="Levels" command="SetLevel" set_number_command="SetNumberOfLevels" use_index="1" repeat_command="1" number_of_elements_per_command="1" number_of_elements="3" default_values="0.1 0.03 0.01">
        <DoubleRangeDomain name="range" min="0.000001" max="1"/>
        <Documentation>Fractions of the input faces to keep, one a level, in (0, 1], any order (the blocks follow it). The first level visited (the largest fraction) is exactly Feature Preserving Decimate at that budget.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ComputeErrors" label="Compute Errors" command="SetComputeErrors" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Measure each level's distances to the input (exact point-to-triangle, vertices only) into its field data. Off saves one distance query of the input's vertices a level.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TargetReduction" label="Target Reduction" command="SetTargetReduction" number_of_elements="1" default_values="0.9" override="1" panel_visibility="never">
        <DoubleRangeDomain name="range" min="0" max="0.999"/>
        <Documentation>Not used: the Levels give the budgets.</Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="TargetNumberOfFaces" label="Target Number Of Faces" command="SetTargetNumberOfFaces" number_of_elements="1" default_values="-1" override="1" panel_visibility="never">
        <Documentation>Not used: the Levels give the budgets.</Documentation>
      </IdTypeVectorProperty>
    </SourceProxy>

    <SourceProxy name="HausdorffCompare" class="vtkHausdorffCompare" label="Hausdorff Compare">
      <Documentation
        short_help="Distances between an original and a simplified surface."
        long_help="Exact point-to-triangle distances between a reference and a compared surface: mean, RMS, max (Hausdorff) and compression ratio.">
        Samples the vertices (and optionally the faces) of one surface and measures their exact
        distance to the other's triangles. Output 0 is the reference with a Distance point array,
        output 1 the compared surface with Distance, output 2 a one-row table with samples, min,
        max, mean and RMS per direction (absolute and relative to the reference's bounding-box
        diagonal), the face counts and the compression ratio, and the feature measures: crease,
        boundary and IsFeature recall, feature-vertex error and retention, normal deviation.
      </Documentation>
      <InputProperty name="Reference" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkPolyData"/></DataTypeDomain>
        <Documentation>The reference (original) surface.</Documentation>
      </InputProperty>
      <InputProperty name="Compared" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkPolyData"/></DataTypeDomain>
        <Documentation>The compared (simplified) surface.</Documentation>
      </InputProperty>
      <IntVectorProperty name="Direction" command="SetDirection" number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Reference to compared"/>
          <Entry value="1" text="Compared to reference"/>
          <Entry value="2" text="Symmetric"/>
        </EnumerationDomain>
        <Documentation>Which surface is sampled: the reference (the thesis' definition: original vertices against the simplified faces), the compared one, or both.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="NumberOfFaceSamples" label="Number Of Face Samples" command="SetNumberOfFaceSamples" number_of_elements="1" default_values="0">
        <Documentation>Extra area-uniform samples on the faces of each sampled surface (Metro-style), counted in the statistics only. 0: vertices only.</Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="FaceSampleDensity" label="Face Sample Density" command="SetFaceSampleDensity" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Face samples per unit area, used when Number Of Face Samples is 0.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Seed" command="SetSeed" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Seed of the face samples: the same seed gives the same samples.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" label="Number Of Threads" command="SetNumberOfThreads" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1024"/>
        <Documentation>Threads to use; 0 uses every core. The result does not depend on it.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeFeatureMeasures" label="Compute Feature Measures" command="SetComputeFeatureMeasures" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Also measure how well the compared surface keeps the reference's features: crease recall (crest samples of the reference's creases within Recall Tolerance of a compared crease edge: a rounded corner fails it), boundary and IsFeature recall, feature-vertex error and retention, normal deviation. Lengths are in spacings: the reference's mean edge length unless Spacing is set.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Spacing" command="SetSpacing" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>The spacing the feature measures' lengths are multiples of, in model units. 0: the reference's mean edge length.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ReferenceCreaseAngle" label="Reference Crease Angle" command="SetReferenceCreaseAngle" number_of_elements="1" default_values="30" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="180"/>
        <Documentation>A reference edge is a crease at this angle (degrees) or more, measured between the mean normals of the faces within Crease Angle Radius on either side.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ComparedCreaseAngle" label="Compared Crease Angle" command="SetComparedCreaseAngle" number_of_elements="1" default_values="20" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="180"/>
        <Documentation>A compared edge is a crease at this angle (degrees) or more.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CreaseAngleRadius" label="Crease Angle Radius" command="SetCreaseAngleRadius" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.01" max="100"/>
        <Documentation>Radius, in spacings, of the neighbourhood the crease angle is measured over: a crease spread over two or three edges still reads as one.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RecallTolerance" label="Recall Tolerance" command="SetRecallTolerance" number_of_elements="1" default_values="0.25" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.001" max="100"/>
        <Documentation>Distance, in spacings, within which a compared crease edge recalls a reference crease sample (the Wide columns use twice this).</Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="FeatureArrayName" label="Feature Array Name" command="SetFeatureArrayName" number_of_elements="1" default_values="IsFeature" panel_visibility="advanced">
        <Documentation>Point array of the reference marking feature vertices (non-zero); without it the Feature columns are NaN.</Documentation>
      </StringVectorProperty>
      <OutputPort name="Reference" index="0"/>
      <OutputPort name="Compared" index="1"/>
      <OutputPort name="Statistics" index="2"/>
      <Hints><ShowInMenu category="UrbanMesh"/></Hints>
    </SourceProxy>

  </ProxyGroup>
  <!-- ======================================================== LAS reader (sources) -->
  <ProxyGroup name="sources">
    <SourceProxy name="UrbanMeshLASReader" class="vtkUrbanMeshLASReader" label="LAS Point Cloud Reader">
      <Documentation
        short_help="Reads LiDAR point clouds from LAS 1.0-1.4 and LAZ files."
        long_help="Reads LAS 1.0-1.4 (point formats 0-10) and LAZ (point formats 0-3 and 6-8) with a class filter, a bounds filter and recentring; other LAZ is refused with a conversion hint.">
        Reads the points of a LAS file as vertices with the point arrays Classification,
        Intensity, ReturnNumber, NumberOfReturns, GpsTime and RGB (where the point format has
        them). The field data hold the CRS of the file and the Offset subtracted from the points.
        LAZ (compressed) files of point formats 0-3 and 6-8 are decoded chunk by chunk with the
        same filters; for other LAZ (waveform formats) the reader says how to convert it.
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" animateable="0" panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The .las or .laz file.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="Classes" command="SetClasses" number_of_elements="1" default_values="">
        <Documentation>Classes to keep, e.g. "6" (buildings) or "2,6" (ground and buildings); empty keeps every class. Applied while reading, so memory follows the kept points.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Recentre" command="SetRecentre" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Store float points relative to the centre of the file's bounds (rounded to whole units, kept in the field data Offset), so that national grid coordinates keep their millimetres. Off: absolute double points.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseBounds" label="Use Bounds" command="SetUseBounds" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Keep only the points inside Bounds.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Bounds" command="SetBounds" number_of_elements="6" default_values="0 0 0 0 0 0">
        <Documentation>xmin xmax ymin ymax zmin zmax in the file's (absolute) coordinates, inclusive.</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="UseBounds" value="1"/></Hints>
      </DoubleVectorProperty>
      <Hints>
        <ReaderFactory extensions="las laz" file_description="LAS LiDAR point cloud (UrbanMesh)"/>
      </Hints>
    </SourceProxy>
    <!-- ===================================================== Tiled Pipeline (sources) -->
    <SourceProxy name="UrbanMeshTiledPipeline" class="vtkUrbanMeshTiledPipeline" label="Tiled Pipeline">
      <Documentation
        short_help="Reconstructs, features and decimates a point file far larger than memory, tile by tile, with closed seams."
        long_help="The tiled, bounded-memory UrbanMesh pipeline (Poisson, structure-tensor features, feature-preserving decimation per tile, then a seam pass) on a .ply, .xyz or .las file; its output is the merged mesh.">
        Reads the point file in one streaming pass into square tiles (Tile Size, or Tile Points
        per tile) with an overlap Tile Margin, reconstructs each tile plus its margin with
        screened Poisson on one lattice shared by all tiles, crops it exactly at the tile core,
        decimates it with its seam vertices locked, then welds and re-decimates the seams so
        that the whole scene meets one face budget (Keep or Target Faces). Memory is set by
        the tile, not by the scene. Under pvserver or pvbatch with MPI the tiles are spread
        over the ranks (the result does not depend on their number). The output is the merged
        mesh (double coordinates), also written to Output File Name when one is given, and the
        per-tile meshes go to Tile Directory when one is given.
      </Documentation>
      <StringVectorProperty name="InputFileName" label="Input File Name" command="SetInputFileName" number_of_elements="1" animateable="0">
        <FileListDomain name="files"/>
        <Documentation>The point file: .ply (binary or ascii, with or without normals), .xyz/.txt/.pts text (x y z [nx ny nz]) or .las.</Documentation>
        <Hints><FileChooser extensions="ply xyz txt pts las" file_description="Point clouds"/></Hints>
      </StringVectorProperty>
      <StringVectorProperty name="OutputFileName" label="Output File Name" command="SetOutputFileName" number_of_elements="1" default_values="" animateable="0">
        <FileListDomain name="files"/>
        <Documentation>Where to write the merged mesh as well (binary PLY, double coordinates). Empty: only the output of this source (through a temporary file).</Documentation>
        <Hints><AcceptAnyFile/><FileChooser extensions="ply" file_description="PLY mesh"/></Hints>
      </StringVectorProperty>
      <StringVectorProperty name="TileDirectory" label="Tile Directory" command="SetTileDirectory" number_of_elements="1" default_values="" animateable="0" panel_visibility="advanced">
        <FileListDomain name="files"/>
        <Documentation>Folder for one mesh per tile (tile_i_j.ply), created if needed. Empty: none.</Documentation>
        <Hints><UseDirectoryName/><AcceptAnyFile/></Hints>
      </StringVectorProperty>
      <StringVectorProperty name="ScratchDirectory" label="Scratch Directory" command="SetScratchDirectory" number_of_elements="1" default_values="" animateable="0" panel_visibility="advanced">
        <FileListDomain name="files"/>
        <Documentation>Parent of the scratch folder of the split and the tile results (removed at the end); it must be seen by every rank. Empty: the folder of Output File Name, else Tile Directory, else the system's temporary folder.</Documentation>
        <Hints><UseDirectoryName/><AcceptAnyFile/></Hints>
      </StringVectorProperty>
      <DoubleVectorProperty name="TileSize" label="Tile Size" command="SetTileSize" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="10000"/>
        <Documentation>Edge of the square tiles (input units, metres for LiDAR). 0: chosen from Tile Points. The finest Poisson cell is about (Tile Size + 2 Tile Margin) x 1.1 / 2^Depth: keep it near the point spacing.</Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="TilePoints" label="Tile Points" command="SetTilePoints" number_of_elements="1" default_values="0">
        <Documentation>When Tile Size is 0: tiles of about this many points (uniform density assumed).</Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="TileMargin" label="Tile Margin" command="SetTileMargin" number_of_elements="1" default_values="-1">
        <DoubleRangeDomain name="range" min="-1" max="10000"/>
        <Documentation>Overlap reconstructed around each tile and cut away again (input units); -1: 10% of the tile, at most 4. It must cover what Poisson needs to agree on both sides of a seam.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SeamWindowReach" label="Seam Window Reach" command="SetSeamWindowReach" number_of_elements="1" default_values="2" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1000"/>
        <Documentation>The seam pass reads the 2R x 2R tiles around each tile corner at a time, so its memory is set by the tiles, not the scene. 0: all seams at once (memory grows with the scene, but no window can leave a seam open). Very small tiles may leave seams open with the windows: the filter warns, then raise it or set 0.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Depth" command="SetDepth" number_of_elements="1" default_values="8">
        <IntRangeDomain name="range" min="1" max="12"/>
        <Documentation>Poisson octree depth of one tile (its cube is the tile with its margins).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Keep" command="SetKeep" number_of_elements="1" default_values="0.1">
        <DoubleRangeDomain name="range" min="0.000001" max="1"/>
        <Documentation>The global budget: the fraction of the cropped Poisson faces of the whole scene to keep.</Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="TargetFaces" label="Target Faces" command="SetTargetFaces" number_of_elements="1" default_values="-1">
        <Documentation>The global budget as a face count; -1 uses Keep.</Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="TrimDistance" label="Trim Distance" command="SetTrimDistance" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Remove the Poisson faces farther than this from every sample (input units) before the crop; 0 keeps them. About 1 m for airborne scans.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Features" command="SetFeatures" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Structure-tensor features protect the decimation.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Threads" command="SetThreads" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1024"/>
        <Documentation>Threads of each process; 0 uses every core. The result does not depend on it.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Verbose" command="SetVerbose" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>One line per stage and tile on the standard output of each rank.</Documentation>
      </IntVectorProperty>
      <Hints><ShowInMenu category="UrbanMesh"/></Hints>
    </SourceProxy>
  </ProxyGroup>
  <ProxyGroup name="writers">
    <WriterProxy name="UrbanMeshGLTFWriter" class="vtkUrbanMeshGLTFWriter" label="glTF binary (UrbanMesh)">
      <Documentation
        short_help="Writes a surface as glTF 2.0 binary (.glb), Draco-compressed by default."
        long_help="Writes the triangles of a surface as .glb with float32 positions about the bounding-box centre (kept in the node, so UTM/RD coordinates keep millimetres), optionally normals, vertex colours and Draco or KHR_mesh_quantization.">
        glTF is y-up: the surface's z becomes glTF's y. A field-data Offset (from the LAS reader's
        recentring) is added back, so the file is at the real coordinates.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type"><DataType value="vtkPolyData"/></DataTypeDomain>
        <Documentation>The surface to write (polygons are triangulated; vertices and lines are ignored).</Documentation>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" panel_visibility="never">
        <Documentation>The .glb file.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Draco" command="SetDraco" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Draco mesh compression (KHR_draco_mesh_compression); an error when this build has no Draco.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="PositionTolerance" label="Position Tolerance" command="SetPositionTolerance" number_of_elements="1" default_values="0.001">
        <DoubleRangeDomain name="range" min="1e-9"/>
        <Documentation>Largest position error Draco may make (distance, in the units of the points).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Quantize" command="SetQuantize" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Without Draco: KHR_mesh_quantization (uint16 positions with a step of the largest extent / 65535, int8 normals).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="WriteNormals" label="Write Normals" command="SetWriteNormals" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Write the point normals when the surface has them.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="ColorArrayName" label="Color Array" command="SetColorArrayName" number_of_elements="1" default_values="">
        <Documentation>Point array written as vertex colours: 3/4-component unsigned char as RGB, any other array (component 0) through a blue-white-red map over Color Range. Empty: no colours.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="ColorRange" label="Color Range" command="SetColorRange" number_of_elements="2" default_values="0 0">
        <Documentation>Range of a scalar colour array; min &gt;= max: the array's range.</Documentation>
      </DoubleVectorProperty>
      <Hints>
        <WriterFactory extensions="glb" file_description="glTF binary (UrbanMesh)"/>
      </Hints>
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
