#include "pal/can/canbus/commands.hpp"

#include <csignal>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "pal/can/bits.hpp"
#include "pal/can/bus.hpp"
#include "pal/can/hex.hpp"
#include "pal/can/text.hpp"

namespace canbus {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t stop_requested = 0;

void on_signal(int) { stop_requested = 1; }

// Ctrl-C / kill end dump and stat cleanly, with buffered output flushed and totals printed.
void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::vector<pal::can::Filter> parse_filters(const std::vector<std::string>& texts) {
  std::vector<pal::can::Filter> out;
  for (const auto& t : texts) out.push_back(pal::can::parse_filter(t));
  return out;
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Time left until an optional limit, capped so signals are noticed.
std::chrono::nanoseconds slice(Clock::time_point end, bool limited) {
  if (!limited) return 200ms;
  const auto left = end - Clock::now();
  return left < 200ms ? std::chrono::duration_cast<std::chrono::nanoseconds>(left) : 200ms;
}

}  // namespace

int dump(const DumpOptions& o) {
  auto bus = pal::can::open(o.url);
  bus->set_filters(parse_filters(o.filters));
  install_signal_handlers();
  pal::can::CandumpFormatter format(bus->name());
  const bool limited = o.seconds > 0;
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
  uint64_t n = 0;
  while (!stop_requested && (o.count == 0 || n < o.count) && (!limited || Clock::now() < end)) {
    // Drain without waiting first; flush only before blocking, so bursts cost one write.
    auto f = bus->receive(0ns);
    if (!f) {
      std::fflush(stdout);
      f = bus->receive(slice(end, limited));
      if (!f) continue;
    }
    const std::string line = o.timestamps ? format.with_time(*f) : format(*f);
    std::fputs(line.c_str(), stdout);
    std::fputc('\n', stdout);
    ++n;
  }
  std::fflush(stdout);
  return 0;
}

int send(const SendOptions& o) {
  std::vector<pal::can::Frame> frames;
  for (const auto& t : o.frames) frames.push_back(pal::can::parse_cansend(t));  // all valid before any is sent
  auto bus = pal::can::open(o.url);
  for (const auto& f : frames)
    if (!bus->send(f, 1s)) throw std::runtime_error(fmt::format("{}: no room to send {} within 1 s", bus->url(), pal::can::to_cansend(f)));
  return 0;
}

int stat(const StatOptions& o) {
  auto bus = pal::can::open(o.url);
  bus->set_filters(parse_filters(o.filters));
  install_signal_handlers();
  const bool limited = o.seconds > 0;
  const auto t0 = Clock::now();
  const auto end = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
  const auto interval = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.interval));
  auto next_report = t0 + interval;
  const bool idle_limited = o.idle > 0;
  const auto idle = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.idle));
  auto last_frame = t0;
  uint64_t total = 0, window = 0, total_bits = 0, window_bits = 0;
  double first_stamp = 0, last_stamp = 0;
  auto report = [&](double span) {
    fmt::print("{}  {:7.1f} s  {:8.0f} frames/s  {:9.0f} bit/s  bus load {:6.1f}% of {} bit/s\n", bus->name(),
               seconds_since(t0), static_cast<double>(window) / span, static_cast<double>(window_bits) / span,
               100.0 * static_cast<double>(window_bits) / span / static_cast<double>(o.bitrate), o.bitrate);
    std::fflush(stdout);
    window = window_bits = 0;
  };
  auto count = [&](const pal::can::Frame& f) {
    const int bits = pal::can::bits_on_wire(f);
    if (total == 0) first_stamp = f.timestamp;
    last_stamp = f.timestamp;
    ++total;
    ++window;
    total_bits += static_cast<uint64_t>(bits);
    window_bits += static_cast<uint64_t>(bits);
  };
  while (!stop_requested && (o.count == 0 || total < o.count)) {
    const auto now = Clock::now();  // one clock read per batch: in user-mode Linux it is a system call
    if (limited && now >= end) break;
    if (idle_limited && total > 0 && now >= last_frame + idle) break;
    if (now >= next_report) {
      report(std::chrono::duration<double>(interval).count());
      next_report += interval;
      continue;
    }
    auto until = std::min(next_report, limited ? end : next_report);
    if (idle_limited && total > 0) until = std::min(until, last_frame + idle);
    auto wait = until - now;
    if (auto f = bus->receive(std::chrono::duration_cast<std::chrono::nanoseconds>(wait))) {
      count(*f);
      last_frame = Clock::now();
      // Drain what is queued without waiting or reading the clock.
      for (int k = 0; k < 4096 && (o.count == 0 || total < o.count); ++k) {
        auto more = bus->receive(std::chrono::nanoseconds(0));
        if (!more) break;
        count(*more);
      }
    }
  }
  const double elapsed = seconds_since(t0);
  const pal::can::Stats s = bus->stats();
  // The sender's rate, from the kernel receive stamps of the first and last frame.
  const double span = last_stamp - first_stamp;
  const double rate = total > 1 && span > 0 ? static_cast<double>(total - 1) / span : 0.0;
  const double load = total > 1 && span > 0 ? 100.0 * static_cast<double>(total_bits) * (static_cast<double>(total - 1) / static_cast<double>(total)) / span / static_cast<double>(o.bitrate) : 0.0;
  fmt::print("total {} frames in {:.3f} s; {:.0f} frames/s over {:.3f} s of traffic, bus load {:.1f}% of {} bit/s; "
             "{} bits, malformed {}, dropped {}\n",
             total, elapsed, rate, span, load, o.bitrate, total_bits, s.malformed, s.dropped);
  std::fflush(stdout);
  return 0;
}

