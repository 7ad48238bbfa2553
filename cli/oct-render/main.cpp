// oct-render: a glTF model rendered with its octree texture (or, with --uv, its
// own 2D maps) from a camera, to PNG (8-bit sRGB) or EXR (half, linear); alpha
// is coverage. Rest pose unless --frame poses it through its animations.
// --filter mip (the default) minifies over each sample's footprint (render.h),
// --filter point looks up the hit's point. --shading lambert lights it from the
// camera, with the shading normals of a normal texture (--texture normal=FILE)
// or, with --uv, of the model's own normal maps.
#include <algorithm>
#include <cctype>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "octex/camera_file.h"
#include "octex/gltf_bake.h"
#include "octex/gltf_read.h"
#include "octex/image_io.h"
#include "octex/render.h"
#include "octex/scene_geometry.h"
#include "octex/scene_read.h"
#include "octex/texture_file.h"
#include "octex/uv_shader.h"
#include "octex_cli/command.h"
#include "octex_cli/json_report.h"
#include "octex_cli/model_flags.h"
#include "octex_cli/number_check.h"
#include "octex_cli/texture_input.h"
#include "octex_cli/texture_set.h"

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

/// The textures a render reads: the colour shown and the shading normals
/// (either may be empty).
struct TextureChoice {
    std::string colour, normal;
};

/// The roles `--texture ROLE=FILE` takes, by their names (toString): all
/// but Normal name the colour shown.
constexpr octex::GltfMapRole kTextureRoles[] = {octex::GltfMapRole::BaseColor, octex::GltfMapRole::Emissive,
                                                octex::GltfMapRole::MetallicRoughness, octex::GltfMapRole::Occlusion,
                                                octex::GltfMapRole::Normal};
const std::string kNormalRole = octex::toString(octex::GltfMapRole::Normal);

/// --texture's arguments, each FILE or ROLE=FILE (ROLE a word of letters
/// before the first '='; anything else is a file name): at most one colour
/// texture (FILE, or a colour role) and one normal texture.
octex::Result<TextureChoice> parseTextures(const std::vector<std::string>& args) {
    TextureChoice chosen;
    for (const std::string& arg : args) {
        std::string role, file = arg;
        const size_t eq = arg.find('=');
        if (eq != std::string::npos && eq > 0 && std::all_of(arg.begin(), arg.begin() + std::ptrdiff_t(eq), [](char c) {
                return std::isalpha(static_cast<unsigned char>(c)) != 0;
            })) {
            role = arg.substr(0, eq);
            file = arg.substr(eq + 1);
            if (std::none_of(std::begin(kTextureRoles), std::end(kTextureRoles),
                             [&](octex::GltfMapRole r) { return role == octex::toString(r); }))
                return octex::cli::usageError("--texture " + arg + ": unknown role '" + role +
                                              "' (baseColor, emissive, metallicRoughness, occlusion or normal)");
            if (file.empty()) return octex::cli::usageError("--texture " + arg + ": no file after '='");
        }
        const bool normal = role == kNormalRole;
        std::string& slot = normal ? chosen.normal : chosen.colour;
        if (!slot.empty())
            return octex::cli::usageError("--texture: two " + std::string(normal ? "normal" : "colour") +
                                          " textures (" + slot + ", " + file + "): the render takes one");
        slot = file;
    }
    return chosen;
}

/// --texture-set PATTERN: the baseColor and normal files it names, each
/// where it exists (at least one must).
octex::Result<TextureChoice> textureSet(const std::string& pattern) {
    if (!octex::cli::isTextureSet(pattern))
        return octex::cli::usageError("--texture-set " + pattern + ": the pattern has no {role}");
    TextureChoice chosen;
    const std::string colour = octex::cli::textureOfRole(pattern, octex::toString(octex::GltfMapRole::BaseColor));
    const std::string normal = octex::cli::textureOfRole(pattern, kNormalRole);
    if (std::filesystem::exists(colour)) chosen.colour = colour;
    if (std::filesystem::exists(normal)) chosen.normal = normal;
    if (chosen.colour.empty() && chosen.normal.empty())
        return octex::invalidData("--texture-set " + pattern + ": neither " + colour + " nor " + normal + " exists");
    return chosen;
}

/// Shades every hit white: the colour of a render given normals alone.
class WhiteShader final : public octex::SurfaceShader {
    struct Context final : octex::ShadingContext {
        octex::Result<bool> shade(const octex::SurfaceHit&, float* rgb) override {
            rgb[0] = rgb[1] = rgb[2] = 1.0f;
            return true;
        }
    };

public:
    std::unique_ptr<octex::ShadingContext> newContext() const override { return std::make_unique<Context>(); }
};

