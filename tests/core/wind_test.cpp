// The wind field against the Dryden model's own statistics (docs/realism.md): the sampled
// standard deviation is sigma at every step size, the correlation at one step and the spectrum
// are the continuous model's, and the low-altitude rules give the handbook's numbers.
#include "quadsmc/environment/wind.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <unsupported/Eigen/FFT>
#include <vector>

#include "quadsmc/common/validation.hpp"

namespace quadsmc {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

/// Dryden with the mean along world x (so u, v, w are world x, y, z), V = 10 m/s and short
/// scale lengths, so a run of a few thousand seconds spans thousands of correlation times.
WindConfig TestDryden() {
  WindConfig c;
  c.model = WindModel::kDryden;
  c.mean = Vec3(4.0, 0.0, 0.0);
  c.airspeed = 10.0;
  c.sigma = Vec3(1.0, 0.7, 0.4);
  c.length_scale = Vec3(2.0, 2.0, 1.0);
  c.seed = 7;
  return c;
}

/// n samples of the turbulence (wind minus its mean), one row per axis.
std::vector<std::vector<double>> Turbulence(const WindConfig& c, double h, std::size_t n) {
  WindField field(c, h);
  std::vector<std::vector<double>> x(3, std::vector<double>(n));
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 wind = field.Next() - c.mean;
    for (int i = 0; i < 3; ++i) x[i][k] = wind[i];
  }
  return x;
}

double Mean(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}
/// Second moment about zero (the turbulence's mean is zero by construction).
double Rms(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return std::sqrt(s / static_cast<double>(x.size()));
}
double LagOneCorrelation(const std::vector<double>& x) {
  double num = 0.0, den = 0.0;
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    num += x[k] * x[k + 1];
    den += x[k] * x[k];
  }
  return num / den;
}

// RotorPy's Tustin filter fed unscaled noise gives 0.012 sigma at 2 ms; here the sampled std is
// sigma at 1 ms, 20 ms and 0.5 s (r = V h / L from 0.005 to 5). The std of a sample std over a
// run of duration D is about sigma sqrt(T / (2 D)) with T = L / V = 0.2 s: about 1 % here, so 5 %
// is a four-sigma bound.
TEST(WindDryden, StdIsSigmaAtEveryStep) {
  const WindConfig c = TestDryden();
  struct Case {
    double h;
    std::size_t n;
  };
  for (const Case& k : {Case{1e-3, 2'000'000}, Case{2e-2, 200'000}, Case{0.5, 200'000}}) {
    const auto x = Turbulence(c, k.h, k.n);
    for (int i = 0; i < 3; ++i) {
      const double ratio = Rms(x[i]) / c.sigma[i];
      EXPECT_NEAR(ratio, 1.0, 0.05) << "h = " << k.h << " axis " << i;
      // Mean of the turbulence: its std is sigma sqrt(2 T / D) <= 0.02 sigma here.
      EXPECT_NEAR(Mean(x[i]) / c.sigma[i], 0.0, 0.08) << "h = " << k.h << " axis " << i;
      RecordProperty("std_ratio_h" + std::to_string(k.h) + "_axis" + std::to_string(i),
                     std::to_string(ratio));
    }
  }
}

// The filter states start from a draw of the stationary distribution: across seeds, the very
// first sample already has std sigma (no warm-up transient). 20000 seeds: a sample std's
// relative std is 1/sqrt(40000) = 0.5 %, so 3 % is a six-sigma bound.
TEST(WindDryden, FirstSampleIsStationary) {
  WindConfig c = TestDryden();
  const int seeds = 20'000;
  Vec3 sum2 = Vec3::Zero();
  for (int s = 0; s < seeds; ++s) {
    c.seed = 1000 + static_cast<std::uint64_t>(s);
    WindField field(c, 0.002);
    sum2 += (field.Next() - c.mean).cwiseAbs2();
  }
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(std::sqrt(sum2[i] / seeds) / c.sigma[i], 1.0, 0.03) << "axis " << i;
}

