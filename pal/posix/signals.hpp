#pragma once
// SIGINT and SIGTERM become a flag and a readable fd (a self-pipe), so a loop blocked
// in poll() wakes at once and the process can stop cleanly and save what it learnt.
namespace pal {

void install_stop_signals();
bool stop_requested();
void request_stop();       // as if a signal had arrived
int stop_fd();             // readable once a stop is requested
int last_signal();

}  // namespace pal
