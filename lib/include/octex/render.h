// A small ray tracer for looking at textured models (DESIGN.md §12, oct-render).
//
// The scene is triangle meshes twice over: the posed positions rays hit and
// the rest positions (texture space) a hit is looked up at, vertex for vertex,
// so a texture stays on a deforming model (paper §3.3). Rays are traced with
// Embree 3. Each pixel takes `samplesPerPixel` stratified samples (a jittered
// grid of ceil(sqrt(n))² strata, the first n of them in scanline order; the
// jitter is a hash of the pixel and the sample, so the image does not depend
// on the number of threads). Pixels are shaded in 16×16 tiles, one shading
// context per tile, so consecutive look-ups are neighbours on the surface and
// an octree Sampler's neighbourhood cache works.
//
// The image is premultiplied linear RGBA, rows top to bottom: alpha is the
// share of samples that hit the model (coverage), colour the average of the
// hits' shaded colours times that share.
//
// Footprints (paper §3.5, DESIGN.md §4). Every hit carries the width, in
// texture (rest) space, of the piece of surface its sample stands for, from
// the cone of its pixel (no ray differentials are traced):
//  - the pixel's width on the surface across the ray: t · 2·tan(yfov/2) /
//    height for a perspective camera (t the distance along the ray),
//    ortho_height / height for an orthographic one;
//  - divided by the strata per axis, ceil(sqrt(samplesPerPixel)): each sample
//    covers 1/strata of the pixel each way;
//  - divided by max(|cos θ|, kMinFootprintCosine), θ the angle between the ray
//    and the surface normal: the footprint stretches along the surface as the
//    view grazes it (its long axis; the floor bounds the blur at silhouettes);
//  - times sqrt(rest area / posed area) of the hit triangle: from posed to
//    texture space (1 where the posed triangle has no area).
// makeOctreeShader(texture, OctreeShaderFilter::Mip) looks up with it.
//
// Shading (Shading). Unlit shows the shader's colour. Lambert multiplies it
// by the cosine of a light at the camera, max(0, n · (−d)), d the ray's unit
// direction and n the hit's shading normal:
//  - without RenderOptions::normals, the posed triangle's geometric normal
//    facing the ray (then |n · d|, bit for bit as before normal sources);
//  - with a NormalShader, the texture-space (rest) normal it gives, carried to
//    the posed frame by the hit triangle's deformation (posedShadingNormal):
//    A is the linear map taking the rest triangle's edges p1 − p0, p2 − p0 and
//    unit normal to the posed triangle's, and normals go through A^−T,
//    renormalised, so skinning turns them with the surface (A is the identity
//    where rest and posed triangles are the same). The result is faced to the
//    side of the geometric normal that faces the ray, so a two-sided surface
//    seen from behind is lit as from the front. Where the source has no
//    normal, or either triangle has no area (A is singular), the geometric
//    normal is used.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "octex/camera.h"
#include "octex/lookup.h"
#include "octex/mesh.h"
#include "octex/status.h"

