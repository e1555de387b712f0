// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/leapfrog.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace rubble::hydro {

std::string describe_fault(const NumericalFault& f, const Particles& p) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "particle id %lld (index %zu, material %d): %s = %g",
                static_cast<long long>(f.particle < p.n ? p.id[f.particle] : -1), f.particle,
                f.particle < p.n ? p.material[f.particle] : -1, f.quantity.c_str(), f.value);
  return buf;
}

Leapfrog::Leapfrog(Sph& sph, Particles& particles) : sph_(sph), p_(particles) {}

namespace {
// to = from, on every thread (a state is several MB; a serial copy each step
// or block is a serial share of the step).
void copy_state(const std::vector<double>& from, std::vector<double>& to) {
  to.resize(from.size());
  const std::size_t n = from.size();
  const double* f = from.data();
  double* t = to.data();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) t[k] = f[k];
}
}  // namespace

void Leapfrog::evaluate(const double* y, std::vector<double>& d, TimestepLimit& limit, const char* active) {
  d.resize(p_.state.size());
  limit = sph_.derivatives(p_, y, d.data(), active);
  ++evaluations_;
  // Keep only the XSPH part of dx/dt: the drift adds the current velocity,
  // which after the correction differs from the one this evaluation saw.
  const std::size_t n = p_.n;
  std::uint64_t count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
  for (std::size_t i = 0; i < n; ++i) {
    if (active && !active[i]) continue;
    for (int k = 0; k < 3; ++k) d[(X + k) * n + i] -= y[(VX + k) * n + i];
    ++count;
  }
  updates_ += count;
}

void Leapfrog::reorder(const std::vector<std::uint32_t>& order) {
  p_.reorder(order);
  const std::size_t n = p_.n;
  std::vector<double> tmp(n);
  for (int v = 0; v < p_.layout.nvar; ++v) {
    double* d = d_old_.data() + static_cast<std::size_t>(v) * n;
    for (std::size_t k = 0; k < n; ++k) tmp[k] = d[order[k]];
    std::copy(tmp.begin(), tmp.end(), d);
  }
  for (std::vector<double>* v : {&own_, &last_}) {
    if (v->size() != n) continue;
    for (std::size_t k = 0; k < n; ++k) tmp[k] = (*v)[order[k]];
    std::copy(tmp.begin(), tmp.end(), v->begin());
  }
  // The limit's particle index refers to the old order.
  for (std::size_t k = 0; k < n; ++k)
    if (order[k] == limit_.particle) {
      limit_.particle = k;
      break;
    }
}

// A limit may grow at most by settings().dt_growth over the one before: a
// particle whose rates jumped (a pocket of vapour collapsing after a deposit)
// takes a few growing steps rather than one long one that overshoots.
void Leapfrog::cap_growth(TimestepLimit& next, double last) const {
  const double cap = sph_.settings().dt_growth * last;
  if (last > 0.0 && std::isfinite(last) && next.dt > cap) next = {cap, Criterion::growth, next.particle};
}

void Leapfrog::start() {
  const double last = limit_.dt;  // kept across a restart from a changed state (energy sources)
  const bool bins = sph_.settings().time_bins > 0;
  if (bins) sph_.record_particle_steps(true);
  evaluate(p_.state.data(), d_old_, limit_);
  if (bins) {
    own_ = sph_.particle_steps();
    if (last_.size() != p_.n) last_.assign(p_.n, std::numeric_limits<double>::infinity());
  }
  cap_growth(limit_, last);
  if (sph_.fault().found)
    throw NumericalError("initial state: " + describe_fault(sph_.fault(), p_), sph_.fault().particle);
}

StepReport Leapfrog::step(double dt_max, Criterion why_max) {
  if (sph_.settings().time_bins > 0) return block_step(dt_max, why_max);
  StepReport r;
  r.limit = limit_;
  r.dt = limit_.dt;
  if (dt_max < r.dt) {
    r.dt = dt_max;
    r.limit.criterion = why_max;
  }
  copy_state(p_.state, backup_);
  // A step whose result is impossible (h <= 0, a non-finite value: rates
  // that jumped within the step) is retried at half its length, up to
  // max_halvings times, before the fault stops the run.
  constexpr int max_halvings = 10;
  for (int halvings = 0;; ++halvings) {
    const NumericalFault f = attempt(r.dt);
    if (!f.found) break;
    p_.state = backup_;
    if (halvings == max_halvings) throw NumericalError(describe_fault(f, p_), f.particle);
    r.dt *= 0.5;
    r.limit.criterion = Criterion::retry;
  }
  return r;
}

