#pragma once
// The phases of a scenario in time: which phase is active at t, and what entering one does.
//
//   PhaseClock      phase i is active from its start s_i (within 1e-12 s) until the next one's; the
//                   first phase is entered at the first cycle; phases that start in the same cycle
//                   are each entered, in order
//   PhaseSequencer  entering a phase: bimanual on/off, mode, spring force, capture of T, grasp or
//                   release of the object, then the hands' pose generators anchored to the poses
//                   known now (home, the desired poses at the phase's start, the trajectory's start)
//
// Entering a phase allocates (its generators); the cycles in between do not.

#include <cstddef>
#include <memory>
#include <vector>

#include "closed_loop.hpp"
#include "duet/pose_generator.hpp"
#include "scenario.hpp"

namespace duet::app {

class PhaseClock {
 public:
  explicit PhaseClock(const std::vector<PhaseSpec>& phases) : phases_(phases) {}
  // true when a phase is due to be entered at t: the first (before any), or the next one whose
  // start is reached; call enter_next() then, and ask again
  bool entry_due(double t) const {
    return !entered_ || (index_ + 1 < phases_.size() && t >= phases_[index_ + 1].start - 1e-12);
  }
  void enter_next() {
    if (entered_) ++index_;
    entered_ = true;
  }
  std::size_t index() const { return index_; }
  const PhaseSpec& phase() const { return phases_[index_]; }
  double time_in_phase(double t) const { return t - phases_[index_].start; }

 private:
  const std::vector<PhaseSpec>& phases_;
  std::size_t index_ = 0;
  bool entered_ = false;
};

// The generators of one hand during one phase, anchored to the poses known at the phase's start.
struct Anchors {
  Isometry3d home, phase_start, trajectory_start;
  const Isometry3d& of(PoseRef::Kind k) const {
    return k == PoseRef::Kind::Home ? home : k == PoseRef::Kind::PhaseStart ? phase_start : trajectory_start;
  }
};

// The pose generator of `g` (the scenario's `trajectory` for GeneratorSpec::Type::Trajectory) at its
// anchors. Reads a replay file: throws InputError for a bad one.
std::unique_ptr<PoseGenerator> make_generator(const GeneratorSpec& g, const GeneratorSpec& trajectory,
                                              const Anchors& anchors);

class PhaseSequencer {
 public:
  // the home poses are those of the IK's reference at reset
  PhaseSequencer(const Scenario& scenario, const ClosedLoop& loop);

  // Enters every phase due at t (see PhaseClock) into `loop`.
  void advance(double t, ClosedLoop& loop);
  // The desired poses at t, Fig. 3(a): the primary from its generator; the secondary from its own
  // while bimanual is off (with it on, the IK's (27) target, which only the IK knows).
  void desired(double t, const ik::BimanualIK& ik, ik::HandTargets& targets);

  std::size_t index() const { return clock_.index(); }
  const PhaseSpec& phase() const { return clock_.phase(); }

 private:
  void enter(ClosedLoop& loop);

  const Scenario& s_;
  PhaseClock clock_;
  Isometry3d X_home_A_, X_home_B_;
  std::unique_ptr<PoseGenerator> gen_primary_, gen_secondary_;
};

}  // namespace duet::app
