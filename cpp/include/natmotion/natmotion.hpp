#pragma once
//! natmotion: null-space mass and friction optimization for hands-on robotics (Petersen et al., T-RO 2015).

#include "natmotion/controller.hpp"
#include "natmotion/damped_inverse.hpp"
#include "natmotion/data.hpp"
#include "natmotion/derivatives.hpp"
#include "natmotion/dynamics.hpp"
#include "natmotion/friction.hpp"
#include "natmotion/measures.hpp"
#include "natmotion/model.hpp"
#include "natmotion/operational_space.hpp"
#include "natmotion/pose.hpp"
#include "natmotion/hands_on.hpp"
#include "natmotion/posture_optimization.hpp"
#include "natmotion/simulation.hpp"
#include "natmotion/step.hpp"
#include "natmotion/strategies.hpp"
#include "natmotion/spectral_inverse.hpp"
