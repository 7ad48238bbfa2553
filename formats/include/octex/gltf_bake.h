// From a loaded glTF scene to a bake job: decoded maps, materials, layout,
// root cube and depth for bakeUvMaps (lib/uv_bake.h). This is uv2oct's glue.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "octex/gltf_read.h"
#include "octex/image_io.h"
#include "octex/status.h"
#include "octex/texture_parts.h"
#include "octex/uv_bake.h"

namespace octex {

const char* toString(GltfMapRole role);

/// The automatic depth's size budget: a texture at most this many times the
/// raw size of the maps it reads (`uv2oct --max-ratio-2d`).
inline constexpr double kDefaultMaxRatio2d = 2.0;

/// How prepareUvBake chooses the texture space and the depth.
struct UvBakePlan {
    PartGrouping parts = PartGrouping::None;
    /// The automatic depth (depth 0) at most this (`--max-depth`).
    int maxDepth = kMaxDepth;
    /// The automatic depth is local (DESIGN.md §7): every triangle at least
    /// at the depth matching the maps' median texel on the surface, and
    /// deeper where its own texels are finer (BakeInput::localDepthLimit).
    /// false (`uv2oct --one-depth`): every leaf at the median's depth.
    bool localDepths = true;
    /// The automatic depths are the deepest, up to those matching the texels,
    /// whose estimated raw .oct size (estimateLeaves() × (bytes per value + 1):
    /// a value and about a third of a 3-byte node record per leaf) is at most
    /// this times the maps' raw size (width × height × channels × bytes per
    /// sample, each distinct map once): the deepest local depth is lowered
    /// first, down to the base depth, then both. 0: no budget.
    double maxRatio2d = kDefaultMaxRatio2d;
    /// The normal role's texels are matched this many levels deeper
    /// (BakeInput::texelDepthOffset; `uv2oct --normal-extra-depth`), within
    /// maxDepth and the budget. Where the budget lowers the depths, each
    /// smaller number of extra levels down to 0 is budgeted too, and the one
    /// whose base depth is deepest wins, then the largest estimate (DESIGN.md
    /// §7.2; DepthBudget::extraDepth). In a set the roles share cells, so a
    /// triangle with a normal map takes that depth in every texture.
    int normalExtraDepth = kNormalExtraDepth;
    /// The other roles' texels are matched this many levels deeper, budgeted
    /// as the normal maps' extra levels are (uv2oct merging to the budget:
    /// cells finer than the texels, then merged where flat; DESIGN.md §7).
    int colourExtraDepth = 0;
};

/// What the budget did to the automatic depth.
struct DepthBudget {
    int wantedDepth = 0;          ///< the deepest depth the texels ask for (after maxDepth)
    int chosenDepth = 0;          ///< the deepest depth taken: the tree's
    int baseDepth = 0;            ///< the depth every triangle has at least (the median texel's, or lower)
    double estimatedBytes = 0.0;  ///< the estimate at the chosen depth
    double wantedBytes = 0.0;     ///< the estimate at the wanted depth
    double mapBytes = 0.0;        ///< the maps' raw size
    /// The normal maps' extra levels taken (UvBakePlan::normalExtraDepth, or
    /// fewer where the budget preferred that; 0 without a normal role).
    int extraDepth = 0;
    /// The deepest depth the texels ask for without the extra levels (after
    /// maxDepth): the budget takes the depth below the texels' own when
    /// chosenDepth is below it.
    int texelDepth = 0;
    bool capped() const { return chosenDepth < wantedDepth; }
};

/// A bake ready to run: one texture per role, of one texture space, one root
/// cube and one set of depths (bakeUvMapSet). It points into the GltfScene it
/// was made from, which must outlive it.
struct UvBakeJob {
    std::vector<GltfMapRole> roles;
    std::vector<BakeInput> inputs;                  ///< one per role
    std::vector<std::unique_ptr<DecodedMap>> maps;  ///< the distinct images used, decoded (once per decoding)
    /// Per role, the maps it reads: file name, or "image N (embedded)".
    std::vector<std::vector<std::string>> mapNames;
    /// medianTexelSize() of the inputs, normal maps at the plan's full extra levels
    double texelSize = 0.0;
    int matchedDepth = 0;  ///< depthMatchingTexels() of it
    /// The first role's input (the only one of a one-role job).
    BakeInput& input() { return inputs[0]; }
    const BakeInput& input() const { return inputs[0]; }
    TextureParts parts;  ///< the parts the scene was moved by
    DepthBudget budget;  ///< for the automatic depth (zeros for a given depth)
    /// The part of each surface number (BakePrimitive::surface: one per
    /// distinct part and material), "" without parts.
    std::vector<std::string> surfaceParts;
};

/// The roles some material of the scene has a map of, in GltfMapRole's order.
std::vector<GltfMapRole> mapRolesOf(const GltfScene& scene);

/// Decodes the maps of each role that the scene's materials use, builds one
/// BakeMaterial per glTF material (plus the glTF default material for
/// primitives without one) per role, and chooses each role's layout:
/// baseColor RGB(A) sRGB (alpha when a map has alpha or a factor's alpha is
/// below 1), emissive RGB sRGB, metallicRoughness RGB data, occlusion one data
/// channel, normal the normal texture layout (normal_texture.h: three data
/// channels of biased texture-space normals, BakeInput::normals, the
/// primitives' tangents); u8 samples, u16 when a map of the role has 16-bit
/// samples, f16 when one is float. The roles share everything else: the
/// depth rule sees every role's maps (a triangle's texel is the finest of
/// its maps), the size budget weighs all the textures against all the maps,
/// and the parts, root cube and depths are one. `depth` 0 means
/// the depths matching the maps' texels (DESIGN.md §7, §12: local depths
/// unless the plan says otherwise), capped by the plan's maxDepth and size
/// budget; the parts' gap is in cells of the base depth. With the plan's `parts` other
/// than None, the primitives are grouped into parts, laid out kPartGapCells
/// finest cells apart (planParts) and the scene is moved into that texture
/// space (applyParts: positions and bounds change; the job's meshes point into
/// the scene). The root cube is RootCube::around the scene's bounds at the
/// (base) depth.
/// InvalidData: no material has a map of a role; an image is missing or
/// cannot be decoded (named with its material); a primitive lacks the UV set
/// its map needs. InvalidArgument: depth out of 0..kMaxDepth, no roles, or a
/// role twice.
Result<std::unique_ptr<UvBakeJob>> prepareUvBake(GltfScene& scene, const std::vector<GltfMapRole>& roles, int depth,
                                                 const UvBakePlan& plan = {});
/// prepareUvBake for one role.
Result<std::unique_ptr<UvBakeJob>> prepareUvBake(GltfScene& scene, GltfMapRole role, int depth,
                                                 const UvBakePlan& plan = {});

}  // namespace octex
