#pragma once
// A PID controller with the derivative supplied by the caller (from the filter's state,
// not a differenced noisy error), output clamping and anti-windup by conditional
// integration.
namespace flo {

struct PidConfig {
  double kp = 0, ki = 0, kd = 0;
  double out_min = -1e9, out_max = 1e9;
  double i_limit = 1e9;  // |integral| bound
};

class Pid {
 public:
  explicit Pid(PidConfig cfg = {}) : cfg_(cfg) {}
  // error e and its rate de/dt; returns the clamped output.
  double update(double e, double de, double dt);
  void reset() { integral_ = 0; }
  double integral() const { return integral_; }
  const PidConfig& config() const { return cfg_; }

 private:
  PidConfig cfg_;
  double integral_ = 0;
};

}  // namespace flo
