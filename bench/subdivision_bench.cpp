// uv2oct on a subdivided cage against the same surface as triangles (issue
// 16's speed goal: at most 1.5x): the generated Catmull-Clark cage
// (sample_cage.h, a 2048² map) written as OBJ and converted with --subdiv
// catmull-clark --subdiv-level 2, and its level-2 refinement written as a
// glTF (the hull points and refined UVs: the same triangles, so the same
// texture) converted plainly. Both processes run in each row, one after the
// other, one thread each; counters: obj_seconds, gltf_seconds (wall),
// obj_cpu_seconds, gltf_cpu_seconds, ratio = obj CPU / glTF CPU, and
// vs_goal = ratio / 1.5 (< 1 meets it). Two rows: the machine may be shared.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "octex/gltf_write.h"
#include "octex/image_io.h"
#include "octex/obj_write.h"
#include "octex/sample_cage.h"
#include "tool_process.h"

namespace {

namespace fs = std::filesystem;
using octex::bench::Run;
using octex::bench::runProcess;
using octex::bench::tool;

constexpr double kGoalRatio = 1.5;

using CageSetup = octex::bench::ToolBenchSetup;

void build(CageSetup& s) {
    if (!fs::exists(tool("uv2oct"))) return void(s.skip = tool("uv2oct") + " is missing: build the tools first");
    if (!s.makeDir("octex-subdiv-bench")) return;
    const octex::Result<octex::SampleCage> sample = octex::makeSampleCage(octex::SubdivisionScheme::CatmullClark, 2048);
    if (!sample) return void(s.skip = sample.status().message());
    const octex::Result<octex::RefinedSurface> refined =
        octex::refineCage(sample->cage, {octex::SubdivisionScheme::CatmullClark, 2, false});
    if (!refined) return void(s.skip = refined.status().message());
    octex::TriangleMesh mesh;
    mesh.positions = refined->hullPositions;
    mesh.uvs = refined->uvSets[0];
    mesh.triangles = refined->triangles;
    const octex::Status written[] = {
        octex::writeImage(sample->baseColor, (s.dir / "cage_baseColor.png").string()),
        octex::writeObjCage(sample->cage, (s.dir / "cage.obj").string(), "cage_baseColor.png"),
        octex::writeGltf(mesh, sample->baseColor, (s.dir / "refined.gltf").string())};
    for (const octex::Status& w : written)
        if (!w) return void(s.skip = w.message());
}

void cageAgainstTriangles(benchmark::State& state) {
    const CageSetup& s = octex::bench::sharedSetup<build>();
    if (!s.skip.empty()) return state.SkipWithError(s.skip.c_str());
    for (auto _ : state) {
        const Run obj = runProcess({tool("uv2oct"), (s.dir / "cage.obj").string(), "--subdiv", "catmull-clark",
                                    "--subdiv-level", "2", "-j", "1", "-q", "-o", (s.dir / "obj.oct").string()},
                                   s.dir);
        if (!obj.error.empty()) return state.SkipWithError(obj.error.c_str());
        const Run gltf = runProcess({tool("uv2oct"), (s.dir / "refined.gltf").string(), "-j", "1", "-q", "-o",
                                     (s.dir / "gltf.oct").string()},
                                    s.dir);
        if (!gltf.error.empty()) return state.SkipWithError(gltf.error.c_str());
        state.SetIterationTime(obj.seconds + gltf.seconds);
        state.counters["obj_seconds"] = obj.seconds;
        state.counters["gltf_seconds"] = gltf.seconds;
        state.counters["obj_cpu_seconds"] = obj.cpuSeconds;
        state.counters["gltf_cpu_seconds"] = gltf.cpuSeconds;
        const double ratio = gltf.cpuSeconds > 0.0 ? obj.cpuSeconds / gltf.cpuSeconds : 0.0;
        state.counters["ratio"] = ratio;
        state.counters["vs_goal"] = ratio / kGoalRatio;
    }
}

const bool registered = octex::bench::registerTwoRuns("uv2oct/cage_level2_vs_triangles", cageAgainstTriangles);

}  // namespace