namespace octex {

/// One triangle mesh of the scene.
struct RenderMesh {
    std::vector<std::array<float, 3>> posed;  ///< what rays hit, one per vertex
    std::vector<std::array<float, 3>> rest;   ///< texture space, one per vertex (same order)
    std::vector<std::array<uint32_t, 3>> triangles;
};

/// What a ray hit.
struct SurfaceHit {
    uint32_t mesh = 0, triangle = 0;
    float u = 0, v = 0;                ///< barycentrics: p = (1 - u - v) p0 + u p1 + v p2
    std::array<double, 3> rest{};      ///< the hit's rest (texture-space) position
    std::array<float, 3> normal{};     ///< unit geometric normal of the posed triangle, facing the ray
    std::array<float, 3> direction{};  ///< the ray's unit direction
    /// The texture-space width of the sample's footprint (see Footprints at
    /// the top of this file); >= 0 (0 where it is not a number: a rest position
    /// that is not finite).
    double footprint = 0.0;
};

/// What the ray through a pixel's centre hits first (RenderScene::firstHits).
struct PixelHit {
    static constexpr uint32_t kNone = 0xffffffffu;
    uint32_t mesh = kNone;  ///< kNone where the ray hits nothing
    uint32_t triangle = 0;
    float depth = 0.0f;  ///< the hit's distance along the camera's forward axis (ImagePoint::depth)
};

/// The floor of |cos θ| in the footprint: at most 4× stretch at grazing angles.
inline constexpr double kMinFootprintCosine = 0.25;

/// The texture-space footprint of a hit (Footprints at the top of this file):
/// `pixelWidth` the pixel's width across the ray at the hit (posed space),
/// `strata` the strata per axis, `cosine` the cosine of the angle between the
/// ray and the normal, `restArea` and `posedArea` the hit triangle's areas.
/// The renderer sets SurfaceHit::footprint with it. NaN comes back as 0.
double footprintWidth(double pixelWidth, int strata, double cosine, double restArea, double posedArea);

/// The colour of hits for one thread: a shader makes one per tile of pixels.
class ShadingContext {
public:
    virtual ~ShadingContext() = default;
    /// The linear RGB colour at the hit. Returns false when the surface there
    /// has no colour (then the renderer shows kNoColour and counts it); an
    /// error Status ends the render.
    virtual Result<bool> shade(const SurfaceHit& hit, float* rgb) = 0;
};

/// Makes shading contexts; shared by all threads.
class SurfaceShader {
public:
    virtual ~SurfaceShader() = default;
    virtual std::unique_ptr<ShadingContext> newContext() const = 0;
};

/// The shading normals of hits for one thread: a normal shader makes one per tile of pixels.
class NormalContext {
public:
    virtual ~NormalContext() = default;
    /// The shading normal at the hit in texture (rest) space, unit length,
    /// either side of the surface (the renderer faces it). Returns false where
    /// the source has no normal there (then the geometric normal lights the
    /// hit); an error Status ends the render.
    virtual Result<bool> normal(const SurfaceHit& hit, std::array<double, 3>& restNormal) = 0;
};

/// Makes normal contexts; shared by all threads.
class NormalShader {
public:
    virtual ~NormalShader() = default;
    virtual std::unique_ptr<NormalContext> newContext() const = 0;
};

/// A rest (texture-space) normal carried into the posed frame by the
/// deformation of its triangle (Shading at the top of this file): A^−T
/// `restNormal`, renormalised, for the A taking the rest triangle's edges and
/// unit normal to the posed one's. Nothing where either triangle has no area
/// (to rounding) or the result is not a finite non-zero vector. Not faced:
/// its side is the rest normal's as the deformation carries it.
std::optional<std::array<double, 3>> posedShadingNormal(const std::array<std::array<double, 3>, 3>& restTriangle,
                                                        const std::array<std::array<double, 3>, 3>& posedTriangle,
                                                        const std::array<double, 3>& restNormal);

/// How hits are lit (Shading at the top of this file).
enum class Shading : uint8_t {
    Unlit = 0,    ///< the surface colour as it is
    Lambert = 1,  ///< times max(0, n · (−d)): a light at the camera, so nothing is in shadow
};

/// The colour shown where the surface has no colour: magenta, linear.
inline constexpr std::array<float, 3> kNoColour{{1.0f, 0.0f, 1.0f}};

struct RenderOptions {
    int samplesPerPixel = 16;  ///< 1..1024
    Shading shading = Shading::Unlit;
    /// Lambert's shading normals (nullptr: the geometric normal); it must
    /// outlive the render. Unlit ignores it (and makes no contexts of it).
    const NormalShader* normals = nullptr;
};

struct RenderStats {
    uint64_t samples = 0;   ///< primary rays traced
    uint64_t hits = 0;      ///< rays that hit the model
    uint64_t noColour = 0;  ///< hits the shader had no colour for
    /// Lambert hits lit with RenderOptions::normals' normal (the others, the
    /// geometric normal); 0 without a normal shader or for Unlit.
    uint64_t shadingNormals = 0;
    double seconds = 0.0;  ///< tracing and shading
};

/// The meshes in an Embree scene, ready to be rendered from any camera.
/// Thread-safe for render() calls once built.
class RenderScene {
public:
    /// InvalidArgument when a mesh's rest and posed vertex counts differ, an
    /// index is out of range, or there are no triangles at all; InvalidData
    /// (naming the mesh and the vertex) when a posed position is not finite or
    /// lies beyond kMaxRenderCoordinate on an axis (float rays cannot trace it);
    /// Internal when Embree fails.
    static Result<RenderScene> build(std::vector<RenderMesh> meshes);
    RenderScene(RenderScene&&) noexcept;
    RenderScene& operator=(RenderScene&&) noexcept;
    ~RenderScene();