int gen(const GenOptions& o) {
  const auto id = pal::can::parse_hex_u32(o.id);
  if (!id) throw std::invalid_argument(fmt::format("--id '{}' is not a hex number of at most 8 digits", o.id));
  pal::can::Frame f;
  f.extended = o.id.size() == 8;
  if (*id > (f.extended ? pal::can::kEffMask : pal::can::kSffMask))
    throw std::invalid_argument(fmt::format("--id {} is too large for a {} id", o.id, f.extended ? "29-bit" : "11-bit"));
  f.id = *id;
  f.dlc = static_cast<uint8_t>(o.dlc);
  auto bus = pal::can::open(o.url);
  install_signal_handlers();
  const auto t0 = Clock::now();
  const double period = o.rate > 0 ? 1.0 / o.rate : 0.0;
  uint64_t sent = 0, refused = 0;
  uint64_t i = 0;
  auto send_one = [&] {
    for (int b = 0; b < 8; ++b) f.data[static_cast<size_t>(b)] = static_cast<uint8_t>(i >> (8 * b));
    if (bus->send(f, 1s)) ++sent;
    else ++refused;
    ++i;
  };
  while (i < o.count && !stop_requested) {
    if (period <= 0) {
      send_one();
      continue;
    }
    // Absolute schedule: frame i is due at t0 + i/rate. Each clock read sends every frame due
    // by then, so a late wake-up is made up at once and the mean rate stays exact.
    const double now = seconds_since(t0);
    const auto due_by_now = std::min<uint64_t>(o.count, static_cast<uint64_t>(now * o.rate) + 1);
    if (i >= due_by_now) {
      const auto due = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(static_cast<double>(i) * period));
      std::this_thread::sleep_until(due);
      continue;
    }
    while (i < due_by_now && !stop_requested) send_one();
  }
  const double elapsed = seconds_since(t0);
  fmt::print(stderr, "canbus gen: sent {} frames in {:.3f} s ({:.0f} frames/s), refused {}\n", sent, elapsed,
             elapsed > 0 ? static_cast<double>(sent) / elapsed : 0.0, refused);
  return refused == 0 ? 0 : 1;
}

}  // namespace canbus
