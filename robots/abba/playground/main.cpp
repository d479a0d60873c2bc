// `abba`: run a network in a scripted world, or draw it.
//   abba run NET.yaml --ticks N [--steps-per-tick K] [--script COND.yaml] [--trace OUT.jsonl]
//            [--seed S --noise SIGMA] [--load-learnt F] [--save-learnt F] [--until-goals]
//   abba dot NET.yaml [--links derived] [-o out.dot]
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "robots/abba/core/network.hpp"
#include "robots/abba/core/registry.hpp"
#include "robots/abba/io/dot_writer.hpp"
#include "robots/abba/io/learnt_yaml.hpp"
#include "robots/abba/io/network_yaml.hpp"
#include "robots/abba/io/script_yaml.hpp"
#include "robots/abba/io/trace_writer.hpp"

namespace {

// Prints what the network does, as it does it.
class Narrator final : public abba::Observer {
 public:
  void on_activated(const abba::Network& net, abba::CmId cm) override {
    std::cout << "tick " << tick(net) << ": activate " << net.cm_name(cm) << "\n";
    sequence.push_back(net.cm_name(cm));
  }
  void on_deactivated(const abba::Network& net, abba::CmId cm) override {
    std::cout << "tick " << tick(net) << ": deactivate " << net.cm_name(cm) << "\n";
  }
  void on_goal_achieved(const abba::Network& net, const abba::Goal& g) override {
    const std::string text = net.literal_text(g.lit);
    std::cout << "tick " << tick(net) << ": goal achieved " << text
              << (g.kind == abba::GoalKind::Permanent ? " (permanent)" : "") << "\n";
    achieved.push_back(text);
  }
  std::vector<std::string> sequence, achieved;

 private:
  static std::uint64_t tick(const abba::Network& net) { return net.current_tick(); }
};

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

int run(const std::string& net_path, long long ticks, std::optional<int> steps, const std::string& script_path,
        const std::string& trace_path, unsigned seed, double noise, const std::string& load_learnt,
        const std::string& save_learnt, bool until_goals) {
  const abba::Registry registry = abba::Registry::with_builtins();
  auto net = abba::io::load_network_file(net_path, registry);
  if (steps) {
    abba::Params p = net->params();
    p.steps_per_tick = *steps;
    net->set_params(p);
  }
  if (!load_learnt.empty()) abba::io::load_learnt_file(*net, load_learnt, registry);
  abba::io::Script script;
  if (!script_path.empty()) script = abba::io::load_script_file(script_path, *net);
  std::ofstream trace_file;
  std::optional<abba::io::TraceWriter> trace;
  if (!trace_path.empty()) {
    trace_file.open(trace_path, std::ios::trunc);
    if (!trace_file) throw std::runtime_error(trace_path + ": cannot write the trace");
    trace.emplace(trace_file);
    net->add_observer(&*trace);
  }
  Narrator narrator;
  net->add_observer(&narrator);
  std::vector<std::string> initial_goals;
  for (const auto& g : net->goals()) initial_goals.push_back(net->literal_text(g.lit));

  // Noise on scripted FDs (off by default): a seeded generator, so runs repeat.
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise > 0.0 ? noise : 1.0);
  auto before_update = [&](abba::Network& n) {
    script.apply(n);
    if (noise <= 0.0) return;
    for (abba::FdId f = 0; f < n.fd_slots(); ++f) {
      if (!n.fd_alive(f) || n.fd_spec(f).type != "scripted") continue;
      double v = n.confidence(f) + gauss(rng);
      n.set_fd_value(f, v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v));
    }
  };
  // The first tick at which every goal the network started with holds at once: with
  // permanent goals the network keeps acting afterwards (selection always finds a ready CM
  // as theta decays, and the only ready ones may undo a goal), so "at the end" alone would
  // hide that the goals were reached.
  auto all_hold = [&] {
    for (const auto& text : initial_goals)
      if (!net->holds(net->parse_literal(text))) return false;
    return !initial_goals.empty();
  };
  std::optional<long long> first_all;
  for (long long t = 0; t < ticks; ++t) {
    net->tick(before_update);
    if (!first_all && all_hold()) {
      first_all = static_cast<long long>(net->current_tick());
      if (until_goals) break;
    }
  }

  std::cout << "active sequence:";
  for (const auto& s : narrator.sequence) std::cout << " " << s;
  std::cout << "\ngoals achieved:";
  for (const auto& s : narrator.achieved) std::cout << " " << s;
  std::cout << "\ngoals holding at the end:";
  bool all = true;
  for (const auto& text : initial_goals) {
    const bool h = net->holds(net->parse_literal(text));
    all = all && h;
    if (h) std::cout << " " << text;
  }
  std::cout << "\nall goals hold at the end: " << (all ? "yes" : "no") << "\n";
  std::cout << "all goals first held together at tick: " << (first_all ? std::to_string(*first_all) : "never")
            << "\n";
  if (!save_learnt.empty()) abba::io::save_learnt_file(*net, save_learnt);
  return 0;
}

