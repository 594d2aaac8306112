#pragma once
// Writes the leaf elements of a radiosity solution as a VTK XML PolyData file (.vtp), without
// linking VTK: cell data Radiosity (RGB, W m^-2), Radiance (RGB), Reflectance, Emission,
// PatchId, Level; the optional links file has one line cell per link.
#include <string>

namespace rg {
class RadiositySolution;
/// Throws rg::Error if the file cannot be written.
void writeElementsVtp(const std::string& path, const RadiositySolution& solution);
/// Links as line cells from receiver centroid to source centroid, with FormFactor,
/// Visibility, VisClass, Receiver and Source cell arrays.
void writeLinksVtp(const std::string& path, const RadiositySolution& solution);
} // namespace rg
