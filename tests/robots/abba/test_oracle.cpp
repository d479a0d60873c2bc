// The sparse core against the straightforward dense implementation on random networks:
// the same activations and input terms after many steps and selections.
#include <gtest/gtest.h>

#include "tests/robots/abba/dense_reference.hpp"

namespace abba {
namespace {

TEST(Oracle, SparseMatchesDenseOnRandomNetworks) {
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    for (int n : {20, 60, 150}) {
      auto net = dense::random_network(n, n / 2 + 3, seed);
      auto d = dense::from_network(*net);
      for (int step = 0; step < 30; ++step) {
        net->spread_step();
        d.step();
        for (int m = 0; m < n; ++m) {
          const double scale = 1.0 + d.A[m];
          ASSERT_NEAR(net->activation(static_cast<CmId>(m)), d.A[m], 1e-9 * scale)
              << "seed " << seed << " n " << n << " step " << step << " cm " << m;
          for (int t = 0; t < kTermCount; ++t) {
            ASSERT_NEAR(net->input(static_cast<CmId>(m), static_cast<Term>(t)), d.terms[t][m],
                        1e-9 * (1.0 + std::abs(d.terms[t][m])))
                << "term " << t;
          }
        }
        // Selection without learning on both sides (the dense one does not learn), so
        // only compare until the first activation changes the correlations.
        if (net->active() == kNone) {
          net->select();
          d.select();
          ASSERT_EQ(static_cast<int>(net->active() == kNone ? -1 : static_cast<int>(net->active())), d.active);
          ASSERT_DOUBLE_EQ(net->theta(), d.theta);
        }
      }
    }
  }
}

TEST(Oracle, RandomNetworksHaveEveryKindOfLink) {
  auto net = dense::random_network(200, 100, 7);
  EXPECT_GT(net->successor_links().size(), 100u);
  EXPECT_GT(net->conflictor_links().size(), 100u);
}

}  // namespace
}  // namespace abba
