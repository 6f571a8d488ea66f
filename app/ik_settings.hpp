#pragma once
// The controller's settings of a scenario: core's IKSettings from the scenario's ik section.

#include "duet/ik/bimanual_ik.hpp"
#include "scenario.hpp"

namespace duet::app {

ik::IKSettings ik_settings(const Scenario& s);

}  // namespace duet::app