NumericalFault Leapfrog::attempt(double dt) {
  const std::size_t n = p_.n;
  double* y = p_.state.data();
  const double* d = d_old_.data();
  const int nvar = p_.layout.nvar;
  // Drift positions; predict the other variables.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k)
      y[(X + k) * n + i] += (y[(VX + k) * n + i] + d[(X + k) * n + i] + 0.5 * dt * d[(VX + k) * n + i]) * dt;
    for (int v = VX; v < nvar; ++v) y[v * n + i] += d[v * n + i] * dt;
  }
  sph_.wrap_and_clamp(p_, y);
  TimestepLimit next;
  evaluate(y, d_new_, next);
  if (sph_.fault().found) return sph_.fault();
  // Correct: q_{n+1} = q_pred + (dq_new - dq_old) dt/2.
  const double* dn = d_new_.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    for (int v = VX; v < nvar; ++v) y[v * n + i] += 0.5 * dt * (dn[v * n + i] - d[v * n + i]);
  sph_.project(p_, y, backup_.data());
  // The first impossible value in state order, whatever the threads.
  const std::size_t size = p_.state.size();
  std::size_t bad = size, bad_h = n;
#pragma omp parallel for schedule(static) reduction(min : bad)
  for (std::size_t k = 0; k < size; ++k)
    if (!std::isfinite(y[k])) bad = std::min(bad, k);
#pragma omp parallel for schedule(static) reduction(min : bad_h)
  for (std::size_t i = 0; i < n; ++i)
    if (!(y[H * n + i] > 0.0)) bad_h = std::min(bad_h, i);
  if (bad < size) return NumericalFault{true, bad % n, var_name(p_.layout, static_cast<int>(bad / n)), y[bad]};
  if (bad_h < n) return NumericalFault{true, bad_h, var_name(p_.layout, H), y[H * n + bad_h]};
  // As in every KDK scheme with prediction, the next step starts from the
  // derivatives evaluated at (x_{n+1}, q_pred); a restart must restore them
  // (they are written with each restartable state) to continue bit for bit.
  std::swap(d_old_, d_new_);
  cap_growth(next, limit_.dt);
  limit_ = next;
  return {};
}

// ------------------------------------------------------------------ individual time steps

StepReport Leapfrog::block_step(double dt_max, Criterion why_max) {
  const std::size_t n = p_.n;
  const int L = sph_.settings().time_bins;
  const double growth = sph_.settings().dt_growth, inf = std::numeric_limits<double>::infinity();
  sph_.record_particle_steps(true);
  if (own_.size() != n) own_.assign(n, limit_.dt);  // no own limits (a restart without them): the finest bin
  if (last_.size() != n) last_.assign(n, inf);
  StepReport r;
  r.limit = limit_;  // the finest particle's limit
  double w_max = 0.0;
#pragma omp parallel for schedule(static) reduction(max : w_max)
  for (std::size_t i = 0; i < n; ++i) w_max = std::max(w_max, std::min(own_[i], growth * last_[i]));
  // T: the finest limit times the largest power of two within the slowest
  // particle's, so that the fastest particle steps at exactly its limit, as
  // with one global step; at most 2^(L-1), which leaves one bin below the
  // finest for a particle whose limit falls inside the block.
  int top = 0;
  while (top < L - 1 && std::ldexp(limit_.dt, top + 1) <= w_max) ++top;
  double T = std::ldexp(limit_.dt, top);
  if (dt_max < T) {
    T = dt_max;
    r.limit.criterion = why_max;
  }
  copy_state(p_.state, backup_);
  // (d_old_ changes only when a block succeeds; own_ and last_ as it runs.)
  const std::vector<double> own_start = own_, last_start = last_;
  constexpr int max_halvings = 10;
  for (int halvings = 0;; ++halvings) {
    TimestepLimit next;
    double end = T;
    const NumericalFault f = block_attempt(T, next, end);
    if (!f.found) {
      if (end < T) r.limit.criterion = Criterion::retry;  // the block ended early: a limit fell below its finest step
      T = end;
      cap_growth(next, limit_.dt);
      limit_ = next;
      break;
    }
    p_.state = backup_;
    own_ = own_start, last_ = last_start;
    if (halvings == max_halvings) throw NumericalError(describe_fault(f, p_), f.particle);
    T *= 0.5;
    r.limit.criterion = Criterion::retry;
  }
  r.dt = T;
  return r;
}

