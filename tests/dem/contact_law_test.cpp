// Contact kernels against their closed forms.
#include "pb/dem/contact_law.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <memory>
#include <numbers>
#include <random>

#include "pair_batch.hpp"

namespace {
using namespace pb::dem;
constexpr double kPi = std::numbers::pi;

PairLaw law(double gamma, double e = 0.5) {
  Material m{"m", 1000.0, 1e7, 0.25};
  Interaction in;
  in.restitution = e;
  in.friction = 0.5;
  in.surface_energy = gamma;
  return make_pair_law(m, m, in);
}

TEST(ContactLaw, EffectiveModuliFollowTheThesis) {
  Material a{"a", 1000, 1e7, 0.25}, b{"b", 1190, 1e8, 0.3};
  const PairLaw p = make_pair_law(a, b, Interaction{});
  const double Ea = a.youngs_modulus(), Eb = b.youngs_modulus();
  EXPECT_NEAR(p.E_star, 1 / ((1 - 0.0625) / Ea + (1 - 0.09) / Eb), 1e-6);
  // 1/G* = Σ (2 − ν)/G (thesis eq. 3.19) = Σ 2(2 − ν)(1 + ν)/E.
  EXPECT_NEAR(p.G_star, 1 / ((2 - 0.25) / 1e7 + (2 - 0.3) / 1e8), 1e-6);
  EXPECT_NEAR(damping_beta(1.0), 0.0, 1e-15);
  EXPECT_NEAR(damping_beta(std::exp(-kPi)), -1 / std::sqrt(2.0), 1e-12);
}

TEST(ContactLaw, HertzForceAndFirstTouch) {
  const PairLaw p = law(0.0);
  ContactHistory h;
  ContactKinematics k{{0, 0, 1}, 1e-6, 2e-4, 1e-6, Eigen::Vector3d::Zero()};
  const auto c = evaluate_contact(p, k, 1e-7, h);
  EXPECT_NEAR(c.force.z(), 4.0 / 3.0 * p.E_star * std::sqrt(2e-4) * std::pow(1e-6, 1.5), 1e-15);
  EXPECT_NEAR(hertz_force(p.E_star, 2e-4, 1e-6), c.force.z(), 1e-15);
  k.delta = 0.0;
  EXPECT_FALSE(evaluate_contact(p, k, 1e-7, h).active);
  k.delta = 1e-15;
  EXPECT_LT(evaluate_contact(p, k, 1e-7, h).force.norm(), 1e-12);  // continuous at first touch
}

TEST(ContactLaw, CoulombCapAndSpringReset) {
  const PairLaw p = law(0.0, 1.0);
  ContactHistory h;
  ContactKinematics k{{0, 0, 1}, 1e-6, 2e-4, 1e-6, Eigen::Vector3d(1.0, 0, 0)};  // fast slip
  const auto c = evaluate_contact(p, k, 1e-4, h);
  const double fn = c.force.z();
  EXPECT_NEAR(std::hypot(c.force.x(), c.force.y()), 0.5 * fn, 1e-12 * fn);
  EXPECT_LT(c.force.x(), 0.0);  // opposes the slip
  // The spring is reset to what the cap can hold.
  EXPECT_NEAR(h.xi.norm() * 8 * p.G_star * std::sqrt(2e-4 * 1e-6), 0.5 * fn, 1e-9 * fn);
}

TEST(ContactLaw, JkrCurveAtSampledPoints) {
  const double gamma = 0.2, R = 2e-4;
  const PairLaw p = law(gamma, 1.0);  // no damping: pure curve
  const double a_c = jkr_break_radius(R, p.E_star, gamma);
  // Force at the break point −1.5πγR*, curve minimum −3πγR*.
  EXPECT_NEAR(jkr_force(a_c, R, p.E_star, gamma) / (-1.5 * kPi * gamma * R), 1.0, 1e-3);
  double fmin = 0;
  for (double a = a_c; a < 20 * a_c; a += a_c * 1e-3) fmin = std::min(fmin, jkr_force(a, R, p.E_star, gamma));
  EXPECT_NEAR(fmin / (-3 * kPi * gamma * R), 1.0, 1e-4);
  // The kernel's normal force follows F(a(δ)) on the stable branch.
  const double a_m = std::pow(0.25 * std::sqrt(4 * kPi * gamma / p.E_star) * R, 2.0 / 3.0);
  for (double a : {1.3 * a_m, 1.5 * a_m, 3 * a_m, 10 * a_m}) {
    const double delta = jkr_overlap(a, R, p.E_star, gamma);
    ASSERT_GT(delta, jkr_break_overlap(R, p.E_star, gamma));
    EXPECT_NEAR(jkr_contact_radius(delta, R, p.E_star, gamma) / a, 1.0, 1e-9);
    ContactHistory h;
    h.bonded = true;
    ContactKinematics k{{0, 0, 1}, delta, R, 1e-6, Eigen::Vector3d::Zero()};
    const auto c = evaluate_contact(p, k, 1e-7, h);
    ASSERT_TRUE(c.active);
    EXPECT_NEAR(c.force.z(), jkr_force(a, R, p.E_star, gamma), 1e-9 * kPi * gamma * R);
  }
  // Attraction is kept down to δ_c, then the bond breaks; unbonded gaps attract nothing.
  const double dc = jkr_break_overlap(R, p.E_star, gamma);
  ContactHistory h;
  h.bonded = true;
  ContactKinematics k{{0, 0, 1}, 0.9999 * dc, R, 1e-6, Eigen::Vector3d::Zero()};
  EXPECT_TRUE(evaluate_contact(p, k, 1e-7, h).active);
  k.delta = 1.0001 * dc;
  EXPECT_FALSE(evaluate_contact(p, k, 1e-7, h).active);
  EXPECT_FALSE(h.bonded);
  k.delta = 0.5 * dc;
  EXPECT_FALSE(evaluate_contact(p, k, 1e-7, h).active);
}

TEST(ContactLaw, RollingTorqueOpposesSpin) {
  const Eigen::Vector3d w(0, 3, 0);
  const auto t = rolling_torque(0.05, 2.0, 1e-3, spin_direction(w));
  EXPECT_NEAR(t.y(), -0.05 * 2.0 * 1e-3, 1e-18);
  EXPECT_NEAR(t.x(), 0.0, 1e-30);
  EXPECT_NEAR(rolling_torque(0.05, 2.0, 1e-3, spin_direction(w), 2e-5).y(), -2e-5, 1e-18);  // capped
  EXPECT_EQ(rolling_torque(0.05, 2.0, 1e-3, spin_direction(Eigen::Vector3d::Zero())), Eigen::Vector3d::Zero());
}

/// Tallies of a batch-kernel-versus-evaluate_contact() comparison over a batch's lanes.
struct LaneTally {
  int touching = 0, sliding = 0, over = 0;
};

/// Lane c of `b` against the scalar law's result r (h: the spring it left): the contact
/// state, the force and ξ to 10⁻¹²; counts the lane as touching, sliding (|F_t| at the
/// Coulomb cap) and over the overlap limit.
void expect_lane_matches(const PairBatch& b, int c, const ContactResult& r, const ContactHistory& h,
                         const Eigen::Vector3d& nrm, double mu, bool over_limit, LaneTally& t) {
  ASSERT_EQ(b.touching[c] != 0.0, r.active) << "lane " << c;
  const Eigen::Vector3d f(b.fx[c], b.fy[c], b.fz[c]), xi(b.xix[c], b.xiy[c], b.xiz[c]);
  const double scale = std::max(1e-12, r.force.norm());
  EXPECT_LT((f - r.force).norm(), 1e-12 * scale) << "lane " << c;
  EXPECT_LT((xi - h.xi).norm(), 1e-12 * std::max(1e-15, h.xi.norm())) << "lane " << c;
  t.touching += r.active;
  t.over += r.active && over_limit;
  const Eigen::Vector3d ft = r.force - r.force.dot(nrm) * nrm;
  t.sliding += r.active && ft.norm() > 0.999 * mu * r.fn_magnitude;
}

/// The kernel's overlap count is the expected one, and the lanes covered every case: above
/// and below the overlap limit, touching and apart, both sides of the Coulomb cap.
void expect_every_kind_of_lane(const LaneTally& t, int over, int n) {
  EXPECT_EQ(over, t.over);
  EXPECT_GT(over, 0);
  EXPECT_LT(over, t.touching);
  EXPECT_GT(t.touching, 3 * n / 5);  // the 30 of 50 lanes this held at 64-lane batches
  EXPECT_LT(t.touching, n);
  EXPECT_GT(t.sliding, n / 10);  // and 5 of 50
  EXPECT_LT(t.sliding, t.touching);
}

// The engine's vectorised batch kernel is the same law as evaluate_contact() and
// rolling_torque(), lane by lane: random pairs (touching and apart, sticking and sliding,
// with and without a spring history, sphere and clump elements, capped and free rolling
// torques).
TEST(ContactLaw, BatchKernelMatchesEvaluateContact) {
  Interaction in;
  in.restitution = 0.4;
  in.friction = 0.3;
  in.rolling_friction = 0.2;
  const Material m{"m", 2500.0, 1e7, 0.25};
  const PairLaw law = make_pair_law(m, m, in);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&](double s) { return Eigen::Vector3d(s * u(rng), s * u(rng), s * u(rng)); };
  auto batch = std::make_unique<PairBatch>();
  PairBatch& b = *batch;
  b.fill_law(law);
  const int n = PairBatch::kSize - 3;  // not a multiple of the vector width: the scalar tail too
  const double dt = 1e-6;
  std::vector<ContactHistory> hist(n);
  std::vector<Eigen::Vector3d> d(n), dv(n), wi(n), wj(n), hi(n), hj(n), ai(n), aj(n);
  std::vector<double> ri(n), rj(n), mi(n), mj(n), capi(n), capj(n);
  for (int c = 0; c < n; ++c) {
    ri[c] = 5e-4 * (1 + 0.5 * u(rng)), rj[c] = 5e-4 * (1 + 0.5 * u(rng));
    mi[c] = 1e-6 * (1.5 + u(rng)), mj[c] = 1e-6 * (1.5 + u(rng));
    const double gap = (c % 5 == 0 ? 1e-5 : -2e-5) * (1.2 + u(rng));  // every fifth pair apart
    d[c] = (ri[c] + rj[c] + gap) * vec(1.0).normalized();
    dv[c] = vec(c % 2 ? 0.5 : 1e-3), wi[c] = vec(100), wj[c] = vec(100);  // fast pairs slide, slow ones stick
    if (c % 3) hist[c].xi = vec(1e-6);
    hi[c] = spin_direction(wi[c]), hj[c] = spin_direction(wj[c]);  // the kernel's ω̂, from ω
    capi[c] = c % 4 ? HUGE_VAL : 1e-8, capj[c] = c % 7 ? HUGE_VAL : 1e-8;  // some torques capped
    ai[c] = c % 2 ? vec(3e-4) : Eigen::Vector3d::Zero(), aj[c] = c % 3 ? Eigen::Vector3d::Zero() : vec(3e-4);
  }
  auto fill = [&](PairBatch& lanes) {
    for (int c = 0; c < n; ++c) {
      lanes.dx[c] = d[c].x(), lanes.dy[c] = d[c].y(), lanes.dz[c] = d[c].z(), lanes.ri[c] = ri[c], lanes.rj[c] = rj[c], lanes.mi[c] = mi[c], lanes.mj[c] = mj[c];
      lanes.dvx[c] = dv[c].x(), lanes.dvy[c] = dv[c].y(), lanes.dvz[c] = dv[c].z();
      lanes.wix[c] = wi[c].x(), lanes.wiy[c] = wi[c].y(), lanes.wiz[c] = wi[c].z(), lanes.wjx[c] = wj[c].x(), lanes.wjy[c] = wj[c].y(), lanes.wjz[c] = wj[c].z();
      lanes.xix[c] = hist[c].xi.x(), lanes.xiy[c] = hist[c].xi.y(), lanes.xiz[c] = hist[c].xi.z();
      lanes.capi[c] = capi[c], lanes.capj[c] = capj[c];
      lanes.iwi[c] = inverse_spin_rate(wi[c].squaredNorm()), lanes.iwj[c] = inverse_spin_rate(wj[c].squaredNorm());
      lanes.aix[c] = ai[c].x(), lanes.aiy[c] = ai[c].y(), lanes.aiz[c] = ai[c].z(), lanes.hasi[c] = c % 2 ? 1.0 : 0.0;
      lanes.ajx[c] = aj[c].x(), lanes.ajy[c] = aj[c].y(), lanes.ajz[c] = aj[c].z(), lanes.hasj[c] = c % 3 ? 0.0 : 1.0;
    }
  };
  fill(b);
  const int over = hertz_mindlin_batch(b, n, dt, 0.05);
  LaneTally tally;
  int capped = 0;
  for (int c = 0; c < n; ++c) {
    const double dist = d[c].norm(), delta = ri[c] + rj[c] - dist;
    const Eigen::Vector3d nrm = d[c] / dist;
    const double li = ri[c] - 0.5 * delta, lj = rj[c] - 0.5 * delta;
    const ContactKinematics k{nrm, delta, ri[c] * rj[c] / (ri[c] + rj[c]), mi[c] * mj[c] / (mi[c] + mj[c]),
                              dv[c] - (li * wi[c] + lj * wj[c]).cross(nrm)};
    ContactHistory h = hist[c];
    const ContactResult r = evaluate_contact(law, k, dt, h);
    ASSERT_NO_FATAL_FAILURE(
        expect_lane_matches(b, c, r, h, nrm, law.mu, delta > 0.05 * std::min(ri[c], rj[c]), tally));
    if (!r.active) continue;
    const double scale = std::max(1e-12, r.force.norm());
    // Torques about the element centres: contact force at the contact point plus rolling
    // friction with the lever from the body centre (|arm − l n| for a clump element).
    const double lever_i = c % 2 ? (ai[c] - li * nrm).norm() : li, lever_j = c % 3 ? lj : (aj[c] + lj * nrm).norm();
    const Eigen::Vector3d ti = -li * nrm.cross(r.force) + rolling_torque(law.mu_r, r.fn_magnitude, lever_i, hi[c], capi[c]);
    const Eigen::Vector3d tj = -lj * nrm.cross(r.force) + rolling_torque(law.mu_r, r.fn_magnitude, lever_j, hj[c], capj[c]);
    const double tscale = scale * 1e-3;
    EXPECT_LT((Eigen::Vector3d(b.tix[c], b.tiy[c], b.tiz[c]) - ti).norm(), 1e-12 * tscale) << "pair " << c;
    EXPECT_LT((Eigen::Vector3d(b.tjx[c], b.tjy[c], b.tjz[c]) - tj).norm(), 1e-12 * tscale) << "pair " << c;
    capped += capi[c] < 1.0 && law.mu_r * r.fn_magnitude * lever_i > 1e-8;
  }
  expect_every_kind_of_lane(tally, over, n);
  EXPECT_GT(capped, 0);  // and a capped rolling torque