    /// The posed positions' bounding box.
    const Aabb& bounds() const;
    uint64_t triangleCount() const;
    /// The meshes the scene was built from.
    const std::vector<RenderMesh>& meshes() const;

    /// InvalidArgument unless the camera is valid (Camera::validate) and float
    /// rays from it can resolve the scene: the spacing of floats at its ray
    /// origins (rayOriginExtent() × FLT_EPSILON) must not exceed the size of
    /// the scene (its bounds' diagonal), or the rays would start anywhere
    /// within a model's size of where the camera says. A scene of size 0 takes
    /// any valid camera.
    Status checkCamera(const Camera& camera) const;

    /// Renders the image (camera.width × camera.height, 4 floats per pixel).
    /// The same scene, camera, shader and options give the same image, whatever
    /// the number of threads. InvalidArgument for a camera checkCamera()
    /// refuses, or bad options.
    Result<std::vector<float>> render(const Camera& camera, const SurfaceShader& shader, const RenderOptions& options,
                                      RenderStats* stats = nullptr) const;

    /// Visibility, as painting asks it (paint_projection.h). The first hit of
    /// the ray through the centre of every pixel (primaryRay(camera, i + ½,
    /// j + ½)), rows top to bottom; independent of the thread count.
    /// InvalidArgument for a camera checkCamera() refuses.
    Result<std::vector<PixelHit>> firstHits(const Camera& camera) const;

    /// Whether the camera sees the posed point `p` of triangle `triangle` of
    /// mesh `mesh` (indices in range): the ray through `at` (its image point,
    /// projectPoint()) hits nothing before reaching p, except that triangle.
    /// "Before" allows for the rounding of float rays: a hit within 1e-4 of
    /// the distance to p, plus 1e-6 of the scene's size, does not hide it.
    /// Precondition: checkCamera() is ok for the frame's camera. Thread-safe.
    bool sees(const CameraFrame& frame, const ImagePoint& at, const std::array<double, 3>& p, uint32_t mesh,
              uint32_t triangle) const;

private:
    struct Impl;
    explicit RenderScene(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> m_impl;
};

/// How makeOctreeShader() looks a hit up.
enum class OctreeShaderFilter : uint8_t {
    Point = 0,  ///< Sampler::sample(rest, Filter::Smooth): the point look-up
    Mip = 1,    ///< Sampler::sample(rest, hit.footprint, Filter::Smooth): minified (lookup.h)
};

/// "point", "mip".
const char* toString(OctreeShaderFilter f);

/// Shades hits with an octree texture's Smooth look-up at their rest position
/// (one Sampler per context), a point look-up or one filtered over the hit's
/// footprint. Colour channels: RGB as stored (decoded to linear), a one- or
/// two-channel texture as grey; alpha is not applied. For Mip the texture
/// should have mip values (an OctreeAccess of a tree without them minifies
/// nowhere: the image is then the point look-up's).
std::unique_ptr<SurfaceShader> makeOctreeShader(const TextureAccess& texture,
                                                OctreeShaderFilter filter = OctreeShaderFilter::Point);

/// Shading normals from a normal texture (normal_map.h: three channels of
/// biased texture-space unit normals; the "normal" metadata member says a
/// file is one, formats/oct/SPEC.md §4.4): the same Smooth look-up as
/// makeOctreeShader's with `filter` (one Sampler per context), unbiasNormal()
/// of its first three channels. No normal where the texture has no colour or
/// the filtered vector is (nearly) zero. InvalidArgument for a texture of
/// fewer than three channels. The texture must outlive the shader.
Result<std::unique_ptr<NormalShader>> makeOctreeNormalShader(const TextureAccess& texture,
                                                             OctreeShaderFilter filter = OctreeShaderFilter::Point);

}  // namespace octex
