#include "pal/posix/signals.hpp"

#include <atomic>
#include <csignal>
#include <fcntl.h>
#include <unistd.h>

namespace pal {
namespace {
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
int g_pipe[2] = {-1, -1};

void on_signal(int sig) {
  g_signal = sig;
  g_stop = true;
  if (g_pipe[1] >= 0) {
    const char c = 1;
    [[maybe_unused]] auto r = write(g_pipe[1], &c, 1);
  }
}

void make_pipe() {
  if (g_pipe[0] >= 0) return;
  if (pipe2(g_pipe, O_CLOEXEC | O_NONBLOCK) != 0) g_pipe[0] = g_pipe[1] = -1;
}
}  // namespace

void install_stop_signals() {
  make_pipe();
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

bool stop_requested() { return g_stop.load(); }
void request_stop() { on_signal(0); }
int stop_fd() {
  make_pipe();
  return g_pipe[0];
}
int last_signal() { return g_signal.load(); }

}  // namespace pal
