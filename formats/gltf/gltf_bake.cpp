// prepareUvBake: decode the maps of one role and describe every material for the baker.
#include "octex/gltf_bake.h"

#include <algorithm>
#include <filesystem>
#include <map>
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
        case GltfMapRole::Normal: break;  // the map's texels are turned into normals, not scaled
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

// The automatic depths for a model of that bounds: the base depth matching
// the median texel, and with local depths the deepest one a triangle's own
// texels match, both capped by the plan's maxDepth; then, over the size
// budget, the deepest depth lowered first (down to the base), then both.
DepthBudget automaticDepth(const BakeInput& in, double texelSize, const Aabb& bounds, const UvBakePlan& plan,
                           double mapBytes) {
    DepthBudget b;
    b.mapBytes = mapBytes;
    const int cap = std::max(plan.maxDepth, 1);
    b.baseDepth = std::min(depthMatchingTexels(texelSize, largestExtent(bounds)), cap);
    const auto trial = [&](int base, int deepest) {
        BakeInput t = in;
        t.depth = base;
        t.localDepthLimit = deepest;
        t.root = RootCube::around(bounds.min, bounds.max, base);
        return t;
    };
    b.wantedDepth = plan.localDepths ? deepestDepth(trial(b.baseDepth, cap)) : b.baseDepth;
    const double perLeaf = double(in.layout.bytesPerValue()) + 1.0;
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

// kPartGapCells cells of `depth` with the root cube around `bounds`.
double partGap(const Aabb& bounds, int depth) {
    return kPartGapCells * RootCube::around(bounds.min, bounds.max, depth).cellEdge(depth);
}

}  // namespace

Result<std::unique_ptr<UvBakeJob>> prepareUvBake(GltfScene& scene, GltfMapRole role, int depth,
                                                 const UvBakePlan& plan) {
    const PartGrouping parts = plan.parts;
    if (depth < 0 || depth > kMaxDepth)
        return invalidArgument("depth " + std::to_string(depth) + " is not 1.." + std::to_string(kMaxDepth));
    auto job = std::make_unique<UvBakeJob>();
    BakeInput& in = job->input;
    const std::string model = std::filesystem::path(scene.path).filename().string();

    // One BakeMaterial per glTF material, then the default material (white, no maps).
    std::map<int, const DecodedMap*> decoded;  // by glTF image index
    bool anyMap = false, alpha = false;
    SampleType type = SampleType::U8;
    for (size_t mi = 0; mi < scene.materials.size(); ++mi) {
        const GltfMaterial& m = scene.materials[mi];
        BakeMaterial b;
        setFactors(m, role, b);
        if (role == GltfMapRole::BaseColor && m.baseColorFactor[3] < 1.0) alpha = true;
        if (const GltfTextureRef* ref = m.map(role)) {
            anyMap = true;
            auto found = decoded.find(ref->image);
            if (found == decoded.end()) {
                const std::string name = ref->imagePath.empty()
                                             ? "image " + std::to_string(ref->image) + " (embedded)"
                                             : std::filesystem::path(ref->imagePath).filename().string();
                const std::string what = "material " + std::to_string(mi) + ": image '" + name + "'";
                if (ref->imagePath.empty() && ref->encodedBytes.empty())
                    return invalidData(model + ": " + what + " has no data");
                if (!ref->imagePath.empty() && !std::filesystem::exists(ref->imagePath))
                    return invalidData(model + ": " + what + " not found");
                Result<DecodedMap> map = ref->imagePath.empty()
                                             ? readTextureMap(ref->encodedBytes, name, isSrgb(role), ref->mimeType)
                                             : readTextureMap(ref->imagePath, isSrgb(role));
                if (!map)
                    return invalidData(model + ": material " + std::to_string(mi) + ": " + map.status().message());
                job->maps.push_back(std::make_unique<DecodedMap>(std::move(map).value()));
                job->mapNames.push_back(name);
                found = decoded.emplace(ref->image, job->maps.back().get()).first;
            }
            const DecodedMap& d = *found->second;
            if (d.channels == 2 || d.channels == 4) alpha = alpha || role == GltfMapRole::BaseColor;
            if (d.isFloat)
                type = SampleType::F16;
            else if (d.bitsPerChannel > 8 && type == SampleType::U8)
                type = SampleType::U16;
            b.map = &d.map;
            b.wrapS = wrapOf(ref->wrapS);
            b.wrapT = wrapOf(ref->wrapT);
        }
        in.materials.push_back(b);
    }
    if (!anyMap) return invalidData(model + ": no material has a " + std::string(toString(role)) + " texture");
    in.materials.push_back(BakeMaterial{});
    const int defaultMaterial = int(in.materials.size()) - 1;

    const std::vector<std::string> names = partNames(scene, parts);
    std::map<std::pair<std::string, int>, uint32_t> surfaces;  // (part, material) → surface number
    for (size_t pi = 0; pi < scene.primitives.size(); ++pi) {
        const GltfPrimitive& p = scene.primitives[pi];
        BakePrimitive b;
        b.mesh = &p.mesh;
        b.material = p.material >= 0 ? p.material : defaultMaterial;
        const auto [surface, added] =
            surfaces.emplace(std::make_pair(names[pi], b.material), uint32_t(surfaces.size()));
        if (added) job->surfaceParts.push_back(names[pi]);
        b.surface = surface->second;
        if (p.material >= 0) {
            if (const GltfTextureRef* ref = scene.materials[size_t(p.material)].map(role)) {
                const int set = ref->uvSet();
                if (set < 0 || size_t(set) >= p.uvSets.size())
                    return invalidData(model + ": mesh " + std::to_string(p.meshIndex) + " primitive " +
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

    // Moving parts changes no length on the surface, so the texel size holds
    // for any layout. The layout's size sets the depth and the depth the gap:
    // settle the two together (each round lays out with the gap the last
    // round's bounds ask for, until the layout needs no wider one).
    job->texelSize = medianTexelSize(in);
    double mapBytes = 0.0;
    for (const auto& m : job->maps)
        mapBytes += double(m->map.width) * double(m->map.height) * m->channels * (m->bitsPerChannel / 8.0);
    // The parts' gap is in cells of the base depth: the coarsest leaves a part has.
    const auto chosenDepth = [&](const Aabb& bounds) {
        return depth > 0 ? depth : automaticDepth(in, job->texelSize, bounds, plan, mapBytes).baseDepth;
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
    if (depth > 0) {
        in.depth = depth;
    } else {
        job->budget = automaticDepth(in, job->texelSize, scene.bounds, plan, mapBytes);
        in.depth = job->budget.baseDepth;
        if (job->budget.chosenDepth > in.depth) in.localDepthLimit = job->budget.chosenDepth;
    }
    in.root = RootCube::around(scene.bounds.min, scene.bounds.max, in.depth);
    return job;
}

}  // namespace octex
