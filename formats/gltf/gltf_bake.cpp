// prepareUvBake: decode the maps of one role and describe every material for the baker.
#include "octex/gltf_bake.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <utility>

#include "octex/normal_texture.h"
#include "octex/parts.h"

namespace octex {

const char* toString(GltfMapRole role) {
    switch (role) {
        case GltfMapRole::BaseColor: return "baseColor";
        case GltfMapRole::Emissive: return "emissive";
        case GltfMapRole::MetallicRoughness: return "metallicRoughness";
        case GltfMapRole::Occlusion: return "occlusion";
        case GltfMapRole::Normal: return "normal";
    }
    return "invalid";
}

namespace {

WrapMode wrapOf(int gltfWrap) {
    if (gltfWrap == kGltfWrapClampToEdge) return WrapMode::ClampToEdge;
    if (gltfWrap == kGltfWrapMirroredRepeat) return WrapMode::MirroredRepeat;
    return WrapMode::Repeat;
}

UvAffine affineOf(const std::optional<GltfTextureTransform>& t) {
    UvAffine a;
    if (!t) return a;
    const auto o = t->apply({0, 0}), u = t->apply({1, 0}), v = t->apply({0, 1});
    a.m = {u[0] - o[0], v[0] - o[0], o[0], u[1] - o[1], v[1] - o[1], o[1]};
    return a;
}

bool isSrgb(GltfMapRole role) { return role == GltfMapRole::BaseColor || role == GltfMapRole::Emissive; }

// A normal-map material without a normal map: the surface's own normal (BakeMaterial::normalScale).
BakeMaterial flatNormal() {
    BakeMaterial b;
    b.scale = {0.0f, 0.0f, 0.0f, 0.0f};
    b.offset = {0.5f, 0.5f, 1.0f, 1.0f};
    return b;
}

// The factor a material applies to its map (BakeMaterial's scale and offset).
void setFactors(const GltfMaterial& m, GltfMapRole role, BakeMaterial& b) {
    switch (role) {
        case GltfMapRole::BaseColor:
            for (int c = 0; c < 4; ++c) b.scale[size_t(c)] = float(m.baseColorFactor[size_t(c)]);
            break;
        case GltfMapRole::Emissive:
            for (int c = 0; c < 3; ++c) b.scale[size_t(c)] = float(m.emissiveFactor[size_t(c)]);
            break;
        case GltfMapRole::MetallicRoughness:
            b.scale = {1.0f, float(m.roughnessFactor), float(m.metallicFactor), 1.0f};
            break;
        case GltfMapRole::Occlusion: {
            const float s = float(m.occlusionStrength);
            b.scale = {s, s, s, 1.0f};
            b.offset = {1.0f - s, 1.0f - s, 1.0f - s, 0.0f};
            break;
        }
        case GltfMapRole::Normal: b.normalScale = float(m.normalScale); break;  // texels become normals (uv_bake.h)
    }
}

}  // namespace

namespace {

double largestExtent(const Aabb& box) {
    const std::array<double, 3> e = box.extent();
    return std::max({e[0], e[1], e[2]});
}

// The bounds of the scene's positions once moved by `parts` (in double: an
// estimate of what applyParts gives, for choosing the depth and the gap).
Result<Aabb> laidOutBounds(const GltfScene& scene, const TextureParts& parts) {
    using Translations = std::vector<std::array<double, 3>>;
    OCTEX_ASSIGN_OR_RETURN(const Translations translations, primitiveTranslations(scene, parts));
    Aabb box;
    for (size_t n = 0; n < translations.size(); ++n) {
        const std::array<double, 3>& t = translations[n];
        for (const auto& v : scene.primitives[n].mesh.positions) box.extend({v[0] + t[0], v[1] + t[1], v[2] + t[2]});
    }
    return box;
}

// The automatic depths for a model of that bounds, the inputs' texel depth
// offsets as they are: the base depth matching the median texel, and with
// local depths the deepest one a triangle's own texels match, both capped by
// the plan's maxDepth; then, over the size budget, the deepest depth lowered
// first (down to the base), then both.
DepthBudget budgetedDepth(const std::vector<BakeInput>& inputs, const Aabb& bounds, const UvBakePlan& plan,
                          double mapBytes) {
    DepthBudget b;
    b.mapBytes = mapBytes;
    const int cap = std::max(plan.maxDepth, 1);
    b.baseDepth = std::min(depthMatchingTexels(medianTexelSize(inputs), largestExtent(bounds)), cap);
    const auto trial = [&](int base, int deepest) {
        std::vector<BakeInput> t = inputs;
        for (BakeInput& in : t) {
            in.depth = base;
            in.localDepthLimit = deepest;
            in.root = RootCube::around(bounds.min, bounds.max, base);
        }
        return t;
    };
    b.wantedDepth = plan.localDepths ? deepestDepth(trial(b.baseDepth, cap)) : b.baseDepth;
    double perLeaf = 0.0;  // every texture has every leaf
    for (const BakeInput& in : inputs) perLeaf += double(in.layout.bytesPerValue()) + 1.0;
    const auto bytesAt = [&](int base, int deepest) { return estimateLeaves(trial(base, deepest)) * perLeaf; };
    b.chosenDepth = b.wantedDepth;
    b.wantedBytes = b.estimatedBytes = bytesAt(b.baseDepth, b.chosenDepth);
    if (plan.maxRatio2d > 0.0)
        while (b.chosenDepth > 1 && b.estimatedBytes > plan.maxRatio2d * mapBytes) {
            if (--b.chosenDepth < b.baseDepth) b.baseDepth = b.chosenDepth;
            b.estimatedBytes = bytesAt(b.baseDepth, b.chosenDepth);
        }
    return b;
}

// The inputs with their texel depth offsets at most `extra`.
std::vector<BakeInput> withExtraDepth(std::vector<BakeInput> inputs, int extra) {
    for (BakeInput& in : inputs) in.texelDepthOffset = std::min(in.texelDepthOffset, extra);
    return inputs;
}

// The automatic depths (DESIGN.md §7.2): budgetedDepth with the normal maps'
// extra levels (the inputs' texelDepthOffset) as asked; when the budget
// lowers that, also with one extra level fewer each time down to none, and
// of these the one whose coarsest leaves are deepest (the base depth), then
// the largest estimate, then the most extra levels. So the budget spends
// itself first on the surface the coarsest cells cover, and a model whose
// local depths already fit keeps them rather than trading them for one
// depth everywhere.
DepthBudget automaticDepth(const std::vector<BakeInput>& inputs, const Aabb& bounds, const UvBakePlan& plan,
                           double mapBytes) {
    int asked = 0;
    for (const BakeInput& in : inputs) asked = std::max(asked, in.texelDepthOffset);
    DepthBudget best;
    for (int extra = asked; extra >= 0; --extra) {
        DepthBudget b = budgetedDepth(withExtraDepth(inputs, extra), bounds, plan, mapBytes);
        b.extraDepth = extra;
        const bool lowered = b.capped();
        if (extra == asked) {
            best = b;
        } else {
            b.wantedDepth = best.wantedDepth;  // what the rule asks for is the full extra levels'
            b.wantedBytes = best.wantedBytes;
            if (b.baseDepth > best.baseDepth ||
                (b.baseDepth == best.baseDepth && b.estimatedBytes > best.estimatedBytes))
                best = b;
        }
        if (!lowered) break;  // fewer extra levels would only be coarser
    }
    UvBakePlan unbudgeted = plan;  // what the texels alone ask for
    unbudgeted.maxRatio2d = 0.0;
    best.texelDepth = asked == 0 ? best.wantedDepth
                                 : budgetedDepth(withExtraDepth(inputs, 0), bounds, unbudgeted, mapBytes).wantedDepth;
    return best;
}

// kPartGapCells cells of `depth` with the root cube around `bounds`.
double partGap(const Aabb& bounds, int depth) {
    return kPartGapCells * RootCube::around(bounds.min, bounds.max, depth).cellEdge(depth);
}

// The maps of the scene decoded once per image and decoding (sRGB or data).
class MapDecoder {
public:
    MapDecoder(const GltfScene& scene, UvBakeJob& job)
        : m_job(job), m_model(std::filesystem::path(scene.path).filename().string()) {}

