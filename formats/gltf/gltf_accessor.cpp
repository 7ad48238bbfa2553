#include "gltf_accessor.h"

#include "../io/little_endian.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <optional>

namespace octex::gltf_detail {

namespace {

int componentSize(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_INT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        case TINYGLTF_COMPONENT_TYPE_DOUBLE: return 8;
        default: return 0;
    }
}

int componentCount(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        case TINYGLTF_TYPE_MAT2: return 4;
        case TINYGLTF_TYPE_MAT3: return 9;
        case TINYGLTF_TYPE_MAT4: return 16;
        default: return 0;
    }
}

double readComponent(const unsigned char* p, int type, bool normalized) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const double v = le::get<int8_t>(p);
            return normalized ? std::max(v / 127.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : p[0];
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            const double v = le::get<int16_t>(p);
            return normalized ? std::max(v / 32767.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            const double v = le::get<uint16_t>(p);
            return normalized ? v / 65535.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_INT: return le::get<int32_t>(p);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            const double v = le::get<uint32_t>(p);
            return normalized ? v / 4294967295.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return le::get<float>(p);
        case TINYGLTF_COMPONENT_TYPE_DOUBLE: return le::get<double>(p);
        default: return 0;
    }
}

/// Where `count` elements of `elementSize` bytes lie in a buffer view.
struct ViewSpan {
    const unsigned char* first = nullptr;
    size_t stride = 0;
};

/// The span of `count` elements at `byteOffset` into view `viewIndex`, every
/// byte checked to lie inside the view and the view inside its buffer.
Result<ViewSpan> locate(const tinygltf::Model& model, int viewIndex, size_t byteOffset, size_t count,
                        size_t elementSize, const std::string& what) {
    if (viewIndex < 0 || static_cast<size_t>(viewIndex) >= model.bufferViews.size())
        return invalidData(what + ": buffer view " + std::to_string(viewIndex) + " does not exist");
    const tinygltf::BufferView& view = model.bufferViews[static_cast<size_t>(viewIndex)];
    if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model.buffers.size())
        return invalidData(what + ": buffer view " + std::to_string(viewIndex) + " names buffer " +
                           std::to_string(view.buffer) + ", which does not exist");
    const tinygltf::Buffer& buffer = model.buffers[static_cast<size_t>(view.buffer)];
    if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset)
        return invalidData(what + ": buffer view " + std::to_string(viewIndex) + " lies outside buffer " +
                           std::to_string(view.buffer) + " (" + std::to_string(buffer.data.size()) + " bytes)");
    const size_t stride = view.byteStride ? view.byteStride : elementSize;
    if (stride < elementSize)
        return invalidData(what + ": byte stride " + std::to_string(stride) + " is below the element size");
    if (count > 0) {
        const size_t limit = view.byteLength;
        // byteOffset + stride * (count - 1) + elementSize <= limit, without overflow
        if (byteOffset > limit || elementSize > limit - byteOffset ||
            (count - 1) > (limit - byteOffset - elementSize) / stride)
            return invalidData(what + ": " + std::to_string(count) + " elements point outside buffer " +
                               std::to_string(view.buffer) + " (buffer view " + std::to_string(viewIndex) + ")");
    }
    return ViewSpan{buffer.data.data() + view.byteOffset + byteOffset, stride};
}

/// Reads `count` elements of `comps` components from a located span.
void readSpan(const ViewSpan& span, size_t count, int compType, int comps, bool normalized, double* out) {
    const size_t cs = static_cast<size_t>(componentSize(compType));
    for (size_t i = 0; i < count; ++i)
        for (int c = 0; c < comps; ++c)
            out[i * static_cast<size_t>(comps) + static_cast<size_t>(c)] =
                readComponent(span.first + i * span.stride + static_cast<size_t>(c) * cs, compType, normalized);
}

uint64_t bufferBytes(const tinygltf::Model& model) {
    uint64_t total = 0;
    for (const tinygltf::Buffer& b : model.buffers) total += b.data.size();
    return total;
}

const char* componentName(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
        case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
        case TINYGLTF_COMPONENT_TYPE_INT: return "INT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
        case TINYGLTF_COMPONENT_TYPE_DOUBLE: return "DOUBLE";
        default: return "an unknown component type";
    }
}

/// Where an accessor's elements lie, every count checked against its bytes.
struct LocatedAccessor {
    const tinygltf::Accessor* accessor = nullptr;
    int components = 0;
    size_t elementSize = 0;
    std::optional<ViewSpan> dense;  ///< none: all zeros before the sparse values
    size_t sparseCount = 0;
    std::optional<ViewSpan> sparseIndices, sparseValues;
};

