// loadObjScene: an OBJ parsed by tinyobjloader (polygons kept, material files
// read through a confined reader), checked, then per object and material a
// cage, subdivided or fanned into triangles (obj_load.h, scene_read.h).
#include "obj_load.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../gltf/gltf_uri.h"
#include "../image/regular_file.h"
#include "../scene/scene_finish.h"

namespace octex::obj_detail {

namespace {

std::string folderOf(const std::string& path) {
    const size_t slash = path.rfind('/');
    return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string firstLine(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.pop_back();
    if (const size_t nl = text.find('\n'); nl != std::string::npos) text.resize(nl);
    return text;
}

// Material files read from the model's folder only (unless allowed), each a regular file.
class ConfinedMaterials : public tinyobj::MaterialReader {
public:
    ConfinedMaterials(std::string baseDir, bool allowOutside)
        : m_baseDir(std::move(baseDir)), m_allowOutside(allowOutside) {}

    bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* names, std::string* warn, std::string* err) override {
        if (!refused.isOk()) return false;
        if (!m_allowOutside && gltf_detail::leavesFolder(name)) {
            refused =
                invalidData("mtllib " + name + ": outside the model's folder (--allow-outside-paths reads such files)");
            return false;
        }
        const std::string path = gltf_detail::resolveReference(m_baseDir, name);
        if (Status regular = detail::requireRegularFile(path); !regular.isOk()) {
            refused = regular.withContext("mtllib " + name);
            return false;
        }
        std::ifstream in(path, std::ios::binary);
        if (!in) {
            refused = Status(Errc::Io, "mtllib " + name + ": cannot be read");
            return false;
        }
        tinyobj::LoadMtl(names, materials, &in, warn, err);
        files.push_back(path);
        return true;
    }

    Status refused = Status::ok();
    std::vector<std::string> files;

private:
    std::string m_baseDir;
    bool m_allowOutside;
};

// Whether `token` is a face corner: v, v/vt, v//vn or v/vt/vn, each a
// non-zero integer of at most 9 digits (what tinyobjloader reads exactly).
bool isCorner(const std::string& token) {
    std::vector<std::string> parts(1);
    for (const char c : token) {
        if (c == '/')
            parts.emplace_back();
        else
            parts.back() += c;
    }
    if (parts.size() > 3) return false;
    for (size_t i = 0; i < parts.size(); ++i) {
        const std::string& part = parts[i];
        if (part.empty()) {
            if (i == 1 && parts.size() == 3) continue;  // v//vn
            return false;
        }
        const size_t first = part[0] == '-' ? 1 : 0;
        if (first == part.size() || part.size() - first > 9) return false;
        if (part.find_first_not_of("0123456789", first) != std::string::npos) return false;
        if (part.find_first_not_of('0', first) == std::string::npos) return false;  // 0 names no vertex
    }
    return true;
}

// What tinyobjloader would pass over unseen, from the text itself: a face's
// corner count outside 3..kMaxCageFaceEdges (it keeps the count in a byte), a
// corner index it would overflow, and a `v` or `vt` number that is not finite
// (it reads "nan" as 0).
Status checkText(const std::string& text) {
    size_t line = 1;
    for (size_t at = 0; at < text.size(); ++line) {
        size_t end = text.find('\n', at);
        if (end == std::string::npos) end = text.size();
        std::vector<std::string> tokens;
        for (size_t q = at; q < end;) {
            while (q < end && (text[q] == ' ' || text[q] == '\t' || text[q] == '\r')) ++q;
            const size_t start = q;
            while (q < end && text[q] != ' ' && text[q] != '\t' && text[q] != '\r') ++q;
            if (q > start) tokens.push_back(text.substr(start, q - start));
        }
        at = end + 1;
        if (tokens.empty()) continue;
        const std::string where = "line " + std::to_string(line) + ": ";
        if (tokens[0] == "f") {
            if (tokens.size() < 4 || tokens.size() - 1 > kMaxCageFaceEdges)
                return invalidData(where + "a face of " + std::to_string(tokens.size() - 1) + " corners (3.." +
                                   std::to_string(kMaxCageFaceEdges) + ")");
            for (size_t k = 1; k < tokens.size(); ++k)
                if (!isCorner(tokens[k]))
                    return invalidData(where + "face corner '" + tokens[k] +
                                       "' is not v, v/vt, v//vn or v/vt/vn of indices in range");
        }
        if (tokens[0] == "v" || tokens[0] == "vt")
            for (size_t k = 1; k < tokens.size(); ++k) {
                char* stop = nullptr;
                const double value = std::strtod(tokens[k].c_str(), &stop);
                if (stop == tokens[k].c_str() || *stop != '\0' || !std::isfinite(value))
                    return invalidData(where + tokens[0] + " '" + tokens[k] + "' is not a finite number");
            }
    }
    return Status::ok();
}

Result<std::vector<GltfMaterial>> materialsOf(const std::vector<tinyobj::material_t>& materials,
                                              const std::string& baseDir, bool allowOutside,
                                              std::vector<std::string>& files) {
    std::vector<GltfMaterial> out;
    std::map<std::string, int> images;
    for (const tinyobj::material_t& m : materials) {
        GltfMaterial g;
        g.name = m.name;
        const double alpha = std::isfinite(m.dissolve) ? std::clamp(double(m.dissolve), 0.0, 1.0) : 1.0;
        if (!m.diffuse_texname.empty()) {
            if (!allowOutside && gltf_detail::leavesFolder(m.diffuse_texname))
                return invalidData("material '" + m.name + "': map_Kd " + m.diffuse_texname +
                                   " is outside the model's folder (--allow-outside-paths reads such files)");
            GltfTextureRef ref;
            ref.imagePath = gltf_detail::resolveReference(baseDir, m.diffuse_texname);
            const auto [it, added] = images.emplace(ref.imagePath, int(images.size()));
            if (added) files.push_back(ref.imagePath);
            ref.texture = ref.image = it->second;
            g.baseColor = ref;
            g.baseColorFactor = {1.0, 1.0, 1.0, alpha};
        } else {
            g.baseColorFactor = {double(m.diffuse[0]), double(m.diffuse[1]), double(m.diffuse[2]), alpha};
        }
        for (double& f : g.baseColorFactor)
            if (!std::isfinite(f)) return invalidData("material '" + m.name + "': Kd is not finite");
        out.push_back(std::move(g));
    }
    return out;
}

// The faces of one object with one material.
struct FaceGroup {
    int material = -1;
    std::vector<size_t> faces;  // face numbers within the object
};

}  // namespace

Result<GltfScene> loadObjScene(const std::string& path, const GltfLoadOptions& options) {
    OCTEX_RETURN_IF_ERROR(detail::requireRegularFile(path));
    std::ifstream file(path, std::ios::binary);
    if (!file) return Status(Errc::Io, "cannot be read");
    const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    if (file.bad()) return Status(Errc::Io, "cannot be read");
    OCTEX_RETURN_IF_ERROR(checkText(text));

    const std::string baseDir = folderOf(path);
    ConfinedMaterials reader(baseDir, options.allowOutsidePaths);
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    std::istringstream in(text);
    const bool parsed = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, &reader, false, false);
    OCTEX_RETURN_IF_ERROR(reader.refused);
    if (!parsed || !err.empty()) return invalidData(err.empty() ? "cannot be parsed as OBJ" : firstLine(err));

