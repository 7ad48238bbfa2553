// refineCage: the cage checked, refined twice over one topology with
// OpenSubdiv (the scheme's surface and UVs; the linear hull), then
// triangulated (subdivision.h).
#include "octex/subdivision.h"

#include <opensubdiv/far/error.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>
#include <utility>

namespace octex {

namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;
using Descriptor = Far::TopologyDescriptor;
using Factory = Far::TopologyRefinerFactory<Descriptor>;

// OpenSubdiv's messages during this thread's refinement, the first kept.
thread_local std::string* t_message = nullptr;

void keepMessage(const char* message) {
    if (t_message != nullptr && t_message->empty()) *t_message = message != nullptr ? message : "unknown error";
}

void routeMessages() {
    static std::once_flag once;
    std::call_once(once, [] {
        Far::SetErrorCallback([](Far::ErrorType, const char* message) { keepMessage(message); });
        Far::SetWarningCallback([](const char* message) { keepMessage(message); });
    });
}

// A primvar for PrimvarRefiner: N doubles.
template <size_t N>
struct Value {
    std::array<double, N> v{};
    void Clear(void* = nullptr) { v.fill(0.0); }
    void AddWithWeight(const Value& src, float weight) {
        for (size_t a = 0; a < N; ++a) v[a] += double(weight) * src.v[a];
    }
};
using Point = Value<3>;
using Uv = Value<2>;

Status invalidCage(const std::string& what) { return invalidData("subdivision cage: " + what); }

uint64_t refinedTriangles(const PolygonCage& cage, const SubdivisionOptions& options) {
    // Catmull-Clark: a face of n corners makes n quads, each a further level 4; Loop: 4 triangles a level.
    const double perLevel = std::pow(4.0, double(options.level - 1));
    double triangles = 0.0;
    for (uint32_t n : cage.faceSizes)
        triangles += options.scheme == SubdivisionScheme::Loop ? 4.0 * perLevel : 2.0 * double(n) * perLevel;
    return triangles >= double(UINT64_MAX) ? UINT64_MAX : uint64_t(triangles);
}

Status checkCage(const PolygonCage& cage, const SubdivisionOptions& options) {
    if (options.level < 1 || options.level > kMaxSubdivisionLevel)
        return invalidArgument("subdivision level " + std::to_string(options.level) + " is not 1.." +
                               std::to_string(kMaxSubdivisionLevel));
    if (cage.positions.empty() || cage.faceSizes.empty()) return invalidCage("no faces");
    if (cage.positions.size() > size_t(INT32_MAX) || cage.faceVertices.size() > size_t(INT32_MAX))
        return invalidCage("too many vertices");
    if (!cage.posedPositions.empty() && cage.posedPositions.size() != cage.positions.size())
        return invalidCage(std::to_string(cage.posedPositions.size()) + " posed positions for " +
                           std::to_string(cage.positions.size()) + " vertices");
    for (size_t v = 0; v < cage.positions.size(); ++v)
        for (int a = 0; a < 3; ++a)
            if (!std::isfinite(cage.positions[v][size_t(a)]) ||
                (!cage.posedPositions.empty() && !std::isfinite(cage.posedPositions[v][size_t(a)])))
                return invalidCage("vertex " + std::to_string(v) + " is not finite");
    uint64_t corners = 0;
    for (size_t f = 0; f < cage.faceSizes.size(); ++f) {
        const uint32_t n = cage.faceSizes[f];
        if (n < 3 || n > kMaxCageFaceEdges)
            return invalidCage("face " + std::to_string(f) + " has " + std::to_string(n) + " corners (3.." +
                               std::to_string(kMaxCageFaceEdges) + ")");
        if (options.scheme == SubdivisionScheme::Loop && n != 3)
            return invalidCage("face " + std::to_string(f) + " has " + std::to_string(n) +
                               " corners: Loop subdivision takes triangles only");
        corners += n;
    }
    if (corners != cage.faceVertices.size())
        return invalidCage("the faces have " + std::to_string(corners) + " corners, the index list " +
                           std::to_string(cage.faceVertices.size()));
    for (size_t k = 0; k < cage.faceVertices.size(); ++k)
        if (cage.faceVertices[k] >= cage.positions.size())
            return invalidCage("corner " + std::to_string(k) + " names vertex " + std::to_string(cage.faceVertices[k]) +
                               ", past the " + std::to_string(cage.positions.size()) + " vertices");
    for (size_t s = 0; s < cage.uvSets.size(); ++s) {
        const PolygonCage::UvSet& set = cage.uvSets[s];
        if (set.corners.size() != cage.faceVertices.size())
            return invalidCage("UV set " + std::to_string(s) + " has " + std::to_string(set.corners.size()) +
                               " corner indices for " + std::to_string(cage.faceVertices.size()) + " corners");
        for (size_t k = 0; k < set.corners.size(); ++k)
            if (set.corners[k] >= set.values.size())
                return invalidCage("UV set " + std::to_string(s) + " corner " + std::to_string(k) + " names UV " +
                                   std::to_string(set.corners[k]) + ", past its " + std::to_string(set.values.size()));
        for (size_t u = 0; u < set.values.size(); ++u)
            if (!std::isfinite(set.values[u][0]) || !std::isfinite(set.values[u][1]))
                return invalidCage("UV set " + std::to_string(s) + " UV " + std::to_string(u) + " is not finite");
    }

    // Edges: (low, high, low-to-high along its face), sorted.
    std::vector<std::tuple<uint32_t, uint32_t, bool>> edges;
    edges.reserve(cage.faceVertices.size());
    size_t first = 0;
    for (size_t f = 0; f < cage.faceSizes.size(); ++f) {
        const uint32_t n = cage.faceSizes[f];
        for (uint32_t k = 0; k < n; ++k) {
            const uint32_t a = cage.faceVertices[first + k], b = cage.faceVertices[first + (k + 1) % n];
            for (uint32_t j = k + 1; j < n; ++j)
                if (cage.faceVertices[first + j] == a)
                    return invalidCage("face " + std::to_string(f) + " uses vertex " + std::to_string(a) + " twice");
            edges.emplace_back(std::min(a, b), std::max(a, b), a < b);
        }
        first += n;
    }
    std::sort(edges.begin(), edges.end());
    for (size_t e = 0; e < edges.size();) {
        size_t end = e;
        while (end < edges.size() && std::get<0>(edges[end]) == std::get<0>(edges[e]) &&
               std::get<1>(edges[end]) == std::get<1>(edges[e]))
            ++end;
        const std::string name = std::to_string(std::get<0>(edges[e])) + "-" + std::to_string(std::get<1>(edges[e]));
        if (end - e > 2)
            return invalidCage("edge " + name + " is shared by " + std::to_string(end - e) +
                               " faces (a non-manifold cage)");
        if (end - e == 2 && std::get<2>(edges[e]) == std::get<2>(edges[e + 1]))
            return invalidCage("edge " + name + " runs the same way in both its faces (faces of opposite orientation)");
        e = end;
    }
    for (const CageCrease& c : cage.creases) {
        const auto key = std::make_tuple(std::min(c.a, c.b), std::max(c.a, c.b), false);
        const auto it = std::lower_bound(edges.begin(), edges.end(), key);
        if (it == edges.end() || std::get<0>(*it) != std::get<0>(key) || std::get<1>(*it) != std::get<1>(key))
            return invalidCage("crease on edge " + std::to_string(c.a) + "-" + std::to_string(c.b) +
                               ", which no face has");
        if (!std::isfinite(c.sharpness) || c.sharpness < 0.0f)
            return invalidCage("crease on edge " + std::to_string(c.a) + "-" + std::to_string(c.b) + " has sharpness " +
                               std::to_string(c.sharpness));
    }
    for (const CageCorner& c : cage.corners) {
        if (c.vertex >= cage.positions.size())
            return invalidCage("corner on vertex " + std::to_string(c.vertex) + ", past the " +
                               std::to_string(cage.positions.size()) + " vertices");
        if (!std::isfinite(c.sharpness) || c.sharpness < 0.0f)
            return invalidCage("corner on vertex " + std::to_string(c.vertex) + " has sharpness " +
                               std::to_string(c.sharpness));
    }
    const uint64_t triangles = refinedTriangles(cage, options);
    if (triangles > kMaxRefinedTriangles)
        return invalidArgument("subdivision to level " + std::to_string(options.level) + " would make about " +
                               std::to_string(triangles) + " triangles, over the limit of " +
                               std::to_string(kMaxRefinedTriangles));
    return Status::ok();
}

// The cage's topology as OpenSubdiv takes it (the arrays it points into).
struct Topology {
    std::vector<int> faceSizes, faceVertices, creaseEnds, cornerVertices;
    std::vector<float> creaseSharpness, cornerSharpness;
    std::vector<std::vector<int>> channelIndices;
    std::vector<Descriptor::FVarChannel> channels;
    Descriptor descriptor;
};

// The descriptor of `cage` with, as face-varying channels, its UV sets, or
// (hull) one channel of its vertices.
void describe(const PolygonCage& cage, bool hull, Topology& t) {
    t.faceSizes.assign(cage.faceSizes.begin(), cage.faceSizes.end());
    t.faceVertices.assign(cage.faceVertices.begin(), cage.faceVertices.end());
    for (const CageCrease& c : cage.creases) {
        t.creaseEnds.push_back(int(c.a));
        t.creaseEnds.push_back(int(c.b));
        t.creaseSharpness.push_back(c.sharpness);
    }
    for (const CageCorner& c : cage.corners) {
        t.cornerVertices.push_back(int(c.vertex));
        t.cornerSharpness.push_back(c.sharpness);
    }
    if (hull) {
        t.channelIndices.push_back(t.faceVertices);
    } else {
        for (const PolygonCage::UvSet& set : cage.uvSets)
            t.channelIndices.emplace_back(set.corners.begin(), set.corners.end());
    }
    t.channels.resize(t.channelIndices.size());
    for (size_t c = 0; c < t.channels.size(); ++c) {
        t.channels[c].numValues = hull ? int(cage.positions.size()) : int(cage.uvSets[c].values.size());
        t.channels[c].valueIndices = t.channelIndices[c].data();
    }
    Descriptor& d = t.descriptor;
    d.numVertices = int(cage.positions.size());
    d.numFaces = int(cage.faceSizes.size());
    d.numVertsPerFace = t.faceSizes.data();
    d.vertIndicesPerFace = t.faceVertices.data();
    d.numCreases = int(cage.creases.size());
    d.creaseVertexIndexPairs = t.creaseEnds.data();
    d.creaseWeights = t.creaseSharpness.data();
    d.numCorners = int(cage.corners.size());
    d.cornerVertexIndices = t.cornerVertices.data();
    d.cornerWeights = t.cornerSharpness.data();
    d.numFVarChannels = int(t.channels.size());
    d.fvarChannels = t.channels.data();
}

using Refiner = std::unique_ptr<Far::TopologyRefiner>;

Result<Refiner> refine(const PolygonCage& cage, const SubdivisionOptions& options, bool hull) {
    Topology topology;
    describe(cage, hull, topology);
    Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    sdc.SetCreasingMethod(Sdc::Options::CREASE_CHAIKIN);
    sdc.SetFVarLinearInterpolation(hull ? Sdc::Options::FVAR_LINEAR_ALL : Sdc::Options::FVAR_LINEAR_CORNERS_PLUS1);
    const Sdc::SchemeType scheme = options.scheme == SubdivisionScheme::Loop ? Sdc::SCHEME_LOOP : Sdc::SCHEME_CATMARK;
    std::string message;
    t_message = &message;
    Refiner refiner(Factory::Create(topology.descriptor, Factory::Options(scheme, sdc)));
    if (refiner) {
        Far::TopologyRefiner::UniformOptions uniform(options.level);
        uniform.fullTopologyInLastLevel = true;
        refiner->RefineUniform(uniform);
    }
    t_message = nullptr;
    if (!refiner || !message.empty())
        return invalidCage("OpenSubdiv refused the topology: " +
                           (message.empty() ? std::string("no reason given") : message));
    return refiner;
}

// Every level's values of a vertex primvar, from the cage's; the last level's returned.
std::vector<Point> refineVertices(const Far::TopologyRefiner& refiner, const std::vector<std::array<double, 3>>& cage,
                                  bool limit) {
    std::vector<Point> all(size_t(refiner.GetNumVerticesTotal()));
    for (size_t v = 0; v < cage.size(); ++v) all[v].v = cage[v];
    const Far::PrimvarRefiner primvar(refiner);
    Point* src = all.data();
    for (int level = 1; level <= refiner.GetMaxLevel(); ++level) {
        Point* dst = src + refiner.GetLevel(level - 1).GetNumVertices();
        primvar.Interpolate(level, src, dst);
        src = dst;
    }
    std::vector<Point> last(src, src + refiner.GetLevel(refiner.GetMaxLevel()).GetNumVertices());
    if (limit) {
        std::vector<Point> onLimit(last.size());
        Point* into = onLimit.data();
        primvar.Limit(last.data(), into);
        return onLimit;
    }
    return last;
}

template <class T>
std::vector<T> refineFaceVarying(const Far::TopologyRefiner& refiner, std::vector<T> all, int channel, bool limit) {
    size_t total = 0;
    for (int level = 0; level <= refiner.GetMaxLevel(); ++level)
        total += size_t(refiner.GetLevel(level).GetNumFVarValues(channel));
    const size_t cageValues = all.size();
    all.resize(total);
    const Far::PrimvarRefiner primvar(refiner);
    T* src = all.data();
    size_t count = cageValues;
    for (int level = 1; level <= refiner.GetMaxLevel(); ++level) {
        T* dst = src + count;
        primvar.InterpolateFaceVarying(level, src, dst, channel);
        src = dst;
        count = size_t(refiner.GetLevel(level).GetNumFVarValues(channel));
    }
    std::vector<T> last(src, src + count);
    if (limit) {
        std::vector<T> onLimit(last.size());
        T* into = onLimit.data();
        primvar.LimitFaceVarying(last.data(), into, channel);
        return onLimit;
    }
    return last;
}

std::array<float, 3> toFloat(const Point& p) { return {float(p.v[0]), float(p.v[1]), float(p.v[2])}; }

}  // namespace

