// oct-render: a glTF model rendered with its octree texture (or, with --uv, its
// own 2D maps) from a camera, to PNG (8-bit sRGB) or EXR (half, linear); alpha
// is coverage. Rest pose unless --frame poses it through its animations.
// --filter mip (the default) minifies over each sample's footprint (render.h),
// --filter point looks up the hit's point.
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "octex/camera_file.h"
#include "octex/gltf_read.h"
#include "octex/image_io.h"
#include "octex/render.h"
#include "octex/texture_file.h"
#include "octex/uv_shader.h"
#include "octex_cli/command.h"
#include "octex_cli/json_report.h"
#include "octex_cli/number_check.h"
#include "octex_cli/texture_input.h"

namespace {

/// "1024x768" -> width, height.
octex::Status parseSize(const std::string& text, int& width, int& height) {
    unsigned w = 0, h = 0;
    char rest = 0;
    if (std::sscanf(text.c_str(), "%ux%u%c", &w, &h, &rest) != 2 || w < 1 || h < 1 || w > 32768 || h > 32768)
        return octex::cli::usageError("--size " + text + ": expected WxH, each 1..32768");
    width = int(w);
    height = int(h);
    return octex::Status::ok();
}

/// OUT.png -> OUT.0003.png for frame 3 of a turntable.
std::string framePath(const std::string& path, int frame) {
    const size_t dot = path.find_last_of('.');
    char number[16];
    std::snprintf(number, sizeof number, ".%04d", frame);
    return dot == std::string::npos ? path + number : path.substr(0, dot) + number + path.substr(dot);
}

/// The scene's primitives as render meshes: rest positions for the look-ups,
/// posed ones (when the scene was posed) for the rays.
std::vector<octex::RenderMesh> renderMeshes(const octex::GltfScene& scene) {
    std::vector<octex::RenderMesh> meshes;
    for (const octex::GltfPrimitive& p : scene.primitives) {
        octex::RenderMesh m;
        m.rest = p.mesh.positions;
        m.posed = p.posedPositions.empty() ? p.mesh.positions : p.posedPositions;
        m.triangles = p.mesh.triangles;
        meshes.push_back(std::move(m));
    }
    return meshes;
}

/// The share of the model's vertices whose rest position lies outside the texture's root cube.
double shareOutside(const octex::GltfScene& scene, const octex::TextureInfo& info) {
    uint64_t outside = 0, total = 0;
    for (const octex::GltfPrimitive& p : scene.primitives)
        for (const auto& v : p.mesh.positions) {
            ++total;
            outside += !info.root.cellAt({v[0], v[1], v[2]}, 0).has_value();
        }
    return total ? double(outside) / double(total) : 0.0;
}

/// The glTF camera named `which` (its name, or its index as a number).
octex::Result<octex::Camera> gltfCamera(const octex::GltfScene& scene, const std::string& which, int width, int height,
                                        bool sizeGiven) {
    const octex::GltfCamera* found = nullptr;
    for (const octex::GltfCamera& c : scene.cameras)
        if (c.name == which || std::to_string(c.index) == which) found = &c;
    if (!found) {
        std::string names;
        for (const octex::GltfCamera& c : scene.cameras)
            names +=
                (names.empty() ? "" : ", ") + std::to_string(c.index) + (c.name.empty() ? "" : " '" + c.name + "'");
        return octex::invalidData(scene.path + ": no camera '" + which + "' (the model has " +
                                  (names.empty() ? "none" : names) + ")");
    }
    octex::Camera camera;
    camera.position = found->position;
    for (int a = 0; a < 3; ++a) camera.target[size_t(a)] = found->position[size_t(a)] + found->forward[size_t(a)];
    camera.up = found->up;
    camera.width = width;
    camera.height = height;
    if (found->perspective) {
        camera.yfovDeg = found->yfov * (180.0 / 3.14159265358979323846);
        // The camera's own aspect ratio sets the height unless --size gave both.
        if (!sizeGiven && found->aspectRatio > 0.0)
            camera.height = std::max(1, int(std::lround(double(width) / found->aspectRatio)));
    } else {
        camera.orthoHeight = 2.0 * found->ymag;
    }
    return camera;
}

}  // namespace

