#pragma once
// Dormand-Prince 5(4) with dense output (Dormand & Prince 1980; Hairer, Norsett & Wanner,
// Solving ODEs I, sec. II.4-II.6), the default integrator. The tableau, the embedded error
// estimate and the dense output are Boost.Odeint's runge_kutta_dopri5; the step-size control
// (accept/reject, counters, NaN refusal, event location, output clock) is ours so that
// rejected steps are counted, ejector cut-offs are hit exactly and the free-air tables'
// nodes are stepped onto.
//
// Table nodes (IntegratorOptions::locate_table_nodes, on by default; OdeSegment::table_nodes):
// the free-air tables are piecewise multilinear, so the right-hand side's slope jumps where a
// lookup coordinate crosses a node, and a step across one is only 2nd order there: its true
// error exceeded the tolerance 270-650 times in the closed-form test (tests/sim/
// step_control_test.cpp). The nodes are located as discontinuities (HNW I, sec. II.6;
// Enright, Jackson, Norsett & Thomsen 1988), by the one mechanism that also ends segments at
// events (TableCellTracker, locateRoot: sim/ode.h): after an accepted step whose end lies in
// another table cell than its start, the first crossing is found on the step's dense output
// (Illinois, to 1e-12 of the step), and the step is redone from its start with exactly that
// length (the 5th-order solution there, and 4th-order outputs before it from the short step's
// own dense output); the integration goes on from the node with the long step's size. A
// trial rejected across a node is retried aimed just past the node. Closed form, 15 nodes:
// true error 5.0 times the tolerance at 1e-9 and 7.2 at 1e-11 (were 270 and 650), within the
// smooth problem's 23-33 times (the tolerance bounds each step's local error), with fewer
// evaluations (619 against 1,027 at 1e-9). M-117, free stream, the four Table II cases at their 1e-9: pitch
// error against a 1e-13 run 6.5e-10-7.8e-10 rad instead of 2.1e-8-1.4e-7, and 872-1,040
// evaluations instead of 1,196-1,388. The landing is the root of the long step's dense
// output, whose error across the node misses it by up to ~1e-7 s at 1e-9; a Newton
// correction onto the node (one more short step) was measured: no change of the error beyond
// the step sequence's scatter, +6 evaluations per landing (M-117 +1-4 %), so not done.
// ADAMS does not locate the nodes (sim/adams.h says why).
#include <algorithm>
#include <cmath>
#include <optional>

#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>

#include "sim/ode.h"

namespace storesep::sim {

// The step-size controller. The standard one (HNW I, eq. II.4.13): h_new = h * fac with
// fac = 0.9 err^(-1/5), limited to [0.2, 5], err the error norm of the trial step (<= 1:
// accepted). Two additions, both for the right-hand sides this program integrates, whose
// free-air tables are piecewise linear (the thesis' TBLNDC): at a table node the derivative
// of the right-hand side jumps, the local error of a step across it goes like h^2 or less,
// not h^5, and the standard controller then (bench_interference_case, M-117 case 3,
// KSTABLE 0, tolerance 1e-9) rejected 143-158 trial steps against ~250 accepted:
//  - no increase of the step right after a rejected one (facmax = 1 there: Shampine & Watts
//    1979, recommended in HNW I, sec. II.4, and in their DOPRI5 code): once past a node with
//    a small step, the step that follows is not grown straight back across the next one;
//  - after two consecutive rejections of the same step, the error's observed order
//    q = log(err1/err2) / log(h1/h2) (limited to [0.5, 5]) replaces the assumed 5 in the
//    reduction: a node inside the step is passed in one more trial instead of a cascade of
//    0.7x cuts (the M-117 trace had up to 7 in a row).
// Together: 2,042-2,072 right-hand-side evaluations for that trajectory instead of
// 2,318-2,456 (rejections 82 instead of 143-158), and 6,494 instead of 8,054 for the four
// Table II conditions' 1-s free-stream runs. A PI controller (Gustafsson; HNW II, sec. IV.2:
// err^-0.17 err_prev^0.04 as in DOPRI5, or err^-0.14 err_prev^0.08) was measured too and
// took more evaluations here (6,764 and 7,748 for the four free-stream runs, with the first
// rule): it damps oscillation of the step sequence, and these rejections are not that.
// StepControl::classic leaves both additions out (for comparison: tests/sim, bench).
class StepController {
 public:
  explicit StepController(StepControl kind) : nodes_(kind == StepControl::table_nodes) {}
  // The factor for the next step after an accepted trial with error norm `en`.
  double accepted(double en) {
    double fac = en == 0.0 ? kFacMax : 0.9 * std::pow(en, -0.2);
    fac = std::clamp(fac, kFacMin, kFacMax);
    if (nodes_ && last_rejected_) fac = std::min(fac, 1.0);
    last_rejected_ = false;
    return fac;
  }
  // The factor for the retry of a trial of size `h` rejected with error norm `en` (> 1 or
  // non-finite).
  double rejected(double h, double en) {
    if (!std::isfinite(en)) {
      // A non-finite trial (a load blew up) shrinks hard; it says nothing of the order.
      last_rejected_ = false;
      return 0.1;
    }
    double fac = std::max(kFacMin, 0.9 * std::pow(en, -0.2));
    if (nodes_ && last_rejected_ && en_rejected_ > en && h_rejected_ > h) {
      const double q =
          std::clamp(std::log(en_rejected_ / en) / std::log(h_rejected_ / h), 0.5, 5.0);
      fac = std::clamp(0.9 * std::pow(en, -1.0 / q), 0.1, 0.9);
    }
    last_rejected_ = true;
    h_rejected_ = h;
    en_rejected_ = en;
    return fac;
  }

