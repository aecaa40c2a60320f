#pragma once
//! natmotion: null-space mass and friction optimization for hands-on robotics (Petersen et al., T-RO 2015).
//! The headers by layer, each including only its own and lower layers (tests/python/test_header_layers.py):
//!   math/       rigid-body and linear-algebra pieces (spatial inertia, poses, spectral and damped inverses);
//!   model/      the robot model loaded from URDF and its preallocated Data;
//!   algorithm/  dynamics, derivatives, the operational space, friction and the measures (1)-(18);
//!   control/    the 1 ms step: the null-space controller, its simulation, the strategies, the torque law;
//!   sim/        offline: the posture optimisation and the hands-on plant (never in the real-time step).

#include "natmotion/algorithm/derivatives.hpp"
#include "natmotion/algorithm/dynamics.hpp"
#include "natmotion/algorithm/friction.hpp"
#include "natmotion/algorithm/measures.hpp"
#include "natmotion/algorithm/operational_space.hpp"
#include "natmotion/algorithm/pose_projection.hpp"
#include "natmotion/control/controller.hpp"
#include "natmotion/control/descent_timing.hpp"
#include "natmotion/control/make_step.hpp"
#include "natmotion/control/robot_torque.hpp"
#include "natmotion/control/simulation.hpp"
#include "natmotion/control/step.hpp"
#include "natmotion/control/strategies.hpp"
#include "natmotion/math/damped_inverse.hpp"
#include "natmotion/math/pose.hpp"
#include "natmotion/math/spectral_inverse.hpp"
#include "natmotion/model/coupling.hpp"
#include "natmotion/model/data.hpp"
#include "natmotion/model/model.hpp"
#include "natmotion/sim/hands_on.hpp"
#include "natmotion/sim/posture_optimization.hpp"