// The u samples are an AR(1) with coefficient exp(-V h / L_u); the v and w samples have the
// Dryden transverse correlation exp(-r) (1 - r / 2), r = V h / L (the filter's impulse response
// convolved with itself). At h = 20 ms: u 0.9048374, v 0.9048374 * 0.95, w 0.8187308 * 0.9. The
// estimate's std is about sqrt((1 - rho^2) / n) ~ 1e-3.
TEST(WindDryden, OneStepCorrelationIsTheModels) {
  const WindConfig c = TestDryden();
  const double h = 0.02;
  const auto x = Turbulence(c, h, 400'000);
  const double r_u = 10.0 * h / 2.0, r_w = 10.0 * h / 1.0;
  EXPECT_NEAR(LagOneCorrelation(x[0]), std::exp(-r_u), 4e-3);
  EXPECT_NEAR(LagOneCorrelation(x[1]), std::exp(-r_u) * (1.0 - r_u / 2.0), 4e-3);
  EXPECT_NEAR(LagOneCorrelation(x[2]), std::exp(-r_w) * (1.0 - r_w / 2.0), 4e-3);
  RecordProperty("rho_u", std::to_string(LagOneCorrelation(x[0])));
  RecordProperty("rho_w", std::to_string(LagOneCorrelation(x[2])));
}

/// One-sided PSD [(m/s)^2/Hz] of the continuous Dryden process at f [Hz]: 2 pi Phi(2 pi f), Phi
/// the MIL-F-8785C spectrum in rad/s (integral over [0, inf) = sigma^2).
double DrydenPsd(bool first_order, double sigma, double length, double speed, double f) {
  const double t = length / speed, x = 2.0 * kPi * f * t;
  if (first_order) return 4.0 * sigma * sigma * t / (1.0 + x * x);
  return 2.0 * sigma * sigma * t * (1.0 + 3.0 * x * x) / ((1.0 + x * x) * (1.0 + x * x));
}
/// The PSD of the samples at step h: the continuous PSD folded at the Nyquist frequency.
double SampledDrydenPsd(bool first_order, double sigma, double length, double speed, double h,
                        double f) {
  const double fs = 1.0 / h;
  double s = 0.0;
  for (int k = -200; k <= 200; ++k)
    s += DrydenPsd(first_order, sigma, length, speed, std::abs(f + k * fs));
  return s;
}

/// Averaged Hann-windowed periodograms (Welch without overlap), one-sided, bins 0..m/2.
std::vector<double> Welch(const std::vector<double>& x, std::size_t m, double h) {
  Eigen::FFT<double> fft;
  std::vector<double> window(m), segment(m), psd(m / 2 + 1, 0.0);
  std::vector<std::complex<double>> spectrum;
  double power = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    window[i] = 0.5 - 0.5 * std::cos(2.0 * kPi * static_cast<double>(i) / static_cast<double>(m));
    power += window[i] * window[i];
  }
  const std::size_t segments = x.size() / m;
  for (std::size_t s = 0; s < segments; ++s) {
    for (std::size_t i = 0; i < m; ++i) segment[i] = window[i] * x[s * m + i];
    fft.fwd(spectrum, segment);
    for (std::size_t b = 0; b <= m / 2; ++b) psd[b] += std::norm(spectrum[b]);
  }
  for (double& p : psd) p *= 2.0 * h / (power * static_cast<double>(segments));
  return psd;
}