int main(int argc, char** argv) {
    octex::cli::Command cmd("oct-render", "Render a glTF model with its octree texture, or with --uv its own 2D maps");
    cmd.setFormats({octex::TextureFormat::Oct, octex::TextureFormat::Octr});
    cmd.addThreads();
    cmd.addJson();
    std::string model, texture, output, cameraPath, cameraOut, viewName = "iso", size, shadingName = "unlit",
                                                               filterName = "mip";
    bool uv = false;
    int spp = 16, turntable = 0;
    double frame = 0.0;
    octex::cli::TextureInputOptions textureInput;
    textureInput.cacheMb = 1024;
    CLI::App& app = cmd.app();
    app.add_option("MODEL", model, "glTF model (.gltf or .glb)")->required();
    CLI::Option* texOpt =
        app.add_option("--texture", texture, "octree texture (.oct or .octr, '-' = stdin) looked up at the rest pose");
    CLI::Option* uvOpt = app.add_flag("--uv", uv, "shade with the model's own baseColor maps through its UVs instead");
    texOpt->excludes(uvOpt);
    app.add_option("-o,--output", output, "image to write: .png (8-bit sRGB) or .exr (half, linear)")
        ->required()
        ->check(CLI::Validator(
            [](std::string& name) {
                if (name.empty()) return std::string("an output path is empty");
                return octex::isRenderImageName(name) ? std::string() : name + ": not a .png or .exr name";
            },
            "FILE.png|FILE.exr"));
    std::string gltfCameraName;
    CLI::Option* camOpt = app.add_option("--camera", cameraPath, "camera JSON (formats/camera/SPEC.md)");
    CLI::Option* gltfCamOpt =
        app.add_option("--gltf-camera", gltfCameraName, "one of the model's own cameras, by name or index")
            ->excludes(camOpt);
    app.add_option("--view", viewName, "automatic framing: front, back, left, right, top, bottom, iso")
        ->check(CLI::Validator(
            [](std::string& name) {
                const octex::Result<octex::View> view = octex::parseView(name);
                return view ? std::string() : view.status().message();
            },
            "VIEW"))
        ->excludes(camOpt)
        ->excludes(gltfCamOpt)
        ->capture_default_str();
    app.add_option("--turntable", turntable, "write N frames around the model (OUT.0000.png ...)")
        ->check(CLI::Range(1, 10000));
    app.add_option("--size", size, "image size WxH (overrides the camera's; default 1024x1024)");
    app.add_option("--spp", spp, "stratified samples per pixel")->check(CLI::Range(1, 1024))->capture_default_str();
    CLI::Option* filterOpt =
        app.add_option("--filter", filterName,
                       "texture look-up: mip (averaged over each sample's footprint, read from the mip values; a .oct "
                       "gets them computed in memory), or point (the Smooth look-up at the hit)")
            ->capture_default_str();
    app.add_option("--shading", shadingName, "unlit, or lambert (a light at the camera)")
        ->check(CLI::IsMember({"unlit", "lambert"}))
        ->capture_default_str();
    CLI::Option* frameOpt =
        app.add_option("--frame", frame, "pose the model at this time of its animations, in seconds")
            ->check(octex::cli::finiteNumber());
    app.add_option("--camera-out", cameraOut, "save the camera used as JSON (the first frame's with --turntable)");
    textureInput.addCacheOption(app);
    textureInput.addMaxMemoryOption(app);

    bool allowOutsidePaths = false;
    app.add_flag("--allow-outside-paths", allowOutsidePaths,
                 "read buffers and maps the model names outside its folder (absolute or ../ URIs; refused by default)");

    return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
        if (texture.empty() && !uv) return octex::cli::usageError("give --texture TEX or --uv");
        if (filterName != "mip" && filterName != "point")
            return octex::cli::usageError("--filter " + filterName + ": expected mip or point");
        if (uv && filterOpt->count())
            return octex::cli::usageError("--filter applies to --texture (--uv filters through OpenImageIO)");
        const octex::OctreeShaderFilter filter =
            filterName == "point" ? octex::OctreeShaderFilter::Point : octex::OctreeShaderFilter::Mip;
        OCTEX_ASSIGN_OR_RETURN(const octex::View view, octex::parseView(viewName));  // checked by --view
        int width = 1024, height = 1024;
        if (!size.empty()) OCTEX_RETURN_IF_ERROR(parseSize(size, width, height));

        octex::GltfLoadOptions loadOptions;
        if (frameOpt->count()) loadOptions.poseSeconds = frame;
        loadOptions.allowOutsidePaths = allowOutsidePaths;
        OCTEX_ASSIGN_OR_RETURN(octex::GltfScene scene, octex::loadGltfScene(model, loadOptions));
        for (const std::string& file : scene.files) ctx.noteInput(file);  // the model, its buffers and maps
        if (frameOpt->count() && scene.poseClamped)
            ctx.warn(model + ": --frame " + std::to_string(frame) + " s is outside the animation (0.." +
                     std::to_string(scene.animationSeconds) + " s): clamped");
        if (scene.triangleCount() == 0) return octex::invalidData(model + ": the model has no triangles");

        std::unique_ptr<octex::TextureFile> access;
        std::unique_ptr<octex::SurfaceShader> shader;
        if (uv) {
            OCTEX_ASSIGN_OR_RETURN(shader, octex::makeUvShader(scene));
        } else {
            octex::TextureOpenOptions open = textureInput.openOptions();
            open.minify = filter == octex::OctreeShaderFilter::Mip;
            OCTEX_ASSIGN_OR_RETURN(access, octex::cli::openTexture(ctx, texture, open));
            OCTEX_RETURN_IF_ERROR(octex::cli::moveIntoTextureSpace(*access, texture, scene, model));
        }
        auto built = octex::RenderScene::build(renderMeshes(scene));
        if (!built) return built.status().withContext(model);
        const octex::RenderScene renderScene = std::move(built).value();
        if (access) {
            const double outside = shareOutside(scene, access->info());
            if (outside > 0.0)
                ctx.warn(texture + ": " + std::to_string(outside * 100.0) +
                         "% of the model's vertices lie outside the texture's root cube (a texture of another model?)");
            shader = octex::makeOctreeShader(*access, filter);
        }

        octex::Camera camera;
        if (!cameraPath.empty()) {
            ctx.noteInput(cameraPath);
            OCTEX_ASSIGN_OR_RETURN(camera, octex::readCamera(cameraPath));
            if (!size.empty()) camera.width = width, camera.height = height;
        } else if (!gltfCameraName.empty()) {
            OCTEX_ASSIGN_OR_RETURN(camera, gltfCamera(scene, gltfCameraName, width, height, !size.empty()));
        } else {
            camera = octex::frameView(renderScene.bounds(), view, width, height);
        }
        if (const octex::Status valid = camera.validate(); !valid)  // from a file or the model: its data
            return octex::invalidData("camera: " + valid.message());
        const octex::Aabb& box = renderScene.bounds();
        bool inside = true;
        for (int a = 0; a < 3; ++a)
            inside = inside && camera.position[size_t(a)] > box.min[size_t(a)] &&
                     camera.position[size_t(a)] < box.max[size_t(a)];
        if (inside) ctx.warn("the camera is inside the model's bounding box: the view may show only its inside");
        const std::vector<octex::Camera> cameras = turntable > 0
                                                       ? octex::turntable(camera, renderScene.bounds(), turntable)
                                                       : std::vector<octex::Camera>{camera};
        for (const octex::Camera& c : cameras)  // float rays must reach the model from every frame
            if (const octex::Status traceable = renderScene.checkCamera(c); !traceable)
                return octex::invalidData((cameraPath.empty() ? "camera" : cameraPath) + ": " + traceable.message());

        octex::RenderOptions options;
        options.samplesPerPixel = spp;
        options.shading = shadingName == "lambert" ? octex::Shading::Lambert : octex::Shading::Unlit;
        // The run's outputs, committed together at the end: a failure leaves none
        // of them. The camera file and the first frame are opened before any
        // rendering (a missing folder fails at once); every frame is closed as
        // soon as it is written (a long turntable holds no open files).
        std::vector<std::unique_ptr<octex::cli::AtomicOutput>> outputs;
        if (!cameraOut.empty()) {
            OCTEX_ASSIGN_OR_RETURN(auto out, ctx.openOutput(cameraOut, false));
            const std::string text = octex::cameraJson(cameras.front());
            OCTEX_RETURN_IF_ERROR(out->write(text.data(), text.size()));
            OCTEX_RETURN_IF_ERROR(out->finish());
            outputs.push_back(std::move(out));
        }
        auto frameOutput = [&](size_t f) {
            return ctx.openOutput(turntable > 0 ? framePath(output, int(f)) : output, true);
        };
        OCTEX_ASSIGN_OR_RETURN(auto firstFrame, frameOutput(0));
        octex::cli::Report frames = octex::cli::Report::array();
        octex::RenderStats total;
        for (size_t f = 0; f < cameras.size(); ++f) {
            std::unique_ptr<octex::cli::AtomicOutput> out;
            if (f == 0) {
                out = std::move(firstFrame);
            } else {
                OCTEX_ASSIGN_OR_RETURN(out, frameOutput(f));
            }
            const std::string path = out->name();
            octex::RenderStats stats;
            OCTEX_ASSIGN_OR_RETURN(const std::vector<float> image,
                                   renderScene.render(cameras[f], *shader, options, &stats));
            if (stats.hits == 0)
                ctx.warn(path + ": the camera sees none of the model (inside it, or looking away): the image is empty");
            if (stats.noColour > 0)
                ctx.warn(path + ": " + std::to_string(100.0 * double(stats.noColour) / double(stats.hits)) +
                         "% of the visible surface has no colour in the texture (shown magenta)");
            OCTEX_ASSIGN_OR_RETURN(const std::vector<uint8_t> encoded,
                                   octex::encodeRenderImage(path, cameras[f].width, cameras[f].height, image));
            OCTEX_RETURN_IF_ERROR(out->write(encoded.data(), encoded.size()));
            OCTEX_RETURN_IF_ERROR(out->finish());
            outputs.push_back(std::move(out));
            frames.push_back({{"image", path},
                              {"rays", stats.samples},
                              {"hits", stats.hits},
                              {"no_colour", stats.noColour},
                              {"seconds", stats.seconds},
                              {"rays_per_second", stats.seconds > 0 ? double(stats.samples) / stats.seconds : 0.0}});
            total.samples += stats.samples;
            total.seconds += stats.seconds;
        }
        std::vector<octex::cli::AtomicOutput*> set;
        for (const auto& out : outputs) set.push_back(out.get());
        OCTEX_RETURN_IF_ERROR(octex::cli::commitAll(set));

        octex::cli::Report report;
        report["model"] = model;
        report["shading_source"] = uv ? "uv" : "texture";
        if (!uv) {
            report["texture"] = texture;
            report["filter"] = octex::toString(filter);
            if (access) octex::cli::reportMinification(*access, report);
        }
        report["width"] = cameras.front().width;
        report["height"] = cameras.front().height;
        report["spp"] = spp;
        report["triangles"] = renderScene.triangleCount();
        if (frameOpt->count()) report["frame_seconds"] = frame;
        report["frames"] = frames;
        report["rays_per_second"] = total.seconds > 0 ? double(total.samples) / total.seconds : 0.0;
        if (ctx.json() || ctx.verbosity() == octex::cli::Verbosity::Verbose) octex::cli::printReport(ctx, report);
        return octex::Status::ok();
    });
}