  // The sphere-only variant (arms = false) equals the general one on lanes without arms.
  auto spheres = std::make_unique<PairBatch>(), general = std::make_unique<PairBatch>();
  for (PairBatch* p : {spheres.get(), general.get()}) {
    p->fill_law(law);
    fill(*p);
    for (int c = 0; c < n; ++c) p->hasi[c] = p->hasj[c] = 0.0;
  }
  hertz_mindlin_batch(*spheres, n, dt, 0.05, /*arms=*/false);
  hertz_mindlin_batch(*general, n, dt, 0.05, /*arms=*/true);
  for (int c = 0; c < n; ++c) {
    EXPECT_EQ(spheres->tix[c], general->tix[c]) << "pair " << c;
    EXPECT_EQ(spheres->tjz[c], general->tjz[c]) << "pair " << c;
    EXPECT_EQ(spheres->fy[c], general->fy[c]) << "pair " << c;
  }
}

// The wall variant: lanes are element–wall contacts with the normal and the centre's
// distance given; R* = r and m* = m (the wall of infinite radius and mass, as the engine's
// scalar wall contact), torque on the element only.
TEST(ContactLaw, WallBatchKernelMatchesEvaluateContact) {
  Interaction in;
  in.restitution = 0.4;
  in.friction = 0.3;
  in.rolling_friction = 0.2;
  const Material m{"m", 2500.0, 1e7, 0.25}, wall{"wall", 1190.0, 1.2e9, 0.37};
  const PairLaw law = make_pair_law(m, wall, in);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&](double s) { return Eigen::Vector3d(s * u(rng), s * u(rng), s * u(rng)); };
  auto batch = std::make_unique<PairBatch>();
  PairBatch& b = *batch;
  const int n = PairBatch::kSize - 5;
  const double dt = 1e-6;
  std::vector<ContactHistory> hist(n);
  std::vector<Eigen::Vector3d> nrm(n), dv(n), w(n), arm(n);
  std::vector<double> r(n), mass(n), gap(n), cap(n);
  for (int c = 0; c < n; ++c) {
    r[c] = 5e-4 * (1 + 0.5 * u(rng)), mass[c] = 1e-6 * (1.5 + u(rng));
    gap[c] = r[c] + (c % 6 == 0 ? 1e-5 : -1e-5) * (1.2 + u(rng));  // every sixth lane apart
    nrm[c] = vec(1.0).normalized();
    dv[c] = vec(c % 2 ? 0.5 : 1e-3), w[c] = vec(100);
    if (c % 3) hist[c].xi = vec(1e-6);
    cap[c] = c % 4 ? HUGE_VAL : 1e-8;
    arm[c] = c % 2 ? vec(3e-4) : Eigen::Vector3d::Zero();
    b.dx[c] = nrm[c].x(), b.dy[c] = nrm[c].y(), b.dz[c] = nrm[c].z(), b.ri[c] = r[c], b.rj[c] = gap[c], b.mi[c] = mass[c];
    b.dvx[c] = dv[c].x(), b.dvy[c] = dv[c].y(), b.dvz[c] = dv[c].z(), b.wix[c] = w[c].x(), b.wiy[c] = w[c].y(), b.wiz[c] = w[c].z();
    b.xix[c] = hist[c].xi.x(), b.xiy[c] = hist[c].xi.y(), b.xiz[c] = hist[c].xi.z(), b.capi[c] = cap[c];
    b.aix[c] = arm[c].x(), b.aiy[c] = arm[c].y(), b.aiz[c] = arm[c].z(), b.hasi[c] = c % 2 ? 1.0 : 0.0;
  }
  b.fill_law(law);
  const int over = hertz_mindlin_wall_batch(b, n, dt, 0.02);
  LaneTally tally;
  for (int c = 0; c < n; ++c) {
    const double delta = r[c] - gap[c], li = r[c] - 0.5 * delta;
    const ContactKinematics k{nrm[c], delta, r[c], mass[c], dv[c] - li * w[c].cross(nrm[c])};
    ContactHistory h = hist[c];
    const ContactResult res = evaluate_contact(law, k, dt, h);
    ASSERT_NO_FATAL_FAILURE(expect_lane_matches(b, c, res, h, nrm[c], law.mu, delta > 0.02 * r[c], tally));
    if (!res.active) continue;
    const double scale = std::max(1e-12, res.force.norm());
    const double lever = c % 2 ? (arm[c] - li * nrm[c]).norm() : li;
    const Eigen::Vector3d ti = -li * nrm[c].cross(res.force) + rolling_torque(law.mu_r, res.fn_magnitude, lever, spin_direction(w[c]), cap[c]);
    EXPECT_LT((Eigen::Vector3d(b.tix[c], b.tiy[c], b.tiz[c]) - ti).norm(), 1e-15 * scale) << "lane " << c;
  }
  expect_every_kind_of_lane(tally, over, n);
}