NumericalFault Leapfrog::block_attempt(double T, TimestepLimit& next, double& end) {
  const std::size_t n = p_.n;
  const int nvar = p_.layout.nvar, L = sph_.settings().time_bins, gap = sph_.settings().time_bin_gap;
  const double growth = sph_.settings().dt_growth;
  auto wanted = [&](std::size_t i, double last) { return std::min(own_[i], growth * last); };
  // The coarsest level at most `finest` whose step is within w.
  auto level_for = [&](double w, int finest) {
    int k = 0;
    while (k < finest && std::ldexp(T, -k) > w) ++k;
    return k;
  };
  // (every loop over the particles below runs on all threads: with few
  // active particles per substep a serial one would be much of the time)
  level_.assign(n, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) level_[i] = level_for(wanted(i, last_[i]), L);
  sph_.limit_levels(p_, p_.state.data(), level_, gap);
  int K = 0;
#pragma omp parallel for schedule(static) reduction(max : K)
  for (std::size_t i = 0; i < n; ++i) K = std::max(K, level_[i]);
  std::int64_t S = std::int64_t{1} << K;
  double dl = std::ldexp(T, -K);
  copy_state(backup_, y0_);
  copy_state(d_old_, d0_);
  t0_.assign(n, 0.0);
  double* y = p_.state.data();
  std::vector<char> active(n), woken(n);
  std::vector<int> lv(n), lv_in(n);
  // Self-gravity's softening term reads the inactive particles' dh/dt: the
  // rates their prediction uses (those of their step's start), and for the
  // woken evaluation this substep's for the particles active in it.
  const bool hdot = sph_.needs_predicted_h_rates();
  std::vector<double> hdot_wake(hdot ? n : 0);
  struct Unset {
    Sph& sph;
    ~Unset() { sph.set_predicted_h_rates(nullptr); }
  } unset{sph_};
  if (hdot) sph_.set_predicted_h_rates(d0_.data() + static_cast<std::size_t>(H) * n);
  // Derivatives of the woken particles, in a buffer of their own: with half
  // lists their evaluation adds to every other particle's rate slots, which
  // hold the active particles' rates of this substep.
  auto wake = [&](TimestepLimit& lim) {
    if (hdot) {
      const std::size_t h0 = static_cast<std::size_t>(H) * n;
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) hdot_wake[i] = active[i] ? d_new_[h0 + i] : d0_[h0 + i];
      sph_.set_predicted_h_rates(hdot_wake.data());
    }
    evaluate(y, d_wake_, lim, woken.data());
    if (hdot) sph_.set_predicted_h_rates(d0_.data() + static_cast<std::size_t>(H) * n);
    if (sph_.fault().found) return false;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      if (woken[i])
        for (int v = 0; v < nvar; ++v) d_new_[v * n + i] = d_wake_[v * n + i];
    return true;
  };
  for (std::int64_t s = 1; s <= S; ++s) {
    const double t = s == S ? T : static_cast<double>(s) * dl;
    const double *Y0 = y0_.data(), *D0 = d0_.data();
    // Every particle at t, predicted from the start of its own step.
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const double tau = t - t0_[i];
      for (int k = 0; k < 3; ++k)
        y[(X + k) * n + i] =
            Y0[(X + k) * n + i] + (Y0[(VX + k) * n + i] + D0[(X + k) * n + i] + 0.5 * tau * D0[(VX + k) * n + i]) * tau;
      for (int v = VX; v < nvar; ++v) y[v * n + i] = Y0[v * n + i] + D0[v * n + i] * tau;
    }
    sph_.wrap_and_clamp(p_, y);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) active[i] = s % (std::int64_t{1} << (K - level_[i])) == 0;
    TimestepLimit lim;
    evaluate(y, d_new_, lim, active.data());
    if (sph_.fault().found) return sph_.fault();
    const std::vector<double>& own = sph_.particle_steps();
    // The active particles' next levels (aligned: their step starts here),
    // then the limiter: a running particle more than `gap` bins coarser
    // than a neighbour's new bin is woken, its step ending now.
    // A particle whose new limit is shorter than the finest step: the
    // substeps split (every level keeps its step; a finer one opens), down
    // to L levels below T. A limit below half of that finest step fits no
    // step of this block: every particle ends its step here (woken), and
    // the block ends at t.
    bool cut = false;
    if (s < S) {
      int need = K;
      const double finest_half = 0.5 * std::ldexp(T, -L);
#pragma omp parallel for schedule(static) reduction(max : need) reduction(|| : cut)
      for (std::size_t i = 0; i < n; ++i)
        if (active[i]) {
          need = std::max(need, level_for(std::min(own[i], growth * (t - t0_[i])), L));
          cut = cut || own[i] < finest_half;
        }
      if (need > K && !cut) {
        s <<= need - K;
        S <<= need - K;
        K = need;
        dl = std::ldexp(T, -K);
      }
    }
    if (cut) {
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) woken[i] = !active[i];
      TimestepLimit lim_woken;
      if (!wake(lim_woken)) return sph_.fault();
      if (lim_woken.dt < lim.dt || (lim_woken.dt == lim.dt && lim_woken.particle < lim.particle)) lim = lim_woken;
      std::size_t count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
      for (std::size_t i = 0; i < n; ++i) count += static_cast<std::size_t>(woken[i]), active[i] = 1;
      woken_ += count;
    } else if (s < S) {
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        lv_in[i] = level_[i];
        if (!active[i]) continue;
        int k = level_for(std::min(own[i], growth * (t - t0_[i])), K);
        while (s % (std::int64_t{1} << (K - k)) != 0) ++k;
        lv_in[i] = k;
      }
      sph_.raise_around(p_, active.data(), lv_in, lv, gap);
      bool any = false;
