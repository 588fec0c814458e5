// Flagged samples (pixel kFlaggedPixel) against dense matrices: P gives them
// zero rows and SystemMatrix marginalises them, so that A = P_gᵀ N_gg⁻¹ P_g
// and b = P_gᵀ N_gg⁻¹ d_g, N_gg the covariance of the unflagged samples g
// (N the covariance whose inverse the band N⁻¹ is): noise-free data come back
// exactly whatever the flagged samples hold, and the map noise is the
// optimum's, where zeroing the flagged samples would cost several times it.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/pcg.hpp"
#include "tiny_problem.hpp"

namespace mm {
namespace {

// A tiny scan with 10 % of its samples flagged at random and a chunk of 40
// flagged, the flagged samples' true pixels kept aside.
struct Flagged {
  test::TinyData data = test::tiny_data({300, 260}, 24, 5, 3);
  std::vector<int64_t> true_pixel = data.sky_pixel;
  std::vector<char> flag;
  Flagged() {
    std::mt19937_64 rng(3);
    std::bernoulli_distribution coin(0.1);
    for (std::size_t t = 0; t < data.sky_pixel.size(); ++t) {
      // The first 24 samples see every pixel once: keep them, so that each
      // pixel stays observed.
      const bool f = t >= 24 && (coin(rng) || (t >= 400 && t < 440));
      flag.push_back(f);
      if (f) data.sky_pixel[t] = kFlaggedPixel;
    }
  }
};

struct Operators {
  SerialCommunicator comm;
  FftPlanCache plans;
  Pointing pointing;
  std::unique_ptr<InverseNoise> noise;
  std::unique_ptr<PixelDomain> domain;
  std::unique_ptr<SystemMatrix> a;
  explicit Operators(const test::TinyData& d)
      : pointing(Pointing::build(d.sky_pixel, d.psi, 3, d.n_sky)) {
    std::vector<std::vector<double>> rows;
    for (std::size_t j = 0; j + 1 < d.interval_begin.size(); ++j)
      rows.push_back(inverse_noise_row([](double f) { return test::one_over_f_psd(f, 1.0); }, 10,
                                       d.interval_begin[j + 1] - d.interval_begin[j], {40, false}));
    noise = std::make_unique<InverseNoise>(d.interval_begin, std::move(rows), plans, 0);
    domain = std::make_unique<PixelDomain>(pointing.sky_pixels(), 3, comm);
    a = std::make_unique<SystemMatrix>(pointing, *noise, *domain, 1);
  }
};

// The dense P_g, N_gg⁻¹ and the zero-weight G N⁻¹ G of a Flagged scan.
struct Dense {
  Eigen::MatrixXd p, ninv, n, pg, ngg_inv;
  std::vector<Eigen::Index> kept;
  Dense(const Flagged& f, const Operators& op)
      : p(test::dense_pointing(op.pointing)), ninv(test::dense_inverse_noise(*op.noise)), n(ninv.inverse()) {
    for (std::size_t t = 0; t < f.flag.size(); ++t)
      if (!f.flag[t]) kept.push_back(static_cast<Eigen::Index>(t));
    const auto g = static_cast<Eigen::Index>(kept.size());
    Eigen::MatrixXd ngg(g, g);
    pg.resize(g, p.cols());
    for (Eigen::Index i = 0; i < g; ++i) {
      pg.row(i) = p.row(kept[static_cast<std::size_t>(i)]);
      for (Eigen::Index j = 0; j < g; ++j)
        ngg(i, j) = n(kept[static_cast<std::size_t>(i)], kept[static_cast<std::size_t>(j)]);
    }
    ngg_inv = ngg.inverse();
  }
  Eigen::VectorXd unflagged(const std::vector<double>& d) const {
    Eigen::VectorXd out(static_cast<Eigen::Index>(kept.size()));
    for (std::size_t i = 0; i < kept.size(); ++i) out(static_cast<Eigen::Index>(i)) = d[static_cast<std::size_t>(kept[i])];
    return out;
  }
};

TEST(FlaggedSamples, AreMarginalisedOutOfAAndB) {
  const Flagged f;
  const Operators op(f.data);
  ASSERT_EQ(op.pointing.n_pixels(), 24u);
  const auto pix = op.pointing.pixel_index();
  for (std::size_t t = 0; t < f.flag.size(); ++t) EXPECT_EQ(pix[t] < 0, f.flag[t] != 0) << t;
  const Dense m(f, op);
  // b from data whose flagged samples hold anything.
  const auto d = test::random_vector(f.flag.size(), 8);
  std::vector<double> b(op.a->rows());
  op.a->rhs(d, b);
  const Eigen::VectorXd want_b = m.pg.transpose() * m.ngg_inv * m.unflagged(d);
  for (Eigen::Index i = 0; i < want_b.size(); ++i)
    ASSERT_NEAR(b[static_cast<std::size_t>(i)], want_b(i), 1e-10 * want_b.norm()) << i;
  const auto x = test::random_vector(op.a->cols(), 9);
  std::vector<double> ax(op.a->rows());
  op.a->apply(x, ax);
  const Eigen::VectorXd want_ax = m.pg.transpose() * m.ngg_inv * m.pg * test::as_eigen(x);
  for (Eigen::Index i = 0; i < want_ax.size(); ++i)
    ASSERT_NEAR(ax[static_cast<std::size_t>(i)], want_ax(i), 1e-10 * want_ax.norm()) << i;
  // Only the intervals asked for: the first alone.
  const std::vector<char> first{1, 0};
  op.a->apply_on_intervals(x, ax, first);
  const Eigen::Index n0 = static_cast<Eigen::Index>(f.data.interval_begin[1]);
  Eigen::MatrixXd p0 = m.p;
  p0.bottomRows(p0.rows() - n0).setZero();
  const Eigen::MatrixXd p0g = [&] {
    Eigen::MatrixXd out(m.pg.rows(), m.pg.cols());
    for (std::size_t i = 0; i < m.kept.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = p0.row(m.kept[i]);
    return out;
  }();
  const Eigen::VectorXd want_first = p0g.transpose() * m.ngg_inv * p0g * test::as_eigen(x);
  for (Eigen::Index i = 0; i < want_first.size(); ++i)
    ASSERT_NEAR(ax[static_cast<std::size_t>(i)], want_first(i), 1e-10 * want_first.norm()) << i;
}

// With two threads the products are the same to round-off.
TEST(FlaggedSamples, TwoThreadsGiveTheSameProduct) {
  const Flagged f;
  const Operators one(f.data);
  const SystemMatrix two(one.pointing, *one.noise, *one.domain, 2);
  const auto x = test::random_vector(one.a->cols(), 4);
  std::vector<double> y1(x.size()), y2(x.size());
  one.a->apply(x, y1);
  two.apply(x, y2);
  for (std::size_t i = 0; i < x.size(); ++i) ASSERT_NEAR(y1[i], y2[i], 1e-12 * (1 + std::abs(y1[i]))) << i;
}

// Noise-free data P s, with a glitch of 1e3 in every flagged sample
// (they keep their true pixels' signal too): PCG gives s to round-off.
TEST(FlaggedSamples, NoiseFreeDataGiveTheInputMapWhateverTheFlaggedSamplesHold) {
  const Flagged f;
  const Operators op(f.data);
  test::TinyData unflagged = f.data;
  unflagged.sky_pixel = f.true_pixel;
  const Pointing full = Pointing::build(unflagged.sky_pixel, unflagged.psi, 3, unflagged.n_sky);
  ASSERT_EQ(full.sky_pixels(), op.pointing.sky_pixels());  // the same columns
  const auto s = test::random_vector(full.cols(), 21);
  std::vector<double> d(full.rows());
  full.apply(s, d);
  for (std::size_t t = 0; t < d.size(); ++t)
    if (f.flag[t]) d[t] += 1e3;
  std::vector<double> b(op.a->rows());
  op.a->rhs(d, b);
  const BlockDiagonal bd = BlockDiagonal::from(PixelBlocks::accumulate(op.pointing, *op.noise));
  const SolveResult x = pcg(*op.a, bd, b, *op.domain, {1e-14, 2000});
  ASSERT_TRUE(x.converged()) << x.detail;
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_NEAR(x.x[i], s[i], 1e-9) << i;
}

// Why marginalise: zeroing the flagged samples (weight G N⁻¹ G, A = Pᵀ N⁻¹ P)
// keeps the map unbiased, but its map noise covariance
// A⁻¹ Pᵀ N⁻¹ (G N G) N⁻¹ P A⁻¹ is several times the optimum (P_gᵀ N_gg⁻¹ P_g)⁻¹,
// which the marginalised operators give.
TEST(FlaggedSamples, ZeroingThemInsteadWouldCostSeveralTimesTheOptimalMapVariance) {
  const Flagged f;
  const Operators op(f.data);
  const Dense m(f, op);
  const Eigen::MatrixXd optimum = (m.pg.transpose() * m.ngg_inv * m.pg).inverse();
  const Eigen::MatrixXd a_inv = (m.p.transpose() * m.ninv * m.p).inverse();
  Eigen::MatrixXd gng = Eigen::MatrixXd::Zero(m.n.rows(), m.n.cols());
  for (const Eigen::Index i : m.kept)
    for (const Eigen::Index j : m.kept) gng(i, j) = m.n(i, j);
  const Eigen::MatrixXd zero_weight = a_inv * m.p.transpose() * m.ninv * gng * m.ninv * m.p * a_inv;
  const double ratio = zero_weight.trace() / optimum.trace();
  std::printf("map variance, zero weight over the optimum: %.3f\n", ratio);
  EXPECT_GT(ratio, 2.0);
}

}  // namespace
}  // namespace mm