// Band 0.1 Hz .. 20 Hz at h = 10 ms (Nyquist 50 Hz), cut into 8 log-spaced sub-bands; in each,
// the mean estimated PSD against the mean sampled Dryden PSD. 128 segments of 8192 samples: one
// bin's relative std is 1/sqrt(128) = 9 %, a sub-band of >= 7 bins has <= 3.4 %, so 10 % bounds
// estimation noise and the Hann window's smoothing over its +-2 bins (0.024 Hz) where the
// spectrum bends.
TEST(WindDryden, SpectrumIsDrydens) {
  WindConfig c = TestDryden();
  c.length_scale = Vec3(20.0, 5.0, 5.0);  // corners at 0.08 Hz (u) and 0.3 Hz (v, w)
  const double h = 0.01, speed = c.airspeed;
  const std::size_t m = 8192;
  const auto x = Turbulence(c, h, 128 * m);
  const double df = 1.0 / (static_cast<double>(m) * h);
  for (int axis : {0, 2}) {
    const std::vector<double> psd = Welch(x[axis], m, h);
    const double lo = 0.1, hi = 20.0;
    const int bands = 8;
    double worst = 0.0;
    for (int b = 0; b < bands; ++b) {
      const double f0 = lo * std::pow(hi / lo, static_cast<double>(b) / bands);
      const double f1 = lo * std::pow(hi / lo, static_cast<double>(b + 1) / bands);
      double est = 0.0, model = 0.0;
      int bins = 0;
      for (std::size_t i = 1; i < psd.size(); ++i) {
        const double f = static_cast<double>(i) * df;
        if (f < f0 || f >= f1) continue;
        est += psd[i];
        model += SampledDrydenPsd(axis == 0, c.sigma[axis], c.length_scale[axis], speed, h, f);
        ++bins;
      }
      ASSERT_GE(bins, 7);
      const double ratio = est / model;
      EXPECT_NEAR(ratio, 1.0, 0.10) << "axis " << axis << " band [" << f0 << ", " << f1 << ")";
      worst = std::max(worst, std::abs(ratio - 1.0));
      RecordProperty("psd_ratio_axis" + std::to_string(axis) + "_band" + std::to_string(b),
                     std::to_string(ratio));
    }
    RecordProperty("psd_worst_error_axis" + std::to_string(axis), std::to_string(worst));
  }
}

TEST(WindDryden, ReproducibleAndResettable) {
  const WindConfig c = TestDryden();
  WindField a(c, 0.002), b(c, 0.002);
  std::vector<Vec3> first;
  for (int k = 0; k < 1000; ++k) {
    first.push_back(a.Next());
    const Vec3 other = b.Next();
    for (int i = 0; i < 3; ++i) ASSERT_EQ(first.back()[i], other[i]);  // bit for bit
  }
  a.Reset();
  for (int k = 0; k < 1000; ++k) {
    const Vec3 again = a.Next();
    for (int i = 0; i < 3; ++i) ASSERT_EQ(first[k][i], again[i]);
  }
  WindConfig d = c;
  d.seed = 8;
  WindField e(d, 0.002);
  int same = 0;
  for (int k = 0; k < 1000; ++k) same += e.Next() == first[k];
  EXPECT_EQ(same, 0);
}

TEST(WindDryden, ZeroSigmaAxisIsTheMeanExactly) {
  WindConfig c = TestDryden();
  c.mean = Vec3(0.0, -3.0, 0.5);  // u along world -y, v along world +x (z cross u)
  c.sigma = Vec3(1.0, 0.0, 0.0);
  WindField field(c, 0.01);
  double spread = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const Vec3 w = field.Next();
    ASSERT_EQ(w[0], c.mean[0]);
    ASSERT_EQ(w[2], c.mean[2]);
    spread = std::max(spread, std::abs(w[1] - c.mean[1]));
  }
  EXPECT_GT(spread, 0.5);  // the u turbulence is on world y
  c.sigma = Vec3(0.0, 1.0, 0.0);
  WindField lateral(c, 0.01);
  for (int k = 0; k < 100; ++k) {
    const Vec3 w = lateral.Next();
    ASSERT_EQ(w[1], c.mean[1]);
    ASSERT_EQ(w[2], c.mean[2]);
  }
}

TEST(WindModels, NoneIsZeroAndConstantIsTheMean) {
  WindConfig c;
  c.mean = Vec3(1.0, -2.0, 0.25);
  WindField none(c, 0.01);
  EXPECT_FALSE(none.enabled());
  c.model = WindModel::kConstant;
  WindField constant(c, 0.01);
  EXPECT_TRUE(constant.enabled());
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(none.Next(), Vec3::Zero());
    EXPECT_EQ(constant.Next(), c.mean);
  }
}

