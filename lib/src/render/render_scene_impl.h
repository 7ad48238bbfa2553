// RenderScene's state, shared by the renderer (render.cpp) and the visibility
// queries (visibility.cpp).
#pragma once

#include <embree3/rtcore.h>

#include <cstdint>
#include <limits>
#include <vector>

#include "octex/render.h"

namespace octex {

struct RenderScene::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::vector<RenderMesh> meshes;
    Aabb bounds;
    uint64_t triangles = 0;

    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

/// The first hit of `ray` in `scene` (hit.geomID RTC_INVALID_GEOMETRY_ID:
/// none), traced in float from distance 0.
inline RTCRayHit traceRay(RTCScene scene, RTCIntersectContext& context, const Ray& ray) {
    RTCRayHit rh{};
    rh.ray.org_x = float(ray.origin[0]);
    rh.ray.org_y = float(ray.origin[1]);
    rh.ray.org_z = float(ray.origin[2]);
    rh.ray.dir_x = float(ray.direction[0]);
    rh.ray.dir_y = float(ray.direction[1]);
    rh.ray.dir_z = float(ray.direction[2]);
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = ~0u;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &context, &rh);
    return rh;
}

}  // namespace octex
