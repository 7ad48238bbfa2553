// RenderScene's visibility queries: first hits through pixel centres, and
// whether the camera sees a point of the surface.
#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "octex/render.h"
#include "octex/vec3.h"
#include "render_scene_impl.h"

namespace octex {

const std::vector<RenderMesh>& RenderScene::meshes() const { return m_impl->meshes; }

Result<std::vector<PixelHit>> RenderScene::firstHits(const Camera& camera) const {
    OCTEX_RETURN_IF_ERROR(checkCamera(camera));
    std::vector<PixelHit> hits(size_t(camera.width) * size_t(camera.height));
    const RTCScene scene = m_impl->scene;
    const CameraFrame frame(camera);
    tbb::parallel_for(0, camera.height, [&](int y) {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        for (int x = 0; x < camera.width; ++x) {
            const Ray ray = frame.ray(x + 0.5, y + 0.5);
            const RTCRayHit rh = traceRay(scene, context, ray);
            if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
            const double depth = double(rh.ray.tfar) * dot(ray.direction, frame.basis().forward) +
                                 dot(sub(ray.origin, camera.position), frame.basis().forward);
            hits[size_t(y) * size_t(camera.width) + size_t(x)] = {rh.hit.geomID, rh.hit.primID, float(depth)};
        }
    });
    return hits;
}

bool RenderScene::sees(const CameraFrame& frame, const ImagePoint& at, const std::array<double, 3>& p, uint32_t mesh,
                       uint32_t triangle) const {
    const Ray ray = frame.ray(at.x, at.y);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    const RTCRayHit rh = traceRay(m_impl->scene, context, ray);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return true;  // the float ray slipped past p's triangle
    if (rh.hit.geomID == mesh && rh.hit.primID == triangle) return true;
    const double distance = dot(sub(p, ray.origin), ray.direction);
    const double slack = 1e-4 * std::abs(distance) + 1e-6 * length(m_impl->bounds.extent());
    return double(rh.ray.tfar) >= distance - slack;
}

}  // namespace octex