// Low-altitude rules at h = 100 ft = 30.48 m with W20 = 10 m/s, by hand:
//   0.177 + 0.000823 * 100 = 0.2593; 0.2593^1.2 = 0.1979534; 0.2593^-0.4 = 1.7158487
//   L_u = L_v = 100 / 0.1979534 = 505.16933 ft = 153.97561 m; L_w = 100 ft = 30.48 m
//   sigma_w = 0.1 * 10 = 1 m/s; sigma_u = sigma_v = 1.7158487 m/s.
TEST(DrydenParameters, LowAltitudeRules) {
  WindConfig c;
  c.model = WindModel::kDryden;
  c.altitude = 30.48;
  c.wind_at_6m = 10.0;
  c.mean = Vec3(3.0, 4.0, 0.0);
  const DrydenParameters d = DrydenParametersOf(c);
  EXPECT_NEAR(d.length[0], 153.97561, 1e-4);
  EXPECT_NEAR(d.length[1], 153.97561, 1e-4);
  EXPECT_NEAR(d.length[2], 30.48, 1e-12);
  EXPECT_NEAR(d.sigma[0], 1.7158487, 1e-6);
  EXPECT_NEAR(d.sigma[1], 1.7158487, 1e-6);
  EXPECT_NEAR(d.sigma[2], 1.0, 1e-12);
  EXPECT_EQ(d.airspeed, 5.0);  // |mean|
  // Given values win, axis by axis.
  c.sigma = Vec3(kNan, 0.3, kNan);
  c.length_scale = Vec3(kNan, kNan, 7.0);
  c.airspeed = 2.5;
  const DrydenParameters g = DrydenParametersOf(c);
  EXPECT_NEAR(g.sigma[0], 1.7158487, 1e-6);
  EXPECT_EQ(g.sigma[1], 0.3);
  EXPECT_EQ(g.length[2], 7.0);
  EXPECT_NEAR(g.length[0], 153.97561, 1e-4);
  EXPECT_EQ(g.airspeed, 2.5);
}

void ExpectRejected(const WindConfig& c, const std::string& field) {
  try {
    c.Validate();
    ADD_FAILURE() << "expected ValidationError naming " << field;
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(WindConfig, ValidateNamesTheField) {
  WindConfig ok = TestDryden();
  EXPECT_NO_THROW(ok.Validate());
  EXPECT_NO_THROW(WindConfig{}.Validate());
  WindConfig c = ok;
  c.sigma[0] = -0.1;
  ExpectRejected(c, "wind.sigma.u");
  c = ok;
  c.sigma[2] = std::numeric_limits<double>::infinity();
  ExpectRejected(c, "wind.sigma.w");
  c = ok;
  c.length_scale[2] = 0.0;
  ExpectRejected(c, "wind.length_scale.w");
  c = ok;
  c.airspeed = 0.0;
  ExpectRejected(c, "wind.airspeed");
  c = ok;
  c.airspeed = kNan;
  c.mean = Vec3::Zero();
  ExpectRejected(c, "wind.airspeed");  // hovering in still mean air: no frozen-turbulence speed
  c.model = WindModel::kConstant;
  EXPECT_NO_THROW(c.Validate());
  c = ok;
  c.mean[1] = kNan;
  ExpectRejected(c, "wind.mean.y");
  c = ok;
  c.altitude = 0.05;
  ExpectRejected(c, "wind.altitude");
  c.altitude = 400.0;
  ExpectRejected(c, "wind.altitude");
  c = ok;
  c.wind_at_6m = -1.0;
  ExpectRejected(c, "wind.wind_at_6m");
  c = ok;
  c.sigma[1] = -1.0;
  try {
    c.Validate("scenario.wind");
    ADD_FAILURE();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "scenario.wind.sigma.v");
    EXPECT_EQ(e.value(), "-1");
  }
  EXPECT_THROW(WindField(ok, 0.0), ValidationError);
  EXPECT_THROW(WindField(c, 0.01), ValidationError);
}

}  // namespace
}  // namespace quadsmc
