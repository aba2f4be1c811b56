#pragma once
/// @file
/// Umbrella header of the real-time core of nlhinf (Eigen only, no heap, no exceptions):
/// Yang & Kung, "Nonlinear H∞ Flight Control of General Six-Degree-of-Freedom Motions",
/// J. Guidance, Control, and Dynamics 23(2), 2000. It also brings in <Eigen/Geometry>, so the
/// vectors it hands out have .cross() and the other members embedders reach for.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nlhinf/version.hpp"

#include "nlhinf/core/assert.hpp"
#include "nlhinf/core/attitude.hpp"
#include "nlhinf/core/certificate.hpp"
#include "nlhinf/core/constants.hpp"
#include "nlhinf/core/cross_product.hpp"
#include "nlhinf/core/gains.hpp"
#include "nlhinf/core/hjpdi.hpp"
#include "nlhinf/core/mass_properties.hpp"
#include "nlhinf/core/matrix_exponential.hpp"
#include "nlhinf/core/normalization.hpp"
#include "nlhinf/core/plant.hpp"
#include "nlhinf/core/rigid_body.hpp"
#include "nlhinf/core/status.hpp"
#include "nlhinf/core/types.hpp"
#include "nlhinf/core/units.hpp"
#include "nlhinf/core/weights.hpp"

#include "nlhinf/analysis/loop_linearization.hpp"
#include "nlhinf/analysis/margins.hpp"

#include "nlhinf/control/attitude_state.hpp"
#include "nlhinf/control/gain_bounds.hpp"
#include "nlhinf/control/hover.hpp"
#include "nlhinf/control/hover_velocity_only.hpp"
#include "nlhinf/control/mode.hpp"
#include "nlhinf/control/modes.hpp"
#include "nlhinf/control/open_loop.hpp"
#include "nlhinf/control/sampled_controller.hpp"
#include "nlhinf/control/velocity_attitude.hpp"
#include "nlhinf/control/velocity_body_rate.hpp"
#include "nlhinf/control/velocity_rate_state.hpp"

#include "nlhinf/gust/disturbance.hpp"
#include "nlhinf/gust/dryden.hpp"
#include "nlhinf/gust/gauss_markov.hpp"
#include "nlhinf/gust/held_noise.hpp"
#include "nlhinf/gust/philox.hpp"
#include "nlhinf/gust/portable_math.hpp"