    GltfScene scene;
    scene.path = path;
    scene.format = "obj";
    scene.subdivision = options.subdivision;
    scene.allowOutsidePaths = options.allowOutsidePaths;
    scene.files.push_back(path);
    scene.files.insert(scene.files.end(), reader.files.begin(), reader.files.end());
    OCTEX_ASSIGN_OR_RETURN(scene.materials, materialsOf(materials, baseDir, options.allowOutsidePaths, scene.files));

    const size_t vertexCount = attrib.vertices.size() / 3, uvCount = attrib.texcoords.size() / 2;
    for (size_t i = 0; i < attrib.vertices.size(); ++i)
        if (!std::isfinite(attrib.vertices[i])) return invalidData("v " + std::to_string(i / 3 + 1) + " is not finite");
    for (size_t i = 0; i < attrib.texcoords.size(); ++i)
        if (!std::isfinite(attrib.texcoords[i]))
            return invalidData("vt " + std::to_string(i / 2 + 1) + " is not finite");

    for (size_t s = 0; s < shapes.size(); ++s) {
        const tinyobj::mesh_t& mesh = shapes[s].mesh;
        const std::string object = "object " + std::to_string(s) + " '" + shapes[s].name + "'";
        // Each face's first corner, its material's group.
        std::vector<size_t> firstCorner(mesh.num_face_vertices.size() + 1, 0);
        for (size_t f = 0; f < mesh.num_face_vertices.size(); ++f)
            firstCorner[f + 1] = firstCorner[f] + mesh.num_face_vertices[f];
        if (firstCorner.back() != mesh.indices.size())
            return invalidData(object + ": the faces' corners do not add up to its indices");
        std::vector<FaceGroup> groups;
        std::map<int, size_t> groupOf;
        for (size_t f = 0; f < mesh.num_face_vertices.size(); ++f) {
            const int material = f < mesh.material_ids.size() ? mesh.material_ids[f] : -1;
            const auto [it, added] = groupOf.emplace(material, groups.size());
            if (added) groups.push_back({material >= 0 && size_t(material) < materials.size() ? material : -1, {}});
            groups[it->second].faces.push_back(f);
        }
        std::vector<bool> tagged(mesh.tags.size(), false);  // whether a group took the tag
        for (size_t g = 0; g < groups.size(); ++g) {
            PolygonCage cage;
            std::map<int, uint32_t> cageVertex;  // OBJ vertex -> cage vertex
            std::map<int, uint32_t> cageUv;      // OBJ vt -> UV value
            PolygonCage::UvSet uvs;
            int withUv = -1;  // whether the group's faces have vt (-1: none seen yet)
            for (const size_t f : groups[g].faces) {
                const size_t n = mesh.num_face_vertices[f];
                size_t corners = 0;
                for (size_t k = firstCorner[f]; k < firstCorner[f + 1]; ++k) {
                    const tinyobj::index_t& index = mesh.indices[k];
                    if (index.vertex_index < 0 || size_t(index.vertex_index) >= vertexCount)
                        return invalidData(object + " face " + std::to_string(f) + ": " +
                                           (index.vertex_index < 0
                                                ? std::string("a vertex before the first v")
                                                : "vertex " + std::to_string(index.vertex_index + 1) + " is past the " +
                                                      std::to_string(vertexCount) + " v"));
                    if (index.texcoord_index >= 0 && size_t(index.texcoord_index) >= uvCount)
                        return invalidData(object + " face " + std::to_string(f) + ": vt " +
                                           std::to_string(index.texcoord_index + 1) + " is past the " +
                                           std::to_string(uvCount) + " vt");
                    corners += index.texcoord_index >= 0 ? 1 : 0;
                }
                if (corners != 0 && corners != n)
                    return invalidData(object + " face " + std::to_string(f) + ": vt on " + std::to_string(corners) +
                                       " of its " + std::to_string(n) + " corners");
                if (withUv >= 0 && withUv != int(corners != 0))
                    return invalidData(object + " face " + std::to_string(f) + (corners != 0 ? " has" : " has no") +
                                       " vt, unlike the faces before it");
                withUv = int(corners != 0);
                cage.faceSizes.push_back(uint32_t(n));
                for (size_t k = firstCorner[f]; k < firstCorner[f + 1]; ++k) {
                    const tinyobj::index_t& index = mesh.indices[k];
                    const auto [v, newVertex] = cageVertex.emplace(index.vertex_index, uint32_t(cage.positions.size()));
                    if (newVertex) {
                        const size_t i = size_t(index.vertex_index) * 3;
                        cage.positions.push_back({double(attrib.vertices[i]), double(attrib.vertices[i + 1]),
                                                  double(attrib.vertices[i + 2])});
                    }
                    cage.faceVertices.push_back(v->second);
                    if (index.texcoord_index < 0) continue;
                    const auto [u, newUv] = cageUv.emplace(index.texcoord_index, uint32_t(uvs.values.size()));
                    if (newUv) {
                        const size_t i = size_t(index.texcoord_index) * 2;
                        uvs.values.push_back({float(attrib.texcoords[i]),
                                              float(1.0 - double(attrib.texcoords[i + 1]))});
                    }
                    uvs.corners.push_back(u->second);
                }
            }
            if (withUv == 1) cage.uvSets.push_back(std::move(uvs));

            // Subdivision tags whose vertices this group has.
            for (size_t t = 0; t < mesh.tags.size(); ++t) {
                const tinyobj::tag_t& tag = mesh.tags[t];
                const bool crease = tag.name == "crease", corner = tag.name == "corner";
                if (!crease && !corner) continue;
                const size_t arity = crease ? 2 : 1;
                if (tag.intValues.size() % arity != 0 || tag.floatValues.empty())
                    return invalidData(object + ": a '" + tag.name + "' tag without its vertices and sharpness");
                for (size_t e = 0; e * arity < tag.intValues.size(); ++e) {
                    std::vector<uint32_t> ends;
                    for (size_t a = 0; a < arity; ++a) {
                        const int v = tag.intValues[e * arity + a];
                        if (v < 0 || size_t(v) >= vertexCount)
                            return invalidData(object + ": a '" + tag.name + "' tag names vertex " + std::to_string(v) +
                                               ", past the " + std::to_string(vertexCount) + " v");
                        if (const auto it = cageVertex.find(v); it != cageVertex.end()) ends.push_back(it->second);
                    }
                    if (ends.size() != arity) continue;  // another group's
                    tagged[t] = true;
                    const float sharpness = float(tag.floatValues[std::min(e, tag.floatValues.size() - 1)]);
                    if (crease)
                        cage.creases.push_back({ends[0], ends[1], sharpness});
                    else
                        cage.corners.push_back({ends[0], sharpness});
                }
            }

            GltfPrimitive p;
            p.material = groups[g].material;
            p.meshIndex = int(s);
            p.primitiveIndex = int(g);
            p.meshName = shapes[s].name;
            if (options.subdivision.scheme) {
                SubdivisionOptions subdivision;
                subdivision.scheme = *options.subdivision.scheme;
                subdivision.level = options.subdivision.level;
                subdivision.limit = options.subdivision.limit;
                OCTEX_RETURN_IF_ERROR(scene_detail::subdividePrimitive(p, cage, subdivision,
                                                                       p.material >= 0
                                                                           ? &scene.materials[size_t(p.material)]
                                                                           : nullptr));
                ++scene.subdividedPrimitives;
            } else {
                // Fans from each face's first corner, a vertex per (v, vt) pair.
                std::map<std::pair<uint32_t, uint32_t>, uint32_t> vertexOf;
                const bool hasUv = !cage.uvSets.empty();
                if (hasUv) p.uvSets.emplace_back();
                std::vector<uint32_t> face;
                size_t k = 0;
                for (const uint32_t n : cage.faceSizes) {
                    face.clear();
                    for (uint32_t c = 0; c < n; ++c, ++k) {
                        const uint32_t v = cage.faceVertices[k], u = hasUv ? cage.uvSets[0].corners[k] : 0;
                        const auto [it, added] =
                            vertexOf.emplace(std::make_pair(v, u), uint32_t(p.mesh.positions.size()));
                        if (added) {
                            const auto& q = cage.positions[v];
                            p.mesh.positions.push_back({float(q[0]), float(q[1]), float(q[2])});
                            if (hasUv) p.uvSets[0].push_back(cage.uvSets[0].values[u]);
                        }
                        face.push_back(it->second);
                    }
                    for (size_t c = 1; c + 1 < face.size(); ++c)
                        p.mesh.triangles.push_back({face[0], face[c], face[c + 1]});
                }
            }
            scene.primitives.push_back(std::move(p));
        }
        for (size_t t = 0; t < mesh.tags.size(); ++t)
            if ((mesh.tags[t].name == "crease" || mesh.tags[t].name == "corner") && !tagged[t] &&
                !mesh.tags[t].intValues.empty())
                return invalidData(object + ": a '" + mesh.tags[t].name +
                                   "' tag on vertices no face of one material has");
    }
    if (scene.triangleCount() == 0) return invalidData("no triangles");
    for (const GltfPrimitive& p : scene.primitives)
        if (p.material >= 0 && scene.materials[size_t(p.material)].baseColor && p.uvSets.empty())
            return invalidData("object " + std::to_string(p.meshIndex) + " '" + p.meshName +
                               "': its material has a map_Kd but its faces have no vt");
    scene_detail::finishScene(scene);
    return scene;
}

}  // namespace octex::obj_detail