    // The decoded map of material `mi`'s `ref`; its name is added to `names`
    // the first time the role reads it.
    Result<const DecodedMap*> decode(size_t mi, const GltfTextureRef& ref, bool srgb, std::vector<std::string>& names) {
        const std::string name = ref.imagePath.empty() ? "image " + std::to_string(ref.image) + " (embedded)"
                                                       : std::filesystem::path(ref.imagePath).filename().string();
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
        const auto key = std::make_pair(ref.image, srgb);
        if (auto found = m_decoded.find(key); found != m_decoded.end()) return found->second;
        const std::string what = "material " + std::to_string(mi) + ": image '" + name + "'";
        if (ref.imagePath.empty() && ref.encodedBytes.empty())
            return invalidData(m_model + ": " + what + " has no data");
        if (!ref.imagePath.empty() && !std::filesystem::exists(ref.imagePath))
            return invalidData(m_model + ": " + what + " not found");
        Result<DecodedMap> map = ref.imagePath.empty() ? readTextureMap(ref.encodedBytes, name, srgb, ref.mimeType)
                                                       : readTextureMap(ref.imagePath, srgb);
        if (!map) return invalidData(m_model + ": material " + std::to_string(mi) + ": " + map.status().message());
        m_job.maps.push_back(std::make_unique<DecodedMap>(std::move(map).value()));
        const DecodedMap* d = m_job.maps.back().get();
        if (m_bytesCounted.insert(ref.image).second)
            m_mapBytes += double(d->map.width) * double(d->map.height) * d->channels * (d->bitsPerChannel / 8.0);
        return m_decoded.emplace(key, d).first->second;
    }

