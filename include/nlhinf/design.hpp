#pragma once
/// @file
/// Umbrella header of nlhinf::design, the gain design of Sec. VII.D (links NLopt; may allocate,
/// never throws; not part of the real-time core, so not in nlhinf.hpp): the three solutions —
/// design_bounds (matrix inequality, Eqs. 30/43/49/53), design_min_energy and
/// design_max_convergence — for every mode, certified by certify(); what the certificate costs in
/// bandwidth (certified_bandwidth_limit), the implementation limits a design must meet and the
/// designs under them (design_min_gamma, design_max_performance). See
/// docs/gain-design.md.

#include "nlhinf/design/bandwidth_limit.hpp"
#include "nlhinf/design/bounds.hpp"
#include "nlhinf/design/certificate_structure.hpp"
#include "nlhinf/design/certify.hpp"
#include "nlhinf/design/implementation_limits.hpp"
#include "nlhinf/design/max_convergence.hpp"
#include "nlhinf/design/min_energy.hpp"
#include "nlhinf/design/problem.hpp"
#include "nlhinf/design/result.hpp"
#include "nlhinf/design/within_limits.hpp"
