// Costs per frame of the udpmc codec and of bits_on_wire(), to compare with the frame rates
// the buses sustain (a 10,000 frames/s bus leaves 100 us per frame).
#include <benchmark/benchmark.h>

#include "pal/can/bits.hpp"
#include "pal/can/text.hpp"
#include "pal/can/udpmc_codec.hpp"

namespace {

const pal::can::Frame kFrame = pal::can::parse_cansend("12345678#0011223344556677");

void BM_UdpmcEncode(benchmark::State& state) {
  std::vector<uint8_t> out;
  out.reserve(200);
  for (auto _ : state) {
    out.clear();
    pal::can::udpmc::encode(kFrame, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_UdpmcEncode);

void BM_UdpmcDecode(benchmark::State& state) {
  const auto datagram = pal::can::udpmc::encode(kFrame);
  for (auto _ : state) benchmark::DoNotOptimize(pal::can::udpmc::decode(datagram));
}
BENCHMARK(BM_UdpmcDecode);

void BM_BitsOnWire(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(pal::can::bits_on_wire(kFrame));
}
BENCHMARK(BM_BitsOnWire);

}  // namespace

BENCHMARK_MAIN();