    // The raw size of the distinct images decoded (each once, whatever its decodings).
    double mapBytes() const { return m_mapBytes; }
    const std::string& model() const { return m_model; }

private:
    UvBakeJob& m_job;
    std::string m_model;
    std::map<std::pair<int, bool>, const DecodedMap*> m_decoded;
    std::set<int> m_bytesCounted;
    double m_mapBytes = 0.0;
};

// One role's BakeInput: a BakeMaterial per glTF material and the default
// material, the primitives (numbered `surfaces`), the layout.
Result<BakeInput> roleInput(const GltfScene& scene, GltfMapRole role, const std::vector<uint32_t>& surfaces,
                            MapDecoder& decoder, std::vector<std::string>& names) {
    BakeInput in;
    in.normals = role == GltfMapRole::Normal;
    bool anyMap = false, alpha = false;
    SampleType type = SampleType::U8;
    for (size_t mi = 0; mi < scene.materials.size(); ++mi) {
        const GltfMaterial& m = scene.materials[mi];
        BakeMaterial b;
        setFactors(m, role, b);
        if (role == GltfMapRole::BaseColor && m.baseColorFactor[3] < 1.0) alpha = true;
        if (const GltfTextureRef* ref = m.map(role)) {
            anyMap = true;
            OCTEX_ASSIGN_OR_RETURN(const DecodedMap* d, decoder.decode(mi, *ref, isSrgb(role), names));
            if (d->channels == 2 || d->channels == 4) alpha = alpha || role == GltfMapRole::BaseColor;
            if (d->isFloat)
                type = SampleType::F16;
            else if (d->bitsPerChannel > 8 && type == SampleType::U8)
                type = SampleType::U16;
            b.map = &d->map;
            b.wrapS = wrapOf(ref->wrapS);
            b.wrapT = wrapOf(ref->wrapT);
        } else if (in.normals) {
            b = flatNormal();
        }
        in.materials.push_back(b);
    }
    if (!anyMap)
        return invalidData(decoder.model() + ": no material has a " + std::string(toString(role)) + " texture");
    in.materials.push_back(in.normals ? flatNormal() : BakeMaterial{});
    const int defaultMaterial = int(in.materials.size()) - 1;

    for (size_t pi = 0; pi < scene.primitives.size(); ++pi) {
        const GltfPrimitive& p = scene.primitives[pi];
        BakePrimitive b;
        b.mesh = &p.mesh;
        b.material = p.material >= 0 ? p.material : defaultMaterial;
        b.surface = surfaces[pi];
        if (in.normals) b.tangents = &p.tangents;
        if (p.material >= 0) {
            if (const GltfTextureRef* ref = scene.materials[size_t(p.material)].map(role)) {
                const int set = ref->uvSet();
                if (set < 0 || size_t(set) >= p.uvSets.size())
                    return invalidData(decoder.model() + ": mesh " + std::to_string(p.meshIndex) + " primitive " +
                                       std::to_string(p.primitiveIndex) + ": no TEXCOORD_" + std::to_string(set) +
                                       " for its " + toString(role) + " map");
                b.uvs = &p.uvSets[size_t(set)];
                b.uvTransform = affineOf(ref->transform);
            }
        }
        in.primitives.push_back(b);
    }

    switch (role) {
        case GltfMapRole::BaseColor:
            in.layout = {uint8_t(alpha ? 4 : 3), type, ColorSpace::Srgb, Role::BaseColor, alpha};
            break;
        case GltfMapRole::Emissive: in.layout = {3, type, ColorSpace::Srgb, Role::Emissive, false}; break;
        case GltfMapRole::MetallicRoughness:
            in.layout = {3, type, ColorSpace::Data, Role::MetallicRoughness, false};
            break;
        case GltfMapRole::Occlusion: in.layout = {1, type, ColorSpace::Data, Role::Occlusion, false}; break;
        case GltfMapRole::Normal: in.layout = normalTextureLayout(type); break;
    }
    return in;
}

}  // namespace

std::vector<GltfMapRole> mapRolesOf(const GltfScene& scene) {
    std::vector<GltfMapRole> roles;
    for (GltfMapRole role : {GltfMapRole::BaseColor, GltfMapRole::Emissive, GltfMapRole::MetallicRoughness,
                             GltfMapRole::Occlusion, GltfMapRole::Normal})
        for (const GltfMaterial& m : scene.materials)
            if (m.map(role)) {
                roles.push_back(role);
                break;
            }
    return roles;
}

Result<std::unique_ptr<UvBakeJob>> prepareUvBake(GltfScene& scene, GltfMapRole role, int depth,
                                                 const UvBakePlan& plan) {
    return prepareUvBake(scene, std::vector<GltfMapRole>{role}, depth, plan);
}

Result<std::unique_ptr<UvBakeJob>> prepareUvBake(GltfScene& scene, const std::vector<GltfMapRole>& roles, int depth,
                                                 const UvBakePlan& plan) {
    const PartGrouping parts = plan.parts;
    if (depth < 0 || depth > kMaxDepth)
        return invalidArgument("depth " + std::to_string(depth) + " is not 1.." + std::to_string(kMaxDepth));
    if (roles.empty()) return invalidArgument("no map roles to bake");
    for (size_t r = 0; r < roles.size(); ++r)
        if (std::find(roles.begin(), roles.begin() + long(r), roles[r]) != roles.begin() + long(r))
            return invalidArgument(std::string("the ") + toString(roles[r]) + " role is asked for twice");
    auto job = std::make_unique<UvBakeJob>();
    job->roles = roles;

    // Surfaces for the conflict count: one per distinct part and material.
    const std::vector<std::string> names = partNames(scene, parts);
    const int defaultMaterial = int(scene.materials.size());
    std::vector<uint32_t> surfaceOf;
    std::map<std::pair<std::string, int>, uint32_t> surfaces;  // (part, material) → surface number
    for (size_t pi = 0; pi < scene.primitives.size(); ++pi) {
        const int material = scene.primitives[pi].material >= 0 ? scene.primitives[pi].material : defaultMaterial;
        const auto [surface, added] = surfaces.emplace(std::make_pair(names[pi], material), uint32_t(surfaces.size()));
        if (added) job->surfaceParts.push_back(names[pi]);
        surfaceOf.push_back(surface->second);
    }
    MapDecoder decoder(scene, *job);
    for (GltfMapRole role : roles) {
        job->mapNames.emplace_back();
        OCTEX_ASSIGN_OR_RETURN(BakeInput in, roleInput(scene, role, surfaceOf, decoder, job->mapNames.back()));
        in.texelDepthOffset = std::max(in.normals ? plan.normalExtraDepth : plan.colourExtraDepth, 0);
        job->inputs.push_back(std::move(in));
    }
    std::vector<BakeInput>& inputs = job->inputs;

    // Moving parts changes no length on the surface, so the texel size holds
    // for any layout. The layout's size sets the depth and the depth the gap:
    // settle the two together (each round lays out with the gap the last
    // round's bounds ask for, until the layout needs no wider one).
    job->texelSize = medianTexelSize(inputs);
    const double mapBytes = decoder.mapBytes();
    // The parts' gap is in cells of the base depth: the coarsest leaves a part has.
    const auto chosenDepth = [&](const Aabb& bounds) {
        return depth > 0 ? depth : automaticDepth(inputs, bounds, plan, mapBytes).baseDepth;
    };
    int chosen = chosenDepth(scene.bounds);
    if (parts != PartGrouping::None) {
        double gap = partGap(scene.bounds, chosen);
        for (int round = 0; round < 8; ++round) {
            job->parts = planParts(scene, parts, gap, kPartGapCells);
            OCTEX_ASSIGN_OR_RETURN(const Aabb laid, laidOutBounds(scene, job->parts));
            chosen = chosenDepth(laid);
            const double needed = partGap(laid, chosen);
            if (needed <= gap) break;
            gap = needed * 1.01;
        }
        OCTEX_RETURN_IF_ERROR(applyParts(scene, job->parts));
    }
    job->matchedDepth = depthMatchingTexels(job->texelSize, largestExtent(scene.bounds));
    int baseDepth = depth, localDepthLimit = 0;
    if (depth == 0) {
        job->budget = automaticDepth(inputs, scene.bounds, plan, mapBytes);
        baseDepth = job->budget.baseDepth;
        for (BakeInput& in : inputs) in.texelDepthOffset = std::min(in.texelDepthOffset, job->budget.extraDepth);
        if (job->budget.chosenDepth > baseDepth) localDepthLimit = job->budget.chosenDepth;
    }
    for (BakeInput& in : inputs) {
        in.depth = baseDepth;
        in.localDepthLimit = localDepthLimit;
        in.root = RootCube::around(scene.bounds.min, scene.bounds.max, baseDepth);
    }
    return job;
}

}  // namespace octex