#pragma omp parallel for schedule(static) reduction(|| : any)
      for (std::size_t i = 0; i < n; ++i) {
        woken[i] = !active[i] && lv[i] > level_[i];
        any = any || woken[i];
      }
      if (any) {
        TimestepLimit lim_woken;
        if (!wake(lim_woken)) return sph_.fault();
        std::size_t count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
        for (std::size_t i = 0; i < n; ++i) {
          if (!woken[i]) continue;
          int k = std::max(lv[i], level_for(std::min(own[i], growth * (t - t0_[i])), K));
          while (s % (std::int64_t{1} << (K - k)) != 0) ++k;
          lv[i] = k;
          active[i] = 1;
          ++count;
        }
        woken_ += count;
      }
    }
    // Correct the particles whose step ends here over the step they ran.
    const double* dn = d_new_.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (!active[i]) continue;
      const double D = t - t0_[i];
      for (int v = VX; v < nvar; ++v) y[v * n + i] += 0.5 * D * (dn[v * n + i] - D0[v * n + i]);
    }
    sph_.project(p_, y, y0_.data(), active.data());
    // The first impossible value (lowest index, whatever the threads).
    std::size_t bad = n;
#pragma omp parallel for schedule(static) reduction(min : bad)
    for (std::size_t i = 0; i < n; ++i) {
      if (!active[i] || i >= bad) continue;
      bool ok = y[H * n + i] > 0.0;
      for (int v = 0; v < nvar; ++v) ok = ok && std::isfinite(y[v * n + i]);
      if (!ok) bad = i;
    }
    if (bad < n) {
      for (int v = 0; v < nvar; ++v)
        if (!std::isfinite(y[v * n + bad])) return NumericalFault{true, bad, var_name(p_.layout, v), y[v * n + bad]};
      return NumericalFault{true, bad, var_name(p_.layout, H), y[H * n + bad]};
    }
    // Reopen them: this state, these derivatives, their new level.
    double over = overshoot_;
    const bool relevel = s < S && !cut;
#pragma omp parallel for schedule(static) reduction(max : over)
    for (std::size_t i = 0; i < n; ++i) {
      if (!active[i]) continue;
      for (int v = 0; v < nvar; ++v) {
        y0_[v * n + i] = y[v * n + i];
        d0_[v * n + i] = dn[v * n + i];
      }
      last_[i] = t - t0_[i];
      over = std::max(over, last_[i] / own[i]);
      t0_[i] = t;
      own_[i] = own[i];
      if (relevel) level_[i] = lv[i];
    }
    overshoot_ = over;
    if (s == S || cut) {  // every particle was active: the limit of the whole state
      next = lim;
      end = t;
      break;
    }
  }
  d_old_.swap(d0_);  // (d0_ is set again at the next block's start)
  return {};
}

}  // namespace rubble::hydro
