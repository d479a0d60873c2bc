#pragma once
// Correlation learning (paper 3.1, spec "Correlation learning"), as pure functions so the
// arithmetic can be checked by hand.
#include "robots/abba/core/types.hpp"

namespace abba {

enum class Sample : std::uint8_t { BecameTrue, BecameFalse, RemainedTrue, RemainedFalse };

struct CorrCounts {
  double bt = 0.0, bf = 0.0, rt = 0.0, rf = 0.0;
  double total() const { return bt + bf + rt + rf; }
};

inline Sample classify(bool before, bool after) {
  if (before) return after ? Sample::RemainedTrue : Sample::BecameFalse;
  return after ? Sample::BecameTrue : Sample::RemainedFalse;
}

// corr = (2Bt + Rt)/(2N) - (2Bf + Rf)/(2N), 0 when N = 0. Computed as one quotient of the
// difference, which rounds once.
inline double correlation_of(const CorrCounts& c) {
  const double n = c.total();
  if (n <= 0.0) return 0.0;
  return ((2.0 * c.bt + c.rt) - (2.0 * c.bf + c.rf)) / (2.0 * n);
}

// Decays the counts by N/(N+1), N their sum before this sample, then counts the case.
inline void add_sample(CorrCounts& c, Sample s) {
  const double n = c.total();
  const double k = n / (n + 1.0);
  c.bt *= k;
  c.bf *= k;
  c.rt *= k;
  c.rf *= k;
  switch (s) {
    case Sample::BecameTrue: c.bt += 1.0; break;
    case Sample::BecameFalse: c.bf += 1.0; break;
    case Sample::RemainedTrue: c.rt += 1.0; break;
    case Sample::RemainedFalse: c.rf += 1.0; break;
  }
}

// The counts that stand for a designer's prior w of strength n0 (their correlation is w;
// the network stores w itself, because the quotient above can differ from w in the last
// bit).
inline CorrCounts prior_counts(double w, double n0) {
  CorrCounts c;
  c.bt = n0 * (w > 0.0 ? w : 0.0);
  c.bf = n0 * (w < 0.0 ? -w : 0.0);
  const double a = w < 0.0 ? -w : w;
  c.rt = n0 * (1.0 - a) / 2.0;
  c.rf = c.rt;
  return c;
}

}  // namespace abba