// JKR lanes in the batch kernels (pairs and walls), mixed with Hertz lanes in one batch,
// against evaluate_contact(): new bonds, bonded contacts warm-started from their last root
// (0.5 % off, more than a step moves it), bonded gaps down to δ_c, and bonds that break. The
// lanes are gathered as the engine gathers them (jkr_start(), set_jkr(), jkr_keep()).
TEST(ContactLaw, CohesiveBatchKernelsMatchEvaluateContact) {
  const PairLaw jkr = law(0.2, 0.4), hertz = law(0.0, 0.4);
  for (bool wall : {false, true}) {
    std::mt19937_64 rng(wall ? 14 : 13);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto vec = [&](double s) { return Eigen::Vector3d(s * u(rng), s * u(rng), s * u(rng)); };
    auto batch = std::make_unique<PairBatch>();
    PairBatch& b = *batch;
    const int n = PairBatch::kSize;  // contacts; the lanes are those the gather keeps
    const double dt = 1e-6;
    std::vector<ContactHistory> hist(n);
    std::vector<Eigen::Vector3d> nrm(n), dv(n);
    std::vector<double> ri(n), rj(n), delta(n), m(n);
    std::vector<const PairLaw*> lane_law(n);
    int lanes = 0, bonded_gaps = 0, broken = 0, new_bonds = 0;
    std::vector<int> lane_of(n, -1);
    for (int c = 0; c < n; ++c) {
      ri[c] = 5e-4 * (1 + 0.3 * u(rng)), rj[c] = wall ? 0.0 : 5e-4 * (1 + 0.3 * u(rng)), m[c] = 1e-6 * (1.5 + u(rng));
      const double R = wall ? ri[c] : ri[c] * rj[c] / (ri[c] + rj[c]);
      const PairLaw& l = c % 2 ? hertz : jkr;
      lane_law[c] = &l;
      const double dc = jkr_break_overlap(R, l.E_star, jkr.gamma);
      const int kind = (c / 2) % 4;  // JKR lanes: new bond, warm bonded, bonded gap, broken
      delta[c] = kind == 0 ? 2e-6 * (1.2 + u(rng)) : kind == 1 ? 4e-6 * (1.2 + u(rng)) : kind == 2 ? 0.5 * dc * (1 + 0.9 * u(rng)) : 1.2 * dc;
      if (c % 2 == 1) delta[c] = 3e-6 * u(rng);  // Hertz lanes, touching or not
      if (c % 2 == 0 && kind > 0) {
        hist[c].bonded = true;
        const double root = std::sqrt(jkr_contact_radius(kind == 3 ? 0.9 * dc : delta[c], R, l.E_star, jkr.gamma));
        hist[c].jkr_root = static_cast<float>(root * (1 + 0.005 * u(rng)));
      }
      if (c % 3) hist[c].xi = vec(1e-7);
      nrm[c] = vec(1.0).normalized(), dv[c] = vec(c % 4 ? 0.3 : 1e-3);
      // The gather: a JKR contact apart and not bonded is not a lane.
      if (c % 2 == 0 && !hist[c].bonded && delta[c] < 0.0) continue;
      const int k = lanes++;
      lane_of[c] = k;
      if (wall) {
        b.dx[k] = nrm[c].x(), b.dy[k] = nrm[c].y(), b.dz[k] = nrm[c].z(), b.rj[k] = ri[c] - delta[c];
      } else {
        const Eigen::Vector3d d = (ri[c] + rj[c] - delta[c]) * nrm[c];
        b.dx[k] = d.x(), b.dy[k] = d.y(), b.dz[k] = d.z(), b.rj[k] = rj[c];
        b.mj[k] = m[c];
      }
      b.ri[k] = ri[c], b.mi[k] = m[c];
      b.dvx[k] = dv[c].x(), b.dvy[k] = dv[c].y(), b.dvz[k] = dv[c].z();
      b.wix[k] = b.wiy[k] = b.wiz[k] = b.wjx[k] = b.wjy[k] = b.wjz[k] = 0.0;
      b.iwi[k] = b.iwj[k] = 0.0;  // no spin
      b.xix[k] = hist[c].xi.x(), b.xiy[k] = hist[c].xi.y(), b.xiz[k] = hist[c].xi.z();
      b.capi[k] = b.capj[k] = HUGE_VAL, b.hasi[k] = b.hasj[k] = 0.0;
      b.E_star[k] = l.E_star, b.G_star[k] = l.G_star, b.beta[k] = l.beta, b.mu[k] = l.mu;
      b.root_st_over_sn[k] = l.root_st_over_sn, b.mu_r[k] = l.mu_r, b.gamma[k] = l.gamma;
      if (l.gamma > 0.0)
        b.set_jkr(k, true, hist[c].bonded, jkr_start(hist[c], R, l.E_star, l.gamma, [&] { return delta[c]; }));
      else
        b.set_jkr(k, false);
    }
    if (wall)
      hertz_mindlin_wall_batch(b, lanes, dt, 0.05, false, true);
    else
      hertz_mindlin_batch(b, lanes, dt, 0.05, false, true);
    for (int c = 0; c < n; ++c) {
      const PairLaw& l = *lane_law[c];
      const double R = wall ? ri[c] : ri[c] * rj[c] / (ri[c] + rj[c]);
      const double mass = wall ? m[c] : 0.5 * m[c];
      // The kernel's lanes see n from the element to i and v_rel = dv (no spin).
      const ContactKinematics k{nrm[c], delta[c], R, mass, dv[c]};
      ContactHistory h = hist[c];
      const ContactResult r = evaluate_contact(l, k, dt, h);
      const int lane = lane_of[c];
      if (lane < 0) {
        EXPECT_FALSE(r.active) << "contact " << c;
        continue;
      }
      ContactHistory kept = hist[c];
      const bool touching = b.touching[lane] != 0.0;
      ASSERT_EQ(touching, r.active) << (wall ? "wall " : "pair ") << c;
      if (l.gamma > 0.0) jkr_keep(kept, touching, b.jkr_root[lane]);
      EXPECT_EQ(kept.bonded, h.bonded) << "contact " << c;
      EXPECT_EQ(kept.jkr_root, h.jkr_root) << "contact " << c;
      const Eigen::Vector3d f(b.fx[lane], b.fy[lane], b.fz[lane]);
      EXPECT_LT((f - r.force).norm(), 1e-12 * std::max(1e-12, r.force.norm())) << "contact " << c;
      if (l.gamma == 0.0) continue;
      const int kind = (c / 2) % 4;
      new_bonds += kind == 0 && touching;
      bonded_gaps += kind == 2 && touching && delta[c] < 0.0;
      broken += kind == 3 && !touching && !h.bonded;
      // Three Newton steps from the start reach the root; the normal force is the JKR curve.
      if (touching) {
        const double a = jkr_contact_radius(delta[c], R, l.E_star, l.gamma);
        EXPECT_NEAR(static_cast<double>(h.jkr_root) * h.jkr_root / a, 1.0, 1e-6) << "contact " << c;
        EXPECT_NEAR(f.dot(nrm[c]),
                    jkr_force(a, R, l.E_star, l.gamma) + 2 * kSqrt5over6 * l.beta * std::sqrt(2 * l.E_star * a * mass) * dv[c].dot(nrm[c]),
                    1e-9 * (std::abs(f.dot(nrm[c])) + kPi * l.gamma * R)) << "contact " << c;
      }
    }
    EXPECT_GT(new_bonds, 2);
    EXPECT_GT(bonded_gaps, 2);
    EXPECT_GT(broken, 2);
  }
}

}  // namespace

