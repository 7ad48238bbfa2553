// writeObjCage (obj_write.h).
#include "octex/obj_write.h"

#include <cstdio>
#include <string>

#include "octex/output_file.h"

namespace octex {

namespace {

std::string number(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.9g", v);
    return buffer;
}

Status writeText(const std::string& path, const std::string& text) {
    return writeFileAtomically(path, text.data(), text.size());
}

}  // namespace

Status writeObjCage(const PolygonCage& cage, const std::string& objPath, const std::string& mapFileName) {
    const bool uvs = !cage.uvSets.empty();
    if (uvs && cage.uvSets[0].corners.size() != cage.faceVertices.size())
        return invalidArgument(objPath + ": UV set 0 has " + std::to_string(cage.uvSets[0].corners.size()) +
                               " corner indices for " + std::to_string(cage.faceVertices.size()) + " corners");
    const size_t slash = objPath.rfind('/');
    const std::string folder = slash == std::string::npos ? "" : objPath.substr(0, slash + 1);
    std::string name = slash == std::string::npos ? objPath : objPath.substr(slash + 1);
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".obj") == 0) name.resize(name.size() - 4);

    std::string mtl = "newmtl cage\nKd 1 1 1\nd 1\nmap_Kd " + mapFileName + "\n";
    std::string obj = "# octex sample cage\nmtllib " + name + ".mtl\no cage\nusemtl cage\n";
    for (const auto& p : cage.positions) obj += "v " + number(p[0]) + " " + number(p[1]) + " " + number(p[2]) + "\n";
    if (uvs)
        for (const auto& uv : cage.uvSets[0].values)
            obj += "vt " + number(uv[0]) + " " + number(1.0 - double(uv[1])) + "\n";
    size_t k = 0;
    for (uint32_t n : cage.faceSizes) {
        obj += "f";
        for (uint32_t c = 0; c < n; ++c, ++k) {
            obj += " " + std::to_string(cage.faceVertices[k] + 1);
            if (uvs) obj += "/" + std::to_string(cage.uvSets[0].corners[k] + 1);
        }
        obj += "\n";
    }
    for (const CageCrease& c : cage.creases)
        obj += "t crease 2/1/0 " + std::to_string(c.a) + " " + std::to_string(c.b) + " " + number(c.sharpness) + "\n";
    for (const CageCorner& c : cage.corners)
        obj += "t corner 1/1/0 " + std::to_string(c.vertex) + " " + number(c.sharpness) + "\n";
    OCTEX_RETURN_IF_ERROR(writeText(folder + name + ".mtl", mtl));
    return writeText(objPath, obj);
}

}  // namespace octex
