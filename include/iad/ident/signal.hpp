#pragma once
/// Signal processing for identification (docs/identification.md#command-alignment,
/// docs/identification.md#zero-phase-fir-and-derivatives): the zero-phase low-pass FIR,
/// the centred two-point derivative and the command alignment for the computation delay.
///
/// Offline code: the functions take whole records and allocate their results. Every record is a
/// uniformly sampled series, index k at time t_k = t_0 + kT.

#include <span>
#include <vector>

#include "iad/core/expected.hpp"

namespace iad::ident {

/// Low-pass FIR of odd length N_h, Hamming-windowed sinc, unit DC gain (I4):
/// <pre>
///   h[n] = w_H[n] sinc(2 f_c T (n - (N_h-1)/2)) / sum_n(...),   w_H[n] = 0.54 - 0.46 cos(2 pi
///   n/(N_h-1))
/// </pre>
/// Equals scipy.signal.firwin(N_h, f_c, window="hamming", fs=1/T) (to rounding; the result is made
/// exactly symmetric). Requires N_h odd and >= 3,
/// 0 < f_c < 0.5/T [Hz], T > 0 [s].
Expected<std::vector<double>> fir_lowpass(int taps, double cutoff_hz, double period);

/// How the FIR is applied without phase shift.
enum class ZeroPhase {
  Centred,          ///< one pass, centred kernel: y[k] = sum_n h[n] x[k + (N_h-1)/2 - n] (I4)
  ForwardBackward,  ///< scipy.signal.filtfilt: squares the magnitude response
};

/// Odd extension of x by `pad` samples at each end, as scipy.signal's odd_ext:
/// x[-i] = 2 x[0] - x[i], x[n-1+i] = 2 x[n-1] - x[n-1-i]. Requires 0 <= pad < x.size().
std::vector<double> odd_extend(std::span<const double> x, std::size_t pad);

/// Centred (non-causal, zero-phase) application of an odd-length kernel h, the ends of x oddly
/// extended by (N_h-1)/2 samples (so the output has x.size() samples; the first and last
/// (N_h-1)/2 are edge estimates a caller discards). Equals
/// numpy.convolve(scipy.signal's odd_ext(x, (N_h-1)/2), h, "valid"). Requires h odd-sized and
/// x.size() > (N_h-1)/2.
Expected<std::vector<double>> filter_centred(std::span<const double> h, std::span<const double> x);

/// Forward-backward application of the FIR h, the exact equivalent of
/// scipy.signal.filtfilt(h, [1.0], x) with its defaults method="pad", padtype="odd",
/// padlen = 3 * h.size(): odd extension by padlen, a forward pass started from the steady state
/// of the first extended sample (lfilter_zi * x_ext[0]), a backward pass started from the steady
/// state of the last forward output, and the padding removed. `padlen` < 0 selects the default;
/// requires padlen < x.size().
Expected<std::vector<double>> filtfilt(std::span<const double> h, std::span<const double> x,
                                       int padlen = -1);

/// Applies h with the given zero-phase mode.
Expected<std::vector<double>> zero_phase(std::span<const double> h, std::span<const double> x,
                                         ZeroPhase mode);

/// Centred two-point Lagrange derivative (I5): d[k] = (x[k+1] - x[k-1]) / (2T) for
/// 0 < k < n-1; the end samples use the one-sided difference (x[1]-x[0])/T and
/// (x[n-1]-x[n-2])/T (edge estimates a caller discards). Requires x.size() >= 2, T > 0.
std::vector<double> derivative(std::span<const double> x, double period);

/// Command aligned to the acceleration stencil centred on t_k (I3), for a command computed at
/// k and applied on [t_{k+D}, t_{k+D+1}): u_al[k] = (u[k-D-1] + u[k-D]) / 2 for k >= D+1; the
/// first D+1 samples, which have no aligned command, repeat u_al[D+1] (edge samples a caller
/// discards). Requires D >= 0 and u.size() >= D+2.
std::vector<double> align_command(std::span<const double> u, int delay);

}  // namespace iad::ident