 private:
  static constexpr double kFacMin = 0.2, kFacMax = 5.0;
  bool nodes_ = true;
  bool last_rejected_ = false;
  double h_rejected_ = 0.0, en_rejected_ = 0.0;
};

template <std::size_t N>
SegmentEnd<N> dopri5Segment(const OdeSegment<N>& seg, double t, OdeState<N> y,
                            const IntegratorOptions& opt, OutputClock& clock,
                            const OutputFn<N>& output, IntegrationStats& stats) {
  using State = OdeState<N>;
  boost::numeric::odeint::runge_kutta_dopri5<State> stepper;
  auto sys = [&](const State& x, State& dxdt, double tt) {
    seg.rhs(tt, x, dxdt);
    ++stats.rhs_evaluations;
  };
  State dydt;
  sys(y, dydt, t);
  requireFinite<N>(dydt, t, opt, "derivative of");
  while (clock.due(t)) { output(clock.time(), y); clock.advance(); }
  double g_old = seg.event ? seg.event(t, y) : -1.0;
  TableCellTracker<N> cells(seg.table_nodes, opt.locate_table_nodes);
  cells.start(t, y);
  double h = seg.h_initial;
  const double t_span = seg.t_end - t;
  // Error norm: RMS over components of err_i / (tol (1 + max(|y_i|, |ynew_i|))) (HNW II.4).
  auto errorNorm = [&](const State& y0, const State& y1, const State& e) {
    double s = 0.0;
    for (std::size_t i = 0; i < N; ++i) {
      const double sc = opt.tolerance * (1.0 + std::max(std::abs(y0[i]), std::abs(y1[i])));
      s += (e[i] / sc) * (e[i] / sc);
    }
    return std::sqrt(s / static_cast<double>(N));
  };
  State y_new, dydt_new, err;
  // The outputs due up to t_b (before it only, when `before`) from the dense output of the
  // step just taken, (t_a, y_a, f_a) -> (t_b, y_b, f_b) (the stepper keeps its stages).
  auto emit = [&](double t_a, const State& y_a, const State& f_a, double t_b, const State& y_b,
                  const State& f_b, bool before) {
    State yi;
    while (clock.due(t_b) && !(before && clock.time() >= t_b)) {
      const double to = std::min(clock.time(), t_b);
      stepper.calc_state(to, yi, y_a, f_a, t_a, y_b, f_b, t_b);
      output(clock.time(), yi);
      clock.advance();
    }
  };
  // Move to the accepted step's end (t_to, y_new, dydt_new), giving the segment its major
  // step (KSTABLE = 1 refreshes its held interference loads there) and refreshing the FSAL
  // derivative.
  auto acceptStep = [&](double t_to) {
    t = t_to;
    y = y_new;
    dydt = dydt_new;
    if (seg.on_major_step) {
      seg.on_major_step(t, y);
      sys(y, dydt, t);  // the held loads changed: the FSAL derivative is stale
    }
    requireFinite<N>(dydt, t, opt, "derivative of");
  };
  StepController ctl(opt.step_control);
  while (t < seg.t_end) {
    if (stats.steps >= opt.max_steps)
      throw core::ComputeError(fmt::format(
          "dopri5 reached max_steps = {} at t = {:.6g} s before tf; raise [integration] "
          "max_steps or loosen the tolerance", opt.max_steps, t));
    bool last = false;
    if (t + h >= seg.t_end - 1e-12 * std::max(1.0, std::abs(seg.t_end))) {
      h = seg.t_end - t;
      last = true;
    }
    stepper.do_step(sys, y, dydt, t, y_new, dydt_new, h, err);
    const double en = errorNorm(y, y_new, err);
    if (!std::isfinite(en) || en > 1.0) {
      ++stats.rejected;
      double h_retry = h * ctl.rejected(h, en);
      if (std::isfinite(en) && cells.enabled()) {
        // A trial across a table node fails for the node (its error goes like h^2 there):
        // aim the retry just past the node where this trial's dense output puts it (1e-4 of
        // the step beyond it: that output's error moves the estimate by less, and a kink that
        // close to the step's end costs ~(1e-4 h)^2 of error), so that it passes and is then
        // cut at the node (below). Not when that would hardly shorten the trial: it then
        // failed for something else and the controller's reduction applies.
        const double t_b = t + h;
        auto dense = [&](double tt, State& yi) {
          stepper.calc_state(tt, yi, y, dydt, t, y_new, dydt_new, t_b);
        };
        if (const auto tc = cells.estimateCrossing(t, y, t_b, y_new, dense)) {
          const double h_aim = (*tc - t) * (1.0 + 1e-4);
          if (h_aim < 0.99 * h) h_retry = h_aim;
        }
      }
      h = h_retry;
      if (h < 1e-12 * std::max(t_span, 1e-9)) {
        requireFinite<N>(y_new, t, opt, "state");
        throw core::ComputeError(fmt::format(
            "dopri5: the step size fell below {:.3g} s at t = {:.9g} s (a discontinuity or a "
            "singular load the error control cannot pass)", h, t));
      }
      continue;
    }
    requireFinite<N>(y_new, t + h, opt, "state");
    double t_new = last ? seg.t_end : t + h;
    // The first switching point inside the accepted step, on its dense output: the segment's
    // event (an ejector cut-off, a re-base: the segment ends there) or a table node (the step
    // ends there and the integration goes on from the node: HNW I, sec. II.6).
    const double t_a = t;
    auto dense = [&](double tt, State& yi) {
      stepper.calc_state(tt, yi, y, dydt, t_a, y_new, dydt_new, t_new);
    };
    std::optional<double> t_stop;
    bool at_event = false;
    double g_new = -1.0;
    if (seg.event) {
      g_new = seg.event(t_new, y_new);
      if (g_old < 0.0 && g_new >= 0.0) {
        State yi;
        t_stop = locateEvent(t, t_new, [&](double tt) {
          dense(tt, yi);
          return seg.event(tt, yi);
        });
        at_event = true;
      }
    }
    if (const std::optional<double> t_node = cells.firstCrossing(t, y, t_new, y_new, dense);
        t_node && (!t_stop || *t_node < *t_stop)) {
      t_stop = t_node;
      at_event = false;
    }
    if (t_stop) {
      // Land on it: redo the step from (t, y) with exactly that length. Its solution is of
      // the 5th order (the long step's dense output is of the 4th, and across a node of the
      // 2nd), and so are the outputs before it, from the short step's own dense output.
      const double h_stop = *t_stop - t;
      stepper.do_step(sys, y, dydt, t, y_new, dydt_new, h_stop, err);
      const double en_stop = errorNorm(y, y_new, err);
      if (!std::isfinite(en_stop) || en_stop > 1.0) {
        // Rare (the long step passed): retry shorter, the crossing is found again.
        ++stats.rejected;
        h = h_stop * ctl.rejected(h_stop, en_stop);
        continue;
      }
      requireFinite<N>(y_new, *t_stop, opt, "state");
      emit(t, y, dydt, *t_stop, y_new, dydt_new, at_event);
      stats.noteStep(h_stop);
      if (at_event) return {*t_stop, y_new, true, h};
      ++stats.table_nodes;
      cells.crossed();
      (void)ctl.accepted(en);  // the controller's record: this trial passed
      acceptStep(*t_stop);
      if (seg.event) g_old = seg.event(t, y);
      // The next step keeps the accepted trial's size h: its error norm measured the node,
      // not the smooth piece that follows (h * fac(en) was measured too: the same accuracy
      // and evaluations to +-5 % on the closed-form test).
      continue;
    }
    g_old = g_new;
    emit(t, y, dydt, t_new, y_new, dydt_new, false);
    stats.noteStep(h);
    const double h_used = h;
    acceptStep(t_new);
    const double fac = ctl.accepted(en);
    h = last ? h_used : h_used * fac;
  }
  return {t, y, false, h};
}

}  // namespace storesep::sim
