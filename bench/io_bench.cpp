// Reader speed on real CMU files: AMC parse from memory (MB/s of uncompressed
// text), the same including gunzip from disk, and the ASF reader.
// Run from the repository root (or set POSEGEO_DATA).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "bench_data.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/io/bvh.hpp"
#include "posegeo/io/text_file.hpp"

namespace {

using namespace posegeo;

std::string data_dir() { return bench::data_dir(); }

struct Trial {
  std::string amc, asf;
};

// 16_35 (a run: 162 frames, 0.13 MB of text) and the trial with the most frames.
Trial trial(bool longest) {
  const std::string dir = data_dir();
  const auto m = read_manifest(dir);
  const ManifestEntry* pick = nullptr;
  for (const auto& e : m) {
    if (!longest && e.trial == "16_35") pick = &e;
    if (longest && (!pick || e.frames > pick->frames)) pick = &e;
  }
  if (!pick) {
    std::fprintf(stderr, "trial not in the manifest\n");
    std::exit(1);
  }
  return {dir + "/" + pick->file, dir + "/" + pick->asf};
}

void parse_from_memory(benchmark::State& state, bool longest) {
  const Trial t = trial(longest);
  const Skeleton sk = read_asf(t.asf);
  const std::string text = read_file(t.amc);
  int frames = 0;
  for (auto _ : state) {
    Motion m = parse_amc(text, sk, t.amc);
    frames = m.frames();
    benchmark::DoNotOptimize(m.theta.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(text.size()));
  state.counters["frames"] = frames;
  state.counters["MB"] = static_cast<double>(text.size()) / 1e6;
}

void read_with_gunzip(benchmark::State& state, bool longest) {
  const Trial t = trial(longest);
  const Skeleton sk = read_asf(t.asf);
  const std::size_t bytes = read_file(t.amc).size();
  for (auto _ : state) {
    Motion m = read_amc(t.amc, sk);
    benchmark::DoNotOptimize(m.theta.data());
  }
  // Bytes of uncompressed AMC text, so the rate compares with the parse alone.
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(bytes));
}

void BM_ParseAmc_16_35(benchmark::State& s) { parse_from_memory(s, false); }
void BM_ParseAmc_Longest(benchmark::State& s) { parse_from_memory(s, true); }
void BM_ReadAmcGz_16_35(benchmark::State& s) { read_with_gunzip(s, false); }
void BM_ReadAmcGz_Longest(benchmark::State& s) { read_with_gunzip(s, true); }
BENCHMARK(BM_ParseAmc_16_35)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ParseAmc_Longest)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadAmcGz_16_35)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadAmcGz_Longest)->Unit(benchmark::kMillisecond);

void BM_FormatAmc_16_35(benchmark::State& state) {
  const Trial t = trial(false);
  const Skeleton sk = read_asf(t.asf);
  const Motion m = read_amc(t.amc, sk);
  std::size_t bytes = 0;
  for (auto _ : state) {
    std::string s = format_amc(m, sk);
    bytes = s.size();
    benchmark::DoNotOptimize(s.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
}
BENCHMARK(BM_FormatAmc_16_35)->Unit(benchmark::kMillisecond);

void BM_ParseAsf(benchmark::State& state) {
  const Trial t = trial(false);
  const std::string text = read_file(t.asf);
  for (auto _ : state) {
    Skeleton sk = parse_asf(text, t.asf);
    benchmark::DoNotOptimize(sk.bones.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_ParseAsf)->Unit(benchmark::kMicrosecond);

void BM_ParseBvh_16_35(benchmark::State& state) {
  const Trial t = trial(false);
  const Skeleton sk = read_asf(t.asf);
  const std::string text = format_bvh(to_bvh(read_amc(t.amc, sk), sk));
  for (auto _ : state) {
    BvhMotion b = parse_bvh(text, "16_35.bvh");
    benchmark::DoNotOptimize(b.values.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_ParseBvh_16_35)->Unit(benchmark::kMillisecond);

}  // namespace
