#include "phases.hpp"

#include "duet/so3.hpp"

namespace duet::app {
namespace {

Isometry3d apply_ref(Isometry3d X, const PoseRef& ref) {
  X.translation() += ref.offset;
  X.linear() = so3::exp(ref.rotate) * X.linear();
  return X;
}

}  // namespace

std::unique_ptr<PoseGenerator> make_generator(const GeneratorSpec& g, const GeneratorSpec& trajectory,
                                              const Anchors& a) {
  using T = GeneratorSpec::Type;
  const GeneratorSpec& s = g.type == T::Trajectory ? trajectory : g;
  const Isometry3d X = apply_ref(a.of(s.at.kind), s.at);
  switch (s.type) {
    case T::Hold: return std::make_unique<HoldGenerator>(X);
    case T::Sine: {
      SineParams p;
      p.position_amplitude = s.position_amplitude;
      p.orientation_amplitude = s.orientation_amplitude;
      p.frequency = s.frequency;
      p.phase = s.phase;
      return std::make_unique<SineGenerator>(X, p);
    }
    case T::MinJerk: return std::make_unique<MinJerkGenerator>(a.phase_start, X, s.duration);
    case T::Replay: {
      std::vector<WristSample> samples = read_wrist_csv(s.file);
      const Vector3d p0 = samples.front().p;
      const Quaterniond q0 = samples.front().q;
      for (WristSample& w : samples) {  // relative to the first sample, scaled, anchored at X
        w.p = (q0.conjugate() * (w.p - p0)).cwiseProduct(s.scale);
        w.q = q0.conjugate() * w.q;
      }
      return std::make_unique<ReplayGenerator>(std::move(samples), s.filter_time_constant, X);
    }
    case T::Trajectory: break;
  }
  return std::make_unique<HoldGenerator>(X);
}

PhaseSequencer::PhaseSequencer(const Scenario& s, const ClosedLoop& loop)
    : s_(s), clock_(s.phases), X_home_A_(loop.ik().X_ref_primary()), X_home_B_(loop.ik().X_ref_secondary()) {}

void PhaseSequencer::advance(double t, ClosedLoop& loop) {
  while (clock_.entry_due(t)) {
    clock_.enter_next();
    enter(loop);
  }
}

void PhaseSequencer::enter(ClosedLoop& loop) {
  const PhaseSpec& ph = clock_.phase();
  ik::BimanualIK& ik = loop.ik();
  if (ph.bimanual) ik.set_bimanual(*ph.bimanual);
  if (ph.mode) ik.set_mode(*ph.mode);
  if (ph.spring_force) ik.set_spring(*ph.spring_force, ik.settings().spring_k);
  if (ph.capture_relative_target) ik.capture_relative_target();
  if (loop.object() && ph.grasp) loop.object()->set_grasp(loop.plant(), *ph.grasp);
  // anchors: the trajectory's start pose, resolved from the current desired poses
  const Isometry3d X_des_A = loop.X_des_A(), X_des_B = loop.X_des_B();
  Anchors a_A{X_home_A_, X_des_A, X_des_A};
  a_A.trajectory_start = make_generator(s_.trajectory, s_.trajectory, a_A)->sample(0.0).X;
  const Isometry3d T = ik.relative_target_spring();
  Anchors a_B{X_home_B_, X_des_B, a_A.trajectory_start * T};
  gen_primary_ = make_generator(ph.primary, s_.trajectory, a_A);
  gen_secondary_ = ph.secondary ? make_generator(*ph.secondary, s_.trajectory, a_B)
                                : std::make_unique<HoldGenerator>(X_des_B);
}

void PhaseSequencer::desired(double t, const ik::BimanualIK& ik, ik::HandTargets& targets) {
  const double t_phase = clock_.time_in_phase(t);
  const PoseSample sa = gen_primary_->sample(t_phase);
  targets.X_des_primary = sa.X;
  targets.V_des_primary = sa.V;
  if (ik.settings().bimanual) {
    targets.X_des_secondary = ik.X_des_secondary_used();
  } else {
    const PoseSample sb = gen_secondary_->sample(t_phase);
    targets.X_des_secondary = sb.X;
    targets.V_des_secondary = sb.V;
  }
}

}  // namespace duet::app