Result<LocatedAccessor> locateAccessor(const tinygltf::Model& model, int index, const std::string& what) {
    if (index < 0 || static_cast<size_t>(index) >= model.accessors.size()) return invalidData(what + " does not exist");
    LocatedAccessor l;
    l.accessor = &model.accessors[static_cast<size_t>(index)];
    const tinygltf::Accessor& acc = *l.accessor;
    l.components = componentCount(acc.type);
    l.elementSize = static_cast<size_t>(componentSize(acc.componentType)) * static_cast<size_t>(l.components);
    if (l.elementSize == 0) return invalidData(what + ": unknown type or component type");
    if (acc.count > (size_t{1} << 32))
        return invalidData(what + ": count " + std::to_string(acc.count) + " is too large");
    // Every count is checked against the bytes backing it before anything is allocated.
    if (acc.bufferView >= 0) {
        OCTEX_ASSIGN_OR_RETURN(l.dense, locate(model, acc.bufferView, acc.byteOffset, acc.count, l.elementSize, what));
    } else if (acc.count > bufferBytes(model) / l.elementSize) {
        return invalidData(what + ": " + std::to_string(acc.count) + " elements without a buffer view exceed the " +
                           std::to_string(bufferBytes(model)) + " bytes of the file's buffers");
    }
    if (acc.sparse.isSparse) {
        l.sparseCount = static_cast<size_t>(std::max(acc.sparse.count, 0));
        if (l.sparseCount > acc.count)
            return invalidData(what + ": " + std::to_string(l.sparseCount) + " sparse elements exceed its count " +
                               std::to_string(acc.count));
        const size_t indexSize = static_cast<size_t>(componentSize(acc.sparse.indices.componentType));
        if (indexSize == 0) return invalidData(what + " sparse indices: unknown component type");
        OCTEX_ASSIGN_OR_RETURN(l.sparseIndices, locate(model, acc.sparse.indices.bufferView,
                                                       static_cast<size_t>(std::max(acc.sparse.indices.byteOffset, 0)),
                                                       l.sparseCount, indexSize, what + " sparse indices"));
        OCTEX_ASSIGN_OR_RETURN(l.sparseValues, locate(model, acc.sparse.values.bufferView,
                                                      static_cast<size_t>(std::max(acc.sparse.values.byteOffset, 0)),
                                                      l.sparseCount, l.elementSize, what + " sparse values"));
    }
    return l;
}

/// The elements the sparse values replace, each checked to be one of the accessor's.
Result<std::vector<size_t>> sparseTargets(const LocatedAccessor& l, const std::string& what) {
    std::vector<double> idx(l.sparseCount);
    readSpan(*l.sparseIndices, l.sparseCount, l.accessor->sparse.indices.componentType, 1, false, idx.data());
    std::vector<size_t> targets(l.sparseCount);
    for (size_t i = 0; i < l.sparseCount; ++i) {
        if (!(idx[i] >= 0 && idx[i] < static_cast<double>(l.accessor->count)))
            return invalidData(what + ": sparse index " + std::to_string(idx[i]) + " out of range");
        targets[i] = static_cast<size_t>(idx[i]);
    }
    return targets;
}

}  // namespace

double storedComponent(const unsigned char* p, int componentType) { return readComponent(p, componentType, false); }

Result<Values> readAccessor(const tinygltf::Model& model, int index, const std::string& context) {
    const std::string what = context + "accessor " + std::to_string(index);
    OCTEX_ASSIGN_OR_RETURN(const LocatedAccessor l, locateAccessor(model, index, what));
    const tinygltf::Accessor& acc = *l.accessor;
    const int comps = l.components;
    Values v;
    v.count = acc.count;
    v.components = comps;
    v.data.assign(acc.count * static_cast<size_t>(comps), 0.0);
    if (l.dense) readSpan(*l.dense, acc.count, acc.componentType, comps, acc.normalized, v.data.data());
    if (acc.sparse.isSparse) {
        OCTEX_ASSIGN_OR_RETURN(const std::vector<size_t> targets, sparseTargets(l, what));
        std::vector<double> vals(l.sparseCount * static_cast<size_t>(comps));
        readSpan(*l.sparseValues, l.sparseCount, acc.componentType, comps, acc.normalized, vals.data());
        for (size_t i = 0; i < l.sparseCount; ++i)
            for (int c = 0; c < comps; ++c)
                v.data[targets[i] * static_cast<size_t>(comps) + static_cast<size_t>(c)] =
                    vals[i * static_cast<size_t>(comps) + static_cast<size_t>(c)];
    }
    return v;
}

