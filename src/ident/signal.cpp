#include "iad/ident/signal.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Core>

#include "iad/core/validation.hpp"

namespace iad::ident {
namespace {

using ConstMap = Eigen::Map<const Eigen::VectorXd>;

// out[i] = kr . buf[i .. i + N - 1] for i = 0 .. count - 1. Eight outputs at a time with the
// accumulators in registers; a symmetric kernel is folded (kr[t] (b[i+t] + b[i+N-1-t])), which
// halves the multiplications
void correlate_into(std::span<const double> kr, const double* buf, std::size_t count, double* out) {
  constexpr std::size_t kLanes = 8;
  using Lanes = Eigen::Array<double, kLanes, 1>;
  using LanesMap = Eigen::Map<const Lanes>;
  const std::size_t n = kr.size();
  const std::size_t half = n / 2;
  bool symmetric = n % 2 == 1;
  for (std::size_t t = 0; symmetric && t < half; ++t)
    symmetric = kr[t] == kr[n - 1 - t];
  std::size_t i = 0;
  for (; i + kLanes <= count; i += kLanes) {
    Lanes acc = Lanes::Zero();
    const double* x = buf + i;
    if (symmetric) {
      for (std::size_t t = 0; t < half; ++t) {
        acc += kr[t] * (LanesMap(x + t) + LanesMap(x + (n - 1 - t)));
      }
      acc += kr[half] * LanesMap(x + half);
    } else {
      for (std::size_t t = 0; t < n; ++t)
        acc += kr[t] * LanesMap(x + t);
    }
    Eigen::Map<Lanes>(out + i) = acc;
  }
  // the last outputs, one by one
  const ConstMap k(kr.data(), static_cast<Eigen::Index>(n));
  for (; i < count; ++i)
    out[i] = k.dot(ConstMap(buf + i, static_cast<Eigen::Index>(n)));
}

// out[i] = kr . B[first + i .. first + i + N - 1] for i < count, where B is x with `left`
// samples before it and values beyond x given by pad(j) (j the index in B). The interior reads
// x in place; only the edges are copied.
template <class Pad>
void correlate_padded(std::span<const double> kr, std::span<const double> x, std::size_t left,
                      const Pad& pad, std::size_t first, std::size_t count, double* out) {
  const std::size_t n = kr.size();
  const std::size_t nx = x.size();
  const auto at = [&](std::size_t j) { return j >= left && j < left + nx ? x[j - left] : pad(j); };
  // interior: B[first + i .. first + i + N - 1] inside x
  const std::size_t i_lo = std::min(count, left > first ? left - first : 0);
  std::size_t i_hi = i_lo;
  if (left + nx >= n - 1 + first)
    i_hi = std::max(i_lo, std::min(count, left + nx - (n - 1) - first));
  if (i_hi > i_lo) correlate_into(kr, x.data() + (first + i_lo - left), i_hi - i_lo, out + i_lo);
  // the two edges through small buffers
  const auto edge = [&](std::size_t from, std::size_t to) {
    if (to <= from) return;
    std::vector<double> b(to - from + n - 1);
    for (std::size_t j = 0; j < b.size(); ++j)
      b[j] = at(first + from + j);
    correlate_into(kr, b.data(), to - from, out + from);
  };
  edge(0, i_lo);
  edge(i_hi, count);
}

std::vector<double> reversed(std::span<const double> h) {
  return {h.rbegin(), h.rend()};
}

}  // namespace

Expected<std::vector<double>> fir_lowpass(int taps, double cutoff_hz, double period) {
  Validator v;
  v.check(taps >= 3 && taps % 2 == 1, "taps",
          "must be odd and >= 3 (got " + std::to_string(taps) + ")");
  v.positive("period", period);
  if (std::isfinite(period) && period > 0.0)
    v.in_range("cutoff_hz", cutoff_hz, 1e-12, 0.5 / period * (1.0 - 1e-12));
  if (!v.ok()) return unexpected(v.to_error("FIR low-pass"));

  // hamming-windowed sinc, then unit DC gain (I4)
  const double fc = 2.0 * cutoff_hz * period;  // cut-off relative to Nyquist
  const double centre = 0.5 * (taps - 1);
  std::vector<double> h(static_cast<std::size_t>(taps));
  double sum = 0.0;
  for (int n = 0; n < taps; ++n) {
    const double z = fc * (n - centre);
    const double sinc = z == 0.0 ? 1.0 : std::sin(std::numbers::pi * z) / (std::numbers::pi * z);
    const double w = 0.54 - 0.46 * std::cos(2.0 * std::numbers::pi * n / (taps - 1));
    h[static_cast<std::size_t>(n)] = fc * sinc * w;
    sum += h[static_cast<std::size_t>(n)];
  }
  for (double& c : h)
    c /= sum;
  return h;
}

std::vector<double> odd_extend(std::span<const double> x, std::size_t pad) {
  const std::size_t n = x.size();
  std::vector<double> e;
  e.reserve(n + 2 * pad);
  for (std::size_t i = pad; i >= 1; --i)
    e.push_back(2.0 * x[0] - x[i]);
  e.insert(e.end(), x.begin(), x.end());
  for (std::size_t i = 1; i <= pad; ++i)
    e.push_back(2.0 * x[n - 1] - x[n - 1 - i]);
  return e;
}

Expected<std::vector<double>> filter_centred(std::span<const double> h, std::span<const double> x) {
  if (h.empty() || h.size() % 2 == 0) {
    return unexpected(ErrorCode::InvalidArgument, "centred FIR: the kernel length must be odd");
  }
  const std::size_t half = (h.size() - 1) / 2;
  if (x.size() <= half) {
    return unexpected(ErrorCode::InvalidArgument, "centred FIR: " + std::to_string(x.size()) +
                                                      " samples, need more than half the kernel (" +
                                                      std::to_string(half) + ")");
  }
  // B = odd extension of x by half samples at each end
  const std::size_t n = x.size();
  const auto odd = [&](std::size_t j) {
    return j < half ? 2.0 * x[0] - x[half - j] : 2.0 * x[n - 1] - x[n - 1 - (j - half - n + 1)];
  };
  std::vector<double> y(n);
  correlate_padded(reversed(h), x, half, odd, 0, n, y.data());
  return y;
}

Expected<std::vector<double>> filtfilt(std::span<const double> h, std::span<const double> x,
                                       int padlen) {
  if (h.empty()) return unexpected(ErrorCode::InvalidArgument, "filtfilt: empty kernel");
  const std::size_t pad = padlen < 0 ? 3 * h.size() : static_cast<std::size_t>(padlen);
  if (x.size() <= pad) {
    return unexpected(ErrorCode::InvalidArgument, "filtfilt: " + std::to_string(x.size()) +
                                                      " samples, need more than the padding (" +
                                                      std::to_string(pad) + ")");
  }
  // forward pass over B = [ext[0] x (N-1), ext], ext the odd extension of x by pad (the past
  // inputs equal to ext[0]: scipy's lfilter_zi * ext[0]); x is read in place, at left in B
  const std::size_t nh = h.size();
  const std::size_t n = x.size();
  const std::size_t m = n + 2 * pad;
  const std::size_t left = nh - 1 + pad;
  const double first = 2.0 * x[0] - x[pad];
  const auto outside_x = [&](std::size_t j) {
    if (j < nh - 1) return first;
    if (j < left) return 2.0 * x[0] - x[left - j];
    return 2.0 * x[n - 1] - x[n - 1 - (j - left - n + 1)];
  };
  std::vector<double> y(m);
  correlate_padded(reversed(h), x, left, outside_x, 0, m, y.data());
  // backward pass from the steady state of the last forward output, read forwards:
  // out[q] = sum_j h[j] y[q + pad + j], y beyond its end = y[m-1]; padding removed. In place:
  // out[q] goes to y[q], below every y it still has to read (y[q' + pad + j], q' >= q)
  const double last = y[m - 1];
  const auto last_value = [last](std::size_t) { return last; };
  correlate_padded(h, std::span<const double>(y), 0, last_value, pad, n, y.data());
  y.resize(n);
  return y;
}

Expected<std::vector<double>> zero_phase(std::span<const double> h, std::span<const double> x,
                                         ZeroPhase mode) {
  return mode == ZeroPhase::Centred ? filter_centred(h, x) : filtfilt(h, x);
}

std::vector<double> derivative(std::span<const double> x, double period) {
  const std::size_t n = x.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  for (std::size_t k = 1; k + 1 < n; ++k)
    d[k] = (x[k + 1] - x[k - 1]) / (2.0 * period);
  d[0] = (x[1] - x[0]) / period;
  d[n - 1] = (x[n - 1] - x[n - 2]) / period;
  return d;
}

std::vector<double> align_command(std::span<const double> u, int delay) {
  const std::size_t n = u.size();
  const std::size_t d = static_cast<std::size_t>(delay < 0 ? 0 : delay);
  std::vector<double> a(n, 0.0);
  if (n < d + 2) return a;
  for (std::size_t k = d + 1; k < n; ++k)
    a[k] = 0.5 * (u[k - d - 1] + u[k - d]);
  for (std::size_t k = 0; k <= d; ++k)
    a[k] = a[d + 1];
  return a;
}

}  // namespace iad::ident
