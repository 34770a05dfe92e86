// Serializing and deserializing one RoSi scan (120 x 400) with Cyclone's CDR stream, the cost
// every publish and every receive pays on top of the transport itself.
#include <benchmark/benchmark.h>

#include "dds/cdr.h"
#include "dds/scan_convert.h"
#include "range/range_image.h"
#include "scan_validator.h"

namespace {

comap::scan::ScanRecord rosi_scan() {
  comap::scan::ScanRecord record;
  record.robot_id = "rosi-1";
  record.image = comap::range::RosiModel{}.empty_image();
  for (std::size_t i = 0; i < record.image.size(); ++i)
    record.image.ranges[i] = 1.0f + (i % 700) * 0.01f;
  record.image.intensities.assign(record.image.size(), 90);
  return record;
}

void BM_ScanCdrEncode(benchmark::State& state) {
  const comap::dds::WireScan wire(rosi_scan());
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto b = comap::dds::encode_cdr(&wire.msg(), &comap_msg_Scan_desc);
    bytes = b.size();
    benchmark::DoNotOptimize(b.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
}
BENCHMARK(BM_ScanCdrEncode)->Unit(benchmark::kMicrosecond);

void BM_ScanCdrDecode(benchmark::State& state) {
  const comap::dds::WireScan wire(rosi_scan());
  const auto bytes = comap::dds::encode_cdr(&wire.msg(), &comap_msg_Scan_desc);
  for (auto _ : state) {
    auto sample = comap::dds::decode_cdr(bytes.data(), bytes.size(), &comap_msg_Scan_desc);
    benchmark::DoNotOptimize(sample.get());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_ScanCdrDecode)->Unit(benchmark::kMicrosecond);

// The master's validation of one decoded scan (master/lib/scan_validator.h): a linear pass,
// ~50 us on one core; an accidental quadratic or allocating pass shows here.
void BM_ScanValidate(benchmark::State& state) {
  comap::scan::ScanRecord record = rosi_scan();
  record.seq = 17;
  record.stamp = comap::from_nanoseconds(1'700'000'000'000'000'000);
  comap::master::ValidationLimits limits;
  limits.allowed_robots = {"rosi-1"};
  if (comap::master::validate_scan(record, limits)) {
    state.SkipWithError("the benchmark's scan does not validate");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(comap::master::validate_scan(record, limits));
}
BENCHMARK(BM_ScanValidate)->Unit(benchmark::kMicrosecond);

}  // namespace