Result<Elements> readAccessorElements(const tinygltf::Model& model, int index, const std::string& context) {
    const std::string what = context + "accessor " + std::to_string(index);
    OCTEX_ASSIGN_OR_RETURN(const LocatedAccessor l, locateAccessor(model, index, what));
    const tinygltf::Accessor& acc = *l.accessor;
    Elements e;
    e.count = acc.count;
    e.elementSize = l.elementSize;
    e.bytes.assign(acc.count * l.elementSize, 0);
    if (l.dense)
        for (size_t i = 0; i < acc.count; ++i)
            std::copy_n(l.dense->first + i * l.dense->stride, l.elementSize, e.bytes.data() + i * l.elementSize);
    if (acc.sparse.isSparse) {
        OCTEX_ASSIGN_OR_RETURN(const std::vector<size_t> targets, sparseTargets(l, what));
        for (size_t i = 0; i < l.sparseCount; ++i)
            std::copy_n(l.sparseValues->first + i * l.sparseValues->stride, l.elementSize,
                        e.bytes.data() + targets[i] * l.elementSize);
    }
    return e;
}

Status checkAttributeFormat(const tinygltf::Model& model, int index, const std::string& semantic, bool meshQuantization,
                            const std::string& context) {
    if (index < 0 || static_cast<size_t>(index) >= model.accessors.size())
        return invalidData(context + semantic + ": accessor " + std::to_string(index) + " does not exist");
    const tinygltf::Accessor& acc = model.accessors[static_cast<size_t>(index)];
    const int ct = acc.componentType;
    const bool n = acc.normalized;
    constexpr int kByte = TINYGLTF_COMPONENT_TYPE_BYTE, kUByte = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                  kShort = TINYGLTF_COMPONENT_TYPE_SHORT, kUShort = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                  kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;
    const bool integer = ct == kByte || ct == kUByte || ct == kShort || ct == kUShort;
    int type = 0;
    bool ok = false;
    const char* allowed = "";
    if (semantic == "POSITION") {
        type = TINYGLTF_TYPE_VEC3;
        ok = ct == kFloat || (meshQuantization && integer);
        allowed = meshQuantization ? "FLOAT, or (KHR_mesh_quantization) BYTE, UNSIGNED_BYTE, SHORT, UNSIGNED_SHORT"
                                   : "FLOAT (integer types need KHR_mesh_quantization, which the file does not use)";
    } else if (semantic == "NORMAL") {
        type = TINYGLTF_TYPE_VEC3;
        ok = ct == kFloat || (meshQuantization && n && (ct == kByte || ct == kShort));
        allowed = meshQuantization ? "FLOAT, or (KHR_mesh_quantization) normalized BYTE or SHORT"
                                   : "FLOAT (integer types need KHR_mesh_quantization, which the file does not use)";
    } else if (semantic == "TANGENT") {
        type = TINYGLTF_TYPE_VEC4;
        ok = ct == kFloat || (meshQuantization && n && (ct == kByte || ct == kShort));
        allowed = meshQuantization ? "FLOAT, or (KHR_mesh_quantization) normalized BYTE or SHORT"
                                   : "FLOAT (integer types need KHR_mesh_quantization, which the file does not use)";
    } else if (semantic.rfind("TEXCOORD_", 0) == 0) {
        type = TINYGLTF_TYPE_VEC2;
        ok = ct == kFloat || (n && (ct == kUByte || ct == kUShort)) || (meshQuantization && integer);
        allowed = meshQuantization ? "FLOAT, normalized UNSIGNED_BYTE or UNSIGNED_SHORT, or (KHR_mesh_quantization) "
                                     "BYTE, UNSIGNED_BYTE, SHORT, UNSIGNED_SHORT"
                                   : "FLOAT, normalized UNSIGNED_BYTE or normalized UNSIGNED_SHORT";
    } else if (semantic == "JOINTS_0") {
        type = TINYGLTF_TYPE_VEC4;
        ok = !n && (ct == kUByte || ct == kUShort);
        allowed = "UNSIGNED_BYTE or UNSIGNED_SHORT";
    } else if (semantic == "WEIGHTS_0") {
        type = TINYGLTF_TYPE_VEC4;
        ok = ct == kFloat || (n && (ct == kUByte || ct == kUShort));
        allowed = "FLOAT, normalized UNSIGNED_BYTE or normalized UNSIGNED_SHORT";
    } else {
        return Status::ok();
    }
    const char* typeName = type == TINYGLTF_TYPE_VEC2 ? "VEC2" : type == TINYGLTF_TYPE_VEC3 ? "VEC3" : "VEC4";
    if (acc.type != type)
        return invalidData(context + semantic + ": accessor " + std::to_string(index) + " is not " + typeName);
    if (!ok)
        return invalidData(context + semantic + ": accessor " + std::to_string(index) + " is " +
                           (n ? "normalized " : "") + componentName(ct) + ", not " + allowed);
    return Status::ok();
}

}  // namespace octex::gltf_detail
