#include "sim/perturbations.hpp"

#include <algorithm>
#include <cmath>

namespace valvesim {
namespace {

void AddVector(const char* prefix, const Vec3& v, Event* e) {
  const std::string p(prefix);
  e->data.emplace_back(p + "_x", v.x());
  e->data.emplace_back(p + "_y", v.y());
  e->data.emplace_back(p + "_z", v.z());
}

}  // namespace

Perturbations::Perturbations(const Scenario& s)
    : dt_s_(s.sim.physics_dt_s), current_(s.current), rng_(s.seed, "current") {
  for (const PushParams& p : s.perturbations) {
    Push push;
    push.params = p;
    push.body_frame = p.frame == "body";
    push.first = std::llround(p.start_s / dt_s_);
    if (p.type == "impulse") {
      push.end = push.first + 1;
      push.force = p.impulse_Ns / dt_s_;
    } else {
      push.end =
          std::max<std::int64_t>(push.first + 1, std::llround((p.start_s + p.duration_s) / dt_s_));
      push.force = p.force_N;
    }
    pushes_.push_back(push);
  }
  for (const CameraOcclusionParams& o : s.camera_occlusions) {
    const std::int64_t first = std::llround(o.start_s / dt_s_);
    occlusions_.push_back(
        {first,
         std::max<std::int64_t>(first + 1, std::llround((o.start_s + o.duration_s) / dt_s_))});
  }
  for (const ThrusterFailureParams& f : s.thruster_failures) {
    failures_.push_back({f, std::llround(f.start_s / dt_s_)});
  }
  for (const ThrusterParams& t : s.vehicle.thrusters) thruster_names_.push_back(t.name);
  thrust_factors_.assign(s.vehicle.thrusters.size(), 1.0);
  current_step_index_ = std::llround(current_.step_time_s / dt_s_);
  if (current_.model == "constant") model_ = CurrentModel::kConstant;
  if (current_.model == "step") model_ = CurrentModel::kStep;
  if (current_.model == "gauss_markov") {
    model_ = CurrentModel::kGaussMarkov;
    phi_ = std::exp(-dt_s_ / current_.time_constant_s);
    for (int i = 0; i < 3; ++i)
      gm_state_[i] = current_.velocity_W_m_s[i] + current_.stddev_m_s[i] * rng_.Normal();
  }
}

void Perturbations::StartEvent(std::size_t i, double t_s, std::vector<Event>* events) const {
  const Push& p = pushes_[i];
  Event e{t_s, "perturbation_start", {}};
  e.data.emplace_back("index", static_cast<std::int64_t>(i));
  e.data.emplace_back("kind", p.params.type);  // not "type": that key names the event
  e.data.emplace_back("frame", p.params.frame);
  if (p.params.type == "impulse") {
    AddVector("impulse_Ns", p.params.impulse_Ns, &e);
  } else {
    AddVector("force_N", p.params.force_N, &e);
    e.data.emplace_back("duration_s", static_cast<double>(p.end - p.first) * dt_s_);
  }
  events->push_back(std::move(e));
}

void Perturbations::Update(std::int64_t step, const Mat3& R_WB, std::vector<Event>* events) {
  const double t = static_cast<double>(step) * dt_s_;
  force_W_.setZero();
  for (std::size_t i = 0; i < pushes_.size(); ++i) {
    const Push& p = pushes_[i];
    if (step == p.first) {
      StartEvent(i, t, events);
    } else if (step == p.end) {
      events->push_back({t, "perturbation_end", {{"index", static_cast<std::int64_t>(i)}}});
    }
    if (step >= p.first && step < p.end) force_W_ += p.body_frame ? Vec3(R_WB * p.force) : p.force;
  }
  UpdateCurrent(step, events);
  UpdateCamera(step, events);
  UpdateThrusters(step, events);
}

void Perturbations::UpdateCamera(std::int64_t step, std::vector<Event>* events) {
  const double t = static_cast<double>(step) * dt_s_;
  for (std::size_t i = 0; i < occlusions_.size(); ++i) {
    const Window& w = occlusions_[i];
    const auto index = static_cast<std::int64_t>(i);
    if (step == w.first) {
      events->push_back(
          {t,
           "camera_occlusion_start",
           {{"index", index}, {"duration_s", static_cast<double>(w.end - w.first) * dt_s_}}});
    } else if (step == w.end) {
      events->push_back({t, "camera_occlusion_end", {{"index", index}}});
    }
  }
}

bool Perturbations::CameraOccludedAt(std::int64_t step) const {
  return std::any_of(occlusions_.begin(), occlusions_.end(),
                     [step](const Window& w) { return step >= w.first && step < w.end; });
}

void Perturbations::UpdateThrusters(std::int64_t step, std::vector<Event>* events) {
  for (std::size_t i = 0; i < failures_.size(); ++i) {
    const Failure& f = failures_[i];
    if (step != f.first) continue;
    const auto k = static_cast<std::size_t>(f.params.thruster);
    thrust_factors_[k] *= f.params.thrust_factor;
    events->push_back({static_cast<double>(step) * dt_s_,
                       "thruster_failure",
                       {{"index", static_cast<std::int64_t>(i)},
                        {"thruster", static_cast<std::int64_t>(k)},
                        {"name", thruster_names_[k]},
                        {"thrust_factor", f.params.thrust_factor}}});
  }
}

void Perturbations::UpdateCurrent(std::int64_t step, std::vector<Event>* events) {
  const double t = static_cast<double>(step) * dt_s_;
  if (model_ == CurrentModel::kNone) {
    current_W_.setZero();
    return;
  }
  if (step == 0) {
    Event e{t, "current_start", {{"model", current_.model}}};
    AddVector("velocity_W_m_s", current_.velocity_W_m_s, &e);
    events->push_back(std::move(e));
  }
  if (model_ == CurrentModel::kConstant) {
    current_W_ = current_.velocity_W_m_s;
  } else if (model_ == CurrentModel::kStep) {
    if (step == current_step_index_ && step > 0) {
      Event e{t, "current_step", {}};
      AddVector("velocity_W_m_s", current_.step_velocity_W_m_s, &e);
      events->push_back(std::move(e));
    }
    current_W_ =
        step >= current_step_index_ ? current_.step_velocity_W_m_s : current_.velocity_W_m_s;
  } else {  // gauss_markov
    if (step > 0) {
      const double k = std::sqrt(1.0 - phi_ * phi_);
      for (int i = 0; i < 3; ++i) {
        const double mean = current_.velocity_W_m_s[i];
        gm_state_[i] =
            mean + phi_ * (gm_state_[i] - mean) + current_.stddev_m_s[i] * k * rng_.Normal();
      }
    }
    current_W_ = gm_state_;
  }
}

}  // namespace valvesim