namespace {

// One full Hertz impact integrated by substep_normal() in one long call (4000 even
// sub-steps' worth, as 500 calls of 8) gives the input restitution: the two-body law the
// engine's sub-stepped lanes integrate is the per-step law's.
TEST(ContactLaw, SubstepNormalIntegratesAnImpactToItsRestitution) {
  for (double e : {0.1, 0.5, 0.9}) {
    const PairLaw p = law(0.0, e);
    const double R = 2.5e-4, m = 1e-6, v = 0.5;
    const double tc = hertz_contact_time(m, R, p.E_star, v), h = 4 * tc / 500;
    double d = 0.0, u = v;
    for (int k = 0; k < 500 && (k == 0 || d > 0.0); ++k) {
      const NormalMotion nm = substep_normal<8, false>(p.E_star, p.beta, R, m, d, u, 0.0, h);
      // Free of other forces, δ moves by u h less the contact's displacement, δ' by −J.
      d += u * h - nm.P;
      u -= nm.J;
    }
    EXPECT_NEAR(-u / v, e, 0.003 * e) << "e = " << e;
  }
}

// The batch kernel with sub-steps: a plain Hertz lane new at this pass and approaching is
// sub-stepped (its normal force leaves f for the impulse, which substep_normal() from the
// onset gives), a slow new one, a JKR one and a clump element's are not; a lane whose
// sub-stepped passes ran out takes back half a step of its force.
TEST(ContactLaw, BatchKernelSubstepsImpactsOnly) {
  auto batch = std::make_unique<PairBatch>();
  PairBatch& b = *batch;
  const PairLaw p = law(0.0, 0.3);
  b.fill_law(p);
  const std::vector<int> body{0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  const std::vector<Eigen::Vector3d> zero(10, Eigen::Vector3d::Zero());
  const std::vector<double> inv_mass(10, 1e6);
  b.acc = {body.data(), zero.data(), zero.data(), inv_mass.data(), 1.0 / 2e-6};
  const double r = 5e-4, m = 1e-6, dt = 2e-6, delta = 1e-7;
  const int n = 5;
  for (int c = 0; c < n; ++c) {
    b.dx[c] = 0, b.dy[c] = 0, b.dz[c] = 2 * r - delta, b.ri[c] = r, b.rj[c] = r, b.mi[c] = m, b.mj[c] = m;
    b.dvx[c] = 0, b.dvy[c] = 0, b.dvz[c] = -0.5;  // approaching at 0.5 m/s
    b.wix[c] = b.wiy[c] = b.wiz[c] = b.wjx[c] = b.wjy[c] = b.wjz[c] = 0;
    b.iwi[c] = b.iwj[c] = 0;
    b.xix[c] = b.xiy[c] = b.xiz[c] = 0;
    b.capi[c] = b.capj[c] = HUGE_VAL;
    b.aix[c] = b.aiy[c] = b.aiz[c] = b.ajx[c] = b.ajy[c] = b.ajz[c] = 0, b.hasi[c] = 0, b.hasj[c] = 0;
    b.ei[c] = 2 * c, b.ej[c] = 2 * c + 1, b.ongoing[c] = 0, b.fprev[c] = 0, b.steps_left[c] = 0;
    b.set_jkr(c, false);
  }
  b.dvz[1] = -1e-9;                          // creeping: its Hertz time spans far more than 60 steps
  b.hasi[2] = 1;                             // a clump element
  b.ongoing[3] = 1, b.steps_left[3] = 0;     // sub-stepped until the last pass
  b.ongoing[4] = 1, b.steps_left[4] = 3;     // still sub-stepped, not new
  hertz_mindlin_batch(b, n, dt, 0.3, true, false, true);
  const double R = r / 2, meff = m / 2, rate = 0.5;
  const double fn = 4.0 / 3.0 * p.E_star * std::sqrt(R) * delta * std::sqrt(delta) -
                    2.0 * kSqrt5over6 * p.beta * std::sqrt(2.0 * p.E_star * std::sqrt(R * delta) * meff) * rate;
  // Lane 0: from the onset a time δ/δ' ago.
  const double tau = delta / rate;
  const NormalMotion nm = substep_normal<8, true>(p.E_star, p.beta, R, meff, 0.0, rate, 0.0, dt + tau);
  EXPECT_EQ(b.sub[0], 1.0);
  EXPECT_NEAR(b.jz[0], meff * nm.J, 1e-12 * meff * nm.J);
  EXPECT_NEAR(b.pz[0], meff * (nm.P - dt * nm.J), 1e-9 * std::abs(meff * (nm.P - dt * nm.J)));
  EXPECT_NEAR(b.fz[0], 0.0, 1e-15);  // no normal force per step
  EXPECT_GT(b.steps_left[0], 10.0);  // its impact: twice its Hertz time
  EXPECT_LT(b.steps_left[0], 2.0 * hertz_contact_time(meff, R, p.E_star, rate) / dt);
  // Lanes 1 and 2: per step, the force in f.
  for (int c : {1, 2}) {
    EXPECT_EQ(b.sub[c], 0.0) << c;
    EXPECT_EQ(b.steps_left[c], -1.0) << c;
    EXPECT_GT(b.fz[c], 0.0) << c;
    EXPECT_EQ(b.impulse[c], 0.0) << c;  // no impulse (J and P are read where this is 1)
  }
  // Lane 3: per step from now, taking back F dt/2.
  EXPECT_EQ(b.sub[3], 0.0);
  EXPECT_NEAR(b.fz[3], fn, 1e-9 * fn);
  EXPECT_NEAR(b.jz[3], -0.5 * dt * fn, 1e-9 * dt * fn);
  // Lane 4: sub-stepped, one pass fewer left.
  EXPECT_EQ(b.sub[4], 1.0);
  EXPECT_EQ(b.steps_left[4], 2.0);
  const NormalMotion on = substep_normal<4, false>(p.E_star, p.beta, R, meff, delta, rate, 0.0, dt);
  EXPECT_NEAR(b.jz[4], meff * on.J, 1e-12 * meff * on.J);
}

}  // namespace