/// Whether two scenes place every vertex alike (a model moved into two textures' spaces).
bool samePlacement(const octex::GltfScene& a, const octex::GltfScene& b) {
    for (size_t p = 0; p < a.primitives.size(); ++p)
        if (a.primitives[p].mesh.positions != b.primitives[p].mesh.positions) return false;
    return true;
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
    std::string model, textureSetPattern, output, cameraPath, cameraOut, viewName = "iso", size, shadingName = "unlit",
                                                                         filterName = "mip";
    bool uv = false;
    int spp = 16, turntable = 0;
    double frame = 0.0;
    std::vector<std::string> textureArgs;
    octex::cli::TextureInputOptions textureInput;
    textureInput.cacheMb = 1024;
    CLI::App& app = cmd.app();
    app.add_option("MODEL", model, "glTF model (.gltf or .glb)")->required();
    CLI::Option* texOpt =
        app.add_option("--texture", textureArgs,
                       "octree texture (.oct or .octr, '-' = stdin) looked up at the rest pose, as FILE or ROLE=FILE "
                       "(may be repeated): the colour shown (FILE, or ROLE baseColor, emissive, metallicRoughness or "
                       "occlusion: one) and ROLE normal, a normal texture lighting --shading lambert")
            ->allow_extra_args(false)  // one file per --texture: `--texture T MODEL` leaves MODEL positional
            ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    CLI::Option* setOpt =
        app.add_option("--texture-set", textureSetPattern,
                       "textures named by a pattern with {role} in it (as uv2oct --map all -o 'OUT.{role}.oct' "
                       "writes them): the colour from its baseColor file, the normals from its normal file, each "
                       "where it exists")
            ->excludes(texOpt);
    CLI::Option* uvOpt = app.add_flag("--uv", uv,
                                      "shade with the model's own baseColor maps through its UVs instead (with "
                                      "--shading lambert, lit with the shading normals of its own normal maps)");
    texOpt->excludes(uvOpt);
    setOpt->excludes(uvOpt);
    bool white = false;
    app.add_flag("--white", white,
                 "shade every hit white, whatever the colour source: with --shading lambert the image is the "
                 "lighting alone (a normal texture's shading against, with --uv, the model's own normal maps')");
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
    app.add_option("--shading", shadingName,
                   "unlit, or lambert (a light at the camera; the normal texture's shading normals, or with --uv the "
                   "model's normal maps', where they are given, else the geometric normal)")
        ->check(CLI::IsMember({"unlit", "lambert"}))
        ->capture_default_str();
    CLI::Option* frameOpt =
        app.add_option("--frame", frame, "pose the model at this time of its animations, in seconds")
            ->check(octex::cli::finiteNumber());
    app.add_option("--camera-out", cameraOut, "save the camera used as JSON (the first frame's with --turntable)");
    textureInput.addCacheOption(app);
    textureInput.addMaxMemoryOption(app);

    octex::cli::ModelFlags modelFlags;
    modelFlags.add(app);
    app.footer(
        "Textures: --texture FILE (or ROLE=FILE, ROLE baseColor, emissive, metallicRoughness or occlusion)\n"
        "is the colour shown, one at most; --texture normal=FILE is a normal texture (the \"normal\"\n"
        "metadata member, formats/oct/SPEC.md 4.4; any other texture there is refused, exit 1) whose\n"
        "shading normals light --shading lambert (--shading unlit ignores them, with a warning). A\n"
        "normal texture given as the colour shows its biased RGB (a warning says so). With normals\n"
        "alone the model is white. --texture-set 'OUT.{role}.oct' takes OUT.baseColor.oct and\n"
        "OUT.normal.oct, each where it exists. --uv --shading lambert uses the model's own normal\n"
        "maps (where a primitive has one and tangents). Lambert: max(0, n . -d), the normal carried\n"
        "from the rest to the posed triangle (lib/include/octex/render.h); the geometric normal where\n"
        "no normal is given. --json reports the normal source (texture, uv or geometric) and per frame\n"
        "the hits lit with its normals (shading_normals).\n\n" +
        app.get_footer());

    return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
        if (textureArgs.empty() && textureSetPattern.empty() && !uv)
            return octex::cli::usageError("give --texture TEX, --texture-set PATTERN or --uv");
        if (filterName != "mip" && filterName != "point")
            return octex::cli::usageError("--filter " + filterName + ": expected mip or point");
        if (uv && filterOpt->count())
            return octex::cli::usageError("--filter applies to --texture (--uv filters through OpenImageIO)");
        const octex::OctreeShaderFilter filter =
            filterName == "point" ? octex::OctreeShaderFilter::Point : octex::OctreeShaderFilter::Mip;
        OCTEX_ASSIGN_OR_RETURN(const TextureChoice chosen,
                               setOpt->count() ? textureSet(textureSetPattern) : parseTextures(textureArgs));
        const bool lambert = shadingName == "lambert";
        OCTEX_ASSIGN_OR_RETURN(const octex::View view, octex::parseView(viewName));  // checked by --view
        int width = 1024, height = 1024;
        if (!size.empty()) OCTEX_RETURN_IF_ERROR(parseSize(size, width, height));

        octex::GltfLoadOptions loadOptions = modelFlags.loadOptions();
        if (frameOpt->count()) loadOptions.poseSeconds = frame;
        OCTEX_ASSIGN_OR_RETURN(octex::GltfScene scene, octex::loadScene(model, loadOptions));
        for (const std::string& file : scene.files) ctx.noteInput(file);  // the model, its buffers and maps
        if (frameOpt->count() && scene.poseClamped)
            ctx.warn(model + ": --frame " + std::to_string(frame) + " s is outside the animation (0.." +
                     std::to_string(scene.animationSeconds) + " s): clamped");
        if (scene.triangleCount() == 0) return octex::invalidData(model + ": the model has no triangles");

        std::unique_ptr<octex::TextureFile> access, normalAccess;  // the colour's and the normals' textures
        std::unique_ptr<octex::SurfaceShader> shader;
        std::unique_ptr<octex::NormalShader> normals;
        if (uv) {
            OCTEX_ASSIGN_OR_RETURN(shader, octex::makeUvShader(scene));
            if (lambert) {
                OCTEX_ASSIGN_OR_RETURN(normals, octex::makeUvNormalShader(scene));
            }
        } else {
            octex::TextureOpenOptions open = textureInput.openOptions();
            open.minify = filter == octex::OctreeShaderFilter::Mip;
            if (!chosen.normal.empty()) {
                OCTEX_ASSIGN_OR_RETURN(normalAccess, octex::cli::openTexture(ctx, chosen.normal, open));
                OCTEX_ASSIGN_OR_RETURN(const bool isNormal,
                                       octex::cli::isNormalTextureFile(*normalAccess, chosen.normal));
                if (!isNormal)
                    return octex::invalidData(chosen.normal +
                                              ": not a normal texture (its metadata has no \"normal\" member), so "
                                              "it cannot be the normal texture");
                if (!lambert) ctx.warn(chosen.normal + ": the normal texture is unused with --shading unlit");
            }
            octex::GltfScene normalSpace;
            if (!chosen.colour.empty()) {
                OCTEX_ASSIGN_OR_RETURN(access, octex::cli::openTexture(ctx, chosen.colour, open));
                const octex::Result<bool> isNormal = octex::cli::isNormalTextureFile(*access, chosen.colour);
                if (isNormal && *isNormal)
                    ctx.warn(chosen.colour + ": a normal texture, shown as the colour: its biased RGB (give normal=" +
                             chosen.colour + " to light with it)");
                if (normalAccess) {
                    normalSpace = scene;
                    OCTEX_RETURN_IF_ERROR(octex::cli::moveIntoTextureSpace(*normalAccess, chosen.normal, normalSpace,
                                                                           model));
                }
                OCTEX_RETURN_IF_ERROR(octex::cli::moveIntoTextureSpace(*access, chosen.colour, scene, model));
                if (normalAccess && !samePlacement(scene, normalSpace))
                    return octex::invalidData(chosen.normal + ": its parts place " + model + " otherwise than " +
                                              chosen.colour + "'s do");
            } else {
                OCTEX_RETURN_IF_ERROR(octex::cli::moveIntoTextureSpace(*normalAccess, chosen.normal, scene, model));
            }
        }
        auto built = octex::RenderScene::build(octex::renderMeshes(scene));
        if (!built) return built.status().withContext(model);
        const octex::RenderScene renderScene = std::move(built).value();
        for (const auto& [file, name] :
             {std::pair{access.get(), &chosen.colour}, {normalAccess.get(), &chosen.normal}}) {
            if (!file) continue;
            const double outside = shareOutside(scene, file->info());
            if (outside > 0.0)
                ctx.warn(*name + ": " + std::to_string(outside * 100.0) +
                         "% of the model's vertices lie outside the texture's root cube (a texture of another model?)");
        }
        if (access) shader = octex::makeOctreeShader(*access, filter);
        if (!uv && !access) {
            if (setOpt->count()) ctx.warn("--texture-set " + textureSetPattern + ": no baseColor texture: shown white");
            shader = std::make_unique<WhiteShader>();
        }
        if (normalAccess && lambert) {
            OCTEX_ASSIGN_OR_RETURN(normals, octex::makeOctreeNormalShader(*normalAccess, filter));
        }
        if (white) shader = std::make_unique<WhiteShader>();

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
        options.shading = lambert ? octex::Shading::Lambert : octex::Shading::Unlit;
        options.normals = normals.get();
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
                              {"shading_normals", stats.shadingNormals},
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
        report["shading_source"] = white ? "white" : uv ? "uv" : "texture";
        if (!uv) {
            if (access) report["texture"] = chosen.colour;
            report["filter"] = octex::toString(filter);
            if (access) octex::cli::reportMinification(*access, report);
            if (normalAccess) report["normal_texture"] = chosen.normal;
        }
        report["normal_source"] = !normals ? "geometric" : uv ? "uv" : "texture";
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