std::string toString(SubdivisionScheme scheme) { return scheme == SubdivisionScheme::Loop ? "loop" : "catmull-clark"; }

std::optional<SubdivisionScheme> parseSubdivisionScheme(const std::string& name) {
    if (name == "catmull-clark") return SubdivisionScheme::CatmullClark;
    if (name == "loop") return SubdivisionScheme::Loop;
    return std::nullopt;
}

Result<RefinedSurface> refineCage(const PolygonCage& cage, const SubdivisionOptions& options) {
    OCTEX_RETURN_IF_ERROR(checkCage(cage, options));
    routeMessages();
    OCTEX_ASSIGN_OR_RETURN(const Refiner surface, refine(cage, options, false));
    OCTEX_ASSIGN_OR_RETURN(const Refiner hull, refine(cage, options, true));

    const std::vector<Point> positions = refineVertices(*surface, cage.positions, options.limit);
    const std::vector<Point> posed = cage.posedPositions.empty()
                                         ? std::vector<Point>()
                                         : refineVertices(*surface, cage.posedPositions, options.limit);
    std::vector<Point> hullCage(cage.positions.size());
    for (size_t v = 0; v < cage.positions.size(); ++v) hullCage[v].v = cage.positions[v];
    const std::vector<Point> hullPoints = refineFaceVarying(*hull, std::move(hullCage), 0, false);
    std::vector<std::vector<Uv>> uvs(cage.uvSets.size());
    for (size_t s = 0; s < cage.uvSets.size(); ++s) {
        std::vector<Uv> values(cage.uvSets[s].values.size());
        for (size_t u = 0; u < values.size(); ++u)
            values[u].v = {double(cage.uvSets[s].values[u][0]), double(cage.uvSets[s].values[u][1])};
        uvs[s] = refineFaceVarying(*surface, std::move(values), int(s), options.limit);
    }

    // One output vertex per refined vertex and UV of every set: each refined
    // vertex's output vertices in a list (firstOut, nextOut), with their UV indices.
    const Far::TopologyLevel& last = surface->GetLevel(surface->GetMaxLevel());
    const Far::TopologyLevel& lastHull = hull->GetLevel(hull->GetMaxLevel());
    constexpr uint32_t kNone = UINT32_MAX;
    const size_t sets = uvs.size();
    std::vector<uint32_t> firstOut(size_t(last.GetNumVertices()), kNone), nextOut;
    std::vector<int> outUvs, cornerUvs(sets);
    RefinedSurface out;
    out.uvSets.resize(sets);
    std::vector<uint32_t> face;
    for (int f = 0; f < last.GetNumFaces(); ++f) {
        const Far::ConstIndexArray vertices = last.GetFaceVertices(f);
        const Far::ConstIndexArray hullValues = lastHull.GetFaceFVarValues(f, 0);
        face.clear();
        for (int k = 0; k < vertices.size(); ++k) {
            const size_t v = size_t(vertices[k]);
            for (size_t s = 0; s < sets; ++s) cornerUvs[s] = last.GetFaceFVarValues(f, int(s))[k];
            uint32_t o = firstOut[v];
            while (o != kNone && !std::equal(cornerUvs.begin(), cornerUvs.end(), outUvs.begin() + ptrdiff_t(o * sets)))
                o = nextOut[o];
            if (o == kNone) {
                o = uint32_t(out.surfacePositions.size());
                nextOut.push_back(firstOut[v]);
                firstOut[v] = o;
                outUvs.insert(outUvs.end(), cornerUvs.begin(), cornerUvs.end());
                out.surfacePositions.push_back(toFloat(positions[v]));
                if (!posed.empty()) out.posedPositions.push_back(toFloat(posed[v]));
                out.hullPositions.push_back(toFloat(hullPoints[size_t(hullValues[k])]));
                for (size_t s = 0; s < sets; ++s) {
                    const Uv& uv = uvs[s][size_t(cornerUvs[s])];
                    out.uvSets[s].push_back({float(uv.v[0]), float(uv.v[1])});
                }
            }
            face.push_back(o);
        }
        for (size_t k = 1; k + 1 < face.size(); ++k) out.triangles.push_back({face[0], face[k], face[k + 1]});
    }
    return out;
}

}  // namespace octex
