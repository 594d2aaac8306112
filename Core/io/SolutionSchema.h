#pragma once
// The names of the arrays and blocks of the radiosity solution's schema, spelled once here and used
// by the file writers and reader (io/SolutionFile, io/VtpWriter) and the VTK filters
// (vtkRGConvert): what each file or output port holds is described in io/SolutionFile.h and
// vtkRGRadiosity.h. Changing a name here changes the files and the filters' outputs together.

namespace rg::schema {

// ---- cell data of the elements (hierarchy and leaves) and of the patches ------------------------
inline constexpr const char* kElementId = "ElementId";
inline constexpr const char* kParent = "Parent";
inline constexpr const char* kFirstChild = "FirstChild";
inline constexpr const char* kLevel = "Level";
inline constexpr const char* kPatchId = "PatchId";
inline constexpr const char* kSourceFace = "SourceFace";
inline constexpr const char* kNormals = "Normals";
inline constexpr const char* kArea = "Area";
inline constexpr const char* kReflectance = "Reflectance";
inline constexpr const char* kEmission = "Emission";
inline constexpr const char* kRadiance = "Radiance";
inline constexpr const char* kIrradiance = "Irradiance";
inline constexpr const char* kRadiosity = "Radiosity";  ///< pi Radiance, the active scalars
/// Clustered solutions: the exposure of the element's patch (RadiositySolution::exposure).
inline constexpr const char* kExposure = "Exposure";

// ---- cell data of the links (one line cell per link) --------------------------------------------
inline constexpr const char* kFormFactor = "FormFactor";
inline constexpr const char* kFormFactorSpread = "FormFactorSpread";
inline constexpr const char* kVisibility = "Visibility";
inline constexpr const char* kVisClass = "VisClass";
inline constexpr const char* kRays = "Rays";
inline constexpr const char* kReceiver = "Receiver";
inline constexpr const char* kSource = "Source";

// ---- field data: the scene's camera -------------------------------------------------------------
inline constexpr const char* kCameraEye = "CameraEye";
inline constexpr const char* kCameraTarget = "CameraTarget";
inline constexpr const char* kCameraUp = "CameraUp";
inline constexpr const char* kCameraFovY = "CameraFovY";

// ---- the scene as polydata (vtkRGSceneReader's output) -------------------------------------------
inline constexpr const char* kMaterialId = "MaterialId";        ///< cell data
inline constexpr const char* kMaterialNames = "MaterialNames";  ///< field data

// ---- the multiblock file (.vtm): its blocks and the names of their files beside it --------------
inline constexpr const char* kHierarchyBlock = "Hierarchy";
inline constexpr const char* kLinksBlock = "Links";
inline constexpr const char* kHierarchyFileSuffix = "_hierarchy.vtp";
inline constexpr const char* kLinksFileSuffix = "_links.vtp";

} // namespace rg::schema
