#include "gltf_accessor.h"

#include "../io/little_endian.h"

#include <tiny_gltf.h>

#include <algorithm>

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

/// Reads `count` elements of a view after checking every byte is inside it.
Status readView(const tinygltf::Model& model, int viewIndex, size_t byteOffset, size_t count, int compType,
                int comps, bool normalized, const std::string& what, double* out) {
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
    const size_t elem = static_cast<size_t>(componentSize(compType)) * static_cast<size_t>(comps);
    const size_t stride = view.byteStride ? view.byteStride : elem;
    if (stride < elem) return invalidData(what + ": byte stride " + std::to_string(stride) + " is below the element size");
    if (count > 0) {
        const size_t limit = view.byteLength;
        // byteOffset + stride * (count - 1) + elem <= limit, without overflow
        if (byteOffset > limit || elem > limit - byteOffset ||
            (count - 1) > (limit - byteOffset - elem) / stride)
            return invalidData(what + " points outside buffer " + std::to_string(view.buffer) + " (buffer view " +
                               std::to_string(viewIndex) + ")");
    }
    const unsigned char* base = buffer.data.data() + view.byteOffset + byteOffset;
    const size_t cs = static_cast<size_t>(componentSize(compType));
    for (size_t i = 0; i < count; ++i)
        for (int c = 0; c < comps; ++c)
            out[i * static_cast<size_t>(comps) + static_cast<size_t>(c)] =
                readComponent(base + i * stride + static_cast<size_t>(c) * cs, compType, normalized);
    return Status::ok();
}

}  // namespace

Result<Values> readAccessor(const tinygltf::Model& model, int index, const std::string& context) {
    const std::string what = context + "accessor " + std::to_string(index);
    if (index < 0 || static_cast<size_t>(index) >= model.accessors.size())
        return invalidData(what + " does not exist");
    const tinygltf::Accessor& acc = model.accessors[static_cast<size_t>(index)];
    const int comps = componentCount(acc.type);
    if (comps == 0 || componentSize(acc.componentType) == 0)
        return invalidData(what + ": unknown type or component type");
    if (acc.count > (size_t{1} << 32)) return invalidData(what + ": count " + std::to_string(acc.count) + " is too large");
    Values v;
    v.count = acc.count;
    v.components = comps;
    v.data.assign(acc.count * static_cast<size_t>(comps), 0.0);
    if (acc.bufferView >= 0)
        OCTEX_RETURN_IF_ERROR(readView(model, acc.bufferView, acc.byteOffset, acc.count, acc.componentType, comps,
                                       acc.normalized, what, v.data.data()));
    if (acc.sparse.isSparse) {
        const size_t n = static_cast<size_t>(std::max(acc.sparse.count, 0));
        std::vector<double> idx(n), vals(n * static_cast<size_t>(comps));
        OCTEX_RETURN_IF_ERROR(readView(model, acc.sparse.indices.bufferView,
                                       static_cast<size_t>(std::max(acc.sparse.indices.byteOffset, 0)), n,
                                       acc.sparse.indices.componentType, 1, false, what + " sparse indices", idx.data()));
        OCTEX_RETURN_IF_ERROR(readView(model, acc.sparse.values.bufferView,
                                       static_cast<size_t>(std::max(acc.sparse.values.byteOffset, 0)), n,
                                       acc.componentType, comps, acc.normalized, what + " sparse values", vals.data()));
        for (size_t i = 0; i < n; ++i) {
            const double target = idx[i];
            if (!(target >= 0 && target < static_cast<double>(acc.count)))
                return invalidData(what + ": sparse index " + std::to_string(target) + " out of range");
            const size_t t = static_cast<size_t>(target);
            for (int c = 0; c < comps; ++c)
                v.data[t * static_cast<size_t>(comps) + static_cast<size_t>(c)] =
                    vals[i * static_cast<size_t>(comps) + static_cast<size_t>(c)];
        }
    }
    return v;
}

}  // namespace octex::gltf_detail
