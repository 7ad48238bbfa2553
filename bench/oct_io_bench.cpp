// .oct write and read throughput on the demo's sphere-shell texture, each next to
// a baseline measured in the same run: copying the same bytes (memcpy), and
// building the same tree from its leaves (buildOctree). Report ratios, not times.
#include <benchmark/benchmark.h>

#include <cstring>

#include "octex/oct_file.h"
#include "octex/procedural.h"

namespace {

const octex::Octree& sphere() {
    static const octex::Octree tree = octex::makeSphereShellTexture(9).value();
    return tree;
}

std::vector<uint8_t> encoded(octex::OctBodyEncoding encoding) {
    octex::MemoryOutputStream out;
    octex::OctWriteOptions o;
    o.encoding = encoding;
    (void)octex::writeOct(out, sphere(), "{}", o);
    return out.release();
}

void setCounters(benchmark::State& state, size_t bytes) {
    state.SetBytesProcessed(int64_t(state.iterations() * bytes));
    state.counters["leaves/s"] =
        benchmark::Counter(double(state.iterations() * sphere().leafCount()), benchmark::Counter::kIsRate);
}

void BM_Baseline_Memcpy(benchmark::State& state) {
    const std::vector<uint8_t> bytes = encoded(octex::OctBodyEncoding::Raw);
    std::vector<uint8_t> copy(bytes.size());
    for (auto _ : state) {
        std::memcpy(copy.data(), bytes.data(), bytes.size());
        benchmark::DoNotOptimize(copy.data());
    }
    setCounters(state, bytes.size());
}

void BM_WriteOct(benchmark::State& state) {
    const auto encoding = octex::OctBodyEncoding(state.range(0));
    octex::OctWriteOptions o;
    o.encoding = encoding;
    size_t bytes = 0;
    for (auto _ : state) {
        octex::MemoryOutputStream out;
        if (!octex::writeOct(out, sphere(), "{}", o)) state.SkipWithError("write failed");
        bytes = out.bytesWritten();
    }
    setCounters(state, bytes);
}

void BM_ReadOct(benchmark::State& state) {
    const std::vector<uint8_t> bytes = encoded(octex::OctBodyEncoding(state.range(0)));
    for (auto _ : state) {
        octex::MemoryInputStream in(bytes);
        auto file = octex::readOct(in);
        if (!file) state.SkipWithError(file.status().message().c_str());
        benchmark::DoNotOptimize(file);
    }
    setCounters(state, bytes.size());
}

void BM_Baseline_BuildFromLeaves(benchmark::State& state) {
    std::vector<octex::LeafSample> leaves;
    struct Collect {
        std::vector<octex::LeafSample>& out;
        void node(octex::Octree::NodeIndex, const octex::CellCoord&) {}
        void leaf(octex::Octree::NodeIndex, int, const octex::CellCoord& c, const uint8_t* v) {
            octex::LeafSample s;
            s.cell = c;
            std::memcpy(s.value.data(), v, 3);
            out.push_back(s);
        }
    };
    sphere().visitDepthFirst(Collect{leaves});
    for (auto _ : state) {
        auto tree = octex::buildOctree(sphere().layout(), sphere().root(), sphere().maxDepth(), leaves);
        benchmark::DoNotOptimize(tree);
    }
    setCounters(state, sphere().leafCount() * 3);
}

BENCHMARK(BM_Baseline_Memcpy)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WriteOct)->Arg(0)->Arg(1)->ArgName("zstd")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadOct)->Arg(0)->Arg(1)->ArgName("zstd")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Baseline_BuildFromLeaves)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