int dot(const std::string& net_path, const std::string& links, const std::string& out_path) {
  if (!links.empty() && links != "derived" && links != "declared") {
    throw CLI::ValidationError("--links", "expected 'derived' or 'declared'");
  }
  const abba::Registry registry = abba::Registry::with_builtins();
  auto net = abba::io::load_network_file(net_path, registry);
  abba::io::DotOptions opt;
  opt.derived = links == "derived";
  if (out_path.empty()) {
    abba::io::write_dot(*net, std::cout, opt);
    return 0;
  }
  {
    std::ofstream out(out_path, std::ios::trunc);
    if (!out) throw std::runtime_error(out_path + ": cannot write");
    abba::io::write_dot(*net, out, opt);
  }
  std::cout << "wrote " << out_path << "\n";
  if (std::system("command -v dot >/dev/null 2>&1") != 0) {
    spdlog::warn("graphviz 'dot' is not installed: wrote only {}", out_path);
    return 0;
  }
  std::string stem = out_path;
  if (stem.size() > 4 && stem.substr(stem.size() - 4) == ".dot") stem.resize(stem.size() - 4);
  for (const char* fmt : {"svg", "png"}) {
    const std::string target = stem + "." + fmt;
    const std::string cmd = "dot -T" + std::string(fmt) + " " + shell_quote(out_path) + " -o " + shell_quote(target);
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("graphviz failed: " + cmd);
    std::cout << "wrote " << target << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ABBA behaviour network playground"};
  app.require_subcommand(1);

  auto* run_cmd = app.add_subcommand("run", "run a network in a scripted world");
  std::string net_path, script_path, trace_path, load_learnt, save_learnt;
  long long ticks = 0;
  int steps = 1;
  unsigned seed = 1;
  double noise = 0.0;
  run_cmd->add_option("network", net_path, "network YAML")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("--ticks", ticks, "ticks to run")->required()->check(CLI::NonNegativeNumber);
  auto* steps_opt = run_cmd->add_option("--steps-per-tick", steps, "spreading steps per tick (default: the network's)")
                        ->check(CLI::Range(0, 1000000));
  run_cmd->add_option("--script", script_path, "condition script YAML (tick -> FD -> confidence)")
      ->check(CLI::ExistingFile);
  run_cmd->add_option("--trace", trace_path, "JSONL trace, one record per tick");
  run_cmd->add_option("--seed", seed, "seed of the scripted world's noise");
  run_cmd->add_option("--noise", noise, "standard deviation of noise on scripted FDs (default 0)")
      ->check(CLI::Range(0.0, 1.0));
  run_cmd->add_option("--load-learnt", load_learnt, "learnt state to apply before the run")->check(CLI::ExistingFile);
  run_cmd->add_option("--save-learnt", save_learnt, "where to save the learnt state after the run");
  bool until_goals = false;
  run_cmd->add_flag("--until-goals", until_goals, "stop at the first tick at which every goal holds");

  auto* dot_cmd = app.add_subcommand("dot", "Graphviz of a network (SVG and PNG too when -o is given)");
  std::string dot_net, links, out_path;
  dot_cmd->add_option("network", dot_net, "network YAML")->required()->check(CLI::ExistingFile);
  dot_cmd->add_option("--links", links, "'derived' for successor/predecessor/conflictor links");
  dot_cmd->add_option("-o,--output", out_path, "output .dot file");

  CLI11_PARSE(app, argc, argv);
  try {
    if (run_cmd->parsed()) {
      std::optional<int> k;
      if (steps_opt->count() > 0) k = steps;
      return run(net_path, ticks, k, script_path, trace_path, seed, noise, load_learnt, save_learnt, until_goals);
    }
    return dot(dot_net, links, out_path);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
