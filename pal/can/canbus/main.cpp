// canbus: candump/cansend-style access to any pal_can bus (socketcan:, udpmc:, auto:), plus
// throughput tools. Diagnostics go to stderr, frames and figures to stdout.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "pal/can/canbus/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"canbus: watch, feed and measure a CAN bus (socketcan:IFACE, udpmc[:GROUP[:PORT]], auto[:IFACE])"};
  app.require_subcommand(1);

  canbus::DumpOptions dump;
  auto* d = app.add_subcommand("dump", "print frames in candump's format");
  d->add_option("url", dump.url, "bus URL")->required();
  d->add_option("filters", dump.filters, "receive filters ID:MASK or ID~MASK (hex, candump syntax)");
  d->add_flag("-t,--timestamps", dump.timestamps, "prefix each frame with its receive time, like candump -t a");
  d->add_option("-n,--count", dump.count, "exit after this many frames");
  d->add_option("--seconds", dump.seconds, "exit after this many seconds");

  canbus::SendOptions send;
  auto* s = app.add_subcommand("send", "send frames given in cansend's syntax");
  s->add_option("url", send.url, "bus URL")->required();
  s->add_option("frames", send.frames, "frames: 123#DEADBEEF, 12345678#00, 123#R, 123#R4")->required();

  canbus::StatOptions stat;
  auto* st = app.add_subcommand("stat", "print frames per second and bus load");
  st->add_option("url", stat.url, "bus URL")->required();
  st->add_option("filters", stat.filters, "receive filters ID:MASK or ID~MASK");
  st->add_option("--seconds", stat.seconds, "measure this long, then print the total (default: until Ctrl-C)");
  st->add_option("--interval", stat.interval, "seconds between rate lines")->check(CLI::PositiveNumber);
  st->add_option("-n,--count", stat.count, "stop once this many frames were counted");
  st->add_option("--idle", stat.idle, "stop when no frame came for this many seconds (after the first)")
      ->check(CLI::NonNegativeNumber);
  st->add_option("--bitrate", stat.bitrate, "bus bit rate for the load figure, bit/s")->check(CLI::PositiveNumber);

  canbus::GenOptions gen;
  auto* g = app.add_subcommand("gen", "send numbered frames at a steady rate (throughput tests)");
  g->add_option("url", gen.url, "bus URL")->required();
  g->add_option("--rate", gen.rate, "frames per second (0: as fast as possible)")->check(CLI::NonNegativeNumber);
  g->add_option("--count", gen.count, "frames to send");
  g->add_option("--id", gen.id, "CAN id in hex (8 digits: extended)");
  g->add_option("--dlc", gen.dlc, "data bytes per frame; the payload is the frame's number, little-endian")
      ->check(CLI::Range(0, 8));

  CLI11_PARSE(app, argc, argv);
  try {
    if (d->parsed()) return canbus::dump(dump);
    if (s->parsed()) return canbus::send(send);
    if (st->parsed()) return canbus::stat(stat);
    if (g->parsed()) return canbus::gen(gen);
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "canbus: %s\n", e.what());
    return 1;
  }
  return 2;
}
