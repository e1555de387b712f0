// SPDX-License-Identifier: GPL-3.0-or-later
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <stdexcept>

#include "rubble/hydro/integrator.hpp"

namespace rubble::hydro {

const std::vector<std::string>& arkode_methods() {
  static const std::vector<std::string> m = {"heun_euler_2_1", "bogacki_shampine_3_2", "cash_karp_5_4",
                                             "dormand_prince_5_4"};
  return m;
}

namespace {

ARKODE_ERKTableID table_of(const std::string& m) {
  if (m == "heun_euler_2_1") return ARKODE_HEUN_EULER_2_1_2;
  if (m == "bogacki_shampine_3_2") return ARKODE_BOGACKI_SHAMPINE_4_2_3;
  if (m == "cash_karp_5_4") return ARKODE_CASH_KARP_6_4_5;
  if (m == "dormand_prince_5_4") return ARKODE_DORMAND_PRINCE_7_4_5;
  throw std::invalid_argument("unknown ARKODE method '" + m + "'");
}

class Arkode : public Integrator {
 public:
  Arkode(Sph& sph, Particles& p, const ArkodeSettings& s) : sph_(sph), p_(p), s_(s) {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw RunError("SUNDIALS: cannot create a context");
    table_ = table_of(s.method);
  }
  ~Arkode() override { release(); }
  const char* name() const override { return "arkode"; }

  void start(double t) override {
    release_solver();
    t_ = t;
    const std::size_t n = p_.n;
    y_ = N_VMake_Serial(static_cast<sunindextype>(p_.state.size()), p_.state.data(), ctx_);  // no copy
    abstol_ = N_VNew_Serial(static_cast<sunindextype>(p_.state.size()), ctx_);
    double* a = N_VGetArrayPointer(abstol_);
    const Layout& l = p_.layout;
    std::vector<double> per_var = {s_.atol_position, s_.atol_position, s_.atol_position,
                                   s_.atol_velocity, s_.atol_velocity, s_.atol_velocity,
                                   s_.atol_density,  s_.atol_energy,   s_.atol_smoothing_length};
    per_var.resize(static_cast<std::size_t>(l.nvar), 0.0);
    for (int f = 0; f < field_count; ++f) {
      const int first = l.first[static_cast<std::size_t>(f)];
      if (first < 0) continue;
      double atol = 0.0;  // FieldTolerance::relative_only
      switch (field_table[f].tolerance) {
        case FieldTolerance::stress:
          atol = s_.atol_stress;
          break;
        case FieldTolerance::damage:
          atol = s_.atol_damage;
          break;
        case FieldTolerance::strain:
          atol = s_.atol_strain;
          break;
        case FieldTolerance::distention:
          atol = s_.atol_distention;
          break;
        case FieldTolerance::relative_only:
          break;
      }
      for (int c = 0; c < field_table[f].blocks; ++c) per_var[static_cast<std::size_t>(first + c)] = atol;
    }
    for (int v = 0; v < l.nvar; ++v)
      for (std::size_t i = 0; i < n; ++i) a[static_cast<std::size_t>(v) * n + i] = per_var[static_cast<std::size_t>(v)];
    mem_ = ERKStepCreate(&Arkode::rhs, t, y_, ctx_);
    if (!mem_) throw RunError("SUNDIALS: ERKStepCreate failed");
    ERKStepSetUserData(mem_, this);
    ERKStepSetTableNum(mem_, table_);
    ERKStepSVtolerances(mem_, s_.rtol, abstol_);
    ERKStepSetStabilityFn(mem_, &Arkode::stability, this);
    ERKStepSetMaxNumSteps(mem_, s_.max_steps_between_outputs);
    // The first step: the SPH limit of the initial state.
    std::vector<double> d(p_.state.size());
    limit_ = sph_.derivatives(p_, p_.state.data(), d.data());
    ++evaluations_;
    if (sph_.fault().found)
      throw NumericalError("initial state: " + describe_fault(sph_.fault(), p_), sph_.fault().particle);
    ERKStepSetInitStep(mem_, 0.5 * limit_.dt);
  }

  StepReport step(double dt_max, Criterion why) override {
    backup_ = p_.state;
    const double t_stop = t_ + dt_max;
    ERKStepSetStopTime(mem_, t_stop);
    double tret = t_;
    int flag = ERKStepEvolve(mem_, t_stop, y_, &tret, ARK_ONE_STEP);
    if (flag < 0) {
      p_.state = backup_;
      std::string what =
          fault_text_.empty() ? std::string("ARKODE step failed (flag ") + std::to_string(flag) + ")" : fault_text_;
      throw NumericalError(what, fault_particle_);
    }
    // The constraints of an accepted step (periodic wrap, h bounds, yield
    // limiter, damage and distention bounds). When they change the state,
    // ARKODE's history no longer matches it: restart from the projected state
    // with the step size reached so far.
    if (sph_.project(p_, p_.state.data(), backup_.data())) {
      double hlast = 0.0;
      ERKStepGetLastStep(mem_, &hlast);
      ERKStepReset(mem_, tret, y_);
      if (hlast > 0.0) ERKStepSetInitStep(mem_, hlast);
    }
    StepReport r;
    r.dt = tret - t_;
    r.limit = limit_;
    if (std::fabs(tret - t_stop) <= 1e-14 * std::max(1.0, std::fabs(t_stop))) r.limit.criterion = why;
    else if (r.dt < 0.999 * limit_.dt) r.limit.criterion = Criterion::error_control;
    t_ = tret;
    return r;
  }

  void reorder(const std::vector<std::uint32_t>& order) override {
    p_.reorder(order);
    start(t_);  // ARKODE's history belongs to the old order
  }
  std::size_t evaluations() const override { return evaluations_; }

 private:
  static int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<Arkode*>(data);
    self->limit_ = self->sph_.derivatives(self->p_, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    ++self->evaluations_;
    if (self->sph_.fault().found) {
      self->fault_text_ = describe_fault(self->sph_.fault(), self->p_);
      self->fault_particle_ = self->sph_.fault().particle;
      return 1;  // recoverable: ARKODE retries with a smaller step
    }
    self->fault_text_.clear();
    return 0;
  }
  static int stability(N_Vector, sunrealtype, sunrealtype* hstab, void* data) {
    *hstab = static_cast<Arkode*>(data)->limit_.dt;
    return 0;
  }
  void release_solver() {
    if (mem_) ERKStepFree(&mem_);
    if (y_) N_VDestroy(y_);
    if (abstol_) N_VDestroy(abstol_);
    mem_ = nullptr;
    y_ = abstol_ = nullptr;
  }
  void release() {
    release_solver();
    if (ctx_) SUNContext_Free(&ctx_);
  }

  Sph& sph_;
  Particles& p_;
  ArkodeSettings s_;
  SUNContext ctx_ = nullptr;
  void* mem_ = nullptr;
  N_Vector y_ = nullptr, abstol_ = nullptr;
  ARKODE_ERKTableID table_;
  double t_ = 0.0;
  TimestepLimit limit_;
  std::size_t evaluations_ = 0;
  std::vector<double> backup_;
  std::string fault_text_;
  std::size_t fault_particle_ = 0;
};

}  // namespace

std::unique_ptr<Integrator> make_arkode(Sph& sph, Particles& p, const ArkodeSettings& s) {
  return std::make_unique<Arkode>(sph, p, s);
}

}  // namespace rubble::hydro
