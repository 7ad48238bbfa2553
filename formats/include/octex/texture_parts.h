// Texture space with parts (DESIGN.md §1; lib/include/octex/parts.h): the
// rest position of each primitive plus its part's translation, read from and
// written to a texture's metadata ("parts" member, formats/oct/SPEC.md §4.4).
//
// A part is matched by what it is, never by triangle order: its material's
// name (`--parts material`), its glTF mesh's name (`mesh`) or its instancing
// node's name (`node`). An unnamed (or ambiguously named) one is matched by
// its index in the file, written "material 3", "mesh 0", "node 12"; a
// primitive without a material belongs to "default material". So a
// re-triangulated or decimated version of a model, with the same materials,
// meshes or nodes, maps into the same texture space.
//
// applyParts() is the one function that moves a loaded model into a
// texture's space: uv2oct (through prepareUvBake), oct-render, oct-diff
// --mesh and oct-info --compare-2d all call it.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "octex/gltf_read.h"
#include "octex/status.h"

namespace octex {

/// How triangles are grouped into parts.
enum class PartGrouping : uint8_t { None, Material, Mesh, Node };

/// "none", "material", "mesh", "node".
const char* toString(PartGrouping by);
/// The inverse of toString(); InvalidArgument naming the choices otherwise.
Result<PartGrouping> parsePartGrouping(const std::string& name);

struct TexturePart {
    std::string name;
    std::array<double, 3> translation{{0.0, 0.0, 0.0}};  ///< texture space = rest position + this
};

/// A texture's parts. `by` None (and no parts): texture space is the rest position.
struct TextureParts {
    PartGrouping by = PartGrouping::None;
    int gapCells = 0;  ///< the gap the layout kept, in finest cells (kPartGapCells)
    std::vector<TexturePart> parts;
};

/// The version of the "parts" metadata member this octex writes and reads.
inline constexpr int kTexturePartsVersion = 1;

/// The name of the part each primitive of `scene` belongs to under `by`, in
/// primitive order (all empty for None).
std::vector<std::string> partNames(const GltfScene& scene, PartGrouping by);

/// Groups the scene's primitives under `by` (parts in order of their first
/// primitive) and lays their rest-pose boxes out at least `gap` apart
/// (layoutParts, parts.h). None gives no parts.
TextureParts planParts(const GltfScene& scene, PartGrouping by, double gap, int gapCells);

/// The translation of each primitive of `scene` into the texture space of
/// `parts`, in primitive order (zeros for no parts). InvalidData naming the
/// part when a primitive's part is not in `parts` (as applyParts()).
Result<std::vector<std::array<double, 3>>> primitiveTranslations(const GltfScene& scene, const TextureParts& parts);

/// Moves every primitive of `scene` into the texture space of `parts`: its
/// positions plus its part's translation (computed in double, stored as the
/// float positions are), and `bounds` with them. A scene that was not posed
/// gets posedPositions (and posedNormals) equal to its rest pose first, so a
/// render still shows the model where it is. No change for no parts.
/// InvalidData naming the part when a primitive's part is not in `parts`:
/// the model is not the one the texture was made for (or was renamed).
Status applyParts(GltfScene& scene, const TextureParts& parts);

/// The "parts" member's value as JSON text (canonical: the caller inserts it
/// in the metadata object); "null" for no parts.
std::string partsToJson(const TextureParts& parts);
/// The parts recorded in a texture's metadata JSON (an object): no parts
/// when it has no "parts" member. InvalidData when the member is malformed
/// or of a newer version.
Result<TextureParts> partsFromMetadata(const std::string& metadataJson);

}  // namespace octex
